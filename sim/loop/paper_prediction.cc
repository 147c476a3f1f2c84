#include "beamguide/sim/loop/paper_prediction.h"

#include <Eigen/Core>

#include <cmath>

#include "beamguide/control/kinematics.h"

namespace beamguide::sim {

double PredictedToleranceMiss(const Scenario& s) {
  // the joint controller servoes the nominal inverse kinematics of the
  // target; the true arm puts the tip at FK_true of those joint readings
  const YAML::Node segments = s.program["segments"];
  Eigen::Vector2d target(0, 0);
  for (const auto& seg : segments) {
    if (seg["to_m"]) target = {seg["to_m"][0].as<double>(), seg["to_m"][1].as<double>()};
  }
  const control::TwoLinkGeometry nominal{s.arm.geometry.link1_length_m, s.arm.geometry.link2_length_m};
  const control::TwoLinkGeometry truth{s.arm.geometry.true_link1_m(), s.arm.geometry.true_link2_m()};
  Eigen::Vector2d q;
  if (!control::InverseKinematics(nominal, target, control::ElbowBranch::kPositive, &q)) return NAN;
  q[0] += s.arm.geometry.joint1_zero_offset_rad;
  q[1] += s.arm.geometry.joint2_zero_offset_rad + s.arm.geometry.link_angle_error_rad;
  return (control::ForwardKinematics(truth, q) - target).norm();
}

}  // namespace beamguide::sim
