// Physics tests of the Bullet arm plant. Every number asserted here
// is measured from a simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "beamguide/common/config_reader.h"
#include "beamguide/control/kinematics.h"
#include "beamguide/sim/arm/arm_inspect.h"
#include "beamguide/sim/arm/arm_plant.h"

namespace beamguide::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kControlPeriod = 0.0008;

using Params = ArmPlant::Params;

Params Koren() { return Params::Preset("koren1987"); }

// Joint control as the paper's original controller: an outer position loop on
// the motor-side angle (what the encoder sees) feeding the speed loops.
void HoldJoints(ArmPlant& plant, const Eigen::Vector2d& target_motor_rad, double duration_s, double gain_per_s = 30.0) {
  const int periods = static_cast<int>(std::lround(duration_s / kControlPeriod));
  for (int i = 0; i < periods; ++i) {
    const ArmState s = plant.State();
    const Eigen::Vector2d ref = gain_per_s * (target_motor_rad - s.motor_angle_rad);
    plant.SetJointSpeedReference(ref[0], ref[1]);
    plant.Advance(kControlPeriod);
  }
}

TEST(ArmPlant, FirstModeOfBothPresetsWithin2Percent) {
  const ModeMeasurement flex = MeasureMode(Koren(), 0, 3.0);
  const ModeMeasurement rigid = MeasureMode(Params::Preset("koren1987-rigid"), 0, 1.0);
  std::printf("first mode: koren1987 %.4f Hz, koren1987-rigid %.4f Hz\n", flex.frequency_hz, rigid.frequency_hz);
  EXPECT_NEAR(flex.frequency_hz, 6.0, 0.02 * 6.0);
  EXPECT_NEAR(rigid.frequency_hz, 20.0, 0.02 * 20.0);
  EXPECT_GT(flex.zero_crossings, 20);
}

// A payload taken up mid-run: the Bullet links' inertias, the modes and the
// modal damping change at once. Measured on the locked arm from the zero
// crossings of the first modal coordinate before and after 4.56 kg is added
// at the tip: 6 Hz, then the 4.5 Hz of an arm built with that tip.
TEST(ArmPlant, PayloadTakenUpMidRunLowersTheFirstModeToTheHeavierArms) {
  Params p = Koren();
  p.joint1.locked = p.joint2.locked = true;
  const double extra_kg = ArmPlant::Analyse([&] {
                            Params q = p;
                            q.link2.first_mode_hz = 4.5;
                            return q;
                          }()).tip_mass_kg -
                          ArmPlant::Analyse(p).tip_mass_kg;
  ArmPlant plant(p);
  auto frequency_over = [&](double duration_s) {
    plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 0.01), ForceFrame::kTool);
    const auto steps = static_cast<int>(std::lround(duration_s / plant.step_s()));
    std::vector<double> crossings;
    double prev = plant.ModalCoordinates()[0];
    for (int i = 0; i < steps; ++i) {
      plant.Step();
      const double eta = plant.ModalCoordinates()[0];
      if ((prev < 0.0 && eta >= 0.0) || (prev > 0.0 && eta <= 0.0)) crossings.push_back(plant.State().time_s);
      prev = eta;
    }
    // skip the first crossings (the impulse's transient), then whole half periods
    const std::size_t first = 2, last = crossings.size() - 1;
    return 1.0 / (2.0 * (crossings[last] - crossings[first]) / static_cast<double>(last - first));
  };
  const double before_hz = frequency_over(2.0);
  plant.AddTipMass(extra_kg);
  const double after_hz = frequency_over(2.0);
  std::printf("[ measured ] first mode %.3f Hz, after %.3f kg at the tip %.3f Hz\n", before_hz, extra_kg, after_hz);
  EXPECT_NEAR(before_hz, 6.0, 0.12);
  EXPECT_NEAR(after_hz, 4.5, 0.09);
  EXPECT_NEAR(plant.derived().locked_modes_hz[0], 4.5, 1e-6);
  EXPECT_NEAR(plant.derived().tip_mass_kg, ArmPlant::Analyse(p).tip_mass_kg + extra_kg, 1e-9);
  // a tip cannot lose more than it has
  EXPECT_THROW(plant.AddTipMass(-100.0), ConfigError);
}

TEST(ArmPlant, SecondModeMatchesTheLinearModel) {
  const Params p = Koren();
  const double design = ArmPlant::Analyse(p).locked_modes_hz.at(1);
  const ModeMeasurement m2 = MeasureMode(p, 1, 0.2);
  std::printf("second mode: measured %.3f Hz, design %.3f Hz\n", m2.frequency_hz, design);
  EXPECT_NEAR(m2.frequency_hz, design, 0.02 * design);
  EXPECT_GT(m2.frequency_hz, 5.0 * 6.0);  // well separated from the first mode
}

TEST(ArmPlant, StaticDeflectionUnder5NWithin2PercentOf06mm) {
  const double d = MeasureStaticDeflection(Koren(), 5.0);
  std::printf("5 N deflection: %.5f mm\n", d * 1e3);
  EXPECT_NEAR(d, 0.6e-3, 0.02 * 0.6e-3);
  // the rigid arm is (20/6)^2 stiffer
  const double dr = MeasureStaticDeflection(Params::Preset("koren1987-rigid"), 5.0);
  EXPECT_NEAR(dr, 0.6e-3 * 0.09, 0.02 * 0.6e-3 * 0.09);
}

TEST(ArmPlant, MeasuredDampingRatioWithin10PercentOfConfigured) {
  for (double zeta : {0.02, 0.04, 0.1}) {
    Params p = Koren();
    p.link2.damping_ratio = zeta;
    const ModeMeasurement m = MeasureMode(p, 0, 3.0);
    std::printf("damping: configured %.3f measured %.4f\n", zeta, m.damping_ratio);
    EXPECT_NEAR(m.damping_ratio, zeta, 0.1 * zeta);
  }
}

// Mean of the total energy over a window: the semi-implicit Euler energy
// oscillates within a step-size band; drift is the change of its mean.
double WindowMeanEnergy(ArmPlant& plant, double window_s, double* max_dev, double ref) {
  const auto steps = static_cast<int>(std::lround(window_s / plant.step_s()));
  double sum = 0.0;
  for (int i = 0; i < steps; ++i) {
    plant.Step();
    const double e = plant.ComputeEnergy().total_j;
    sum += e;
    if (ref > 0.0) *max_dev = std::max(*max_dev, std::fabs(e - ref) / ref);
  }
  return sum / steps;
}

double EnergyDrift(const Params& p, double* max_dev) {
  ArmPlant plant(p);
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 0.2), ForceFrame::kTool);
  plant.Step();
  *max_dev = 0.0;
  const double e0 = WindowMeanEnergy(plant, 1.0, max_dev, 0.0);
  for (int k = 0; k < 18; ++k) WindowMeanEnergy(plant, 1.0, max_dev, e0);
  const double e1 = WindowMeanEnergy(plant, 1.0, max_dev, e0);
  return (e1 - e0) / e0;
}

TEST(ArmPlant, EnergyDriftBelow1PercentOver20sWithoutDamping) {
  Params p = Koren();
  p.link2.damping_ratio = 0.0;
  p.link2.higher_modes_damping_ratio = 0.0;
  // joints locked: the flexible link alone
  Params locked = p;
  locked.joint1.locked = locked.joint2.locked = true;
  double dev = 0.0;
  const double drift_locked = EnergyDrift(locked, &dev);
  std::printf("energy drift, joints locked: %.3e (max excursion from the mean %.3e)\n", drift_locked, dev);
  EXPECT_LT(std::fabs(drift_locked), 0.01);
  EXPECT_LT(dev, 0.02);
  // joints free, every dissipation off (speed loops, friction, gear damping):
  // the gear springs and the motor sides conserve energy too. (Backlash
  // impacts through an undamped penalty contact gain energy at this step; with
  // the configured contact damping they dissipate, see the next test.)
  for (ArmPlant::JointParams* j : {&p.joint1, &p.joint2}) {
    j->velocity_gain_n_m_s_per_rad = 0.0;
    j->velocity_integral_gain_n_m_per_rad = 0.0;
    j->motor_friction_n_m = 0.0;
    j->link_friction_n_m = 0.0;
    j->gear_damping_ratio = 0.0;
    j->backlash_rad = 0.0;
  }
  const double drift_free = EnergyDrift(p, &dev);
  std::printf("energy drift, joints and motors free: %.3e (max excursion %.3e)\n", drift_free, dev);
  EXPECT_LT(std::fabs(drift_free), 0.01);
}

TEST(ArmPlant, BacklashImpactsDissipateWithTheConfiguredContactDamping) {
  Params p = Koren();
  p.link2.damping_ratio = 0.0;
  p.link2.higher_modes_damping_ratio = 0.0;
  for (ArmPlant::JointParams* j : {&p.joint1, &p.joint2}) {
    j->velocity_gain_n_m_s_per_rad = 0.0;
    j->velocity_integral_gain_n_m_per_rad = 0.0;
    j->motor_friction_n_m = 0.0;
    j->link_friction_n_m = 0.0;
  }
  double dev = 0.0;
  const double drift = EnergyDrift(p, &dev);
  std::printf("energy change with backlash impacts (contact damping %.2f): %.3e\n", p.joint2.gear_damping_ratio, drift);
  EXPECT_LT(drift, 0.0);
}

TEST(ArmPlant, VelocityReferenceIsFollowed) {
  ArmPlant plant(Koren());
  const Eigen::Vector2d ref(0.2, -0.3);  // rad/s
  plant.SetJointSpeedReference(ref[0], ref[1]);
  plant.Advance(0.5);
  // bounds: after 0.5 s the motor speeds are within 2% of the reference at every
  // step (the link's vibration reaches them through the gear), and the
  // link-side mean speed over the next 0.5 s within 1%
  const ArmState s0 = plant.State();
  double worst = 0.0;
  for (int i = 0; i < 2500; ++i) {
    plant.Step();
    const ArmState s = plant.State();
    worst = std::max(worst, (s.motor_speed_rad_s - ref).cwiseAbs().cwiseQuotient(ref.cwiseAbs()).maxCoeff());
  }
  const ArmState s1 = plant.State();
  const Eigen::Vector2d mean_link = (s1.q_rad - s0.q_rad) / (s1.time_s - s0.time_s);
  std::printf("speed loop: worst motor speed error %.3e relative; link mean speed %.5f %.5f\n", worst, mean_link[0],
              mean_link[1]);
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(mean_link[0], ref[0], 0.01 * std::fabs(ref[0]));
  EXPECT_NEAR(mean_link[1], ref[1], 0.01 * std::fabs(ref[1]));
}

TEST(ArmPlant, TorqueLimitHolds) {
  const Params p = Koren();
  ArmPlant plant(p);
  plant.SetJointSpeedReference(-50.0, 50.0);  // far beyond what the motors can reach in 0.2 s
  double max1 = 0.0, max2 = 0.0;
  for (int i = 0; i < 1000; ++i) {
    plant.Step();
    const ArmState s = plant.State();
    max1 = std::max(max1, std::fabs(s.motor_torque_n_m[0]));
    max2 = std::max(max2, std::fabs(s.motor_torque_n_m[1]));
  }
  EXPECT_LE(max1, p.joint1.torque_limit_n_m);
  EXPECT_LE(max2, p.joint2.torque_limit_n_m);
  EXPECT_EQ(max1, p.joint1.torque_limit_n_m);  // saturated
  EXPECT_EQ(max2, p.joint2.torque_limit_n_m);
}

TEST(ArmPlant, BacklashProducesItsDeadBand) {
  Params p = Koren();
  p.joint1.locked = true;
  p.initial_q2_rad = 1.5;  // mid-count of the encoder (pi/2 sits on a count edge)
  ArmPlant plant(p);
  const Eigen::Vector2d hold = plant.State().motor_angle_rad;
  const double l2 = p.geometry.true_link2_m();
  const double force = 2.0;  // N: 1.5 N m at the joint, above the 0.5 N m link friction
  auto twist = [&](double f) {
    plant.SetTipForce(Eigen::Vector2d(0.0, f), ForceFrame::kTool);
    HoldJoints(plant, hold, 5.0);  // the 0.02-damped link rings ~1.3 s per e-fold
    const ArmState s = plant.State();
    return std::make_pair(s.q_rad[1] - (s.motor_angle_rad[1] + p.geometry.joint2_zero_offset_rad), s.encoder2_counts);
  };
  const auto [plus, counts_plus] = twist(force);
  const auto [minus, counts_minus] = twist(-force);
  const double gear = 2.0 * force * l2 / p.joint2.gear_stiffness_n_m_per_rad;
  std::printf("backlash: link-minus-motor %.4e / %.4e rad, span %.4e rad (dead band %.4e + gear %.2e)\n", plus, minus,
              plus - minus, p.joint2.backlash_rad, gear);
  EXPECT_NEAR(plus - minus, p.joint2.backlash_rad + gear, 0.03 * p.joint2.backlash_rad);
  // one side: half the dead band plus the gear's own compliance under the load
  EXPECT_NEAR(plus, 0.5 * (p.joint2.backlash_rad + gear), 0.05 * p.joint2.backlash_rad);
  // the motor-side encoder never sees it
  EXPECT_EQ(counts_plus, counts_minus);
  // without backlash only the gear compliance remains
  Params nb = p;
  nb.joint2.backlash_rad = 0.0;
  ArmPlant stiff(nb);
  stiff.SetTipForce(Eigen::Vector2d(0.0, force), ForceFrame::kTool);
  HoldJoints(stiff, hold, 5.0);
  const ArmState s = stiff.State();
  EXPECT_NEAR(s.q_rad[1] - s.motor_angle_rad[1], 0.5 * gear, 0.1 * gear);
}

TEST(ArmPlant, BacklashLeavesASteadyStateErrorAfterAnImpulseUnderJointControl) {
  // the paper's Fig. 4: joint servo holding, the link settles somewhere in the
  // dead band, and the encoder (motor side) cannot tell
  const Params p = Koren();
  const double bound = 0.5 * p.joint2.backlash_rad * p.geometry.true_link2_m() + 0.02e-3;
  double largest = 0.0;
  for (double impulse : {0.05, 0.1, 0.15, 0.2}) {
    ArmPlant plant(p);
    const ArmState s0 = plant.State();
    const Eigen::Vector2d y_T = s0.X_WT.linear().block<2, 1>(0, 1);
    plant.ApplyTipImpulse(Eigen::Vector2d(0.0, impulse), ForceFrame::kTool);
    HoldJoints(plant, s0.motor_angle_rad, 4.0);
    const ArmState s = plant.State();
    const double along = (s.X_WT.translation() - s0.X_WT.translation()).head<2>().dot(y_T);
    std::printf("impulse %.2f N s under joint control: steady tip error %+.4f mm, motor error %.1e rad\n", impulse,
                along * 1e3, (s.motor_angle_rad - s0.motor_angle_rad).norm());
    EXPECT_LT(std::fabs(along), bound);
    EXPECT_LT((s.motor_angle_rad - s0.motor_angle_rad).norm(), 1e-5);  // motor stiction: 7 um at the tip
    largest = std::max(largest, std::fabs(along));
    // still there a second later: a steady state
    HoldJoints(plant, s0.motor_angle_rad, 1.0);
    const double later = (plant.State().X_WT.translation() - s0.X_WT.translation()).head<2>().dot(y_T);
    EXPECT_NEAR(later, along, 0.005e-3);
  }
  // visibly off centre: at least half of the half dead band at the tip
  // (0.039 mm for the paper arm's 0.006 deg; this test prints each steady error)
  EXPECT_GT(largest, 0.25 * p.joint2.backlash_rad * p.geometry.true_link2_m());
}

TEST(ArmPlant, TipForceInToolOrWorldFrameAndAsATimeFunction) {
  Params p = Koren();
  p.joint1.locked = p.joint2.locked = true;
  p.link2.damping_ratio = 0.7;
  auto settled = [&](auto setup) {
    ArmPlant plant(p);
    setup(plant);
    plant.Advance(1.5);
    return plant.State().tip_deflection_m;
  };
  const double tool_y = settled([](ArmPlant& a) { a.SetTipForce(Eigen::Vector2d(0.0, 5.0), ForceFrame::kTool); });
  const double tool_x = settled([](ArmPlant& a) { a.SetTipForce(Eigen::Vector2d(5.0, 0.0), ForceFrame::kTool); });
  // at q = (0, 90 deg) the tool y axis is world -x
  const double world = settled([](ArmPlant& a) { a.SetTipForce(Eigen::Vector2d(-5.0, 0.0), ForceFrame::kWorld); });
  const double fn = settled([](ArmPlant& a) {
    a.SetTipForceFunction([](double t) { return Eigen::Vector2d(0.0, t < 0.2 ? 0.0 : 5.0); }, ForceFrame::kTool);
  });
  EXPECT_NEAR(tool_y, 0.6e-3, 0.012e-3);
  EXPECT_NEAR(std::fabs(tool_x), 0.0, 1e-6);  // along the link: no bending
  EXPECT_NEAR(world, tool_y, 1e-8);
  EXPECT_NEAR(fn, tool_y, 0.005e-3);
  // an impulse J along y starts the tip at J / m_eff: the tip moves the right way
  ArmPlant plant(p);
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 0.05), ForceFrame::kTool);
  plant.Advance(0.01);
  EXPECT_GT(plant.State().tip_deflection_m, 0.0);
}

TEST(ArmPlant, ConstantLoadUnderJointControlAddsBacklashAndGearToTheLinkDeflection) {
  // the paper's Fig. 7 set-up: joint servo holding, 5 N along the flexible axis
  const Params p = Koren();
  ArmPlant plant(p);
  const ArmState s0 = plant.State();
  const Eigen::Vector2d y_T = s0.X_WT.linear().block<2, 1>(0, 1);
  plant.SetTipForce(Eigen::Vector2d(0.0, 5.0), ForceFrame::kTool);
  HoldJoints(plant, s0.motor_angle_rad, 8.0);  // the 0.02-damped link rings ~1.3 s per e-fold
  const ArmState s = plant.State();
  const double dev = (s.X_WT.translation() - s0.X_WT.translation()).head<2>().dot(y_T);
  const double l2 = p.geometry.true_link2_m();
  const double expect = 0.6e-3 + 0.5 * p.joint2.backlash_rad * l2 + 5.0 * l2 * l2 / p.joint2.gear_stiffness_n_m_per_rad;
  std::printf("5 N under joint control: tip deviation %.4f mm (link %.4f mm; link + half backlash + gear %.4f mm)\n",
              dev * 1e3, s.tip_deflection_m * 1e3, expect * 1e3);
  EXPECT_NEAR(s.tip_deflection_m, 0.6e-3, 0.012e-3);
  EXPECT_NEAR(dev, expect, 0.03e-3);
}

TEST(ArmPlant, TheLargestAcceptedStepStaysBounded) {
  // the linear stability analysis is what the constructor trusts: at its limit
  // (10% below the computed instability) a hard-hit, servo-held arm stays bounded
  Params p = Koren();
  const ArmPlant::Derived d = ArmPlant::Analyse(p);
  std::printf("step limit %.4e s, stiffest mode %.1f Hz\n", d.step_limit_s, d.stiffest_mode_hz);
  EXPECT_GT(d.step_limit_s, p.step_s);  // the default is accepted
  p.step_s = d.step_limit_s;
  ArmPlant plant(p);
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 1.0), ForceFrame::kTool);
  plant.Step();
  const double e0 = plant.ComputeEnergy().total_j;
  double e_max = 0.0;
  for (int i = 0; i < 10000; ++i) {
    plant.SetJointSpeedReference(0.0, 0.0);
    plant.Step();
    e_max = std::max(e_max, plant.ComputeEnergy().total_j);
  }
  EXPECT_TRUE(std::isfinite(e_max));
  EXPECT_LT(e_max, 1.5 * e0);
  EXPECT_LT(plant.ComputeEnergy().total_j, e0);
  // and just past it the constructor refuses
  p.step_s = d.step_limit_s * 1.01;
  EXPECT_THROW(ArmPlant refused(p), ConfigError);
}

TEST(ArmPlant, SameInputsGiveTheSameTrajectoryBitForBit) {
  auto run = [](std::vector<double>* out) {
    ArmPlant plant(Koren());
    plant.SetTipForceFunction([](double t) { return Eigen::Vector2d(0.3 * std::sin(7.0 * t), 1.0); }, ForceFrame::kTool);
    plant.ApplyTipImpulse(Eigen::Vector2d(0.05, 0.2), ForceFrame::kWorld);
    for (int i = 0; i < 2500; ++i) {
      plant.SetJointSpeedReference(0.1 * std::sin(0.01 * i), -0.2);
      plant.Advance(kControlPeriod);
      const ArmState s = plant.State();
      for (double v : {s.q_rad[0], s.q_rad[1], s.qd_rad_s[0], s.qd_rad_s[1], s.motor_angle_rad[0],
                       s.motor_angle_rad[1], s.X_WT.translation().x(), s.X_WT.translation().y(), s.tip_deflection_m,
                       s.motor_torque_n_m[0], s.motor_torque_n_m[1], static_cast<double>(s.encoder2_counts)}) {
        out->push_back(v);
      }
    }
  };
  std::vector<double> a, b;
  run(&a);
  run(&b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
}

TEST(ArmPlant, BulletTipAgreesWithTheChainKinematics) {
  Params p = Koren();
  p.geometry.link_angle_error_rad = 0.5 * kPi / 180.0;
  p.geometry.link2_length_error_m = 0.004;
  ArmPlant plant(p);
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 2.0), ForceFrame::kTool);
  plant.SetJointSpeedReference(0.3, -0.5);
  for (int i = 0; i < 10; ++i) {
    plant.Advance(0.05);
    const ArmState s = plant.State();
    EXPECT_NEAR((plant.TipPositionFromBullet() - s.X_WT.translation().head<2>()).norm(), 0.0, 1e-12);
    EXPECT_TRUE(plant.TipPose().matrix() == s.X_WT.matrix());  // the loop's shortcut: the same bits
  }
  EXPECT_GT(std::fabs(plant.State().tip_deflection_m), 1e-5);  // really bending
}

TEST(ArmPlant, TipPoseFollowsTheTrueGeometry) {
  Params p = Koren();
  p.initial_q1_rad = 0.3;
  p.initial_q2_rad = 1.2;
  p.geometry.link1_length_error_m = 0.002;
  p.geometry.link2_length_error_m = -0.003;
  p.geometry.link_angle_error_rad = 0.2 * kPi / 180.0;
  p.geometry.joint2_zero_offset_rad = 0.4 * kPi / 180.0;
  p.geometry.tip_height_m = 0.1;
  ArmPlant plant(p);
  const ArmState s = plant.State();
  const double a12 = p.initial_q1_rad + p.initial_q2_rad + p.geometry.link_angle_error_rad;
  const Eigen::Vector2d expect(0.302 * std::cos(0.3) + 0.747 * std::cos(a12), 0.302 * std::sin(0.3) + 0.747 * std::sin(a12));
  EXPECT_NEAR((s.X_WT.translation().head<2>() - expect).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.X_WT.translation().z(), 0.1);
  // x of T along link 2, y the flexible axis, z up
  EXPECT_NEAR(s.X_WT.linear()(0, 0), std::cos(a12), 1e-12);
  EXPECT_NEAR(s.X_WT.linear()(1, 0), std::sin(a12), 1e-12);
  EXPECT_NEAR(s.X_WT.linear()(2, 2), 1.0, 1e-12);
  // the motor side (and the encoder) read the true angle minus the zero offset
  EXPECT_NEAR(s.motor_angle_rad[1], p.initial_q2_rad - p.geometry.joint2_zero_offset_rad, 1e-15);
  // the nominal model the controller uses misses the tip by millimetres
  const control::TwoLinkGeometry nominal;
  const Eigen::Vector2d p_nom = control::ForwardKinematics(nominal, s.motor_angle_rad);
  EXPECT_GT((p_nom - s.X_WT.translation().head<2>()).norm(), 1e-3);
}

TEST(ArmPlant, EncoderCountsTheMotorSide) {
  Params p = Koren();
  ArmPlant plant(p);
  plant.SetJointSpeedReference(0.0, 1.0);
  plant.Advance(0.3);
  const ArmState s = plant.State();
  EXPECT_EQ(s.encoder2_counts, static_cast<std::int64_t>(std::floor(s.motor_angle_rad[1] / (2.0 * kPi / 512.0))));
  EXPECT_FALSE(s.encoder1_enabled);
  EXPECT_EQ(s.encoder1_counts, 0);
}

TEST(ArmPlant, AdvanceTakesWholeSteps) {
  ArmPlant plant(Koren());
  plant.Advance(0.0008);
  EXPECT_EQ(plant.steps(), 4);
  EXPECT_DOUBLE_EQ(plant.State().time_s, 0.0008);
  EXPECT_THROW(plant.Advance(0.0003), ConfigError);
}

template <class F>
std::string ConfigMessage(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

TEST(ArmPlant, BadParametersFailNamingTheParameter) {
  EXPECT_NE(ConfigMessage([] {
              Params p = Koren();
              p.link2.tip_stiffness_n_per_mm = -8.0;
              ArmPlant plant(p);
            }).find("link2.tip_stiffness_n_per_mm"),
            std::string::npos);
  EXPECT_NE(ConfigMessage([] {
              Params p = Koren();
              p.joint2.gear_stiffness_n_m_per_rad = -1.0;
              p.Validate();
            }).find("joint2.gear_stiffness_n_m_per_rad"),
            std::string::npos);
  const std::string unstable = ConfigMessage([] {
    Params p = Koren();
    p.step_s = 0.001;
    ArmPlant plant(p);
  });
  std::printf("unstable step: %s\n", unstable.c_str());
  EXPECT_NE(unstable.find("step_s"), std::string::npos);
  EXPECT_NE(unstable.find("unstable"), std::string::npos);
  // more segments need a smaller step
  EXPECT_NE(ConfigMessage([] {
              Params p = Koren();
              p.link2.segments = 12;
              p.Validate();
            }).find("step_s"),
            std::string::npos);
  EXPECT_NE(ConfigMessage([] { Params::Preset("puma560"); }).find("preset"), std::string::npos);
  EXPECT_NE(ConfigMessage([] {
              Params p = Koren();
              p.link2.first_mode_hz = 500.0;  // more than the bare link can do
              p.Validate();
            }).find("link2.first_mode_hz"),
            std::string::npos);
  // an unknown key in a file or --set
  EXPECT_NE(ConfigMessage([] {
              Params p = Koren();
              YAML::Node n(YAML::NodeType::Map);
              ApplyOverride(n, "joint2.backlash_arcmin=3");
              LoadParams(n, "arm", p);
            }).find("backlash_arcmin"),
            std::string::npos);
}

TEST(ArmPlant, ParamsRoundTripThroughYaml) {
  Params p = Params::Preset("koren1987-rigid");
  p.joint2.backlash_rad = 0.07 * kPi / 180.0;
  const YAML::Node n = SaveParams(p);
  Params q = Koren();
  LoadParams(n, "arm", q);
  EXPECT_EQ(q.link2.segments, 2);
  EXPECT_NEAR(q.joint2.backlash_rad, p.joint2.backlash_rad, 1e-15);
  EXPECT_DOUBLE_EQ(q.link2.first_mode_hz, 20.0);
}

TEST(ArmInspectCli, BadSetKeyExitsWith2) {
  const std::string cli = BEAMGUIDE_CLI;
  if (std::FILE* f = std::fopen(cli.c_str(), "r")) {
    std::fclose(f);
  } else {
    GTEST_SKIP() << "beamguide not built";
  }
  const int rc = std::system((cli + " arm inspect --set link2.bogus_key=1 > /dev/null 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const int rc2 = std::system((cli + " arm inspect --preset nope > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc2), 2);
}

}  // namespace
}  // namespace beamguide::sim
