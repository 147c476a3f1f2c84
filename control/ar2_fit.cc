#include "beamguide/control/ar2_fit.h"

#include <Eigen/Dense>
#include <cmath>

namespace beamguide::control {

bool Ar2Fit::Solve(double sample_s, double* ring_hz, double* damping) const {
  // normal equations of z_j = a1 z_(j-1) + a2 z_(j-2) + c
  Eigen::Matrix3d m;
  m << s11_, s12_, s1_, s12_, s22_, s2_, s1_, s2_, sn_;
  const Eigen::Vector3d r(s01_, s02_, s0_);
  const Eigen::Vector3d a = m.ldlt().solve(r);
  const double a1 = a[0], a2 = a[1];
  // complex poles inside the unit circle: rho^2 = -a2, 2 rho cos(theta) = a1
  if (!std::isfinite(a1) || !std::isfinite(a2) || !(a2 < 0.0) || !(a1 * a1 + 4.0 * a2 < 0.0)) return false;
  const double rho = std::sqrt(-a2);
  const double theta = std::acos(std::fmax(-1.0, std::fmin(1.0, a1 / (2.0 * rho))));
  const double decay = -std::log(rho);
  *ring_hz = theta / (2.0 * M_PI * sample_s);
  *damping = decay / std::hypot(decay, theta);
  return true;
}

}  // namespace beamguide::control
