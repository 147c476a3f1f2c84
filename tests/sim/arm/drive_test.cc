// Physics of one joint drive (motor, speed loop, gear with backlash, friction)
// without Bullet: the link side is either held at given angles and speeds or
// a rigid inertia integrated here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/sim/arm/drive.h"

namespace beamguide::sim {
namespace {

constexpr double kH = 0.0002;

// A drive with no speed loop, no friction and no contact damping: only the gear spring acts.
Drive::Params SpringOnly(double backlash_rad, double zero_offset_rad) {
  Drive::Params p;
  p.step_s = kH;
  p.velocity_gain_n_m_s_per_rad = 0.0;
  p.velocity_integral_gain_n_m_per_rad = 0.0;
  p.gear_damping_n_m_s_per_rad = 0.0;
  p.motor_friction_n_m = 0.0;
  p.link_friction_n_m = 0.0;
  p.backlash_rad = backlash_rad;
  p.zero_offset_rad = zero_offset_rad;
  return p;
}

// Gear torque on the link at link angle x, the motor centred on 0 and at rest.
double GearTorqueAt(const Drive::Params& p, double x) {
  Drive d(p, 0.0);
  return d.Step({0.0, x, 0.0}).gear_torque_n_m;
}

TEST(Drive, BacklashDeadBandIsTheFullBacklashCentredOnTheMotor) {
  const double b = 0.01, k = 1.0e5;
  const Drive::Params p = SpringOnly(b, 0.3);  // the zero offset must not shift the band
  // scan the link angle: the contact-free interval is the dead band
  double first_free = 0.0, last_free = 0.0;
  bool seen = false;
  const double dx = 1e-6;
  for (int i = -10000; i <= 10000; ++i) {
    const double x = i * dx;
    if (GearTorqueAt(p, x) == 0.0) {
      if (!seen) first_free = x;
      seen = true;
      last_free = x;
    }
  }
  ASSERT_TRUE(seen);
  EXPECT_NEAR(last_free - first_free, b, 2.0 * dx);
  EXPECT_NEAR(0.5 * (first_free + last_free), 0.0, dx);
  // outside it a spring of the gear stiffness on the twist beyond the band, pushing the link back
  for (double x : {0.006, 0.02, -0.006, -0.02}) {
    const double beyond = x > 0.0 ? x - 0.5 * b : x + 0.5 * b;
    EXPECT_NEAR(GearTorqueAt(p, x), -k * beyond, 1e-9 * k * b) << "x = " << x;
  }
}

TEST(Drive, ContactDampingNeverMakesTheGearPull) {
  Drive::Params p = SpringOnly(0.01, 0.0);
  p.gear_damping_n_m_s_per_rad = 100.0;
  Drive d(p, 0.0);
  // the link 1e-4 rad into contact beyond the band (the spring pushes it back
  // with -10 N m) but leaving it fast (damping alone would give +100 N m): the
  // contact releases instead of pulling
  EXPECT_EQ(d.Step({0.0, 0.0051, -1.0}).gear_torque_n_m, 0.0);
  // entering it slowly: spring and damping both push back
  Drive d2(p, 0.0);
  EXPECT_NEAR(d2.Step({0.0, 0.0051, 0.05}).gear_torque_n_m, -1.0e5 * 1e-4 - 100.0 * 0.05, 1e-9);
}

// Speed loop P only (Kp = 10 N m s/rad), motor Coulomb friction 2 N m, no contact (wide backlash).
Drive::Params FrictionProbe() {
  Drive::Params p = SpringOnly(0.1, 0.0);
  p.velocity_gain_n_m_s_per_rad = 10.0;
  p.motor_friction_n_m = 2.0;
  return p;
}

TEST(Drive, MotorStaysStuckBelowTheCoulombBreakawayTorque) {
  Drive d(FrictionProbe(), 0.0);
  const double angle0 = d.state().motor_angle_rad;
  for (int i = 0; i < 5000; ++i) {
    const Drive::Output out = d.Step({0.19, 0.0, 0.0});  // 1.9 N m command against 2 N m friction
    ASSERT_DOUBLE_EQ(out.motor_torque_n_m, 1.9);
    ASSERT_EQ(d.state().motor_speed_rad_s, 0.0) << "step " << i;
  }
  EXPECT_EQ(d.state().motor_angle_rad, angle0);
}

TEST(Drive, MotorBreaksAwayAboveCoulombAndSettlesAtTheFrictionSpeedError) {
  const Drive::Params p = FrictionProbe();
  Drive d(p, 0.0);
  d.Step({0.21, 0.0, 0.0});  // 2.1 N m against 2 N m: 0.1 N m accelerates the rotor
  EXPECT_NEAR(d.state().motor_speed_rad_s, kH * 0.1 / p.motor_inertia_kg_m2, 1e-15);
  for (int i = 0; i < 2500; ++i) d.Step({0.21, 0.0, 0.0});
  // P loop against Coulomb friction: Kp (w_ref - w) = f_m, so w = 0.21 - 2 / 10
  EXPECT_NEAR(d.state().motor_speed_rad_s, 0.01, 1e-9);
  // reference to zero: the rotor stops and then sticks exactly (no chatter about zero)
  for (int i = 0; i < 500; ++i) d.Step({0.0, 0.0, 0.0});
  const double stopped_at = d.state().motor_angle_rad;
  for (int i = 0; i < 1000; ++i) {
    d.Step({0.0, 0.0, 0.0});
    ASSERT_EQ(d.state().motor_speed_rad_s, 0.0);
  }
  EXPECT_EQ(d.state().motor_angle_rad, stopped_at);
}

TEST(Drive, LinkFrictionIsCoulombAboveTheSmoothingSpeedAndViscousBelow) {
  Drive::Params p = SpringOnly(0.1, 0.0);
  p.link_friction_n_m = 0.5;
  p.link_friction_smoothing_rad_s = 0.05;
  auto link_torque = [&](double qd) { return Drive(p, 0.0).Step({0.0, 0.0, qd}).link_torque_n_m; };
  EXPECT_DOUBLE_EQ(link_torque(0.15), -0.5);
  EXPECT_DOUBLE_EQ(link_torque(-3.0), 0.5);
  EXPECT_DOUBLE_EQ(link_torque(0.025), -0.25);
  EXPECT_EQ(link_torque(0.0), 0.0);
}

// The drive of joint 2 (the presets' values) moving a rigid link of inertia J_l,
// integrated here with the same semi-implicit Euler step as the plant.
struct DriveOnLink {
  Drive::Params p;
  double j_link = 0.5;
  double q = 0.0, qd = 0.0;
  Drive d;
  Drive::Output out;

  static Drive::Params Joint2() {
    Drive::Params p;
    p.step_s = kH;
    p.backlash_rad = 0.001;
    p.zero_offset_rad = 0.02;
    const double j_red = 0.08 * 0.5 / (0.08 + 0.5);
    p.gear_damping_n_m_s_per_rad = 2.0 * 0.2 * std::sqrt(p.gear_stiffness_n_m_per_rad * j_red);
    return p;
  }
  DriveOnLink() : p(Joint2()), d(p, 0.0) {}
  void Run(double w_ref, double duration_s) {
    for (int i = 0; i < static_cast<int>(std::lround(duration_s / kH)); ++i) {
      out = d.Step({w_ref, q, qd});
      qd += kH * out.link_torque_n_m / j_link;
      q += kH * qd;
    }
  }
};

TEST(Drive, SpeedLoopTracksWithoutSteadyErrorAndCarriesTheFrictionThroughTheGear) {
  DriveOnLink s;
  s.Run(1.0, 2.0);
  const Drive::Params& p = s.p;
  // PI: no steady speed error on either side of the gear
  EXPECT_NEAR(s.d.state().motor_speed_rad_s, 1.0, 1e-6);
  EXPECT_NEAR(s.qd, 1.0, 1e-6);
  // the motor torque balances both frictions (the link's is saturated at 1 rad/s) ...
  EXPECT_NEAR(s.out.motor_torque_n_m, p.motor_friction_n_m + p.link_friction_n_m, 1e-6);
  // ... which the integral alone supplies at zero error
  EXPECT_NEAR(p.velocity_integral_gain_n_m_per_rad * s.d.state().speed_error_integral_rad,
              p.motor_friction_n_m + p.link_friction_n_m, 1e-6);
  // the gear carries the link friction: the motor leads by half the backlash plus f_l / k
  EXPECT_NEAR(s.out.gear_torque_n_m, p.link_friction_n_m, 1e-6);
  const double lead = s.d.state().motor_angle_rad + p.zero_offset_rad - s.q;
  EXPECT_NEAR(lead, 0.5 * p.backlash_rad + p.link_friction_n_m / p.gear_stiffness_n_m_per_rad, 1e-10);
}

TEST(Drive, TorqueLimitHoldsWithoutIntegratorWindUp) {
  DriveOnLink s;
  const Drive::Params& p = s.p;
  for (int i = 0; i < 500; ++i) {  // 0.1 s of a 100 rad/s step: saturated throughout
    s.Run(100.0, kH);
    ASSERT_EQ(s.out.motor_torque_n_m, p.torque_limit_n_m);
    ASSERT_EQ(s.d.state().speed_error_integral_rad, 0.0);
  }
  // the limit torque less both frictions accelerates motor and link together
  const double accel = (p.torque_limit_n_m - p.motor_friction_n_m - p.link_friction_n_m) /
                       (p.motor_inertia_kg_m2 + s.j_link);
  EXPECT_NEAR(s.qd, accel * 0.1, 0.02 * accel * 0.1);
}

TEST(Drive, BadParametersFailNamingTheParameter) {
  Drive::Params p;
  p.motor_inertia_kg_m2 = 0.0;
  try {
    Drive d(p, 0.0);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("motor_inertia_kg_m2"), std::string::npos);
  }
}

}  // namespace
}  // namespace beamguide::sim
