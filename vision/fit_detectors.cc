// gauss-mle, correlation and blob.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_common.h"
#include "beamguide/vision/detectors.h"
#include "beamguide/vision/gauss_mle.h"

namespace beamguide::vision {

using detail::Core;

// ---------------------------------------------------------------- gauss-mle
void GaussMleDetector::Params::Validate() const {
  ValidateDetection("gauss-mle.");
  RequireInRange(sigma_px, 0.3, 50.0, "gauss-mle.sigma_px");
  if (max_iterations < 1) throw ConfigError("gauss-mle.max_iterations must be >= 1");
  RequirePositive(tolerance_px, "gauss-mle.tolerance_px");
}

GaussMleDetector::GaussMleDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
}

SpotMeasurement GaussMleDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "gauss-mle");
  const Core core = detail::MeasureCore(frame, params_);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  if (core.status == SpotStatus::kNoSpot) return m;
  // the window in electrons
  thread_local std::vector<double> win;
  detail::ExtractWindow(frame.image, core.x0, core.y0, core.x1, core.y1, win);
  for (double& a : win) a = (a - params_.offset_adu) * params_.gain_e_per_adu;
  GaussFitProblem pb;
  pb.data_e = win.data();
  pb.width = core.x1 - core.x0 + 1;
  pb.height = core.y1 - core.y0 + 1;
  pb.x0 = core.x0;
  pb.y0 = core.y0;
  pb.read_noise_e = params_.read_noise_e;
  if (core.status == SpotStatus::kSaturated) {
    pb.saturation_e = (detail::SaturationLevel(params_, frame) - params_.offset_adu) * params_.gain_e_per_adu;
  }
  pb.fit_sigma = params_.fit_sigma;
  pb.max_iterations = params_.max_iterations;
  pb.tolerance_px = params_.tolerance_px;
  pb.u_px = core.u_px;
  pb.v_px = core.v_px;
  pb.signal_e = core.signal_adu * params_.gain_e_per_adu;
  pb.background_e = (core.bg.level_adu - params_.offset_adu) * params_.gain_e_per_adu;
  pb.sigma_px = params_.sigma_px;
  const GaussFitResult fit = FitPixelGaussian(pb);
  // a fit that did not converge inside the window keeps the cog answer
  if (!fit.converged || fit.u_px < core.x0 || fit.u_px > core.x1 || fit.v_px < core.y0 ||
      fit.v_px > core.y1 || !(fit.signal_e > 0.0)) {
    return m;
  }
  m.u_px = fit.u_px;
  m.v_px = fit.v_px;
  m.cov_uu_px2 = fit.cov_uu;
  m.cov_uv_px2 = fit.cov_uv;
  m.cov_vv_px2 = fit.cov_vv;
  m.signal = fit.signal_e;
  m.sigma_px = fit.sigma_px;
  m.snr = fit.sd_signal_e > 0.0 ? fit.signal_e / fit.sd_signal_e : core.snr;
  detail::FillMetres(camera_, m);
  return m;
}

// ---------------------------------------------------------------- correlation
void CorrelationDetector::Params::Validate() const {
  ValidateDetection("correlation.");
  RequireInRange(template_sigma_px, 0.3, 50.0, "correlation.template_sigma_px");
  if (search_half_px < 1 || search_half_px > 50) {
    throw ConfigError("correlation.search_half_px must be in [1, 50] (got " + std::to_string(search_half_px) + ")");
  }
  RequireInRange(min_correlation, 0.0, 1.0, "correlation.min_correlation");
}

CorrelationDetector::CorrelationDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
  // pixel-integrated Gaussian template over +-3 sigma
  const int t = static_cast<int>(std::ceil(3.0 * params_.template_sigma_px));
  template_.create(2 * t + 1, 2 * t + 1, CV_32F);
  const double k = 0.7071067811865476 / params_.template_sigma_px;
  std::vector<double> e(static_cast<size_t>(2 * t + 1));
  for (int i = -t; i <= t; ++i) e[size_t(i + t)] = 0.5 * (std::erf((i + 0.5) * k) - std::erf((i - 0.5) * k));
  for (int y = 0; y <= 2 * t; ++y) {
    for (int x = 0; x <= 2 * t; ++x) template_.at<float>(y, x) = static_cast<float>(e[size_t(x)] * e[size_t(y)]);
  }
}

SpotMeasurement CorrelationDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "correlation");
  const Core core = detail::MeasureCore(frame, params_);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  if (core.status == SpotStatus::kNoSpot || core.status == SpotStatus::kOnBorder) return m;
  const int t = template_.cols / 2;
  const int r = t + params_.search_half_px;
  int u = core.peak.u, v = core.peak.v;
  thread_local cv::Mat roi32, response;
  double best = 0.0;
  cv::Point at;
  // a maximum on the edge of the search region: recentre there (a flat or
  // ring-shaped spot's brightest pixel can sit far from its centre), 3 times
  bool inside = false;
  for (int attempt = 0; attempt < 4 && !inside; ++attempt) {
    if (u - r < 0 || v - r < 0 || u + r >= frame.image.cols || v + r >= frame.image.rows) {
      m.status = SpotStatus::kOnBorder;
      return m;
    }
    frame.image(cv::Rect(u - r, v - r, 2 * r + 1, 2 * r + 1)).convertTo(roi32, CV_32F);
    cv::matchTemplate(roi32, template_, response, cv::TM_CCOEFF_NORMED);
    cv::minMaxLoc(response, nullptr, &best, nullptr, &at);
    inside = at.x > 0 && at.y > 0 && at.x + 1 < response.cols && at.y + 1 < response.rows;
    if (!inside) {
      u += at.x - params_.search_half_px;
      v += at.y - params_.search_half_px;
    }
  }
  if (!inside) {
    m.status = SpotStatus::kNoSpot;  // no correlation peak to localise
    return m;
  }
  if (!(best >= params_.min_correlation)) {
    m.status = SpotStatus::kNoSpot;  // nothing spot-shaped here
    return m;
  }
  // sub-pixel: Gaussian (log-parabola) through the 3 samples per axis
  auto refine = [](double l, double c, double rr) {
    if (l > 0.0 && c > 0.0 && rr > 0.0) {
      const double a = std::log(l), b = std::log(c), d = std::log(rr);
      const double den = a - 2.0 * b + d;
      if (den < 0.0) return std::clamp(0.5 * (a - d) / den, -0.5, 0.5);
    }
    const double den = l - 2.0 * c + rr;
    return den < 0.0 ? std::clamp(0.5 * (l - rr) / den, -0.5, 0.5) : 0.0;
  };
  const double du = refine(response.at<float>(at.y, at.x - 1), best, response.at<float>(at.y, at.x + 1));
  const double dv = refine(response.at<float>(at.y - 1, at.x), best, response.at<float>(at.y + 1, at.x));
  // response (0,0) puts the template centre at roi (t, t) = image (u - r + t, v - r + t)
  m.u_px = u - params_.search_half_px + at.x + du;
  m.v_px = v - params_.search_half_px + at.y + dv;
  detail::FillMetres(camera_, m);
  return m;
}

// ---------------------------------------------------------------- blob
void BlobDetector::Params::Validate() const {
  ValidateDetection("blob.");
  ValidateRecentring("blob.");
  RequirePositive(threshold_sigmas, "blob.threshold_sigmas");
  if (min_area_px < 1) throw ConfigError("blob.min_area_px must be >= 1 (got " + std::to_string(min_area_px) + ")");
  RequireInRange(min_roundness, 0.0, 1.0, "blob.min_roundness");
}

BlobDetector::BlobDetector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera) {
  params_.Validate();
}

namespace {

// Frame background and noise from a strided sample: median and scaled MAD.
void FrameBackground(const cv::Mat& img, const DetectionParams& params, double& level, double& noise) {
  thread_local std::vector<double> sample;
  sample.clear();
  // ~1000 pixels on a staggered grid: a spot covers a few of them at most
  const int stride = std::max(1, static_cast<int>(std::sqrt(double(img.cols) * img.rows / 1000.0)));
  for (int y = stride / 2; y < img.rows; y += stride) {
    const int x0 = ((y / stride) % 2) * (stride / 2);
    if (img.depth() == CV_8U) {
      const std::uint8_t* p = img.ptr<std::uint8_t>(y);
      for (int x = x0; x < img.cols; x += stride) sample.push_back(p[x]);
    } else {
      const std::uint16_t* p = img.ptr<std::uint16_t>(y);
      for (int x = x0; x < img.cols; x += stride) sample.push_back(p[x]);
    }
  }
  const auto mid = sample.begin() + static_cast<long>(sample.size() / 2);
  std::nth_element(sample.begin(), mid, sample.end());
  level = *mid;
  for (double& a : sample) a = std::fabs(a - level);
  std::nth_element(sample.begin(), mid, sample.end());
  const double mad = 1.4826 * *mid;
  noise = std::max(std::sqrt(detail::PixelVarianceAdu2(level, params)), mad);
}

struct Candidate {
  double signal = 0.0;  // ADU
  double roundness = 0.0;
  int area = 0;
  detail::Peak peak;
};

}  // namespace

SpotMeasurement BlobDetector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "blob");
  const cv::Mat& img = frame.image;
  double bg = 0.0, noise = 1.0;
  FrameBackground(img, params_, bg, noise);
  SpotMeasurement none;
  detail::FillMetres(camera_, none);
  cv::compare(img, cv::Scalar(bg + params_.threshold_sigmas * noise), mask_, cv::CMP_GT);
  const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
  std::vector<Candidate> cands;
  for (int label = 1; label < n; ++label) {
    const int area = stats_.at<int>(label, cv::CC_STAT_AREA);
    if (area < params_.min_area_px) continue;  // hot pixels and noise specks
    const int bx = stats_.at<int>(label, cv::CC_STAT_LEFT), by = stats_.at<int>(label, cv::CC_STAT_TOP);
    const int bw = stats_.at<int>(label, cv::CC_STAT_WIDTH), bh = stats_.at<int>(label, cv::CC_STAT_HEIGHT);
    Candidate c;
    c.area = area;
    double s = 0.0, su = 0.0, sv = 0.0, suu = 0.0, svv = 0.0, suv = 0.0;
    for (int y = by; y < by + bh; ++y) {
      const int* lab = labels_.ptr<int>(y);
      for (int x = bx; x < bx + bw; ++x) {
        if (lab[x] != label) continue;
        const double p = img.depth() == CV_8U ? img.at<std::uint8_t>(y, x) : img.at<std::uint16_t>(y, x);
        const double a = p - bg;
        s += a;
        su += a * x;
        sv += a * y;
        suu += a * x * x;
        svv += a * y * y;
        suv += a * x * y;
        // hot-pixel-proof peak of the component
        if (x + 1 < img.cols && lab[x + 1] == label) {
          const double q = img.depth() == CV_8U ? img.at<std::uint8_t>(y, x + 1) : img.at<std::uint16_t>(y, x + 1);
          const double sc = std::min(p, q);
          if (sc > c.peak.score_adu) c.peak = detail::Peak{p >= q ? x : x + 1, y, sc};
        }
      }
    }
    if (!(s > 0.0) || c.peak.u < 0) continue;
    const double mu = su / s, mv = sv / s;
    const double cuu = suu / s - mu * mu + 1.0 / 12, cvv = svv / s - mv * mv + 1.0 / 12, cuv = suv / s - mu * mv;
    const double tr = 0.5 * (cuu + cvv), det = std::sqrt(std::max(0.0, 0.25 * (cuu - cvv) * (cuu - cvv) + cuv * cuv));
    const double l1 = tr + det, l2 = std::max(tr - det, 0.0);
    c.roundness = l1 > 0.0 ? std::sqrt(l2 / l1) : 0.0;
    if (c.roundness < params_.min_roundness) continue;  // streaks, edges
    c.signal = s;
    // centre the measurement window on the component's intensity centroid
    c.peak.u = std::clamp(static_cast<int>(std::lround(mu)), 0, img.cols - 1);
    c.peak.v = std::clamp(static_cast<int>(std::lround(mv)), 0, img.rows - 1);
    cands.push_back(c);
  }
  if (cands.empty()) return none;
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.signal > b.signal; });
  // the strongest round candidate is the beam, measured like cog around its peak
  Core core = detail::MeasureAt(frame, params_, cands[0].peak, params_.window_half_px);
  detail::RecentreWindow(img, params_, params_, params_.window_half_px, core);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  if (core.status == SpotStatus::kNoSpot || core.status == SpotStatus::kOnBorder) return m;
  if (cands.size() > 1 && cands[1].signal > params_.ambiguous_ratio * cands[0].signal) {
    const detail::Peak& p2 = cands[1].peak;
    const Core c2 = detail::MeasureAt(frame, params_, p2, params_.window_half_px);
    if (c2.status != SpotStatus::kNoSpot) m.status = SpotStatus::kAmbiguous;
  }
  return m;
}

}  // namespace beamguide::vision
