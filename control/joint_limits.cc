#include "beamguide/control/joint_limits.h"

#include <algorithm>
#include <cmath>

namespace beamguide::control {

LimitResult ApplyJointLimits(const JointLimits& limits, const Eigen::Vector2d& requested,
                             const Eigen::Vector2d& previous, double period_s) {
  LimitResult out;
  // speed: one scale factor for both joints
  const double speed_scale =
      std::min({1.0, limits.max_speed1_rad_s / std::max(std::fabs(requested[0]), 1e-300),
                limits.max_speed2_rad_s / std::max(std::fabs(requested[1]), 1e-300)});
  Eigen::Vector2d qd = requested * speed_scale;
  out.speed_limited = speed_scale < 1.0;
  // acceleration: one scale factor on the change
  const Eigen::Vector2d delta = qd - previous;
  const double accel_scale =
      std::min({1.0, limits.max_accel1_rad_s2 * period_s / std::max(std::fabs(delta[0]), 1e-300),
                limits.max_accel2_rad_s2 * period_s / std::max(std::fabs(delta[1]), 1e-300)});
  out.accel_limited = accel_scale < 1.0;
  out.qd_rad_s = previous + delta * accel_scale;
  return out;
}

}  // namespace beamguide::control
