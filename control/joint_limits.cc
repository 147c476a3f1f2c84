#include "beamguide/control/joint_limits.h"

#include <algorithm>
#include <cmath>

namespace beamguide::control {

LimitResult ApplyJointLimits(const JointLimits& limits, const Eigen::Vector2d& requested,
                             const Eigen::Vector2d& previous, double period_s) {
  LimitResult out;
  // speed: one scale factor for both joints (within the limits it is 1
  // exactly, max / |qd| >= 1: no division then)
  const bool over_speed =
      std::fabs(requested[0]) > limits.max_speed1_rad_s || std::fabs(requested[1]) > limits.max_speed2_rad_s;
  const double speed_scale =
      over_speed ? std::min({1.0, limits.max_speed1_rad_s / std::max(std::fabs(requested[0]), 1e-300),
                             limits.max_speed2_rad_s / std::max(std::fabs(requested[1]), 1e-300)})
                 : 1.0;
  Eigen::Vector2d qd = requested * speed_scale;
  out.speed_limited = speed_scale < 1.0;
  // acceleration: one scale factor on the change
  const Eigen::Vector2d delta = qd - previous;
  const double max_delta1 = limits.max_accel1_rad_s2 * period_s, max_delta2 = limits.max_accel2_rad_s2 * period_s;
  const bool over_accel = std::fabs(delta[0]) > max_delta1 || std::fabs(delta[1]) > max_delta2;
  const double accel_scale =
      over_accel ? std::min({1.0, max_delta1 / std::max(std::fabs(delta[0]), 1e-300),
                             max_delta2 / std::max(std::fabs(delta[1]), 1e-300)})
                 : 1.0;
  out.accel_limited = accel_scale < 1.0;
  out.qd_rad_s = previous + delta * accel_scale;
  return out;
}

}  // namespace beamguide::control
