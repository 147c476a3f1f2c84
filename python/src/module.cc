// beamguide._core: the C++ libraries for Python. Errors become
// beamguide.ConfigError (a ValueError) and beamguide.InputError (an OSError)
// with the same one-line message the command-line tool prints.
#include <pybind11/pybind11.h>

#include "beamguide/common/errors.h"
#include "beamguide/common/revision.h"
#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "beamguide: laser-beam end-effector guidance (Koren & Shoham 1987) from Python";
  m.attr("__version__") = beamguide::BuildVersion();
  m.attr("revision") = beamguide::BuildRevision();
  py::register_exception<beamguide::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<beamguide::InputError>(m, "InputError", PyExc_OSError);
  beamguide::python::BindVision(m);
  beamguide::python::BindSim(m);
  beamguide::python::BindData(m);
  beamguide::python::BindBench(m);
}
