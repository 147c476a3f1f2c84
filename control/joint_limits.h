// Joint speed and acceleration limits applied to a joint speed reference.
//
// Both limits scale by one factor: the speed limit the whole requested vector
// (a speed-limited command still moves the tool in the direction the law asked
// for), the acceleration limit the whole change from the previous output (the
// command turns toward the request along a straight line in joint space).
#pragma once

#include <Eigen/Core>

#include "beamguide/common/errors.h"

namespace beamguide::control {

struct JointLimits {
  double max_speed1_rad_s = 2.0;
  double max_speed2_rad_s = 3.0;
  double max_accel1_rad_s2 = 40.0;
  double max_accel2_rad_s2 = 60.0;

  template <class V>
  void VisitFields(V& v) {
    v("max_speed1_rad_s", max_speed1_rad_s);
    v("max_speed2_rad_s", max_speed2_rad_s);
    v("max_accel1_rad_s2", max_accel1_rad_s2);
    v("max_accel2_rad_s2", max_accel2_rad_s2);
  }
  void Validate() const {
    RequirePositive(max_speed1_rad_s, "limits.max_speed1_rad_s");
    RequirePositive(max_speed2_rad_s, "limits.max_speed2_rad_s");
    RequirePositive(max_accel1_rad_s2, "limits.max_accel1_rad_s2");
    RequirePositive(max_accel2_rad_s2, "limits.max_accel2_rad_s2");
  }
};

struct LimitResult {
  Eigen::Vector2d qd_rad_s;
  bool speed_limited = false;
  bool accel_limited = false;
};

// Limits `requested` given the previous output `previous` and the period.
LimitResult ApplyJointLimits(const JointLimits& limits, const Eigen::Vector2d& requested,
                             const Eigen::Vector2d& previous, double period_s);

}  // namespace beamguide::control
