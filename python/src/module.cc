// beamguide._core: the C++ libraries for Python. Errors become
// beamguide.ConfigError (a ValueError), beamguide.InputError and
// beamguide.OutputError (an InputError) with the same one-line message the
// command-line tool prints; a Python detector that raises, beamguide.DetectorError.
#include <pybind11/pybind11.h>

#include "beamguide/common/errors.h"
#include "beamguide/common/revision.h"
#include "beamguide/common/share_dir.h"
#include "bindings.h"
#include "python_detector.h"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "beamguide: laser-beam end-effector guidance (Koren & Shoham 1987) from Python";
  m.attr("__version__") = beamguide::BuildVersion();
  m.attr("revision") = beamguide::BuildRevision();
  py::register_exception<beamguide::ConfigError>(m, "ConfigError", PyExc_ValueError);
  const auto& input_error = py::register_exception<beamguide::InputError>(m, "InputError", PyExc_OSError);
  py::register_exception<beamguide::OutputError>(m, "OutputError", input_error.ptr());
  beamguide::python::BindDetectorError(m);
  m.def("_share_dir", &beamguide::ShareDir, "share/beamguide beside the libraries (plotting scripts, scenarios)");
  beamguide::python::BindVision(m);
  beamguide::python::BindSim(m);
  beamguide::python::BindData(m);
  beamguide::python::BindBench(m);
}
