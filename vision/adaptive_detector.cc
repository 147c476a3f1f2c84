#include "beamguide/vision/adaptive_detector.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "beamguide/vision/detector_common.h"

namespace beamguide::vision::detail {

namespace {

double NumberOr(const YAML::Node& config, const char* key, double fallback) {
  if (!config || !config.IsMap() || !config[key]) return fallback;
  try {
    return config[key].as<double>();
  } catch (const YAML::Exception&) {
    return fallback;  // the detector's own loader reports the bad value
  }
}

// bins b x b, each the sum of (p - background + pedestal) over its pixels
// divided by `divisor`; the background is separable (plane and column/row
// terms), so its sum over a bin is a column part plus a row part
template <class T>
void BinT(const cv::Mat& in, int b, double divisor, const BackgroundPlane* background, cv::Mat& out) {
  const int w = in.cols / b, h = in.rows / b;
  out.create(h, w, CV_16UC1);
  std::vector<double> acc(static_cast<std::size_t>(w)), col_sum(static_cast<std::size_t>(w), 0.0);
  double pedestal = 0.0;
  if (background != nullptr) {
    const double base = background->At(0, 0);
    for (int x = 0; x < w * b; ++x) col_sum[static_cast<std::size_t>(x / b)] += background->At(x, 0) - base;
    for (double& c : col_sum) c *= b;  // b rows in every bin
    pedestal = background->At(0.5 * in.cols, 0.5 * in.rows);
  }
  const double inv = 1.0 / divisor;
  for (int y = 0; y < h; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0);
    double row_sum = 0.0;  // the background's row part (and base) over the bin's rows, per pixel column
    if (background != nullptr) {
      for (int r = 0; r < b; ++r) row_sum += background->At(0, y * b + r);
      row_sum *= b;  // b columns
    }
    for (int r = 0; r < b; ++r) {
      const T* p = in.ptr<T>(y * b + r);
      for (int x = 0; x < w; ++x) {
        const T* q = p + x * b;
        double s = 0.0;
        for (int c = 0; c < b; ++c) s += q[c];
        acc[static_cast<std::size_t>(x)] += s;
      }
    }
    auto* o = out.ptr<std::uint16_t>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(x);
      const double sum = background != nullptr ? acc[i] - col_sum[i] - row_sum + b * b * pedestal : acc[i];
      o[x] = static_cast<std::uint16_t>(std::clamp(std::floor(sum * inv + 0.5), 0.0, 65535.0));
    }
  }
}

double FullScale(const ImageFrame& frame) {
  const int container = frame.image.depth() == CV_8U ? 8 : 16;
  const int bits = frame.bit_depth > 0 && frame.bit_depth <= container ? frame.bit_depth : container;
  return std::ldexp(1.0, bits) - 1.0;
}

}  // namespace

void BinFrame(const ImageFrame& frame, int b, double divisor, const BackgroundPlane* background, ImageFrame& out) {
  if (frame.image.depth() == CV_8U) BinT<std::uint8_t>(frame.image, b, divisor, background, out.image);
  else BinT<std::uint16_t>(frame.image, b, divisor, background, out.image);
  out.index = frame.index;
  out.time_s = frame.time_s;
  out.bit_depth = 16;
}

AdaptiveScaleDetector::AdaptiveScaleDetector(std::string name, const YAML::Node& config, const CameraModel& camera,
                                             Builder build, double target_sigma_px,
                                             std::vector<std::string> sigma_keys, int tracking_window_half_px)
    : name_(std::move(name)),
      config_(YAML::Clone(config)),
      camera_(camera),
      build_(std::move(build)),
      target_sigma_px_(target_sigma_px),
      sigma_keys_(std::move(sigma_keys)),
      window_half_px_(tracking_window_half_px) {
  nominal_ = build_(config_);  // also validates the keys
  gain_e_per_adu_ = NumberOr(config_, "gain_e_per_adu", 1.0);
  offset_adu_ = NumberOr(config_, "offset_adu", 0.0);
  read_noise_e_ = NumberOr(config_, "read_noise_e", 2.0);
  saturation_adu_ = NumberOr(config_, "saturation_adu", 0.0);
}

void AdaptiveScaleDetector::Reset() {
  nominal_->Reset();
  for (auto& entry : binned_) entry.second->Reset();
  tracking_ = false;
  binning_ = 1;
  scale_px_ = 0.0;
  sigma_ref_px_ = 0.0;
  last_acquisition_empty_ = false;
  frames_since_acquisition_ = 0;
}

SpotDetector& AdaptiveScaleDetector::BinnedDetector(int b, double divisor, double sigma_b) {
  // rebuilt when the binned spot's size moved by more than 10%
  if (!sigma_keys_.empty() && std::fabs(sigma_b - binned_sigma_px_) > 0.1 * sigma_b) {
    binned_.clear();
    binned_sigma_px_ = sigma_b;
  }
  auto& slot = binned_[{b, static_cast<int>(divisor)}];
  if (!slot) {
    YAML::Node c = YAML::Clone(config_);
    if (!c.IsMap()) c = YAML::Node(YAML::NodeType::Map);
    // the sensor model of a bin: b^2 pixels summed, then divided by `divisor`
    c["offset_adu"] = offset_adu_ * b * b / divisor;
    c["gain_e_per_adu"] = gain_e_per_adu_ * divisor;
    c["read_noise_e"] = read_noise_e_ * b;
    c["saturation_adu"] = 65535.0 + 1.0;  // tested on the frame's own pixels instead
    for (const std::string& key : sigma_keys_) c[key] = std::clamp(binned_sigma_px_, 0.5, 50.0);
    slot = build_(c);
  }
  return *slot;
}

SpotMeasurement AdaptiveScaleDetector::RunAt(const ImageFrame& frame, int b) {
  if (b <= 1) {
    SpotMeasurement m = nominal_->Detect(frame);
    m.scale_px = scale_px_;
    return m;
  }
  const double divisor = std::max(1.0, std::ceil(b * b * FullScale(frame) / 65535.0));
  BinFrame(frame, b, divisor, &tilt_, binned_frame_);
  SpotMeasurement m = BinnedDetector(b, divisor, scale_px_ / b).Detect(binned_frame_);
  // back to the frame's pixels: bin j covers pixels b j .. b j + b - 1
  m.u_px = b * m.u_px + 0.5 * (b - 1);
  m.v_px = b * m.v_px + 0.5 * (b - 1);
  m.cov_uu_px2 *= b * b;
  m.cov_uv_px2 *= b * b;
  m.cov_vv_px2 *= b * b;
  m.sigma_px *= b;
  m.binning = b;
  m.scale_px = scale_px_;
  FillMetres(camera_, m);
  if (m.status == SpotStatus::kFound) {
    // saturation on the frame's own pixels, over +-3 scales around the centre
    const double r = 3.0 * std::max(scale_px_, 1.0);
    const int x0 = std::clamp(static_cast<int>(m.u_px - r), 0, frame.image.cols - 1);
    const int x1 = std::clamp(static_cast<int>(m.u_px + r), 0, frame.image.cols - 1);
    const int y0 = std::clamp(static_cast<int>(m.v_px - r), 0, frame.image.rows - 1);
    const int y1 = std::clamp(static_cast<int>(m.v_px + r), 0, frame.image.rows - 1);
    double peak = 0.0;
    cv::minMaxLoc(frame.image(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)), nullptr, &peak);
    const double full = saturation_adu_ > 0.0 ? saturation_adu_ : FullScale(frame);
    if (peak >= full) m.status = SpotStatus::kSaturated;
  }
  return m;
}

bool AdaptiveScaleDetector::Holds(const SpotMeasurement& m) const {
  const bool held = m.found() || m.status == SpotStatus::kSaturated;
  const bool same_size = sigma_ref_px_ <= 0.0 || m.sigma_px <= 0.0 ||
                         (m.sigma_px < 1.6 * sigma_ref_px_ && m.sigma_px > sigma_ref_px_ / 1.6);
  return held && same_size;
}

cv::Rect AdaptiveScaleDetector::ReadWindow() const {
  if (window_half_px_ <= 0 || !tracking_ || binning_ != 1 || frame_w_ <= 0) return {};
  const int h = window_half_px_;
  const int u = static_cast<int>(std::lround(last_u_px_)), v = static_cast<int>(std::lround(last_v_px_));
  return cv::Rect(u - h, v - h, 2 * h + 1, 2 * h + 1) & cv::Rect(0, 0, frame_w_, frame_h_);
}

std::optional<SpotMeasurement> AdaptiveScaleDetector::DetectInWindow(const ImageFrame& frame) {
  const cv::Rect r = ReadWindow();
  if (r.empty() || frame.image.cols != frame_w_ || frame.image.rows != frame_h_) return std::nullopt;
  ImageFrame window = frame;
  window.image = frame.image(r);  // a view: no copy
  SpotMeasurement m = nominal_->Detect(window);
  // a spot cut by the window's edge is on_border there: read the whole frame
  if (!Holds(m)) return std::nullopt;
  m.u_px += r.x;
  m.v_px += r.y;
  m.scale_px = scale_px_;
  FillMetres(camera_, m);
  last_u_px_ = m.u_px;
  last_v_px_ = m.v_px;
  return m;
}

SpotMeasurement AdaptiveScaleDetector::Detect(const ImageFrame& frame) {
  CheckFrame(frame, name_.c_str());
  if (auto m = DetectInWindow(frame)) return *m;
  frame_w_ = frame.image.cols;
  frame_h_ = frame.image.rows;
  SpotMeasurement m = DetectWhole(frame);
  if (tracking_) {
    last_u_px_ = m.u_px;
    last_v_px_ = m.v_px;
  }
  return m;
}

SpotMeasurement AdaptiveScaleDetector::DetectWhole(const ImageFrame& frame) {
  if (tracking_) {
    SpotMeasurement m = RunAt(frame, binning_);
    if (Holds(m)) return m;
  }
  // nothing seen at the last acquisition: between acquisitions (every
  // kAcquireEvery frames) the detector runs as it is, and a spot it sees is
  // sized by an acquisition in that same frame
  if (!tracking_ && last_acquisition_empty_ && frames_since_acquisition_ + 1 < kAcquireEvery) {
    SpotMeasurement m = RunAt(frame, 1);
    if (!(m.found() || m.status == SpotStatus::kSaturated)) {
      ++frames_since_acquisition_;
      return m;
    }
  }
  const SpotAcquisition a = AcquireSpot(frame);
  frames_since_acquisition_ = 0;
  last_acquisition_empty_ = !a.found;
  int b = 1;
  if (a.found) {
    const int largest = std::max(1, std::min(frame.image.cols, frame.image.rows) / 16);
    b = a.sigma_px < 1.5 * kDesignSigmaPx
            ? 1
            : std::clamp(static_cast<int>(std::lround(a.sigma_px / target_sigma_px_)), 1, largest);
  }
  binning_ = b;
  scale_px_ = a.found ? a.sigma_px : 0.0;
  // only the plane is flattened: the column and row terms of the model can
  // carry part of a real beam's wide halo, and removing them shifts its centre
  tilt_ = a.background;
  tilt_.col_adu.clear();
  tilt_.col_u_px.clear();
  tilt_.row_adu.clear();
  tilt_.row_v_px.clear();
  SpotMeasurement m = RunAt(frame, b);
  tracking_ = m.found() || m.status == SpotStatus::kSaturated;
  sigma_ref_px_ = tracking_ ? m.sigma_px : 0.0;
  return m;
}

}  // namespace beamguide::vision::detail
