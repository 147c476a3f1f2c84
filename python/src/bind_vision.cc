// beamguide.Detector, detect, detect_batch, detector_names, crlb.
#include <pybind11/stl.h>

#include <memory>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/vision/camera_model.h"
#include "beamguide/vision/crlb.h"
#include "beamguide/vision/spot_detector.h"
#include "bindings.h"
#include "convert.h"

namespace beamguide::python {
namespace {

vision::CameraModel::Params CameraParams(const py::object& camera) {
  vision::CameraModel::Params p;
  LoadParams(ToYaml(camera, "camera"), "camera", p);
  return p;
}

// One detector with its tracking state; params and camera as dicts.
class PyDetector {
 public:
  PyDetector(const std::string& name, const py::object& params, const py::object& camera, int bit_depth)
      : camera_(CameraParams(camera)),
        detector_(vision::MakeSpotDetector(name, ToYaml(params, name), camera_)),
        bit_depth_(bit_depth) {}

  py::dict Detect(const py::array& image) {
    vision::ImageFrame frame = FrameFromArray(image, bit_depth_, "image");
    frame.index = index_++;
    vision::SpotMeasurement m;
    {
      py::gil_scoped_release release;  // the array stays referenced by the caller
      m = detector_->Detect(frame);
    }
    return MeasurementDict(m);
  }

  // Every frame of a (frames, height, width) stack, in order (tracking carries over).
  py::dict DetectBatch(const py::array& stack) {
    if (stack.ndim() != 3) throw InputError("stack: expected (frames, height, width)");
    const auto n = stack.shape(0);
    py::array_t<double> u(n), v(n), cuu(n), cvv(n), cuv(n), signal(n), spot_sigma(n), snr(n), x(n), y(n);
    py::array_t<bool> found(n);
    py::list status;
    py::module_ np = py::module_::import("numpy");
    for (py::ssize_t k = 0; k < n; ++k) {
      const py::array frame_k = stack[py::int_(k)];
      vision::ImageFrame frame = FrameFromArray(frame_k, bit_depth_, "stack[" + std::to_string(k) + "]");
      frame.index = index_++;
      vision::SpotMeasurement m;
      {
        py::gil_scoped_release release;
        m = detector_->Detect(frame);
      }
      found.mutable_at(k) = m.found();
      status.append(vision::ToString(m.status));
      u.mutable_at(k) = m.u_px;
      v.mutable_at(k) = m.v_px;
      cuu.mutable_at(k) = m.cov_uu_px2;
      cvv.mutable_at(k) = m.cov_vv_px2;
      cuv.mutable_at(k) = m.cov_uv_px2;
      signal.mutable_at(k) = m.signal;
      spot_sigma.mutable_at(k) = m.sigma_px;
      snr.mutable_at(k) = m.snr;
      x.mutable_at(k) = m.x_m;
      y.mutable_at(k) = m.y_m;
    }
    py::dict d;
    d["found"] = found;
    d["status"] = np.attr("array")(status);
    d["u_px"] = u;
    d["v_px"] = v;
    d["cov_uu_px2"] = cuu;
    d["cov_uv_px2"] = cuv;
    d["cov_vv_px2"] = cvv;
    d["signal"] = signal;
    d["spot_sigma_px"] = spot_sigma;
    d["snr"] = snr;
    d["x_m"] = x;
    d["y_m"] = y;
    return d;
  }

  void Reset() {
    detector_->Reset();
    index_ = 0;
  }
  std::string name() const { return detector_->name(); }

 private:
  vision::CameraModel camera_;
  std::unique_ptr<vision::SpotDetector> detector_;
  int bit_depth_;
  std::int64_t index_ = 0;
};

vision::CrlbNoise ParseNoise(const std::string& noise) {
  if (noise == "exact") return vision::CrlbNoise::kExact;
  if (noise == "shifted-poisson") return vision::CrlbNoise::kShiftedPoisson;
  if (noise == "poisson") return vision::CrlbNoise::kPoissonOnly;
  throw ConfigError("noise: '" + noise + "' is not one of exact, shifted-poisson, poisson");
}

}  // namespace

void BindVision(py::module_& m) {
  m.def("detector_names", &vision::SpotDetectorNames, "Names of the built-in spot detectors.");

  py::class_<PyDetector>(m, "Detector",
                         "A spot detector by name, with its params as a dict (the keys of its YAML block).\n"
                         "Keeps its tracking state between detect() calls; reset() forgets it.")
      .def(py::init<const std::string&, const py::object&, const py::object&, int>(), py::arg("name"),
           py::arg("params") = py::none(), py::arg("camera") = py::none(), py::arg("bit_depth") = 0)
      .def("detect", &PyDetector::Detect, py::arg("image"),
           "Measures the spot in a 2-D uint8/uint16/float array; returns a dict (found, status, u_px, v_px, ...).")
      .def("detect_batch", &PyDetector::DetectBatch, py::arg("stack"),
           "Measures every frame of a (frames, height, width) array; returns a dict of numpy arrays.")
      .def("reset", &PyDetector::Reset)
      .def_property_readonly("name", &PyDetector::name);

  m.def(
      "crlb",
      [](double sigma_px, double signal_e, double background_e, double read_noise_e, double u_px, double v_px,
         int half_window_px, const std::string& noise) {
        vision::CrlbSpot spot;
        spot.sigma_px = sigma_px;
        spot.signal_e = signal_e;
        spot.background_e = background_e;
        spot.read_noise_e = read_noise_e;
        spot.u_px = u_px;
        spot.v_px = v_px;
        spot.half_window_px = half_window_px;
        const vision::CrlbResult r = vision::PixelGaussianCrlb(spot, ParseNoise(noise));
        py::dict d;
        d["sd_u_px"] = r.sd_u_px;
        d["sd_v_px"] = r.sd_v_px;
        d["cov_uv_px2"] = r.cov_uv_px2;
        d["sd_signal_e"] = r.sd_signal_e;
        d["sd_background_e"] = r.sd_background_e;
        return d;
      },
      py::arg("sigma_px"), py::arg("signal_e"), py::arg("background_e"), py::arg("read_noise_e"),
      py::arg("u_px") = 0.0, py::arg("v_px") = 0.0, py::arg("half_window_px") = 5, py::arg("noise") = "exact",
      "Cramer-Rao bound of a pixel-integrated Gaussian spot (vision/crlb.h); noise: exact, shifted-poisson, "
      "poisson.");
}

}  // namespace beamguide::python
