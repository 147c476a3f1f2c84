#include "beamguide/control/ar2_fit.h"

#include <Eigen/Dense>
#include <cmath>

#include "beamguide/common/errors.h"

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

void RingingGates::Validate(const std::string& k) const {
  RequireNonNegative(min_swing_m, k + "min_swing_m");
  RequireInRange(max_damping, 0.0, 1.0, k + "max_damping");
  RequireNonNegative(max_disagreement, k + "max_disagreement");
  RequirePositive(min_hz, k + "min_hz");
  if (!(max_hz > min_hz)) throw ConfigError(k + "max_hz must be above min_hz");
}

bool RingingGates::Believable(const Eigen::Vector2d& swing_m, double damping, double ring_hz, double check_ring_hz,
                              double resonance_hz) const {
  return swing_m.y() >= min_swing_m && swing_m.y() >= swing_m.x() && damping > 0.0 && damping < max_damping &&
         std::fabs(ring_hz / check_ring_hz - 1.0) <= max_disagreement && resonance_hz >= min_hz &&
         resonance_hz <= max_hz;
}

}  // namespace beamguide::control
