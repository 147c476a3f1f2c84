#include "beamguide/control/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace beamguide::control {
namespace {

const TwoLinkGeometry kGeometry{};  // 0.30 m and 0.75 m, the koren1987 arm

// Central-difference Jacobian of the forward kinematics.
Eigen::Matrix2d NumericJacobian(const Eigen::Vector2d& q) {
  constexpr double h = 1e-6;
  Eigen::Matrix2d j;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();
    dq[k] = h;
    j.col(k) = (ForwardKinematics(kGeometry, q + dq) - ForwardKinematics(kGeometry, q - dq)) / (2 * h);
  }
  return j;
}

// Configurations over the workspace, including theta2 within 1e-3 rad of 0 and pi.
std::vector<Eigen::Vector2d> Grid() {
  std::vector<Eigen::Vector2d> qs;
  const double theta2s[] = {1e-3, 0.01, 0.3, 1.0, M_PI / 2, 2.0, 3.0, M_PI - 0.01, M_PI - 1e-3,
                            -1e-3, -0.5, -M_PI / 2, -(M_PI - 1e-3)};
  for (double t1 = -M_PI; t1 < M_PI; t1 += 0.7) {
    for (double t2 : theta2s) qs.emplace_back(t1, t2);
  }
  return qs;
}

TEST(Kinematics, WorldJacobianMatchesFiniteDifferences) {
  for (const auto& q : Grid()) {
    EXPECT_LT((JacobianWorld(kGeometry, q) - NumericJacobian(q)).norm(), 1e-8) << q.transpose();
  }
}

TEST(Kinematics, ToolJacobianIsWorldJacobianRotatedIntoT) {
  for (const auto& q : Grid()) {
    const Eigen::Matrix2d j_w = NumericJacobian(q);
    Eigen::Matrix2d j_t;
    for (int k = 0; k < 2; ++k) j_t.col(k) = WorldToTool(q[0] + q[1], j_w.col(k));
    EXPECT_LT((JacobianTool(kGeometry, q[1]) - j_t).norm(), 1e-8) << q.transpose();
  }
}

// Eq. (1) and Eq. (2) are the inverses of the finite-difference Jacobians,
// down to theta2 = 1e-3 rad where the inverse is ~3000 times larger.
TEST(Kinematics, Eq1AndEq2InvertTheFiniteDifferenceJacobian) {
  const Eigen::Vector2d velocities[] = {{0.1, 0.0}, {0.0, 0.1}, {-0.03, 0.07}};
  for (const auto& q : Grid()) {
    const Eigen::Matrix2d j_w = NumericJacobian(q);
    for (const auto& v : velocities) {
      const Eigen::Vector2d qd_w = Eq2WorldRateToJointRate(kGeometry, q, v);
      EXPECT_LT((j_w * qd_w - v).norm(), 1e-6 * (1.0 + qd_w.norm())) << q.transpose();
      const Eigen::Vector2d v_t = WorldToTool(q[0] + q[1], v);
      const Eigen::Vector2d qd_t = Eq1ToolRateToJointRate(kGeometry, std::sin(q[1]), std::cos(q[1]), v_t);
      // tool and world laws agree once the velocity is rotated into T
      EXPECT_LT((qd_t - qd_w).norm(), 1e-9 * (1.0 + qd_w.norm())) << q.transpose();
    }
  }
}

TEST(Kinematics, BothInverseKinematicsBranchesReturnToThePoint) {
  for (const auto& q : Grid()) {
    const Eigen::Vector2d p = ForwardKinematics(kGeometry, q);
    for (ElbowBranch b : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
      Eigen::Vector2d q_ik;
      ASSERT_TRUE(InverseKinematics(kGeometry, p, b, &q_ik));
      EXPECT_LT((ForwardKinematics(kGeometry, q_ik) - p).norm(), 1e-9);
      EXPECT_EQ(q_ik[1] >= 0.0, b == ElbowBranch::kPositive);
    }
    Eigen::Vector2d q_same;
    InverseKinematics(kGeometry, p, q[1] >= 0 ? ElbowBranch::kPositive : ElbowBranch::kNegative, &q_same);
    EXPECT_NEAR(std::remainder(q_same[0] - q[0], 2 * M_PI), 0.0, 1e-5);
    EXPECT_NEAR(q_same[1], q[1], 1e-5);
  }
}

TEST(Kinematics, UnreachablePointIsRefused) {
  Eigen::Vector2d q(0.1, 0.2);
  EXPECT_FALSE(InverseKinematics(kGeometry, {1.2, 0.0}, ElbowBranch::kPositive, &q));
  EXPECT_FALSE(InverseKinematics(kGeometry, {0.1, 0.0}, ElbowBranch::kPositive, &q));  // inside L2 - L1
  EXPECT_EQ(q, Eigen::Vector2d(0.1, 0.2));
}

TEST(Kinematics, BadGeometryThrowsNamingTheField) {
  TwoLinkGeometry g;
  g.link1_length_m = -0.3;
  try {
    g.Validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("link1_length_m"), std::string::npos);
  }
  g = TwoLinkGeometry{};
  g.link2_length_m = std::nan("");
  EXPECT_THROW(g.Validate(), ConfigError);
}

}  // namespace
}  // namespace beamguide::control
