#include "beamguide/control/theta1_estimator.h"

#include <cmath>

namespace beamguide::control {

bool Theta1Estimator::Anchor(const Eigen::Vector2d& p_beam_W, const Eigen::Vector2d& offset_T_m,
                             double theta2_meas_rad) {
  const ElbowBranch branch = theta2_meas_rad >= 0.0 ? ElbowBranch::kPositive : ElbowBranch::kNegative;
  // the offset's rotation into W needs theta12: fixed-point passes, each one
  // shrinking the error by about |e_T| / reach (~0.003), reach 1e-11 rad in four
  double theta12 = (anchored_ ? theta1_rad_ : 0.0) + theta2_meas_rad;
  Eigen::Vector2d q;
  for (int pass = 0; pass < 4; ++pass) {
    const Eigen::Vector2d p_tool_W = p_beam_W - ToolToWorld(theta12, offset_T_m);
    if (!InverseKinematics(geometry_, p_tool_W, branch, &q)) return false;
    theta12 = q[0] + q[1];
  }
  theta1_rad_ = q[0];
  theta2_ik_rad_ = q[1];
  anchored_ = true;
  return true;
}

}  // namespace beamguide::control
