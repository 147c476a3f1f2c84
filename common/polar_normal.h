// The Marsaglia polar method, shared by the generators (common/rng.h,
// common/philox.h): two standard normals from pairs of uniforms in the unit
// disc, the second kept for the next call.
#pragma once

#include <cmath>

namespace beamguide {

// The factor that maps an accepted point (u, v), s = u^2 + v^2, of the unit
// disc to the two normals u * f and v * f.
inline double PolarScale(double s) { return std::sqrt(-2.0 * std::log(s) / s); }

// `uniform()` gives a uniform in [0, 1); `has_spare` / `spare` hold the cached
// second normal between calls.
template <class Uniform>
double PolarNormal(Uniform&& uniform, bool& has_spare, double& spare) {
  if (has_spare) {
    has_spare = false;
    return spare;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = PolarScale(s);
  spare = v * f;
  has_spare = true;
  return u * f;
}

}  // namespace beamguide
