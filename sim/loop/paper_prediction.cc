#include "beamguide/sim/loop/paper_prediction.h"

#include <Eigen/Core>

#include <cmath>

#include "beamguide/control/kinematics.h"

namespace beamguide::sim {

double PredictedToleranceMiss(const Scenario& s) {
  // the joint controller servoes the nominal inverse kinematics of the
  // target; the true arm puts the tip at FK_true of those joint readings
  Eigen::Vector2d target(0, 0);  // where the last straight segment goes
  for (const auto& seg : s.guidance.program.segments) {
    if (seg.type == "move_to" || seg.type == "line") target = {seg.to_m[0], seg.to_m[1]};
  }
  const ArmPlant::GeometryParams& g = s.arm.plant.geometry;
  const control::TwoLinkGeometry nominal = s.NominalModel().geometry;
  const control::TwoLinkGeometry truth{g.true_link1_m(), g.true_link2_m()};
  Eigen::Vector2d q;
  if (!control::InverseKinematics(nominal, target, control::ElbowBranch::kPositive, &q)) return NAN;
  q[0] += g.joint1_zero_offset_rad;
  q[1] += g.joint2_zero_offset_rad + g.link_angle_error_rad;
  return (control::ForwardKinematics(truth, q) - target).norm();
}

}  // namespace beamguide::sim
