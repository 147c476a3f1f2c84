#include "beamguide/vision/detector_common.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::vision {

void DetectionParams::ValidateDetection(const std::string& prefix) const {
  RequirePositive(gain_e_per_adu, prefix + "gain_e_per_adu");
  RequireFinite(offset_adu, prefix + "offset_adu");
  RequireNonNegative(read_noise_e, prefix + "read_noise_e");
  RequireNonNegative(saturation_adu, prefix + "saturation_adu");
  if (window_half_px < 1 || window_half_px > 200) {
    throw ConfigError(prefix + "window_half_px must be in [1, 200] (got " +
                      std::to_string(window_half_px) + ")");
  }
  RequirePositive(detect_sigmas, prefix + "detect_sigmas");
  RequireNonNegative(min_snr, prefix + "min_snr");
  RequireInRange(max_peak_fraction, 0.0, 1.0, prefix + "max_peak_fraction");
  RequireInRange(ambiguous_ratio, 0.0, 1.0, prefix + "ambiguous_ratio");
  if (search_row_stride < 1 || search_row_stride > 4) {
    throw ConfigError(prefix + "search_row_stride must be in [1, 4] (got " + std::to_string(search_row_stride) + ")");
  }
}

namespace detail {

void CheckFrame(const ImageFrame& frame, const char* detector) {
  const cv::Mat& m = frame.image;
  if (!m.empty() && m.channels() == 1 && (m.depth() == CV_8U || m.depth() == CV_16U) && m.dims == 2 &&
      m.cols >= 3 && m.rows >= 3) {
    return;
  }
  const std::string who = std::string(detector) + ": frame " + std::to_string(frame.index);
  if (m.empty()) throw InputError(who + ": empty image");
  if (m.channels() != 1) {
    throw InputError(who + ": expected a grey image, got " + std::to_string(m.channels()) + " channels");
  }
  if (m.depth() != CV_8U && m.depth() != CV_16U) {
    throw InputError(who + ": expected 8- or 16-bit unsigned pixels (CV_8UC1 / CV_16UC1)");
  }
  if (m.dims != 2 || m.cols < 3 || m.rows < 3) throw InputError(who + ": image smaller than 3x3");
}

double SaturationLevel(const DetectionParams& params, const ImageFrame& frame) {
  if (params.saturation_adu > 0.0) return params.saturation_adu;
  int bits = frame.bit_depth;
  const int container = frame.image.depth() == CV_8U ? 8 : 16;
  if (bits <= 0 || bits > container) bits = container;
  return std::ldexp(1.0, bits) - 1.0;
}

namespace {

// The search score s(x, y) = min(p(x, y), p(x+1, y), p(x, y+1)): an isolated
// hot pixel, or a hot pair in a row or a column, scores like the background; a
// spot of sigma >= ~0.7 px scores about its third-brightest pixel.
// RowMax: max over x in [a, b) of s on the row p with next row q (b < width).
template <class T>
inline T RowMax(const T* p, const T* q, int a, int b) {
  T best = 0;
  for (int x = a; x < b; ++x) {
    T m = p[x] < p[x + 1] ? p[x] : p[x + 1];
    m = m < q[x] ? m : q[x];
    best = best > m ? best : m;
  }
  return best;
}

// The 16-bit scan over every stride-th row is the hot loop of every detector:
// built for AVX2 as well, picked at load time where the CPU has it (GCC
// function multi-versioning). out[r] = RowMax of row r for the scanned rows.
__attribute__((target_clones("avx2", "default"))) void ScanRows16(const unsigned char* data, std::size_t step,
                                                                  int rows, int cols, int stride,
                                                                  std::uint16_t* out) {
  for (int r = 0; r < rows; r += stride) {
    const std::uint16_t* p = reinterpret_cast<const std::uint16_t*>(data + step * std::size_t(r));
    const std::uint16_t* q = reinterpret_cast<const std::uint16_t*>(data + step * std::size_t(r + 1 < rows ? r + 1 : r - 1));
    std::uint16_t best = 0;
    for (int x = 0; x + 1 < cols; ++x) {
      std::uint16_t m = p[x] < p[x + 1] ? p[x] : p[x + 1];
      m = m < q[x] ? m : q[x];
      best = best > m ? best : m;
    }
    out[r] = best;
  }
}

template <class T>
inline int RowArgMax(const T* p, const T* q, int a, int b, T value) {
  for (int x = a; x < b; ++x) {
    T m = p[x] < p[x + 1] ? p[x] : p[x + 1];
    m = m < q[x] ? m : q[x];
    if (m == value) return x;
  }
  return a;
}

template <class T>
inline const T* NextRow(const cv::Mat& m, int r) {
  return m.ptr<T>(r + 1 < m.rows ? r + 1 : r - 1);
}

template <class T>
Peak FindPeakT(const cv::Mat& m, int stride, std::vector<double>* row_scores) {
  const int w = m.cols;
  const int h = m.rows;
  if (row_scores) row_scores->assign(static_cast<size_t>(h), -1.0);  // -1: row not scanned
  // per-row maximum of min(p[x], p[x+1]) on every stride-th row: a plain
  // reduction the compiler vectorises; a spot of sigma >= 1 px spans rows
  int best_row = 0;
  T best = 0;
  if constexpr (sizeof(T) == 2) {
    thread_local std::vector<std::uint16_t> scan;
    scan.resize(static_cast<size_t>(h));
    ScanRows16(m.data, m.step[0], h, w, stride, scan.data());
    for (int r = 0; r < h; r += stride) {
      const T rb = scan[static_cast<size_t>(r)];
      if (row_scores) (*row_scores)[static_cast<size_t>(r)] = rb;
      if (rb > best) {
        best = rb;
        best_row = r;
      }
    }
  } else {
    for (int r = 0; r < h; r += stride) {
      const T rb = RowMax(m.ptr<T>(r), NextRow<T>(m, r), 0, w - 1);
      if (row_scores) (*row_scores)[static_cast<size_t>(r)] = rb;
      if (rb > best) {
        best = rb;
        best_row = r;
      }
    }
  }
  // the skipped rows next to the best one
  for (int r = std::max(0, best_row - stride + 1); r <= std::min(h - 1, best_row + stride - 1); ++r) {
    if (r % stride == 0) continue;
    const T rb = RowMax(m.ptr<T>(r), NextRow<T>(m, r), 0, w - 1);
    if (row_scores) (*row_scores)[static_cast<size_t>(r)] = rb;
    if (rb > best) {
      best = rb;
      best_row = r;
    }
  }
  const int bx = RowArgMax(m.ptr<T>(best_row), NextRow<T>(m, best_row), 0, w - 1, best);
  // refine to the 3x3-box maximum within +-2 px (centres the window on the spot)
  Peak peak{bx, best_row, static_cast<double>(best)};
  double best_box = -1.0;
  for (int y = std::max(1, best_row - 2); y <= std::min(h - 2, best_row + 2); ++y) {
    for (int x = std::max(1, bx - 2); x <= std::min(w - 2, bx + 2); ++x) {
      double s = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        const T* q = m.ptr<T>(y + dy);
        s += double(q[x - 1]) + double(q[x]) + double(q[x + 1]);
      }
      if (s > best_box) {
        best_box = s;
        peak.u = x;
        peak.v = y;
      }
    }
  }
  return peak;
}

template <class T>
double PairScore(const cv::Mat& m, int x, int y) {
  if (x + 1 >= m.cols) x = m.cols - 2;
  const T* p = m.ptr<T>(y);
  const T* q = NextRow<T>(m, y);
  return std::min({p[x], p[x + 1], q[x]});
}

template <class T>
Peak FindSeparatePeakT(const cv::Mat& m, const Peak& first, int ex, const std::vector<double>& rows,
                       double min_score) {
  const int w = m.cols;
  const int h = m.rows;
  Peak second{-1, -1, -1.0};
  // rows away from the first spot: their stored row maxima
  int best_row = -1;
  double best = -1.0;
  for (int r = 0; r < h; ++r) {
    if (std::abs(r - first.v) <= ex) continue;
    if (rows[static_cast<size_t>(r)] > best) {  // unscanned rows hold -1
      best = rows[static_cast<size_t>(r)];
      best_row = r;
    }
  }
  if (best_row >= 0) {
    second = Peak{RowArgMax(m.ptr<T>(best_row), NextRow<T>(m, best_row), 0, w - 1, static_cast<T>(best)),
                  best_row, best};
  }
  // rows through the first spot: the two segments outside its square
  const int left_end = std::min(w - 1, std::max(0, first.u - ex - 1));  // x + 1 < u - ex
  const int right_begin = std::max(0, first.u + ex + 1);
  for (int r = std::max(0, first.v - ex); r <= std::min(h - 1, first.v + ex); ++r) {
    const T* p = m.ptr<T>(r);
    const T* q = NextRow<T>(m, r);
    if (left_end > 0) {
      const T a = RowMax(p, q, 0, left_end);
      if (a > second.score_adu) second = Peak{RowArgMax(p, q, 0, left_end, a), r, double(a)};
    }
    if (right_begin < w - 1) {
      const T a = RowMax(p, q, right_begin, w - 1);
      if (a > second.score_adu) second = Peak{RowArgMax(p, q, right_begin, w - 1, a), r, double(a)};
    }
  }
  if (second.score_adu < min_score) return Peak{-1, -1, -1.0};
  if (second.u < 0) return second;
  // climb uphill on the pair score: a tail of the first spot leads back into its square
  int x = second.u, y = second.v;
  double s = second.score_adu;
  for (int step = 0; step < w + h; ++step) {
    int bx = x, by = y;
    double bs = s;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const double ns = PairScore<T>(m, nx, ny);
        if (ns > bs) {
          bs = ns;
          bx = nx;
          by = ny;
        }
      }
    }
    if (bx == x && by == y) break;
    x = bx;
    y = by;
    s = bs;
    if (std::abs(x - first.u) <= ex && std::abs(y - first.v) <= ex) return Peak{-1, -1, -1.0};
  }
  return second;
}

template <class T>
Background RingBackgroundT(const cv::Mat& m, int u, int v, int hw, const DetectionParams& params,
                           bool* clipped) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  bool clip = false;
  // the two square rings at distance hw+1 and hw+2
  auto visit = [&](auto&& f) {
    for (int d = hw + 1; d <= hw + 2; ++d) {
      for (int y = v - d; y <= v + d; ++y) {
        const bool edge_row = (y == v - d || y == v + d);
        if (y < 0 || y >= m.rows) {
          clip = true;
          continue;
        }
        const T* p = m.ptr<T>(y);
        if (edge_row) {
          for (int x = u - d; x <= u + d; ++x) {
            if (x < 0 || x >= m.cols) {
              clip = true;
              continue;
            }
            f(static_cast<double>(p[x]));
          }
        } else {
          for (int x : {u - d, u + d}) {
            if (x < 0 || x >= m.cols) {
              clip = true;
              continue;
            }
            f(static_cast<double>(p[x]));
          }
        }
      }
    }
  };
  visit([&](double a) {
    sum += a;
    sum2 += a * a;
    ++n;
  });
  Background bg;
  if (clipped) *clipped = clip;
  if (n == 0) return bg;
  double mean = sum / n;
  double sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  // one 3-sigma clipping pass (a hot pixel or a neighbour's tail in the ring)
  const double lim = 3.0 * std::max(sd, std::sqrt(PixelVarianceAdu2(mean, params)));
  double s1 = 0.0, s2 = 0.0;
  int k = 0;
  visit([&](double a) {
    if (std::fabs(a - mean) <= lim) {
      s1 += a;
      s2 += a * a;
      ++k;
    }
  });
  if (k > 0) {
    mean = s1 / k;
    sd = std::sqrt(std::max(0.0, s2 / k - mean * mean));
  }
  bg.level_adu = mean;
  bg.count = k > 0 ? k : n;
  bg.noise_adu = std::max(std::sqrt(PixelVarianceAdu2(mean, params)), sd);
  if (!(bg.noise_adu > 0.0)) bg.noise_adu = 1e-9;
  return bg;
}

template <class T>
void WindowSums(const cv::Mat& m, const DetectionParams& params, Core& c) {
  const double bg = c.bg.level_adu;
  double s = 0.0, su = 0.0, sv = 0.0, suu = 0.0, svv = 0.0, suv = 0.0;
  double var = 0.0, varu = 0.0, varv = 0.0, varuu = 0.0, varvv = 0.0, varuv = 0.0;
  double mx = 0.0;
  const double g2 = params.gain_e_per_adu * params.gain_e_per_adu;
  const double rn2 = params.read_noise_e * params.read_noise_e;
  const double off = params.offset_adu;
  const double gain = params.gain_e_per_adu;
  for (int y = c.y0; y <= c.y1; ++y) {
    const T* p = m.ptr<T>(y);
    const double dy = y - c.peak.v;
    double rs = 0.0, rsu = 0.0, rsuu = 0.0, rvar = 0.0, rvaru = 0.0, rvaruu = 0.0;
    for (int x = c.x0; x <= c.x1; ++x) {
      const double a = p[x];
      mx = std::max(mx, a);
      const double wgt = a - bg;
      const double dx = x - c.peak.u;
      rs += wgt;
      rsu += wgt * dx;
      rsuu += wgt * dx * dx;
      const double e = (a - off) * gain;
      const double vk = ((e > 0.0 ? e : 0.0) + rn2) / g2;
      rvar += vk;
      rvaru += vk * dx;
      rvaruu += vk * dx * dx;
    }
    s += rs;
    su += rsu;
    suu += rsuu;
    sv += rs * dy;
    svv += rs * dy * dy;
    suv += rsu * dy;
    var += rvar;
    varu += rvaru;
    varv += rvar * dy;
    varuu += rvaruu;
    varvv += rvar * dy * dy;
    varuv += rvaru * dy;
  }
  c.max_adu = mx;
  const double npix = double(c.x1 - c.x0 + 1) * double(c.y1 - c.y0 + 1);
  c.signal_adu = s;
  // background error enters every window pixel alike
  const double bg_var = c.bg.noise_adu * c.bg.noise_adu / std::max(1, c.bg.count);
  c.signal_var_adu2 = var + npix * npix * bg_var;
  c.snr = s / std::sqrt(std::max(c.signal_var_adu2, 1e-300));
  if (!(s > 0.0)) return;
  const double du = su / s, dv = sv / s;
  c.u_px = c.peak.u + du;
  c.v_px = c.peak.v + dv;
  const double s2 = s * s;
  c.cov_uu = (varuu - 2.0 * du * varu + du * du * var) / s2;
  c.cov_vv = (varvv - 2.0 * dv * varv + dv * dv * var) / s2;
  c.cov_uv = (varuv - du * varv - dv * varu + du * dv * var) / s2;
  const double m2 = 0.5 * ((suu / s - du * du) + (svv / s - dv * dv)) - 1.0 / 12.0;
  c.sigma_px = m2 > 0.0 ? std::sqrt(m2) : 0.0;
  (void)suv;
  // hot-cluster test on the 5x5 core around the peak: a cluster of hot pixels
  // puts nearly all its excess into its 4 brightest pixels (a 2x2 cluster ~1.0,
  // a 1.5 px spot ~0.35, a 0.7 px spot ~0.7)
  double t = 0.0;
  double top[4] = {-1e300, -1e300, -1e300, -1e300};
  for (int y = std::max(c.y0, c.peak.v - 2); y <= std::min(c.y1, c.peak.v + 2); ++y) {
    const T* p = m.ptr<T>(y);
    for (int x = std::max(c.x0, c.peak.u - 2); x <= std::min(c.x1, c.peak.u + 2); ++x) {
      double a = p[x] - bg;
      t += a;
      for (double& slot : top) {
        if (a > slot) std::swap(a, slot);
      }
    }
  }
  double t4 = 0.0;
  for (double v : top) t4 += v > -1e299 ? v : 0.0;
  c.peak_fraction = t > 0.0 ? t4 / t : 1.0;
}

template <class T>
Core MeasureAtT(const ImageFrame& frame, const DetectionParams& params, const Peak& peak, int hw) {
  const cv::Mat& m = frame.image;
  Core c;
  c.peak = peak;
  c.u_px = peak.u;
  c.v_px = peak.v;
  c.bg = RingBackgroundT<T>(m, peak.u, peak.v, hw, params, &c.clipped);
  c.x0 = std::max(0, peak.u - hw);
  c.x1 = std::min(m.cols - 1, peak.u + hw);
  c.y0 = std::max(0, peak.v - hw);
  c.y1 = std::min(m.rows - 1, peak.v + hw);
  // detection: hot-pixel-proof peak well above the background
  const double excess = peak.score_adu - c.bg.level_adu;
  if (!(excess >= params.detect_sigmas * c.bg.noise_adu)) {
    c.status = SpotStatus::kNoSpot;
    return c;
  }
  WindowSums<T>(m, params, c);
  if (!(c.signal_adu > 0.0) || !(c.snr >= params.min_snr) || c.peak_fraction > params.max_peak_fraction) {
    c.status = SpotStatus::kNoSpot;
    return c;
  }
  if (c.clipped) {
    c.status = SpotStatus::kOnBorder;
    return c;
  }
  c.status = c.max_adu >= SaturationLevel(params, frame) ? SpotStatus::kSaturated : SpotStatus::kFound;
  return c;
}

// Sum over the 3x3 box at (x, y) minus 9 backgrounds (the box clipped to the image).
template <class T>
double BoxExcess(const cv::Mat& m, int x, int y, double bg) {
  double s = 0.0;
  for (int yy = std::max(0, y - 1); yy <= std::min(m.rows - 1, y + 1); ++yy) {
    const T* p = m.ptr<T>(yy);
    for (int xx = std::max(0, x - 1); xx <= std::min(m.cols - 1, x + 1); ++xx) s += p[xx] - bg;
  }
  return s;
}

template <class T>
Core MeasureCoreT(const ImageFrame& frame, const DetectionParams& params, int hw) {
  thread_local std::vector<double> rows;
  const Peak peak = FindPeakT<T>(frame.image, params.search_row_stride, &rows);
  Core c = MeasureAtT<T>(frame, params, peak, hw);
  if (c.status == SpotStatus::kNoSpot || c.status == SpotStatus::kOnBorder) return c;
  // ambiguity: a separate second peak nearly as strong as the first
  const double excess = peak.score_adu - c.bg.level_adu;
  // candidates by score (loose: a single pixel's score is noisy), then decided
  // by the 3x3 box sums, which are ~3x steadier
  const double min2 = c.bg.level_adu + std::max(0.5 * params.ambiguous_ratio * excess,
                                                   params.detect_sigmas * c.bg.noise_adu);
  const Peak second = FindSeparatePeakT<T>(frame.image, peak, hw + 2, rows, min2);
  if (second.u >= 0) {
    const double b1 = BoxExcess<T>(frame.image, peak.u, peak.v, c.bg.level_adu);
    double b2 = 0.0;
    for (int y = second.v - 2; y <= second.v + 2; ++y) {
      for (int x = second.u - 2; x <= second.u + 2; ++x) b2 = std::max(b2, BoxExcess<T>(frame.image, x, y, c.bg.level_adu));
    }
    if (b2 > params.ambiguous_ratio * b1) c.status = SpotStatus::kAmbiguous;
  }
  return c;
}

}  // namespace

Peak FindPeak(const cv::Mat& image, int row_stride, std::vector<double>* row_scores) {
  return image.depth() == CV_8U ? FindPeakT<std::uint8_t>(image, row_stride, row_scores)
                                : FindPeakT<std::uint16_t>(image, row_stride, row_scores);
}

Peak FindSeparatePeak(const cv::Mat& image, const Peak& first, int exclusion_half,
                      const std::vector<double>& row_scores, double min_score) {
  return image.depth() == CV_8U ? FindSeparatePeakT<std::uint8_t>(image, first, exclusion_half, row_scores, min_score)
                                : FindSeparatePeakT<std::uint16_t>(image, first, exclusion_half, row_scores, min_score);
}

Background RingBackground(const cv::Mat& image, int u, int v, int h, const DetectionParams& params,
                          bool* clipped) {
  return image.depth() == CV_8U ? RingBackgroundT<std::uint8_t>(image, u, v, h, params, clipped)
                                : RingBackgroundT<std::uint16_t>(image, u, v, h, params, clipped);
}

Core MeasureCore(const ImageFrame& frame, const DetectionParams& params, int h) {
  if (h < 0) h = params.window_half_px;
  return frame.image.depth() == CV_8U ? MeasureCoreT<std::uint8_t>(frame, params, h)
                                      : MeasureCoreT<std::uint16_t>(frame, params, h);
}

Core MeasureAt(const ImageFrame& frame, const DetectionParams& params, const Peak& peak, int h) {
  return frame.image.depth() == CV_8U ? MeasureAtT<std::uint8_t>(frame, params, peak, h)
                                      : MeasureAtT<std::uint16_t>(frame, params, peak, h);
}

void ExtractWindow(const cv::Mat& image, int x0, int y0, int x1, int y1, std::vector<double>& out) {
  out.resize(static_cast<size_t>(x1 - x0 + 1) * static_cast<size_t>(y1 - y0 + 1));
  size_t k = 0;
  for (int y = y0; y <= y1; ++y) {
    if (image.depth() == CV_8U) {
      const std::uint8_t* p = image.ptr<std::uint8_t>(y);
      for (int x = x0; x <= x1; ++x) out[k++] = p[x];
    } else {
      const std::uint16_t* p = image.ptr<std::uint16_t>(y);
      for (int x = x0; x <= x1; ++x) out[k++] = p[x];
    }
  }
}

void FillMetres(const CameraModel& camera, SpotMeasurement& m) {
  camera.PixelToDetector(m.u_px, m.v_px, m.x_m, m.y_m);
  const double s2 = camera.metres_per_px() * camera.metres_per_px();
  m.cov_xx_m2 = m.cov_uu_px2 * s2;
  m.cov_xy_m2 = m.cov_uv_px2 * s2;
  m.cov_yy_m2 = m.cov_vv_px2 * s2;
}

SpotMeasurement ToMeasurement(const Core& core, const DetectionParams& params, const CameraModel& camera) {
  SpotMeasurement m;
  m.status = core.status;
  m.u_px = core.u_px;
  m.v_px = core.v_px;
  m.cov_uu_px2 = core.cov_uu;
  m.cov_uv_px2 = core.cov_uv;
  m.cov_vv_px2 = core.cov_vv;
  m.signal = core.signal_adu * params.gain_e_per_adu;
  m.sigma_px = core.sigma_px;
  m.snr = core.snr;
  FillMetres(camera, m);
  return m;
}

}  // namespace detail
}  // namespace beamguide::vision
