#include "convert.h"

#include <cmath>
#include <opencv2/core.hpp>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"

namespace beamguide::python {

YAML::Node ToYaml(const py::handle& obj, const std::string& where) {
  if (obj.is_none()) return YAML::Node(YAML::NodeType::Null);
  // bool before int: Python's bool is an int
  if (py::isinstance<py::bool_>(obj)) return YAML::Node(obj.cast<bool>());
  if (py::isinstance<py::int_>(obj)) return YAML::Node(obj.cast<long long>());
  if (py::isinstance<py::float_>(obj)) return ShortestDouble(obj.cast<double>());
  if (py::isinstance<py::str>(obj)) return YAML::Node(obj.cast<std::string>());
  if (py::isinstance<py::dict>(obj)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& item : obj.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first)) throw ConfigError(where + ": keys must be strings");
      const std::string key = item.first.cast<std::string>();
      map[key] = ToYaml(item.second, where + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    int i = 0;
    for (const auto& item : obj) seq.push_back(ToYaml(item, where + "[" + std::to_string(i++) + "]"));
    return seq;
  }
  // numpy scalars and anything else float() or int() accepts
  if (py::hasattr(obj, "dtype")) {
    const py::dtype dt = obj.attr("dtype").cast<py::dtype>();
    if (dt.kind() == 'f') return ShortestDouble(obj.cast<double>());
    if (dt.kind() == 'i' || dt.kind() == 'u') return YAML::Node(obj.cast<long long>());
    if (dt.kind() == 'b') return YAML::Node(obj.cast<bool>());
  }
  throw ConfigError(where + ": cannot use a value of type " + std::string(py::str(obj.get_type().attr("__name__"))));
}

namespace {

cv::Mat FloatToAdu(const py::array& array, const std::string& where) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  const auto h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  cv::Mat out(h, w, CV_16UC1);
  const double* src = a.data();
  double max_value = 0.0;
  for (int v = 0; v < h; ++v) {
    auto* row = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < w; ++u) {
      const double x = src[static_cast<std::size_t>(v) * w + u];
      if (!std::isfinite(x) || x < 0.0 || x > 65535.0) {
        throw InputError(where + ": pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                         ") is not a count in [0, 65535]");
      }
      max_value = std::max(max_value, x);
      row[u] = static_cast<std::uint16_t>(std::lround(x));
    }
  }
  if (max_value <= 1.0 && h * w > 1) {
    throw InputError(where + ": every value lies in [0, 1]: a normalised image; detectors need counts (ADU), "
                             "so multiply by the full scale first");
  }
  return out;
}

}  // namespace

vision::ImageFrame FrameFromArray(const py::array& array, int bit_depth, const std::string& where) {
  if (array.ndim() != 2) {
    throw InputError(where + ": expected a 2-D grey image, got " + std::to_string(array.ndim()) + " dimensions");
  }
  if (array.shape(0) < 1 || array.shape(1) < 1) throw InputError(where + ": empty image");
  vision::ImageFrame frame;
  const char kind = array.dtype().kind();
  const auto item = array.itemsize();
  int type = -1;
  if (kind == 'u' && item == 1) type = CV_8UC1;
  if (kind == 'u' && item == 2) type = CV_16UC1;
  if (type >= 0) {
    // a view when each row is contiguous (any row stride), else one contiguous copy
    py::array view = array;
    if (array.strides(1) != item || array.strides(0) < array.shape(1) * item) {
      view = py::array::ensure(array, py::array::c_style);
    }
    frame.image = cv::Mat(static_cast<int>(view.shape(0)), static_cast<int>(view.shape(1)), type,
                          const_cast<void*>(view.data()), static_cast<std::size_t>(view.strides(0)));
    if (view.ptr() != array.ptr()) frame.image = frame.image.clone();  // the temporary dies here
  } else if (kind == 'f') {
    frame.image = FloatToAdu(array, where);
  } else {
    throw InputError(where + ": pixel type " + std::string(py::str(array.dtype())) +
                     " not supported (uint8, uint16, float32 or float64)");
  }
  frame.bit_depth = bit_depth > 0 ? bit_depth : (type == CV_8UC1 ? 8 : 16);
  return frame;
}

py::array ArrayFromMat(const cv::Mat& mat) {
  py::dtype dt;
  switch (mat.type()) {
    case CV_8UC1: dt = py::dtype::of<std::uint8_t>(); break;
    case CV_16UC1: dt = py::dtype::of<std::uint16_t>(); break;
    case CV_64FC1: dt = py::dtype::of<double>(); break;
    default: throw std::logic_error("ArrayFromMat: unsupported cv::Mat type");
  }
  // the capsule holds a reference to the Mat's buffer for as long as numpy needs it
  auto* owner = new cv::Mat(mat);
  py::capsule keep(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
  return py::array(dt, {mat.rows, mat.cols}, {static_cast<py::ssize_t>(mat.step[0]), static_cast<py::ssize_t>(mat.elemSize())},
                   mat.data, keep);
}

py::dict MeasurementDict(const vision::SpotMeasurement& m) {
  py::dict d;
  d["found"] = m.found();
  d["status"] = vision::ToString(m.status);
  d["u_px"] = m.u_px;
  d["v_px"] = m.v_px;
  d["cov_uu_px2"] = m.cov_uu_px2;
  d["cov_uv_px2"] = m.cov_uv_px2;
  d["cov_vv_px2"] = m.cov_vv_px2;
  d["sigma_u_px"] = std::sqrt(std::max(0.0, m.cov_uu_px2));
  d["sigma_v_px"] = std::sqrt(std::max(0.0, m.cov_vv_px2));
  d["signal"] = m.signal;
  d["spot_sigma_px"] = m.sigma_px;
  d["snr"] = m.snr;
  d["x_m"] = m.x_m;
  d["y_m"] = m.y_m;
  d["cov_xx_m2"] = m.cov_xx_m2;
  d["cov_xy_m2"] = m.cov_xy_m2;
  d["cov_yy_m2"] = m.cov_yy_m2;
  d["d_major_px"] = m.d_major_px;
  d["d_minor_px"] = m.d_minor_px;
  d["orientation_rad"] = m.orientation_rad;
  d["scale_px"] = m.scale_px;
  d["binning"] = m.binning;
  return d;
}

py::dict TruthDict(const vision::SpotTruth& t) {
  py::dict d;
  d["beam_on"] = t.beam_on;
  d["on_active_area"] = t.on_active_area;
  d["u_px"] = t.u_px;
  d["v_px"] = t.v_px;
  d["x_m"] = t.x_m;
  d["y_m"] = t.y_m;
  d["signal_e"] = t.signal_e;
  d["sigma_u_px"] = t.sigma_u_px;
  d["sigma_v_px"] = t.sigma_v_px;
  d["incidence_rad"] = t.incidence_rad;
  return d;
}

}  // namespace beamguide::python
