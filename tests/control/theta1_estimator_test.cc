#include "beamguide/control/theta1_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "beamguide/control/encoder.h"

namespace beamguide::control {
namespace {

// The anchoring as it was before the closed form: the rotation of the offset
// into W needs theta12, found by fixed-point passes of the IK from the
// previous theta1 and the measured theta2.
bool AnchorByFourPasses(const TwoLinkGeometry& g, const Eigen::Vector2d& p_beam_W, const Eigen::Vector2d& offset_T,
                        double theta1_guess, double theta2_meas, Eigen::Vector2d* q) {
  const ElbowBranch branch = theta2_meas >= 0.0 ? ElbowBranch::kPositive : ElbowBranch::kNegative;
  double theta12 = theta1_guess + theta2_meas;
  for (int pass = 0; pass < 4; ++pass) {
    if (!InverseKinematics(g, p_beam_W - ToolToWorld(theta12, offset_T), branch, q)) return false;
    theta12 = (*q)[0] + (*q)[1];
  }
  return true;
}

// Over poses on both elbow branches and offsets across a camera's field of
// view (12.8 mm), with theta2 measured a count off: the closed form is the
// fixed point the passes converge to, exact to round-off against the true
// joint angles. Four passes had not quite converged at the field's corners:
// within 7e-9 rad of it over the envelope's theta2 (30-150 deg, 9 mm
// offsets; 7 nm at the tip), 4e-8 rad at 17 deg.
TEST(Theta1Estimator, ClosedFormIsTheFixedPointOfThePasses) {
  const TwoLinkGeometry g;
  const Encoder encoder(Encoder::Params{});
  double worst_vs_truth = 0.0, worst_vs_passes = 0.0;
  int cases = 0;
  for (double theta1 = -3.0; theta1 <= 3.0; theta1 += 0.37) {
    for (double theta2_abs = 0.3; theta2_abs <= 2.85; theta2_abs += 0.07) {
      for (const double sign : {1.0, -1.0}) {
        for (double ex = -6.4e-3; ex <= 6.5e-3; ex += 3.2e-3) {
          for (double ey = -6.4e-3; ey <= 6.5e-3; ey += 3.2e-3) {
            const Eigen::Vector2d q(theta1, sign * theta2_abs);
            const Eigen::Vector2d e(ex, ey);
            const Eigen::Vector2d p_beam = ForwardKinematics(g, q) + ToolToWorld(q.sum(), e);
            const double theta2_meas = q[1] + encoder.rad_per_count();  // a count off
            Theta1Estimator est(g);
            est.Set(theta1 - 1e-3);  // the estimate as it was before the sighting
            ASSERT_TRUE(est.Anchor(p_beam, e, theta2_meas));
            const double d1 = std::fabs(std::remainder(est.theta1_rad() - q[0], 2 * M_PI));
            worst_vs_truth = std::fmax(worst_vs_truth, std::fmax(d1, std::fabs(est.theta2_ik_rad() - q[1])));
            if (theta2_abs >= 30.0 * M_PI / 180.0 && theta2_abs <= 150.0 * M_PI / 180.0) {
              Eigen::Vector2d q4;
              ASSERT_TRUE(AnchorByFourPasses(g, p_beam, e, theta1 - 1e-3, theta2_meas, &q4));
              const double d4 = std::fabs(std::remainder(est.theta1_rad() - q4[0], 2 * M_PI));
              worst_vs_passes = std::fmax(worst_vs_passes, std::fmax(d4, std::fabs(est.theta2_ik_rad() - q4[1])));
            }
            ++cases;
          }
        }
      }
    }
  }
  std::printf("closed form against the truth %.2g rad, against four passes %.2g rad (%d poses)\n", worst_vs_truth,
              worst_vs_passes, cases);
  EXPECT_GT(cases, 20000);
  EXPECT_LE(worst_vs_truth, 1e-13);
  EXPECT_LE(worst_vs_passes, 1e-8);
}

// One estimator anchored tick after tick as the arm moves (the small-angle
// step from the last base direction, taken again after 0.01 rad): exact to
// round-off against the truth all the way, also across theta1 = +-pi, after a
// jump and when the arm turns back.
TEST(Theta1Estimator, AnchoringTickAfterTickStaysExact) {
  const TwoLinkGeometry g;
  Theta1Estimator est(g);
  double worst = 0.0;
  int ticks = 0;
  auto anchor = [&](const Eigen::Vector2d& q, const Eigen::Vector2d& e) {
    const Eigen::Vector2d p_beam = ForwardKinematics(g, q) + ToolToWorld(q.sum(), e);
    ASSERT_TRUE(est.Anchor(p_beam, e, q[1]));
    worst = std::fmax(worst, std::fabs(std::remainder(est.theta1_rad() - q[0], 2 * M_PI)));
    ++ticks;
  };
  for (int k = 0; k <= 20000; ++k) {  // theta1 from 2.6 to 3.6 rad and back: through pi twice
    const double s = 1e-4 * k;
    const double theta1 = 2.6 + (s <= 1.0 ? s : 2.0 - s);
    anchor({theta1, 1.2 + 0.3 * std::sin(3.0 * s)}, {4e-3 * std::sin(7.0 * s), -3e-3 * std::cos(5.0 * s)});
  }
  anchor({-1.0, 0.8}, {1e-3, 2e-3});  // a jump
  anchor({-1.0 + 1e-6, 0.8}, {1e-3, 2e-3});
  std::printf("theta1 over %d sightings: worst %.2g rad from the truth\n", ticks, worst);
  EXPECT_LE(worst, 1e-13);
}

TEST(Theta1Estimator, OutOfReachLeavesTheEstimateUnchanged) {
  Theta1Estimator est{TwoLinkGeometry{}};
  est.Set(0.4);
  EXPECT_FALSE(est.Anchor({2.0, 0.0}, {0.0, 0.0}, 1.0));
  EXPECT_FALSE(est.Anchor({std::nan(""), 0.0}, {0.0, 0.0}, 1.0));
  EXPECT_DOUBLE_EQ(est.theta1_rad(), 0.4);
}

}  // namespace
}  // namespace beamguide::control
