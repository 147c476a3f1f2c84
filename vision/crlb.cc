#include "beamguide/vision/crlb.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"

namespace beamguide::vision {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double PixelFisherInformation(double mean_e, double read_noise_e, CrlbNoise noise) {
  const double mu = std::max(mean_e, 1e-9);
  const double rn = std::max(read_noise_e, 0.0);
  if (noise == CrlbNoise::kPoissonOnly) return 1.0 / mu;
  if (noise == CrlbNoise::kShiftedPoisson) return 1.0 / (mu + rn * rn);
  // exact: below a third of an electron the counts stay resolved (Poisson limit);
  // far above, the Gaussian limit is exact to better than 1e-4
  if (rn < 0.3) return 1.0 / mu;
  if (mu > 5000.0) return 1.0 / (mu + rn * rn);
  const double spread = 8.0 * std::sqrt(mu) + 6.0;
  const int nlo = std::max(0, static_cast<int>(std::floor(mu - spread)));
  const int nhi = static_cast<int>(std::ceil(mu + spread));
  std::vector<double> pmf(static_cast<size_t>(nhi - nlo + 1));
  const double lmu = std::log(mu);
  for (int n = nlo; n <= nhi; ++n) pmf[size_t(n - nlo)] = std::exp(n * lmu - mu - std::lgamma(n + 1.0));
  // trapezoid on a grid of step 1/k (k per electron, so x - 1 is a grid point);
  // the integrand is smooth on the scale of rn, so this converges fast
  const int k = std::max(4, static_cast<int>(std::ceil(6.0 / rn)));
  const double hx = 1.0 / k;
  const double reach = 8.0 * rn;
  const double xlo = nlo - reach - 1.0, xhi = nhi + reach;
  const int nx = static_cast<int>(std::ceil((xhi - xlo) / hx)) + 1;
  std::vector<double> p(static_cast<size_t>(nx));
  const double norm = 1.0 / (std::sqrt(2.0 * kPi) * rn);
  const double inv2 = 0.5 / (rn * rn);
  for (int j = 0; j < nx; ++j) {
    const double x = xlo + j * hx;
    const int a = std::max(nlo, static_cast<int>(std::ceil(x - reach)));
    const int b = std::min(nhi, static_cast<int>(std::floor(x + reach)));
    double s = 0.0;
    for (int n = a; n <= b; ++n) s += pmf[size_t(n - nlo)] * std::exp(-(x - n) * (x - n) * inv2);
    p[size_t(j)] = s * norm;
  }
  double info = 0.0;
  for (int j = k; j < nx; ++j) {
    const double pj = p[size_t(j)];
    if (pj <= 1e-300) continue;
    const double d = p[size_t(j - k)] - pj;
    info += d * d / pj;
  }
  return info * hx;
}

namespace {

// J(mu) (mu + rn^2) is smooth in log mu: the exact information is tabulated
// once per read noise on 481 log-spaced means (1e-2 .. 1e4, 80 per decade) and
// interpolated (error < 1e-5), so a bound costs microseconds, not milliseconds.
double TabulatedInformation(double mu, double rn) {
  constexpr int kPerDecade = 80;
  constexpr double kLo = -2.0, kHi = 4.0;
  constexpr int kN = static_cast<int>((kHi - kLo) * kPerDecade) + 1;
  thread_local double table_rn = -1.0;
  thread_local std::vector<double> ratio;
  if (!(mu > 1e-2 && mu < 1e4) || rn < 0.3) return PixelFisherInformation(mu, rn, CrlbNoise::kExact);
  if (table_rn != rn) {
    ratio.resize(kN);
    for (int i = 0; i < kN; ++i) {
      const double m = std::pow(10.0, kLo + double(i) / kPerDecade);
      ratio[size_t(i)] = PixelFisherInformation(m, rn, CrlbNoise::kExact) * (m + rn * rn);
    }
    table_rn = rn;
  }
  const double x = (std::log10(mu) - kLo) * kPerDecade;
  const int i = std::min(kN - 2, static_cast<int>(x));
  const double f = x - i;
  return ((1.0 - f) * ratio[size_t(i)] + f * ratio[size_t(i + 1)]) / (mu + rn * rn);
}

}  // namespace

CrlbResult PixelGaussianCrlb(const CrlbSpot& s, CrlbNoise noise) {
  RequireFinite(s.u_px, "crlb.u_px");
  RequireFinite(s.v_px, "crlb.v_px");
  RequirePositive(s.sigma_px, "crlb.sigma_px");
  RequirePositive(s.signal_e, "crlb.signal_e");
  RequireNonNegative(s.background_e, "crlb.background_e");
  RequireNonNegative(s.read_noise_e, "crlb.read_noise_e");
  if (s.half_window_px < 1 || s.half_window_px > 200) throw ConfigError("crlb.half_window_px must be in [1, 200]");
  const int cu = static_cast<int>(std::lround(s.u_px)), cv = static_cast<int>(std::lround(s.v_px));
  const int n = 2 * s.half_window_px + 1;
  const size_t nn = static_cast<size_t>(n);
  std::vector<double> ex(nn), dex(nn), ey(nn), dey(nn);
  const double k = 1.0 / (std::sqrt(2.0) * s.sigma_px);
  const double pdf = 1.0 / (std::sqrt(2.0 * kPi) * s.sigma_px);
  auto axis = [&](int c, double m, std::vector<double>& e, std::vector<double>& de) {
    for (int i = 0; i < n; ++i) {
      const double x = c - s.half_window_px + i;
      const double zl = x - 0.5 - m, zr = x + 0.5 - m;
      e[size_t(i)] = 0.5 * (std::erf(zr * k) - std::erf(zl * k));
      de[size_t(i)] = -pdf * (std::exp(-zr * zr * k * k) - std::exp(-zl * zl * k * k));
    }
  };
  axis(cu, s.u_px, ex, dex);
  axis(cv, s.v_px, ey, dey);
  Eigen::Matrix4d fisher = Eigen::Matrix4d::Zero();
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double mu = s.background_e + s.signal_e * ex[size_t(x)] * ey[size_t(y)];
      Eigen::Vector4d g(s.signal_e * dex[size_t(x)] * ey[size_t(y)], s.signal_e * ex[size_t(x)] * dey[size_t(y)],
                        ex[size_t(x)] * ey[size_t(y)], 1.0);
      const double j = noise == CrlbNoise::kExact ? TabulatedInformation(mu, s.read_noise_e)
                                                  : PixelFisherInformation(mu, s.read_noise_e, noise);
      fisher += j * g * g.transpose();
    }
  }
  const Eigen::Matrix4d cov = fisher.inverse();
  CrlbResult r;
  r.sd_u_px = std::sqrt(cov(0, 0));
  r.sd_v_px = std::sqrt(cov(1, 1));
  r.cov_uv_px2 = cov(0, 1);
  r.sd_signal_e = std::sqrt(cov(2, 2));
  r.sd_background_e = std::sqrt(cov(3, 3));
  return r;
}

double MortensenMleSdPx(double sigma_px, double signal_e, double background_e, double read_noise_e) {
  const double sa2 = sigma_px * sigma_px + 1.0 / 12.0;
  const double b = background_e + read_noise_e * read_noise_e;
  const double tau = 2.0 * kPi * sa2 * b / signal_e;
  if (!(tau > 0.0)) return std::sqrt(sa2 / signal_e);
  // int_0^1 ln t / (1 + t/tau) dt with t = e^-z: -int_0^inf z e^-z / (1 + e^-z / tau) dz
  const int steps = 8000;
  const double zmax = 60.0, h = zmax / steps;
  double integral = 0.0;
  for (int i = 0; i <= steps; ++i) {
    const double z = i * h;
    const double f = -z * std::exp(-z) / (1.0 + std::exp(-z) / tau);
    integral += (i == 0 || i == steps ? 0.5 : 1.0) * f;
  }
  integral *= h;
  return std::sqrt(sa2 / signal_e / (1.0 + integral));
}

double MortensenLsqSdPx(double sigma_px, double signal_e, double background_e, double read_noise_e) {
  const double sa2 = sigma_px * sigma_px + 1.0 / 12.0;
  const double b = background_e + read_noise_e * read_noise_e;
  return std::sqrt(sa2 / signal_e * (16.0 / 9.0 + 8.0 * kPi * sa2 * b / signal_e));
}

}  // namespace beamguide::vision
