#include "beamguide/vision/acquisition.h"

#include "beamguide/vision/detector_common.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace beamguide::vision {

namespace {

struct Candidate {
  double snr = -1.0;
  int level = 1;
  int u = 0, v = 0;  // in level pixels
};

// Best hot-pixel-proof score minus background on one level, outside the
// square of half-size `exclude_half` (level pixels) around (ex, ey) if given.
Candidate BestOnLevel(const cv::Mat& level_img, const BackgroundPlane& b, double noise, int c, int ex = -1,
                      int ey = -1, int exclude_half = -1) {
  Candidate best;
  best.level = c;
  const int w = level_img.cols, h = level_img.rows;
  if (w < 3 || h < 3) return best;
  // the background is separable: its value along a row, once
  std::vector<double> col(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x) col[static_cast<std::size_t>(x)] = b.At(x, 0);
  for (int y = 0; y + 1 < h; ++y) {
    const float* p = level_img.ptr<float>(y);
    const float* q = level_img.ptr<float>(y + 1);
    const double row_bg = b.At(0, y) - b.At(0, 0);
    const bool row_excluded = exclude_half >= 0 && std::abs(y - ey) <= exclude_half;
    for (int x = 0; x + 1 < w; ++x) {
      if (row_excluded && std::abs(x - ex) <= exclude_half) continue;
      // on coarse levels a candidate keeps a level pixel from the border,
      // where the background model extrapolates
      if (c > 1 && (x == 0 || y == 0 || x + 2 >= w || y + 2 >= h)) continue;
      const double s = std::min({p[x], p[x + 1], q[x]}) - (row_bg + col[static_cast<std::size_t>(x)]);
      if (s > best.snr) {
        best.snr = s;
        best.u = x;
        best.v = y;
      }
    }
  }
  // a level-c pixel averages c^2 pixels (noise / c), but the background
  // model's own error does not average away
  best.snr = best.snr / std::sqrt(noise * noise / (c * c) + b.residual_adu * b.residual_adu);
  return best;
}

// The first halving without hot pixels: each 2x2 block's mean of its three
// lowest pixels (a hot pixel, or one of a hot pair, drops out; a spot loses
// a little of its peak). The coarser levels average this one, so scattered
// hot pixels never add up into a coarse "spot".
// `mean` gets the plain 2x2 means (for measuring), in the same pass.
template <class T>
void HotProofHalf(const cv::Mat& in, cv::Mat& out, cv::Mat& mean) {
  const int w = in.cols / 2, h = in.rows / 2;
  out.create(h, w, CV_32F);
  mean.create(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    const T* p = in.ptr<T>(2 * y);
    const T* q = in.ptr<T>(2 * y + 1);
    float* o = out.ptr<float>(y);
    float* m = mean.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float a = p[2 * x], b = p[2 * x + 1], c = q[2 * x], d = q[2 * x + 1];
      const float sum = a + b + c + d;
      o[x] = (sum - std::max(std::max(a, b), std::max(c, d))) * (1.0f / 3.0f);
      m[x] = 0.25f * sum;
    }
  }
}

struct HalfMaxRegion {
  double area = 0.0;    // level pixels above half the peak excess, connected to the peak
  double u = 0.0, v = 0.0;  // their excess-weighted centroid, level pixels
  bool touches_window = false;
};

// The half-maximum region of the spot at (cu, cv) of a level, inside a window
// of +-kHalf level pixels (4-connected, grown from the brightest pixel near
// the candidate).
HalfMaxRegion MeasureHalfMax(const cv::Mat& level, const BackgroundPlane& b, int cu, int cv) {
  constexpr int kHalf = 12;
  HalfMaxRegion r;
  const int x0 = std::max(0, cu - kHalf), x1 = std::min(level.cols - 1, cu + kHalf);
  const int y0 = std::max(0, cv - kHalf), y1 = std::min(level.rows - 1, cv + kHalf);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  cv::Mat win;
  level(cv::Rect(x0, y0, w, h)).convertTo(win, CV_32F);
  // excess over the background
  for (int y = 0; y < h; ++y) {
    float* p = win.ptr<float>(y);
    for (int x = 0; x < w; ++x) p[x] -= static_cast<float>(b.At(x0 + x, y0 + y));
  }
  // the seed: the brightest 3x3 mean within +-2 of the candidate
  int sx = cu - x0, sy = cv - y0;
  double best = -1e300;
  for (int y = std::max(1, cv - y0 - 2); y <= std::min(h - 2, cv - y0 + 2); ++y) {
    for (int x = std::max(1, cu - x0 - 2); x <= std::min(w - 2, cu - x0 + 2); ++x) {
      double m = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) m += win.at<float>(y + dy, x + dx);
      }
      if (m > best) {
        best = m;
        sx = x;
        sy = y;
      }
    }
  }
  double peak = 0.0;
  for (int y = std::max(0, sy - 1); y <= std::min(h - 1, sy + 1); ++y) {
    for (int x = std::max(0, sx - 1); x <= std::min(w - 1, sx + 1); ++x) peak = std::max(peak, double(win.at<float>(y, x)));
  }
  if (!(peak > 0.0)) return r;
  const float half = static_cast<float>(0.5 * peak);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(w * h), 0);
  std::vector<int> stack;
  auto push = [&](int x, int y) {
    const std::size_t i = static_cast<std::size_t>(y * w + x);
    if (seen[i] || win.at<float>(y, x) <= half) return;
    seen[i] = 1;
    stack.push_back(y * w + x);
  };
  // start from the brightest pixel of the seed's 3x3
  int bx = sx, by = sy;
  for (int y = std::max(0, sy - 1); y <= std::min(h - 1, sy + 1); ++y) {
    for (int x = std::max(0, sx - 1); x <= std::min(w - 1, sx + 1); ++x) {
      if (win.at<float>(y, x) > win.at<float>(by, bx)) {
        bx = x;
        by = y;
      }
    }
  }
  push(bx, by);
  double s = 0.0, su = 0.0, sv = 0.0;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int x = i % w, y = i / w;
    const double e = win.at<float>(y, x);
    r.area += 1.0;
    s += e;
    su += e * x;
    sv += e * y;
    const bool window_edge = (x == 0 && x0 > 0) || (y == 0 && y0 > 0) || (x == w - 1 && x1 < level.cols - 1) ||
                             (y == h - 1 && y1 < level.rows - 1);
    r.touches_window = r.touches_window || window_edge;
    if (x > 0) push(x - 1, y);
    if (x + 1 < w) push(x + 1, y);
    if (y > 0) push(x, y - 1);
    if (y + 1 < h) push(x, y + 1);
  }
  r.u = x0 + su / s;
  r.v = y0 + sv / s;
  return r;
}

// Share of the 5x5 core's excess in its 4 brightest pixels around (u, v): a
// hot pixel, pair or 2x2 cluster puts nearly all of it there (~1.0), a spot
// of sigma 0.7 px about 0.7, a wider one less.
double PeakFraction(const cv::Mat& img, const BackgroundPlane& b, double u, double v) {
  const int cu = static_cast<int>(std::lround(u)), cv = static_cast<int>(std::lround(v));
  cv::Mat core;
  const int x0 = std::max(0, cu - 2), x1 = std::min(img.cols - 1, cu + 2);
  const int y0 = std::max(0, cv - 2), y1 = std::min(img.rows - 1, cv + 2);
  img(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)).convertTo(core, CV_64F);
  std::vector<double> e;
  double total = 0.0;
  for (int y = 0; y < core.rows; ++y) {
    for (int x = 0; x < core.cols; ++x) {
      const double a = core.at<double>(y, x) - b.At(x0 + x, y0 + y);
      e.push_back(a);
      total += a;
    }
  }
  std::sort(e.rbegin(), e.rend());
  double top = 0.0;
  for (std::size_t k = 0; k < std::min<std::size_t>(4, e.size()); ++k) top += e[k];
  return total > 0.0 ? top / total : 1.0;
}

}  // namespace

SpotAcquisition AcquireSpot(const ImageFrame& frame, const AcquisitionParams& params) {
  SpotAcquisition a;
  const cv::Mat& img = frame.image;
  a.noise_adu = EstimatePixelNoiseAdu(img);
  const BackgroundPlane plane = FitBackgroundPlane(img, params.background_tiles);

  // the levels: the frame itself, its hot-pixel-proof halving, then 2x2
  // averages while at least 16 px remain
  std::vector<cv::Mat> levels{img}, scored{img};
  std::vector<int> factors{1};
  if (img.cols >= 16 && img.rows >= 16) {
    levels.emplace_back();
    scored.emplace_back();
    if (img.depth() == CV_8U) HotProofHalf<std::uint8_t>(img, scored.back(), levels.back());
    else HotProofHalf<std::uint16_t>(img, scored.back(), levels.back());
    factors.push_back(2);
  }
  while (levels.size() > 1 && levels.back().cols >= 32 && levels.back().rows >= 32) {
    const cv::Size size(levels.back().cols / 2, levels.back().rows / 2);
    cv::Mat next, next_scored;
    cv::resize(levels.back(), next, size, 0, 0, cv::INTER_AREA);
    cv::resize(scored.back(), next_scored, size, 0, 0, cv::INTER_AREA);
    levels.push_back(next);
    scored.push_back(next_scored);
    factors.push_back(factors.back() * 2);
  }
  // the frame's own level through the detectors' fast hot-pixel-proof search
  Candidate best;
  std::vector<double> row_scores;
  detail::Peak fine_peak;
  {
    const detail::Peak p = detail::FindPeak(img, 1, &row_scores);
    fine_peak = p;
    if (p.u >= 0) {
      best.snr = (p.score_adu - plane.At(p.u, p.v)) / a.noise_adu;
      best.u = p.u;
      best.v = p.v;
      best.level = 1;
    }
  }
  std::vector<double> level_snr(levels.size(), 0.0);  // the best candidate's SNR on each level
  level_snr[0] = best.snr;
  for (std::size_t k = 1; k < levels.size(); ++k) {
    const Candidate c = BestOnLevel(scored[k], plane.AtLevel(factors[k]), a.noise_adu, factors[k]);
    level_snr[k] = c.snr;
    if (c.snr > best.snr) best = c;
  }
  a.snr = best.snr;
  a.level = best.level;
  if (!(best.snr >= params.detect_sigmas)) return a;

  // scale: the half-maximum region around the candidate on its level (a
  // Gaussian's has area 2 pi ln2 sigma^2), moving to a coarser level while the
  // region reaches the edge of its window; centre: its excess-weighted centroid
  std::size_t k = static_cast<std::size_t>(std::find(factors.begin(), factors.end(), best.level) - factors.begin());
  int cu = best.u, cv = best.v;
  HalfMaxRegion r;
  for (;;) {
    r = MeasureHalfMax(levels[k], plane.AtLevel(factors[k]), cu, cv);
    if (r.touches_window && k + 1 < levels.size()) {
      cu /= 2;
      cv /= 2;
      ++k;
      continue;
    }
    break;
  }
  if (r.area <= 0) return a;
  {
    const int c = factors[k];
    a.found = true;
    a.level = c;
    a.u_px = r.u * c + 0.5 * (c - 1);
    a.v_px = r.v * c + 0.5 * (c - 1);
    a.sigma_px = c * std::sqrt(r.area / (2.0 * M_PI * std::log(2.0)));
  }
  // a hot pixel or cluster is not a spot
  if (PeakFraction(img, plane, a.u_px, a.v_px) > params.max_peak_fraction) {
    a.found = false;
    return a;
  }
  // the strongest candidate outside the spot's +-3 FWHM (a second spot, a reflection)
  if (params.find_second) {
    const double exclude = 7.0 * a.sigma_px + 2.0;  // +-3 FWHM
    for (std::size_t k2 = 1; k2 < levels.size(); ++k2) {
      const int c = factors[k2];
      const int ex = static_cast<int>(a.u_px / c), ey = static_cast<int>(a.v_px / c);
      const Candidate s2 = BestOnLevel(scored[k2], plane.AtLevel(c), a.noise_adu, c, ex, ey,
                                       static_cast<int>(std::ceil(exclude / c)));
      // on the levels where the spot itself stands out most
      if (level_snr[k2] >= std::max(params.detect_sigmas, 0.5 * a.snr)) a.second_ratio = std::max(a.second_ratio, s2.snr / level_snr[k2]);
    }
    if (fine_peak.u >= 0 && std::hypot(fine_peak.u - a.u_px, fine_peak.v - a.v_px) <= exclude) {
      const detail::Peak p2 = detail::FindSeparatePeak(img, fine_peak, static_cast<int>(std::ceil(exclude)), row_scores,
                                                      plane.At(fine_peak.u, fine_peak.v) + params.detect_sigmas * a.noise_adu);
      if (p2.u >= 0 && level_snr[0] >= std::max(params.detect_sigmas, 0.5 * a.snr)) {
        a.second_ratio = std::max(a.second_ratio, (p2.score_adu - plane.At(p2.u, p2.v)) / a.noise_adu / level_snr[0]);
      }
    }
  }
  // the background refitted outside the beam (+-4.5 sigma, where a Gaussian
  // is down to 4e-5 of its peak, and a margin)
  a.background = FitBackgroundPlane(img, params.background_tiles, a.u_px, a.v_px, 4.5 * a.sigma_px + 2.0 * a.level);
  const int reach = static_cast<int>(std::ceil(3.0 * a.sigma_px)) + 1;
  const int x0 = std::clamp(static_cast<int>(a.u_px) - reach, 0, img.cols - 1);
  const int x1 = std::clamp(static_cast<int>(a.u_px) + reach, 0, img.cols - 1);
  const int y0 = std::clamp(static_cast<int>(a.v_px) - reach, 0, img.rows - 1);
  const int y1 = std::clamp(static_cast<int>(a.v_px) + reach, 0, img.rows - 1);
  cv::minMaxLoc(img(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)), nullptr, &a.peak_adu);
  return a;
}

}  // namespace beamguide::vision
