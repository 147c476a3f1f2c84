#include "beamguide/sim/optics/fast_gauss.h"

#include <cmath>

namespace beamguide::sim {
namespace detail {

GaussTables::GaussTables() {
  for (int i = 0; i <= kGaussKnots; ++i) {
    const double z = kGaussLo + i / kGaussScale;
    cdf[i] = 0.5 * std::erfc(-z / std::sqrt(2.0));
    pdf[i] = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
  }
}

const GaussTables kGaussTables;

}  // namespace detail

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
