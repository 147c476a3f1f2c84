// Fast standard-normal CDF and density for the renderers: cubic Hermite
// interpolation of exact values (std::erfc) on a grid of 1/64 over [-9, 9];
// absolute error below 1e-9, no transcendental call. Outside the grid the CDF is
// 0 or 1 and the density 0 (both below 1e-18 there).
#pragma once

#include <algorithm>

namespace beamguide::sim {

namespace detail {
constexpr double kGaussLo = -9.0;
constexpr double kGaussHi = 9.0;
constexpr double kGaussScale = 64.0;  // knots per unit of z
constexpr int kGaussKnots = static_cast<int>((kGaussHi - kGaussLo) * kGaussScale) + 1;
struct GaussTables {
  GaussTables();
  double cdf[kGaussKnots + 1];
  double pdf[kGaussKnots + 1];
};
extern const GaussTables kGaussTables;

// cubic Hermite between two knots with values f and slopes d (per unit z)
inline double Hermite(double f0, double f1, double d0, double d1, double s) {
  constexpr double h = 1.0 / kGaussScale;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * f0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * f1 + (s3 - s2) * h * d1;
}
}  // namespace detail

// Phi(z)
inline double NormalCdf(double z) {
  using namespace detail;
  if (!(z > kGaussLo)) return 0.0;
  if (z >= kGaussHi) return 1.0;
  const double x = (z - kGaussLo) * kGaussScale;
  const int i = static_cast<int>(x);
  return Hermite(kGaussTables.cdf[i], kGaussTables.cdf[i + 1], kGaussTables.pdf[i], kGaussTables.pdf[i + 1], x - i);
}

// Phi(z) without branches, for inner loops (same values as NormalCdf up to
// 1e-19 beyond |z| = 9)
inline double NormalCdfFast(double z) {
  using namespace detail;
  const double x = std::min(std::max((z - kGaussLo) * kGaussScale, 0.0), (kGaussHi - kGaussLo) * kGaussScale - 1e-9);
  const int i = static_cast<int>(x);
  return Hermite(kGaussTables.cdf[i], kGaussTables.cdf[i + 1], kGaussTables.pdf[i], kGaussTables.pdf[i + 1], x - i);
}

// phi(z)
inline double NormalPdf(double z) {
  using namespace detail;
  if (!(z > kGaussLo) || z >= kGaussHi) return 0.0;
  const double x = (z - kGaussLo) * kGaussScale;
  const int i = static_cast<int>(x);
  const double z0 = kGaussLo + i / kGaussScale, z1 = z0 + 1.0 / kGaussScale;
  return Hermite(kGaussTables.pdf[i], kGaussTables.pdf[i + 1], -z0 * kGaussTables.pdf[i],
                 -z1 * kGaussTables.pdf[i + 1], x - i);
}

// Probability and mean of a standard normal over [a, b] (a <= b):
// mass = Phi(b) - Phi(a), mean = (phi(a) - phi(b)) / mass (the midpoint when mass < 1e-7).
struct NormalInterval {
  double mass = 0.0;
  double mean = 0.0;
};
NormalInterval NormalOver(double a, double b);

}  // namespace beamguide::sim
