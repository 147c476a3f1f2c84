// A detector written in Python: fn(image) -> (found, u_px, v_px) or a dict,
// called back from C++ by beamguide.bench (every frame of the bench) and by
// the closed loop (PythonSpotDetector, a vision::SpotDetector).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "beamguide/vision/camera_model.h"
#include "beamguide/vision/image_frame.h"
#include "beamguide/vision/spot_detector.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::python {

namespace py = pybind11;

// fn raised: the Python error, kept to be raised again (chained) as
// beamguide.DetectorError once the C++ caller has unwound; what() names the
// detector and the frame.
class DetectorCallError : public std::runtime_error {
 public:
  DetectorCallError(const std::string& message, py::error_already_set error)
      : std::runtime_error(message), error_(std::make_shared<py::error_already_set>(std::move(error))) {}
  // Sets beamguide.DetectorError (its __cause__ fn's exception) as the Python
  // error; the caller then throws py::error_already_set. Needs the GIL.
  void Raise() const;

 private:
  std::shared_ptr<py::error_already_set> error_;
};

// Registers beamguide.DetectorError (a RuntimeError) in the module.
void BindDetectorError(py::module_& m);

// fn's answer: (found, u_px, v_px) or a dict with found, u_px, v_px and
// optionally cov_uu_px2, cov_uv_px2, cov_vv_px2, signal (Detector.detect's
// dict is one). Anything else is a ConfigError naming `where`.
vision::SpotMeasurement Answer(const py::handle& result, const std::string& where);

// Calls fn on a read-only numpy view of `image` (no copy; the view keeps the
// buffer alive, but a camera in the loop renders its next frame into it) and
// reads the answer. Needs the GIL. fn raising: DetectorCallError; an unusable
// answer: ConfigError; both name `where`.
vision::SpotMeasurement CallDetector(const py::object& fn, const cv::Mat& image, const std::string& where);

// The closed loop's camera detector calling fn on each frame (with the GIL,
// which the loop need not hold). It fills the detector-plane metres from the
// pixels through the camera model; it has no tracking window (the camera
// renders whole frames) and no state to reset (fn keeps its own).
class PythonSpotDetector : public vision::SpotDetector {
 public:
  PythonSpotDetector(py::object fn, std::string name, const vision::CameraModel& camera);
  ~PythonSpotDetector() override;
  PythonSpotDetector(const PythonSpotDetector&) = delete;
  PythonSpotDetector& operator=(const PythonSpotDetector&) = delete;

  vision::SpotMeasurement Detect(const vision::ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return name_; }

 private:
  py::object fn_;
  std::string name_;
  vision::CameraModel camera_;
};

}  // namespace beamguide::python
