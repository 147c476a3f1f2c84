// Test double: an ideal kinematic two-link arm whose joints follow the speed
// reference through a first-order velocity loop (no Bullet, no flexibility).
#pragma once

#include <Eigen/Core>

#include "beamguide/control/kinematics.h"

namespace beamguide::control::testing {

struct IdealArm {
  TwoLinkGeometry geometry;
  Eigen::Vector2d q{0.3, M_PI / 2};
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();
  double velocity_tau_s = 0.0;  // 0: joints follow the reference exactly

  void Step(const Eigen::Vector2d& qd_ref, double dt) {
    if (velocity_tau_s > 0.0) {
      qd += (qd_ref - qd) * (1.0 - std::exp(-dt / velocity_tau_s));
    } else {
      qd = qd_ref;
    }
    q += qd * dt;
  }
  Eigen::Vector2d tip_W() const { return ForwardKinematics(geometry, q); }
  // The end-effector sensor: beam spot relative to the tool point, in T.
  Eigen::Vector2d OffsetT(const Eigen::Vector2d& p_beam_W) const {
    return WorldToTool(q[0] + q[1], p_beam_W - tip_W());
  }
};

}  // namespace beamguide::control::testing
