// Joint speed and acceleration limits: one factor scales the whole requested
// vector (speed) and one the whole change from the previous output
// (acceleration), so the speed limit keeps the requested direction and the
// acceleration limit the direction of the change.
#include "beamguide/control/joint_limits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace beamguide::control {
namespace {

const JointLimits kLimits{};  // 2 and 3 rad/s, 40 and 60 rad/s^2
constexpr double kPeriod = 0.8e-3;

TEST(ApplyJointLimits, WithinLimitsUnchanged) {
  const Eigen::Vector2d previous(1.0, -2.0), requested(1.01, -2.02);
  const LimitResult r = ApplyJointLimits(kLimits, requested, previous, kPeriod);
  EXPECT_EQ(r.qd_rad_s, requested);
  EXPECT_FALSE(r.speed_limited);
  EXPECT_FALSE(r.accel_limited);
  // exactly at the limits is within them
  const Eigen::Vector2d at(2.0, -3.0);
  const LimitResult e = ApplyJointLimits(kLimits, at, at, kPeriod);
  EXPECT_EQ(e.qd_rad_s, at);
  EXPECT_FALSE(e.speed_limited);
  // zero in, zero out (no 0/0)
  const LimitResult z = ApplyJointLimits(kLimits, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), kPeriod);
  EXPECT_EQ(z.qd_rad_s, Eigen::Vector2d::Zero());
  EXPECT_FALSE(z.speed_limited || z.accel_limited);
}

TEST(ApplyJointLimits, SpeedScalesTheWholeVectorByTheTightestJoint) {
  struct Case {
    Eigen::Vector2d requested, expect;
  };
  const Case cases[] = {
      {{4.0, 1.0}, {2.0, 0.5}},        // joint 1 at twice its limit: everything halved
      {{1.0, -6.0}, {0.5, -3.0}},      // joint 2
      {{4.0, 9.0}, {4.0 / 3.0, 3.0}},  // both over: the tighter factor (1/3) wins
      {{-10.0, 0.0}, {-2.0, 0.0}},
  };
  for (const auto& c : cases) {
    // previous = the expected output, so the acceleration limit stays out of it
    const LimitResult r = ApplyJointLimits(kLimits, c.requested, c.expect, kPeriod);
    EXPECT_TRUE(r.speed_limited) << c.requested.transpose();
    EXPECT_FALSE(r.accel_limited) << c.requested.transpose();
    EXPECT_NEAR((r.qd_rad_s - c.expect).norm(), 0.0, 1e-15) << c.requested.transpose();
    // same direction as requested
    EXPECT_NEAR(r.qd_rad_s[0] * c.requested[1] - r.qd_rad_s[1] * c.requested[0], 0.0, 1e-14);
  }
}

TEST(ApplyJointLimits, AccelerationScalesTheWholeChange) {
  // from rest, 1 rad/s asked of joint 1: 40 rad/s^2 x 0.8 ms = 0.032 rad/s allowed
  LimitResult r = ApplyJointLimits(kLimits, Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d::Zero(), kPeriod);
  EXPECT_TRUE(r.accel_limited);
  EXPECT_FALSE(r.speed_limited);
  EXPECT_NEAR(r.qd_rad_s[0], 0.032, 1e-15);
  EXPECT_EQ(r.qd_rad_s[1], 0.0);
  // a change of (0.1, 0.3) against (0.032, 0.048) allowed: factors 0.32 and
  // 0.16, the smaller scales both
  const Eigen::Vector2d previous(0.5, 0.5);
  r = ApplyJointLimits(kLimits, previous + Eigen::Vector2d(0.1, 0.3), previous, kPeriod);
  EXPECT_TRUE(r.accel_limited);
  EXPECT_NEAR((r.qd_rad_s - (previous + Eigen::Vector2d(0.016, 0.048))).norm(), 0.0, 1e-15);
  // speed first, then acceleration on what is left: 4 rad/s -> 2 rad/s -> 0.032 from rest
  r = ApplyJointLimits(kLimits, Eigen::Vector2d(4.0, 0.0), Eigen::Vector2d::Zero(), kPeriod);
  EXPECT_TRUE(r.speed_limited);
  EXPECT_TRUE(r.accel_limited);
  EXPECT_NEAR(r.qd_rad_s[0], 0.032, 1e-15);
  // braking is limited like speeding up
  r = ApplyJointLimits(kLimits, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 3.0), kPeriod);
  EXPECT_TRUE(r.accel_limited);
  EXPECT_NEAR(r.qd_rad_s[1], 3.0 - 0.048, 1e-15);
}

// Random requests from outputs within the limits: the output stays within
// the speed limits, changes by at most max_accel x period per joint, lies on
// the segment from the previous output to the speed-limited request, and
// reaches that request when it is near enough.
TEST(ApplyJointLimits, PropertiesOverRandomRequests) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> any(-10.0, 10.0), unit(-1.0, 1.0);
  const double max1 = kLimits.max_speed1_rad_s, max2 = kLimits.max_speed2_rad_s;
  const double step1 = kLimits.max_accel1_rad_s2 * kPeriod, step2 = kLimits.max_accel2_rad_s2 * kPeriod;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d previous(max1 * unit(gen), max2 * unit(gen));
    const Eigen::Vector2d requested = i % 2 ? Eigen::Vector2d(any(gen), any(gen))
                                            : previous + Eigen::Vector2d(0.1 * unit(gen), 0.1 * unit(gen));
    const LimitResult r = ApplyJointLimits(kLimits, requested, previous, kPeriod);
    const Eigen::Vector2d& qd = r.qd_rad_s;
    EXPECT_LE(std::fabs(qd[0]), max1 * (1 + 1e-12));
    EXPECT_LE(std::fabs(qd[1]), max2 * (1 + 1e-12));
    EXPECT_LE(std::fabs(qd[0] - previous[0]), step1 * (1 + 1e-9));
    EXPECT_LE(std::fabs(qd[1] - previous[1]), step2 * (1 + 1e-9));
    const double s = std::min({1.0, max1 / std::fabs(requested[0]), max2 / std::fabs(requested[1])});
    const Eigen::Vector2d target = requested * s;
    const Eigen::Vector2d want = target - previous, got = qd - previous;
    EXPECT_NEAR(want[0] * got[1] - want[1] * got[0], 0.0, 1e-12 * (1 + want.norm()));  // parallel
    EXPECT_GE(want.dot(got), -1e-15);                                                  // same way
    EXPECT_LE(got.norm(), want.norm() * (1 + 1e-12));                                  // not past it
    EXPECT_EQ(r.speed_limited, s < 1.0);
    if (std::fabs(want[0]) <= step1 && std::fabs(want[1]) <= step2) {
      EXPECT_FALSE(r.accel_limited);
      EXPECT_LT((qd - target).norm(), 1e-15 * (1 + target.norm()));
    } else {
      EXPECT_TRUE(r.accel_limited);
    }
  }
}

}  // namespace
}  // namespace beamguide::control
