// The damped least-squares inverse: the exact inverse outside the threshold,
// bounded joint rates inside it (|qd| <= |v| / (2 lambda), lambda at most
// lambda_max at theta2 = 0, pi), and one property test over hand-picked edge
// cases of theta2 (0, pi, either side of the threshold, tiny and huge s2).
#include "beamguide/control/damped_inverse.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <vector>

#include "beamguide/control/kinematics.h"

namespace beamguide::control {
namespace {

const TwoLinkGeometry kGeometry{};  // 0.30 m and 0.75 m, the koren1987 arm
const SingularityParams kSingularity{};  // |s2| < 0.05, lambda_max 0.01 m

TEST(DampingSquared, ZeroOutsideTheThresholdLambdaMaxSquaredAtTheSingularity) {
  const SingularityParams& p = kSingularity;
  const double lmax2 = p.lambda_max_m * p.lambda_max_m;
  EXPECT_EQ(DampingSquared(p, 0.0), lmax2);
  EXPECT_EQ(DampingSquared(p, -0.0), lmax2);
  EXPECT_EQ(DampingSquared(p, p.s2_threshold), 0.0);
  EXPECT_EQ(DampingSquared(p, -p.s2_threshold), 0.0);
  EXPECT_EQ(DampingSquared(p, 0.5), 0.0);
  EXPECT_EQ(DampingSquared(p, 1.0), 0.0);
  // (1 - r^2) lambda_max^2 inside, even in s2
  EXPECT_DOUBLE_EQ(DampingSquared(p, 0.5 * p.s2_threshold), 0.75 * lmax2);
  EXPECT_DOUBLE_EQ(DampingSquared(p, -0.5 * p.s2_threshold), 0.75 * lmax2);
  // continuous at the threshold, and never more than lambda_max^2
  EXPECT_LT(DampingSquared(p, p.s2_threshold * (1 - 1e-9)), 3e-9 * lmax2);
  for (double s2 = -1.0; s2 <= 1.0; s2 += 1e-3) {
    EXPECT_GE(DampingSquared(p, s2), 0.0);
    EXPECT_LE(DampingSquared(p, s2), lmax2);
  }
}

// Far from the singularity (lambda = 0) the damped law is the exact inverse:
// Eq. (1) in T and J^-1.
TEST(DampedLeastSquares, ExactInverseWithoutDamping) {
  const Eigen::Vector2d vs[] = {{0.1, 0.0}, {0.0, 0.1}, {-0.03, 0.07}};
  for (double theta2 : {0.3, 1.0, M_PI / 2, 2.5, -1.2, -2.9}) {
    const double s2 = std::sin(theta2), c2 = std::cos(theta2);
    ASSERT_EQ(DampingSquared(kSingularity, s2), 0.0);
    const Eigen::Matrix2d j = JacobianTool(kGeometry, s2, c2);
    for (const auto& v : vs) {
      const Eigen::Vector2d qd = DampedLeastSquares(j, 0.0, v);
      const Eigen::Vector2d exact = j.inverse() * v;
      EXPECT_LT((qd - exact).norm(), 1e-12 * exact.norm()) << theta2;
      EXPECT_LT((qd - Eq1ToolRateToJointRate(kGeometry, s2, c2, v)).norm(), 1e-12 * exact.norm()) << theta2;
      EXPECT_LT((j * qd - v).norm(), 1e-12 * v.norm()) << theta2;
    }
  }
}

// Stretched arm (theta2 = 0): J_T = [[0, 0], [L1 + L2, L2]]. A velocity along
// link 2 (x_T) is out of reach and gets no joint rate at all; one across it
// gets J^T e_y / ((L1 + L2)^2 + L2^2 + lambda^2).
TEST(DampedLeastSquares, StretchedArmInClosedForm) {
  const double l1 = kGeometry.link1_length_m, l2 = kGeometry.link2_length_m;
  const Eigen::Matrix2d j = JacobianTool(kGeometry, 0.0, 1.0);
  const double lambda2 = DampingSquared(kSingularity, 0.0);
  const Eigen::Vector2d along = DampedLeastSquares(j, lambda2, Eigen::Vector2d(0.1, 0.0));
  EXPECT_EQ(along.norm(), 0.0);
  const Eigen::Vector2d across = DampedLeastSquares(j, lambda2, Eigen::Vector2d(0.0, 0.1));
  const double den = (l1 + l2) * (l1 + l2) + l2 * l2 + lambda2;
  EXPECT_NEAR(across[0], 0.1 * (l1 + l2) / den, 1e-15);
  EXPECT_NEAR(across[1], 0.1 * l2 / den, 1e-15);
  // folded arm (theta2 = pi): J_T = [[0, 0], [L2 - L1, L2]]
  const Eigen::Matrix2d jf = JacobianTool(kGeometry, 0.0, -1.0);
  const Eigen::Vector2d folded = DampedLeastSquares(jf, lambda2, Eigen::Vector2d(0.0, 0.1));
  const double den_f = (l2 - l1) * (l2 - l1) + l2 * l2 + lambda2;
  EXPECT_NEAR(folded[0], 0.1 * (l2 - l1) / den_f, 1e-15);
  EXPECT_NEAR(folded[1], 0.1 * l2 / den_f, 1e-15);
}

double SmallestSingularValue(const Eigen::Matrix2d& j) {
  return Eigen::JacobiSVD<Eigen::Matrix2d>(j).singularValues()[1];
}

// One property test over the edge cases: for each theta2 and velocity, with
// lambda^2 = DampingSquared(sin theta2),
//  - qd minimises |J qd - v|^2 + lambda^2 |qd|^2 (normal equations hold);
//  - |qd| <= |v| / (2 lambda) when damped, and never more than the exact
//    inverse's |v| / sigma_min;
//  - the tool-rate error |J qd - v| never exceeds |v| (damping never makes the
//    tool go the wrong way faster than standing still), and is 0 undamped.
TEST(DampedLeastSquares, PropertiesOverEdgeCasesOfTheta2) {
  const double th = std::asin(kSingularity.s2_threshold);
  const std::vector<double> theta2s = {0.0,         1e-12,       -1e-12,          1e-9,        1e-6,
                                       1e-3,        -1e-3,       0.01,            th * 0.999,  th,
                                       th * 1.001,  0.3,         M_PI / 2,        M_PI - th,   M_PI - 1e-3,
                                       M_PI - 1e-6, M_PI - 1e-12, M_PI,           -M_PI + 1e-6, -(M_PI - th * 0.5),
                                       2 * M_PI - 1e-9};
  const Eigen::Vector2d vs[] = {{0.1, 0.0}, {0.0, 0.1}, {-0.03, 0.07}, {1.0, -1.0}, {1e-6, 0.0}};
  const double lmax = kSingularity.lambda_max_m;
  for (double theta2 : theta2s) {
    const double s2 = std::sin(theta2), c2 = std::cos(theta2);
    const double lambda2 = DampingSquared(kSingularity, s2);
    EXPECT_LE(lambda2, lmax * lmax);
    const Eigen::Matrix2d j = JacobianTool(kGeometry, s2, c2);
    const double sigma_min = SmallestSingularValue(j);
    for (const auto& v : vs) {
      const Eigen::Vector2d qd = DampedLeastSquares(j, lambda2, v);
      ASSERT_TRUE(qd.allFinite()) << theta2;
      const double scale = v.norm() * (1.0 + j.norm() * qd.norm() / v.norm());
      // normal equations of the damped problem
      EXPECT_LT((j.transpose() * (j * qd - v) + lambda2 * qd).norm(), 1e-12 * j.norm() * scale) << theta2;
      if (lambda2 > 0.0) {
        EXPECT_LE(qd.norm(), v.norm() / (2.0 * std::sqrt(lambda2)) * (1 + 1e-12)) << theta2;
      } else {
        EXPECT_LT((j * qd - v).norm(), 1e-9 * v.norm()) << theta2;
      }
      if (sigma_min > 0.0) {
        EXPECT_LE(qd.norm(), v.norm() / sigma_min * (1 + 1e-9)) << theta2;
      }
      EXPECT_LE((j * qd - v).norm(), v.norm() * (1 + 1e-12)) << theta2;
    }
  }
  // at the singularity itself the bound is the documented |v| / (2 lambda_max):
  // 5 rad/s for 0.1 m/s, where the exact inverse is unbounded
  const Eigen::Matrix2d j0 = JacobianTool(kGeometry, std::sin(1e-12), std::cos(1e-12));
  const Eigen::Vector2d qd0 = DampedLeastSquares(j0, DampingSquared(kSingularity, std::sin(1e-12)),
                                                 Eigen::Vector2d(0.1, 0.0));
  EXPECT_LE(qd0.norm(), 0.1 / (2 * lmax));
}

// The damping fades out over the threshold: the rates just inside and just
// outside it agree (no jump when the arm crosses |s2| = s2_threshold).
TEST(DampedLeastSquares, ContinuousAcrossTheThreshold) {
  const double s_in = kSingularity.s2_threshold * (1 - 1e-9), s_out = kSingularity.s2_threshold * (1 + 1e-9);
  for (const Eigen::Vector2d& v : {Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.0, 0.1)}) {
    const Eigen::Vector2d a = DampedLeastSquares(JacobianTool(kGeometry, s_in, std::sqrt(1 - s_in * s_in)),
                                                 DampingSquared(kSingularity, s_in), v);
    const Eigen::Vector2d b = DampedLeastSquares(JacobianTool(kGeometry, s_out, std::sqrt(1 - s_out * s_out)),
                                                 DampingSquared(kSingularity, s_out), v);
    EXPECT_LT((a - b).norm(), 1e-6 * b.norm());
  }
}

}  // namespace
}  // namespace beamguide::control
