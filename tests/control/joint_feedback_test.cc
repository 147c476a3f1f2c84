#include "beamguide/control/joint_feedback.h"

#include <gtest/gtest.h>

#include <cmath>

#include "beamguide/control/encoder.h"
#include "beamguide/control/theta1_estimator.h"
#include "ideal_arm.h"

namespace beamguide::control {
namespace {

using testing::IdealArm;
constexpr double kDt = 0.0008;

TEST(JointFeedback, MovesToAWorldTargetThroughEq2) {
  JointFeedbackController ctl(JointFeedbackController::Params{}, NominalModel{});
  IdealArm arm;
  const Eigen::Vector2d target = arm.tip_W() + Eigen::Vector2d(-0.12, 0.09);  // 150 mm away
  double peak_speed = 0.0;
  Eigen::Vector2d prev = arm.tip_W();
  for (int k = 0; k < 5000; ++k) {
    const auto out = ctl.MoveTo(target, arm.q);  // exact joint feedback
    arm.Step(out.qd_ref_rad_s, kDt);
    peak_speed = std::fmax(peak_speed, (arm.tip_W() - prev).norm() / kDt);
    prev = arm.tip_W();
  }
  EXPECT_LT((arm.tip_W() - target).norm(), 1e-6);
  EXPECT_LE(peak_speed, ctl.params().max_tool_speed_m_s * 1.001);
  EXPECT_GT(peak_speed, ctl.params().max_tool_speed_m_s * 0.95);  // it cruised
}

// With only the coarse encoder on joint 2 (512 counts) joint feedback can
// only be as good as the count: the tool misses by up to L2 * pi / 512 = 4.6 mm.
TEST(JointFeedback, CoarseEncoderMissesByWhatTheQuantisationPredicts) {
  JointFeedbackController ctl(JointFeedbackController::Params{}, NominalModel{});
  const Encoder encoder(Encoder::Params{});
  IdealArm arm;
  const Eigen::Vector2d target = arm.tip_W() + Eigen::Vector2d(0.05, 0.05);
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector2d q_meas(arm.q[0], encoder.Angle(encoder.Count(arm.q[1])));
    arm.Step(ctl.MoveTo(target, q_meas).qd_ref_rad_s, kDt);
  }
  const double miss = (arm.tip_W() - target).norm();
  EXPECT_LE(miss, arm.geometry.link2_length_m * encoder.rad_per_count() / 2 + 1e-6);
}

TEST(JointFeedback, HoldServoesTheJointsToTheirReference) {
  JointFeedbackController ctl(JointFeedbackController::Params{}, NominalModel{});
  IdealArm arm;
  const Eigen::Vector2d q_ref = arm.q + Eigen::Vector2d(0.01, -0.02);
  for (int k = 0; k < 2000; ++k) arm.Step(ctl.Hold(q_ref, arm.q).qd_ref_rad_s, kDt);
  EXPECT_LT((arm.q - q_ref).norm(), 1e-9);
}

TEST(Theta1Estimator, AnchorsFromTheBeamAndTheCoarseTheta2) {
  IdealArm arm;
  const Encoder encoder(Encoder::Params{});
  Theta1Estimator est(arm.geometry);
  const Eigen::Vector2d offset_T(0.002, -0.001);  // the beam is 2.2 mm from the tool point
  const Eigen::Vector2d p_beam = arm.tip_W() + ToolToWorld(arm.q[0] + arm.q[1], offset_T);
  ASSERT_TRUE(est.Anchor(p_beam, offset_T, encoder.Angle(encoder.Count(arm.q[1]))));
  EXPECT_NEAR(est.theta1_rad(), arm.q[0], 1e-9);  // exact: the IK uses the sensed position
  EXPECT_NEAR(est.theta2_ik_rad(), arm.q[1], 1e-9);
}

// Propagating with the speed reference while the velocity loop lags by tau
// drifts by tau * (the last speed) when the joint stops: bounded, not growing.
TEST(Theta1Estimator, DriftWhileIntegratingTheReferenceIsTheVelocityLag) {
  IdealArm arm;
  arm.velocity_tau_s = 0.01;
  Theta1Estimator est(arm.geometry);
  est.Set(arm.q[0]);
  const double speed = 0.3;
  for (int k = 0; k < 1000; ++k) {  // 0.8 s at 0.3 rad/s, then stop
    const double ref = k < 500 ? speed : 0.0;
    est.Propagate(ref, kDt);
    arm.Step({ref, 0.0}, kDt);
  }
  const double drift = est.theta1_rad() - arm.q[0];
  EXPECT_NEAR(drift, 0.0, 1e-4);  // the lag is made up once the joint stops
  // a 1% scale error on the tachometer instead: drift = 1% of the angle moved
  Theta1Estimator scaled(arm.geometry);
  scaled.Set(0.0);
  for (int k = 0; k < 500; ++k) scaled.Propagate(1.01 * speed, kDt);
  EXPECT_NEAR(scaled.theta1_rad() - speed * 0.4, 0.01 * speed * 0.4, 1e-9);
}

}  // namespace
}  // namespace beamguide::control
