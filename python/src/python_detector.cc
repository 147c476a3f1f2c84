#include "python_detector.h"

#include <pybind11/numpy.h>

#include <cmath>
#include <utility>

#include "beamguide/common/errors.h"
#include "convert.h"

namespace beamguide::python {
namespace {

// beamguide.DetectorError, created once with the module (never freed: the
// module lives as long as the interpreter)
PyObject* g_detector_error = nullptr;

}  // namespace

void DetectorCallError::Raise() const {
  py::raise_from(*error_, g_detector_error != nullptr ? g_detector_error : PyExc_RuntimeError, what());
}

void BindDetectorError(py::module_& m) {
  g_detector_error = PyErr_NewExceptionWithDoc(
      "beamguide._core.DetectorError",
      "A Python detector raised: the message names the detector and the frame, __cause__ is its exception.",
      PyExc_RuntimeError, nullptr);
  m.attr("DetectorError") = py::handle(g_detector_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const DetectorCallError& e) {
      e.Raise();
    }
  });
}

vision::SpotMeasurement Answer(const py::handle& result, const std::string& where) {
  vision::SpotMeasurement m;
  bool found = false;
  if (py::isinstance<py::dict>(result)) {
    const auto d = py::reinterpret_borrow<py::dict>(result);
    for (const char* key : {"found", "u_px", "v_px"}) {
      if (!d.contains(key)) throw ConfigError(where + ": the dict has no '" + key + "'");
    }
    found = py::bool_(d["found"]);
    m.u_px = py::float_(d["u_px"]);
    m.v_px = py::float_(d["v_px"]);
    if (d.contains("cov_uu_px2")) m.cov_uu_px2 = py::float_(d["cov_uu_px2"]);
    if (d.contains("cov_uv_px2")) m.cov_uv_px2 = py::float_(d["cov_uv_px2"]);
    if (d.contains("cov_vv_px2")) m.cov_vv_px2 = py::float_(d["cov_vv_px2"]);
    if (d.contains("signal")) m.signal = py::float_(d["signal"]);
  } else if (py::isinstance<py::tuple>(result) || py::isinstance<py::list>(result)) {
    const auto t = py::reinterpret_borrow<py::sequence>(result);
    if (t.size() != 3) throw ConfigError(where + ": expected (found, u_px, v_px), got " + std::to_string(t.size()) + " items");
    found = py::bool_(t[0]);
    m.u_px = py::float_(t[1]);
    m.v_px = py::float_(t[2]);
  } else {
    throw ConfigError(where + ": expected (found, u_px, v_px) or a dict, got " +
                      std::string(py::str(result.get_type().attr("__name__"))));
  }
  if (found && !(std::isfinite(m.u_px) && std::isfinite(m.v_px))) {
    throw ConfigError(where + ": found a spot at a non-finite centre");
  }
  m.status = found ? vision::SpotStatus::kFound : vision::SpotStatus::kNoSpot;
  return m;
}

vision::SpotMeasurement CallDetector(const py::object& fn, const cv::Mat& image, const std::string& where) {
  py::array view = ArrayFromMat(image);
  // read-only: a detector writing into the frame would change what the others see
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  py::object result;
  try {
    result = fn(view);
  } catch (py::error_already_set& e) {
    std::string message = where + ": " + e.what();  // before e is moved from
    throw DetectorCallError(message, std::move(e));
  }
  try {
    return Answer(result, where);
  } catch (py::error_already_set& e) {  // a value that is no number or bool
    throw ConfigError(where + ": unreadable answer: " + e.what());
  }
}

PythonSpotDetector::PythonSpotDetector(py::object fn, std::string name, const vision::CameraModel& camera)
    : fn_(std::move(fn)), name_(std::move(name)), camera_(camera) {}

PythonSpotDetector::~PythonSpotDetector() {
  // the loop may end (or unwind) without the GIL: drop fn's reference with it
  py::gil_scoped_acquire gil;
  fn_ = py::object();
}

vision::SpotMeasurement PythonSpotDetector::Detect(const vision::ImageFrame& frame) {
  vision::SpotMeasurement m;
  {
    py::gil_scoped_acquire gil;
    m = CallDetector(fn_, frame.image,
                     "detector '" + name_ + "' on frame " + std::to_string(frame.index) + " (t = " +
                         FormatValue(frame.time_s) + " s)");
  }
  camera_.PixelToDetector(m.u_px, m.v_px, m.x_m, m.y_m);
  const double s2 = camera_.metres_per_px() * camera_.metres_per_px();
  m.cov_xx_m2 = m.cov_uu_px2 * s2;
  m.cov_xy_m2 = m.cov_uv_px2 * s2;
  m.cov_yy_m2 = m.cov_vv_px2 * s2;
  return m;
}

}  // namespace beamguide::python
