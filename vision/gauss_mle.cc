#include "beamguide/vision/gauss_mle.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace beamguide::vision {

namespace {

// Per-axis pixel integrals of the unit Gaussian and their derivatives in the
// centre and in sigma, from the n+1 pixel edges.
struct Axis {
  std::vector<double> e, de, ds;  // integral, d/du, d/dsigma
  void Resize(int n) {
    e.resize(static_cast<size_t>(n));
    de.resize(static_cast<size_t>(n));
    ds.resize(static_cast<size_t>(n));
  }
};

inline void FillAxis(int n, int first, double c, double s, bool with_sigma, Axis& a) {
  const double inv_s = 1.0 / s;
  const double k = 0.7071067811865476 * inv_s;
  const double pdf_k = 0.3989422804014327 * inv_s;
  double z_prev = (first - 0.5 - c);
  double cdf_prev = 0.5 * std::erfc(-z_prev * k);
  double pdf_prev = std::exp(-0.5 * z_prev * z_prev * inv_s * inv_s);
  a.Resize(n);
  for (int i = 0; i < n; ++i) {
    const double z = z_prev + 1.0;
    const double cdf = 0.5 * std::erfc(-z * k);
    const double pdf = std::exp(-0.5 * z * z * inv_s * inv_s);
    a.e[size_t(i)] = cdf - cdf_prev;
    a.de[size_t(i)] = -(pdf - pdf_prev) * pdf_k;
    if (with_sigma) a.ds[size_t(i)] = -(z * pdf - z_prev * pdf_prev) * pdf_k * inv_s;
    z_prev = z;
    cdf_prev = cdf;
    pdf_prev = pdf;
  }
}

template <int NP>
GaussFitResult Fit(const GaussFitProblem& p) {
  using Vec = Eigen::Matrix<double, NP, 1>;
  using Mat = Eigen::Matrix<double, NP, NP>;
  GaussFitResult r;
  const int w = p.width, h = p.height;
  if (w <= 0 || h <= 0 || p.data_e == nullptr) return r;
  const double rn2 = p.read_noise_e * p.read_noise_e;
  // theta = (u, v, N, b[, s])
  double u = p.u_px, v = p.v_px, n = std::max(p.signal_e, 1.0), b = p.background_e;
  double s = p.sigma_px;
  thread_local Axis ax, ay;
  Mat fisher = Mat::Zero();
  int it = 0;
  bool converged = false;
  for (; it < p.max_iterations; ++it) {
    FillAxis(w, p.x0, u, s, NP == 5, ax);
    FillAxis(h, p.y0, v, s, NP == 5, ay);
    fisher.setZero();
    Vec grad = Vec::Zero();
    for (int y = 0; y < h; ++y) {
      const double ey = ay.e[size_t(y)], dey = ay.de[size_t(y)], dsy = NP == 5 ? ay.ds[size_t(y)] : 0.0;
      const double* row = p.data_e + static_cast<size_t>(y) * static_cast<size_t>(w);
      for (int x = 0; x < w; ++x) {
        // a pixel at full scale says only "at least this much": left out
        // of the likelihood (censored) rather than fitted as a clipped value
        if (row[x] >= p.saturation_e) continue;
        const double ex = ax.e[size_t(x)];
        const double mu = std::max(b + n * ex * ey + rn2, 1e-6);
        const double d = std::max(row[x] + rn2, 0.0);
        Vec g;
        g(0) = n * ax.de[size_t(x)] * ey;
        g(1) = n * ex * dey;
        g(2) = ex * ey;
        g(3) = 1.0;
        if constexpr (NP == 5) g(4) = n * (ax.ds[size_t(x)] * ey + ex * dsy);
        const double inv = 1.0 / mu;
        grad.noalias() += (d * inv - 1.0) * g;
        fisher.noalias() += (g * inv) * g.transpose();
      }
    }
    const Vec step = fisher.ldlt().solve(grad);
    if (!step.allFinite()) break;
    // keep the step physical: at most a pixel in the centre, positive signal
    double su = std::clamp(step(0), -1.0, 1.0), sv = std::clamp(step(1), -1.0, 1.0);
    u += su;
    v += sv;
    n = n + step(2) > 0.0 ? n + step(2) : 0.5 * n;
    b = std::max(b + step(3), -rn2 + 1e-3);
    if constexpr (NP == 5) s = std::clamp(s + step(4), 0.3, 0.5 * std::max(w, h));
    if (std::fabs(su) < p.tolerance_px && std::fabs(sv) < p.tolerance_px) {
      converged = true;
      ++it;
      break;
    }
  }
  const Mat cov = fisher.inverse();
  r.converged = converged && cov.allFinite();
  r.iterations = it;
  r.u_px = u;
  r.v_px = v;
  r.signal_e = n;
  r.background_e = b;
  r.sigma_px = s;
  r.cov_uu = cov(0, 0);
  r.cov_uv = cov(0, 1);
  r.cov_vv = cov(1, 1);
  r.sd_signal_e = std::sqrt(std::max(0.0, cov(2, 2)));
  r.sd_background_e = std::sqrt(std::max(0.0, cov(3, 3)));
  if constexpr (NP == 5) r.sd_sigma_px = std::sqrt(std::max(0.0, cov(4, 4)));
  return r;
}

}  // namespace

GaussFitResult FitPixelGaussian(const GaussFitProblem& problem) {
  return problem.fit_sigma ? Fit<5>(problem) : Fit<4>(problem);
}

}  // namespace beamguide::vision
