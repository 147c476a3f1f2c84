#include "sim/optics/fast_gauss.h"

#include <cmath>
#include <vector>

namespace beamguide::sim {
namespace {

constexpr double kLo = -9.0;
constexpr double kHi = 9.0;
constexpr double kScale = 64.0;  // knots per unit
constexpr int kKnots = static_cast<int>((kHi - kLo) * kScale) + 1;

struct Tables {
  std::vector<double> cdf, pdf;
  Tables() : cdf(kKnots + 1), pdf(kKnots + 1) {
    for (int i = 0; i <= kKnots; ++i) {
      const double z = kLo + i / kScale;
      cdf[i] = 0.5 * std::erfc(-z / std::sqrt(2.0));
      pdf[i] = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    }
  }
};

const Tables& T() {
  static const Tables t;
  return t;
}

// cubic Hermite between knots i and i+1 with values f and slopes d (per unit z)
inline double Hermite(double f0, double f1, double d0, double d1, double s) {
  constexpr double h = 1.0 / kScale;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * f0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * f1 +
         (s3 - s2) * h * d1;
}

}  // namespace

double NormalCdf(double z) {
  if (!(z > kLo)) return 0.0;
  if (z >= kHi) return 1.0;
  const Tables& t = T();
  const double x = (z - kLo) * kScale;
  const int i = static_cast<int>(x);
  const double s = x - i;
  return Hermite(t.cdf[i], t.cdf[i + 1], t.pdf[i], t.pdf[i + 1], s);
}

double NormalPdf(double z) {
  if (!(z > kLo) || z >= kHi) return 0.0;
  const Tables& t = T();
  const double x = (z - kLo) * kScale;
  const int i = static_cast<int>(x);
  const double s = x - i;
  const double z0 = kLo + i / kScale, z1 = z0 + 1.0 / kScale;
  return Hermite(t.pdf[i], t.pdf[i + 1], -z0 * t.pdf[i], -z1 * t.pdf[i + 1], s);
}

NormalInterval NormalOver(double a, double b) {
  NormalInterval r;
  r.mass = NormalCdf(b) - NormalCdf(a);
  // the table's absolute error makes the ratio meaningless for tiny masses
  if (r.mass > 1e-7) {
    r.mean = (NormalPdf(a) - NormalPdf(b)) / r.mass;
  } else {
    r.mean = std::isfinite(a) && std::isfinite(b) ? 0.5 * (a + b) : (std::isfinite(a) ? a : b);
  }
  return r;
}

}  // namespace beamguide::sim
