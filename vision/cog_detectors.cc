// cog, cog-threshold, iwcog and moments-binary: centre-of-gravity family.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_common.h"
#include "beamguide/vision/detectors.h"

namespace beamguide::vision {

using detail::Core;

// ---------------------------------------------------------------- cog
CogDetector::CogDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
}

SpotMeasurement CogDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "cog");
  Core core = detail::MeasureCore(frame, params_);
  detail::RecentreWindow(frame.image, params_, params_, params_.window_half_px, core);
  return detail::ToMeasurement(core, params_, camera_);
}

// ---------------------------------------------------------------- cog-threshold
void CogThresholdDetector::Params::Validate() const {
  ValidateDetection("cog-threshold.");
  RequireNonNegative(threshold_sigmas, "cog-threshold.threshold_sigmas");
}

CogThresholdDetector::CogThresholdDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
}

SpotMeasurement CogThresholdDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "cog-threshold");
  const Core core = detail::MeasureCore(frame, params_);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  if (core.status == SpotStatus::kNoSpot) return m;
  thread_local std::vector<double> win;
  detail::ExtractWindow(frame.image, core.x0, core.y0, core.x1, core.y1, win);
  const double t = core.bg.level_adu + params_.threshold_sigmas * core.bg.noise_adu;
  // centre of gravity of (p - T) over the pixels above T
  double s = 0.0, su = 0.0, sv = 0.0;
  const int w = core.x1 - core.x0 + 1;
  for (int y = core.y0; y <= core.y1; ++y) {
    for (int x = core.x0; x <= core.x1; ++x) {
      const double a = win[static_cast<size_t>((y - core.y0) * w + (x - core.x0))] - t;
      if (a <= 0.0) continue;
      s += a;
      su += a * x;
      sv += a * y;
    }
  }
  if (!(s > 0.0)) {
    m.status = SpotStatus::kNoSpot;
    return m;
  }
  m.u_px = su / s;
  m.v_px = sv / s;
  // covariance: propagate the noise of the pixels above T
  double cuu = 0.0, cvv = 0.0, cuv = 0.0;
  for (int y = core.y0; y <= core.y1; ++y) {
    for (int x = core.x0; x <= core.x1; ++x) {
      const double p = win[static_cast<size_t>((y - core.y0) * w + (x - core.x0))];
      if (p <= t) continue;
      const double vk = detail::PixelVarianceAdu2(p, params_);
      cuu += vk * (x - m.u_px) * (x - m.u_px);
      cvv += vk * (y - m.v_px) * (y - m.v_px);
      cuv += vk * (x - m.u_px) * (y - m.v_px);
    }
  }
  m.cov_uu_px2 = cuu / (s * s);
  m.cov_vv_px2 = cvv / (s * s);
  m.cov_uv_px2 = cuv / (s * s);
  detail::FillMetres(camera_, m);
  return m;
}

// ---------------------------------------------------------------- iwcog
void IwcogDetector::Params::Validate() const {
  ValidateDetection("iwcog.");
  RequirePositive(weight_sigma_px, "iwcog.weight_sigma_px");
  if (max_iterations < 1) throw ConfigError("iwcog.max_iterations must be >= 1");
  RequirePositive(tolerance_px, "iwcog.tolerance_px");
}

IwcogDetector::IwcogDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
}

SpotMeasurement IwcogDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "iwcog");
  const Core core = detail::MeasureCore(frame, params_);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  if (core.status == SpotStatus::kNoSpot) return m;
  thread_local std::vector<double> win, wx, wy;
  detail::ExtractWindow(frame.image, core.x0, core.y0, core.x1, core.y1, win);
  const int w = core.x1 - core.x0 + 1;
  const int h = core.y1 - core.y0 + 1;
  for (double& a : win) a -= core.bg.level_adu;
  wx.resize(static_cast<size_t>(w));
  wy.resize(static_cast<size_t>(h));
  const double k = -0.5 / (params_.weight_sigma_px * params_.weight_sigma_px);
  double u = core.u_px, v = core.v_px;
  double s = 0.0;
  // fixed point u = sum w(x-u) (p-b) x / sum w(x-u) (p-b), separable Gaussian weight
  for (int it = 0; it < params_.max_iterations; ++it) {
    for (int x = 0; x < w; ++x) wx[size_t(x)] = std::exp(k * (core.x0 + x - u) * (core.x0 + x - u));
    for (int y = 0; y < h; ++y) wy[size_t(y)] = std::exp(k * (core.y0 + y - v) * (core.y0 + y - v));
    double su = 0.0, sv = 0.0;
    s = 0.0;
    for (int y = 0; y < h; ++y) {
      const double* row = &win[size_t(y * w)];
      double rs = 0.0, rsu = 0.0;
      for (int x = 0; x < w; ++x) {
        const double a = wx[size_t(x)] * row[x];
        rs += a;
        rsu += a * (core.x0 + x);
      }
      s += wy[size_t(y)] * rs;
      su += wy[size_t(y)] * rsu;
      sv += wy[size_t(y)] * rs * (core.y0 + y);
    }
    if (!(s > 0.0)) break;
    const double nu = su / s, nv = sv / s;
    const double step = std::max(std::fabs(nu - u), std::fabs(nv - v));
    u = nu;
    v = nv;
    if (step < params_.tolerance_px) break;
  }
  if (!(s > 0.0) || u < core.x0 || u > core.x1 || v < core.y0 || v > core.y1) {
    m.status = SpotStatus::kNoSpot;  // the weight wandered off: no stable spot
    return m;
  }
  m.u_px = u;
  m.v_px = v;
  // covariance of the fixed point: var(F) / (dF/du)^2, F(u) = sum w (x-u) (p-b)
  double fu2 = 0.0, fv2 = 0.0, du = 0.0, dv = 0.0;
  const double iw2 = 1.0 / (params_.weight_sigma_px * params_.weight_sigma_px);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = core.x0 + x - u, dy = core.y0 + y - v;
      const double wt = wx[size_t(x)] * wy[size_t(y)];
      const double a = win[size_t(y * w + x)];
      const double vk = detail::PixelVarianceAdu2(a + core.bg.level_adu, params_);
      fu2 += wt * wt * dx * dx * vk;
      fv2 += wt * wt * dy * dy * vk;
      du += a * wt * (dx * dx * iw2 - 1.0);
      dv += a * wt * (dy * dy * iw2 - 1.0);
    }
  }
  m.cov_uu_px2 = du != 0.0 ? fu2 / (du * du) : core.cov_uu;
  m.cov_vv_px2 = dv != 0.0 ? fv2 / (dv * dv) : core.cov_vv;
  m.cov_uv_px2 = 0.0;
  detail::FillMetres(camera_, m);
  return m;
}

// ---------------------------------------------------------------- moments-binary
void MomentsBinaryDetector::Params::Validate() const {
  ValidateDetection("moments-binary.");
  RequireInRange(threshold_fraction, 0.01, 0.99, "moments-binary.threshold_fraction");
}

MomentsBinaryDetector::MomentsBinaryDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
}

SpotMeasurement MomentsBinaryDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "moments-binary");
  const Core core = detail::MeasureCore(frame, params_);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  if (core.status == SpotStatus::kNoSpot) return m;
  const cv::Rect roi(core.x0, core.y0, core.x1 - core.x0 + 1, core.y1 - core.y0 + 1);
  const double t = core.bg.level_adu + params_.threshold_fraction * (core.max_adu - core.bg.level_adu);
  thread_local cv::Mat binary;
  cv::threshold(frame.image(roi), binary, t, 1.0, cv::THRESH_BINARY);
  const cv::Moments mo = cv::moments(binary, true);
  if (!(mo.m00 > 0.0)) {
    m.status = SpotStatus::kNoSpot;
    return m;
  }
  m.u_px = core.x0 + mo.m10 / mo.m00;
  m.v_px = core.y0 + mo.m01 / mo.m00;
  // no closed form for a binary centroid's noise: the cog covariance plus the
  // quantisation of an area of m00 pixels
  m.cov_uu_px2 = core.cov_uu + 1.0 / (12.0 * mo.m00);
  m.cov_vv_px2 = core.cov_vv + 1.0 / (12.0 * mo.m00);
  m.cov_uv_px2 = core.cov_uv;
  detail::FillMetres(camera_, m);
  return m;
}

}  // namespace beamguide::vision
