// The centre-of-gravity window re-centred on its own estimate (cog, blob):
// see WindowRecentring in detectors.h.
//
// A box of width 2a = 2h+1 px centred on c, its edges softened by a linear
// ramp (kEdgeRampPx), weights pixel x by w(x - c) (1 inside, fractional at the
// edges). Its centroid F(c) = c + sum w (p-b) (x-c) / sum w (p-b) is a smooth
// function of c with slope F' = sum dw/dc (p-b) (x - F) / S, non-zero on the
// ramps only (a 1.5 px spot in a 7 px box: F' ~ 0.13). The estimate is the
// fixed point F(u) = u, reached by Newton steps u <- c + (F(c) - c) / (1 - F')
// until |F(c) - c| < recentre_tolerance_px (the last step is still taken: its
// error is the slope's noise times the tolerance, < 1e-3 px at 1000 e-). At
// 50k e- that is one pass at a pixel centre, two at a corner; at 1000 e- two.
// Its noise is the centroid's amplified by 1 / (1 - F') (the box follows the
// noise), which the covariance includes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_common.h"

namespace beamguide::vision {

void WindowRecentring::ValidateRecentring(const std::string& prefix) const {
  if (recentre_passes < 0 || recentre_passes > 10) {
    throw ConfigError(prefix + "recentre_passes must be in [0, 10] (got " + std::to_string(recentre_passes) + ")");
  }
  RequireInRange(recentre_tolerance_px, 1e-9, 0.5, prefix + "recentre_tolerance_px");
}

namespace detail {
namespace {

// Width of the linear ramp at each edge of the box (the box convolved with a
// 2 px wide box, sampled at the pixel centres: full weight to h - 1/2 from the
// centre, none beyond h + 3/2). A 1 px ramp (each pixel weighted by its overlap
// with the box) leaves a +-0.003 px bias at quarter-pixel phases (50k e-,
// sigma 1.5 px, h = 3); the 2 px ramp -0.002 px, and lower noise at
// 1000 e- (RMSE/CRLB 1.07 against 1.10). Reaches h + 2 px from the peak pixel
// with the 1 px clamp below: the outer background ring, inside the image.
constexpr double kEdgeRampPx = 2.0;
static_assert(kEdgeRampPx <= 2.0, "the box must stay inside the background rings");

// Weighted sums of the box centred on (cu, cv); coordinates relative to it.
// d_* are the derivatives of s, su (by cu) and of s, sv (by cv).
struct BoxSums {
  double s = 0.0, su = 0.0, sv = 0.0, suu = 0.0, svv = 0.0;
  double var = 0.0, varu = 0.0, varv = 0.0, varuu = 0.0, varvv = 0.0, varuv = 0.0;
  double ds_u = 0.0, dsu_u = 0.0, ds_v = 0.0, dsv_v = 0.0;
};

// Weights of the pixels i0.. (returned) for the box [c - a, c + a] smoothed by
// a ramp of width L: w = |[x - L/2, x + L/2] n [c - a, c + a]| / L, and dw/dc.
int BoxWeights(double c, double a, double L, std::vector<double>& w, std::vector<double>& dw) {
  const int i0 = static_cast<int>(std::ceil(c - a - 0.5 * L));
  const int i1 = static_cast<int>(std::floor(c + a + 0.5 * L));
  w.resize(static_cast<size_t>(i1 - i0 + 1));
  dw.resize(w.size());
  for (int i = i0; i <= i1; ++i) {
    const double lo = i - 0.5 * L, hi = i + 0.5 * L;
    const double o = std::min(hi, c + a) - std::max(lo, c - a);
    w[size_t(i - i0)] = std::clamp(o / L, 0.0, 1.0);
    // moving c right: the right edge gains while inside [lo, hi], the left loses
    double d = 0.0;
    if (c + a > lo && c + a < hi) d += 1.0 / L;
    if (c - a > lo && c - a < hi) d -= 1.0 / L;
    dw[size_t(i - i0)] = o > 0.0 ? d : 0.0;
  }
  return i0;
}

template <class T>
BoxSums BoxAt(const cv::Mat& m, const DetectionParams& params, double bg, int h, double taper_px, double cu,
              double cv) {
  thread_local std::vector<double> wx, wy, dwx, dwy;
  const double a = h + 0.5;
  const int x0 = BoxWeights(cu, a, taper_px, wx, dwx);
  const int y0 = BoxWeights(cv, a, taper_px, wy, dwy);
  const int nx = static_cast<int>(wx.size()), ny = static_cast<int>(wy.size());
  const double g2 = params.gain_e_per_adu * params.gain_e_per_adu;
  const double rn2 = params.read_noise_e * params.read_noise_e;
  BoxSums b;
  for (int j = 0; j < ny; ++j) {
    const T* p = m.ptr<T>(y0 + j) + x0;
    double rs = 0.0, rsu = 0.0, rsuu = 0.0, rvar = 0.0, rvaru = 0.0, rvaruu = 0.0, rd = 0.0, rdu = 0.0;
    for (int i = 0; i < nx; ++i) {
      const double w = wx[size_t(i)];
      const double e = (p[i] - params.offset_adu) * params.gain_e_per_adu;
      const double vk = w * w * ((e > 0.0 ? e : 0.0) + rn2) / g2;
      const double ex = p[i] - bg;
      const double wa = w * ex;
      const double dx = x0 + i - cu;
      rs += wa;
      rsu += wa * dx;
      rsuu += wa * dx * dx;
      rvar += vk;
      rvaru += vk * dx;
      rvaruu += vk * dx * dx;
      rd += dwx[size_t(i)] * ex;
      rdu += dwx[size_t(i)] * ex * dx;
    }
    const double wr = wy[size_t(j)], wr2 = wr * wr;
    const double dy = y0 + j - cv;
    b.s += wr * rs;
    b.su += wr * rsu;
    b.suu += wr * rsuu;
    b.sv += wr * rs * dy;
    b.svv += wr * rs * dy * dy;
    b.var += wr2 * rvar;
    b.varu += wr2 * rvaru;
    b.varv += wr2 * rvar * dy;
    b.varuu += wr2 * rvaruu;
    b.varvv += wr2 * rvar * dy * dy;
    b.varuv += wr2 * rvaru * dy;
    b.ds_u += wr * rd;
    b.dsu_u += wr * rdu;
    b.ds_v += dwy[size_t(j)] * rs;
    b.dsv_v += dwy[size_t(j)] * rs * dy;
  }
  return b;
}

template <class T>
int RecentreT(const cv::Mat& m, const DetectionParams& params, const WindowRecentring& rc, int h, Core& c) {
  double u = c.u_px, v = c.v_px;
  int passes = 0;
  while (passes < rc.recentre_passes) {
    // the box stays within 1 px of the peak pixel: inside the background rings,
    // which are inside the image
    const double cu = std::clamp(u, c.peak.u - 1.0, c.peak.u + 1.0);
    const double cv = std::clamp(v, c.peak.v - 1.0, c.peak.v + 1.0);
    const BoxSums b = BoxAt<T>(m, params, c.bg.level_adu, h, kEdgeRampPx, cu, cv);
    ++passes;
    if (!(b.s > 0.0)) break;  // nothing left in the box: keep the last estimate
    const double du = b.su / b.s, dv = b.sv / b.s;  // F(c) - c
    // slope of F(c) = c + su / s: dF/dc = (dsu/dc - du ds/dc) / s (the sums
    // are relative to c, whose own shift cancels the 1); clamped against noise
    // (a 1.5 px spot in 7 px: ~0.13)
    const double fu = std::clamp((b.dsu_u - du * b.ds_u) / b.s, 0.0, 0.5);
    const double fv = std::clamp((b.dsv_v - dv * b.ds_v) / b.s, 0.0, 0.5);
    u = cu + du / (1.0 - fu);
    v = cv + dv / (1.0 - fv);
    const double s2 = b.s * b.s;
    c.cov_uu = (b.varuu - 2.0 * du * b.varu + du * du * b.var) / (s2 * (1.0 - fu) * (1.0 - fu));
    c.cov_vv = (b.varvv - 2.0 * dv * b.varv + dv * dv * b.var) / (s2 * (1.0 - fv) * (1.0 - fv));
    c.cov_uv = (b.varuv - du * b.varv - dv * b.varu + du * dv * b.var) / (s2 * (1.0 - fu) * (1.0 - fv));
    c.signal_adu = b.s;
    const double m2 = 0.5 * ((b.suu / b.s - du * du) + (b.svv / b.s - dv * dv)) - 1.0 / 12.0;
    c.sigma_px = m2 > 0.0 ? std::sqrt(m2) : 0.0;
    // converged: the box on the estimate has its centroid there
    if (std::max(std::fabs(du), std::fabs(dv)) < rc.recentre_tolerance_px) break;
  }
  c.u_px = u;
  c.v_px = v;
  return passes;
}

}  // namespace

int RecentreWindow(const cv::Mat& image, const DetectionParams& params, const WindowRecentring& recentring,
                   int h, Core& c) {
  if (c.status == SpotStatus::kNoSpot || c.status == SpotStatus::kOnBorder) return 0;
  return image.depth() == CV_8U ? RecentreT<std::uint8_t>(image, params, recentring, h, c)
                                : RecentreT<std::uint16_t>(image, params, recentring, h, c);
}

}  // namespace detail
}  // namespace beamguide::vision
