#include "beamguide/control/endpoint_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "ideal_arm.h"

namespace beamguide::control {
namespace {

using testing::IdealArm;

constexpr double kDt = 0.0008;

// The paper's arm as the controller knows it, at the 0.8 ms cycle.
NominalModel Model() {
  NominalModel m;
  m.period_s = kDt;
  return m;
}

struct RunResult {
  Eigen::Vector2d final_offset_T;  // spot minus tool, in T, at the end
  Eigen::Vector2d final_beam_v_T;  // beam velocity in T at the end
  double max_speed1 = 0, max_speed2 = 0, max_accel1 = 0, max_accel2 = 0;
  bool any_near_singular = false;
};

// Drives the ideal arm after a beam that starts at the tip and moves at v_W.
RunResult Follow(EndpointFollower::Params params, const Eigen::Vector2d& v_W, double duration_s) {
  EndpointFollower follower(params, Model());
  IdealArm arm;
  const Encoder encoder(Model().encoder2);
  const Eigen::Vector2d start = arm.tip_W();
  RunResult r;
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  const int ticks = static_cast<int>(std::lround(duration_s / kDt));
  for (int k = 0; k < ticks; ++k) {
    const Eigen::Vector2d beam = start + v_W * (k * kDt);
    EndpointFollower::Input in;
    in.offset_T_m = arm.OffsetT(beam);
    in.encoder2_count = encoder.Count(arm.q[1]);
    in.beam_velocity_T_m_s = WorldToTool(arm.q[0] + arm.q[1], v_W);
    const auto out = follower.Step(in);
    r.max_speed1 = std::fmax(r.max_speed1, std::fabs(out.qd_motion_rad_s[0]));
    r.max_speed2 = std::fmax(r.max_speed2, std::fabs(out.qd_motion_rad_s[1]));
    r.max_accel1 = std::fmax(r.max_accel1, std::fabs(out.qd_motion_rad_s[0] - previous[0]) / kDt);
    r.max_accel2 = std::fmax(r.max_accel2, std::fabs(out.qd_motion_rad_s[1] - previous[1]) / kDt);
    r.any_near_singular |= out.near_singular;
    previous = out.qd_motion_rad_s;
    arm.Step(out.qd_motion_rad_s, kDt);
  }
  const Eigen::Vector2d beam_end = start + v_W * (ticks * kDt);
  r.final_offset_T = arm.OffsetT(beam_end);
  r.final_beam_v_T = WorldToTool(arm.q[0] + arm.q[1], v_W);
  return r;
}

// The 1987 law is a proportional follower: a beam moving at v leaves a
// steady lag of v / kp along each tool axis (here kp = 30 /s, v = 0.1 m/s:
// 3.3 mm). The coarse 512-count theta2 only rescales Eq. (1) slightly, which
// the loop absorbs: the lag matches v / kp within 2%.
TEST(EndpointFollower, ProportionalLawLagsByVelocityOverGain) {
  EndpointFollower::Params p;
  p.kp_x_per_s = 30.0;
  p.kp_y_per_s = 20.0;
  const Eigen::Vector2d v_W(0.06, -0.08);  // 0.1 m/s
  const RunResult r = Follow(p, v_W, 1.5);
  const Eigen::Vector2d expected(r.final_beam_v_T.x() / p.kp_x_per_s, r.final_beam_v_T.y() / p.kp_y_per_s);
  EXPECT_LT((r.final_offset_T - expected).norm(), 0.02 * expected.norm())
      << "offset " << r.final_offset_T.transpose() << " expected " << expected.transpose();
}

TEST(EndpointFollower, IntegralActionRemovesTheLag) {
  EndpointFollower::Params p;
  p.ki_x_per_s2 = 200.0;
  p.ki_y_per_s2 = 200.0;
  const RunResult r = Follow(p, {0.06, -0.08}, 3.0);
  // The lag of v / kp = 3.3 mm is gone. What remains (printed) is the type-2
  // loop's acceleration error: v_T turns with the arm (omega ~ 0.13 rad/s), so
  // a_T ~ omega v = 0.013 m/s^2 and e ~ a_T / ki = 0.065 mm.
  std::printf("integral action: final offset %.4f mm\n", r.final_offset_T.norm() * 1e3);
  EXPECT_LT(r.final_offset_T.norm(), 0.1e-3);
}

TEST(EndpointFollower, FeedForwardRemovesTheLag) {
  EndpointFollower::Params p;
  p.feedforward_gain = 1.0;
  const RunResult r = Follow(p, {0.06, -0.08}, 1.5);
  // left: Eq. (1) evaluated at the count centre instead of the true theta2
  EXPECT_LT(r.final_offset_T.norm(), 0.1e-3);
  p.use_lookup_table = false;  // same law through std::sin / std::cos
  const RunResult r2 = Follow(p, {0.06, -0.08}, 1.5);
  EXPECT_LT((r.final_offset_T - r2.final_offset_T).norm(), 1e-9);
}

TEST(EndpointFollower, ConvergesOntoAStillBeamAndRespectsItsLimits) {
  EndpointFollower::Params p;
  p.limits.max_speed1_rad_s = 0.5;
  p.limits.max_speed2_rad_s = 0.6;
  p.limits.max_accel1_rad_s2 = 5.0;
  p.limits.max_accel2_rad_s2 = 6.0;
  EndpointFollower follower(p, Model());
  IdealArm arm;
  const Encoder encoder(Model().encoder2);
  const Eigen::Vector2d beam = arm.tip_W() + Eigen::Vector2d(0.05, 0.04);  // 64 mm away
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  bool was_limited = false;
  for (int k = 0; k < 4000; ++k) {
    EndpointFollower::Input in;
    in.offset_T_m = arm.OffsetT(beam);
    in.encoder2_count = encoder.Count(arm.q[1]);
    const auto out = follower.Step(in);
    ASSERT_LE(std::fabs(out.qd_motion_rad_s[0]), 0.5 + 1e-12);
    ASSERT_LE(std::fabs(out.qd_motion_rad_s[1]), 0.6 + 1e-12);
    ASSERT_LE(std::fabs(out.qd_motion_rad_s[0] - previous[0]), 5.0 * kDt + 1e-12);
    ASSERT_LE(std::fabs(out.qd_motion_rad_s[1] - previous[1]), 6.0 * kDt + 1e-12);
    was_limited |= out.speed_limited || out.accel_limited;
    previous = out.qd_motion_rad_s;
    arm.Step(out.qd_motion_rad_s, kDt);
  }
  EXPECT_TRUE(was_limited);
  EXPECT_LT(arm.OffsetT(beam).norm(), 1e-6);
}

// At theta2 -> 0 Eq. (1) divides by ~0; the damped inverse keeps the joint
// speeds bounded by |v| / (2 lambda) and says so.
TEST(EndpointFollower, StaysBoundedAndReportsNearTheSingularity) {
  EndpointFollower::Params p;
  p.limits.max_speed1_rad_s = 1e3;
  p.limits.max_speed2_rad_s = 1e3;
  p.limits.max_accel1_rad_s2 = 1e9;
  p.limits.max_accel2_rad_s2 = 1e9;
  EndpointFollower follower(p, Model());
  for (std::int64_t count : {0, -1, 255, 256, 1}) {  // theta2 = +-0.35 deg and 180 +- 0.35 deg
    follower.Reset();
    EndpointFollower::Input in;
    in.offset_T_m = {0.003, 0.003};
    in.encoder2_count = count;
    const auto out = follower.Step(in);
    EXPECT_TRUE(out.near_singular) << count;
    const double bound = out.v_T_m_s.norm() / (2.0 * p.singularity.lambda_max_m);
    EXPECT_LE(out.qd_motion_rad_s.norm(), bound * 1.0001) << count;
  }
  follower.Reset();
  EndpointFollower::Input in;
  in.encoder2_count = 128;  // 90 deg: far from singular
  in.offset_T_m = {0.003, 0.0};
  EXPECT_FALSE(follower.Step(in).near_singular);
}

// Deflection feedback: at the mode frequency the band-pass estimate is -e,
// so the commanded tool velocity along the flexible axis is (kp - g) e: with
// g > kp the joint moves WITH the tip error. At low frequency it is kp e.
TEST(EndpointFollower, DeflectionFeedbackReversesTheLawAtTheModeOnly) {
  EndpointFollower::Params p;
  p.kp_y_per_s = 10.0;
  p.damping_gain_y_per_s = 30.0;
  p.limits.max_accel1_rad_s2 = p.limits.max_accel2_rad_s2 = 1e9;
  auto ratio_at = [&](double f_hz) {
    EndpointFollower follower(p, Model());
    const double w = 2 * M_PI * f_hz;
    double s = 0, ee = 0;
    const int n0 = static_cast<int>(20 / f_hz / kDt), n = static_cast<int>(10 / f_hz / kDt);
    for (int k = 0; k < n0 + n; ++k) {
      EndpointFollower::Input in;
      in.encoder2_count = 128;  // theta2 = 90 deg
      in.offset_T_m = {0.0, 1e-4 * std::sin(w * k * kDt)};
      const auto out = follower.Step(in);
      if (k >= n0) s += out.v_T_m_s.y() * in.offset_T_m.y(), ee += in.offset_T_m.y() * in.offset_T_m.y();
    }
    return s / ee;  // in-phase gain from e_y to v_y
  };
  EXPECT_NEAR(ratio_at(6.0), 10.0 - 30.0, 0.3);
  EXPECT_NEAR(ratio_at(0.1), 10.0, 0.3);
}

// FollowerFeedbackResponse (used to close the loop on a measured plant) is
// the response of the law Step() really runs: integral, band-pass and all.
TEST(EndpointFollower, FeedbackResponseIsTheStepLawsResponse) {
  EndpointFollower::Params p;
  p.kp_y_per_s = 15.0;
  p.ki_y_per_s2 = 40.0;
  p.damping_gain_y_per_s = 10.5;
  p.mode_hz = 3.125;
  p.bandpass_q = 0.5;
  p.max_integral_m_s = 1e9;
  p.limits.max_accel1_rad_s2 = p.limits.max_accel2_rad_s2 = 1e9;
  for (int ticks_per_period : {2000, 400, 100}) {  // 0.625, 3.125 (the centre), 12.5 Hz
    const double f_hz = 1.0 / (ticks_per_period * kDt);
    EndpointFollower follower(p, Model());
    const double w = 2 * M_PI * f_hz;
    const int n0 = 30 * ticks_per_period, n = 20 * ticks_per_period;  // whole periods
    std::complex<double> num = 0, den = 0;
    for (int k = 0; k < n0 + n; ++k) {
      EndpointFollower::Input in;
      in.encoder2_count = 128;
      // e = cos(wt): its integral sin(wt) / w has zero mean, so no drift
      in.offset_T_m = {0.0, 1e-4 * std::cos(w * k * kDt)};
      const auto out = follower.Step(in);
      if (k >= n0) {
        const std::complex<double> phasor = std::polar(1.0, -w * k * kDt);
        num += out.v_T_m_s.y() * phasor;
        den += in.offset_T_m.y() * phasor;
      }
    }
    const std::complex<double> measured = num / den;
    const std::complex<double> predicted = FollowerFeedbackResponse(p, kDt, 1, f_hz);
    EXPECT_LT(std::abs(measured - predicted), 0.01 * std::abs(predicted)) << f_hz << " Hz";
  }
  // at its centre the band-pass is real: the law's gain there is kp - g (the notch)
  p.ki_y_per_s2 = 0.0;
  EXPECT_NEAR(std::abs(FollowerFeedbackResponse(p, kDt, 1, 3.125)), 15.0 - 10.5, 1e-6);
  EXPECT_NEAR(std::abs(FollowerFeedbackResponse(p, kDt, 0, 3.125)), p.kp_x_per_s, 1e-9);  // x: no band-pass
}

// The schedule scales the flexible axis' feedback law in frequency:
// C'(f) = r C(f / r) (kp, g and the band-pass centre times r, ki times r^2),
// so a frequency-scaled plant sees the same loop. Checked on the digital law
// that Step() runs, where the control rate is far above the band (the
// bilinear transform is pre-warped at the centre, so away from it the digital
// law departs from the analogue one by (f T)^2).
TEST(EndpointFollower, ScheduleScalesTheFlexibleAxisLawInFrequency) {
  EndpointFollower::Params design;
  design.kp_y_per_s = 15.0;
  design.ki_y_per_s2 = 20.0;
  design.damping_gain_y_per_s = 10.5;
  design.mode_hz = 3.5;
  design.bandpass_q = 0.5;
  EndpointFollower::Params scheduled = design;
  scheduled.schedule_design_resonance_hz = 4.37;
  scheduled.schedule_resonance_hz = 2.72;
  const double r = 2.72 / 4.37;
  EXPECT_DOUBLE_EQ(scheduled.ScheduleRatio(), r);
  const EndpointFollower::Params applied = scheduled.Scheduled();
  EXPECT_DOUBLE_EQ(applied.kp_y_per_s, r * 15.0);
  EXPECT_DOUBLE_EQ(applied.ki_y_per_s2, r * r * 20.0);
  EXPECT_DOUBLE_EQ(applied.mode_hz, r * 3.5);
  EXPECT_DOUBLE_EQ(applied.kp_x_per_s, design.kp_x_per_s);  // the stiff axis is not scaled
  for (double f_hz : {0.3, 1.0, 2.18, 5.0, 12.0}) {
    const std::complex<double> c_scaled = FollowerFeedbackResponse(scheduled, kDt, 1, f_hz);
    const std::complex<double> c_design = r * FollowerFeedbackResponse(design, kDt, 1, f_hz / r);
    EXPECT_LT(std::abs(c_scaled - c_design), 0.005 * std::abs(c_design)) << f_hz << " Hz";
  }
  // the follower runs the scheduled law: at the scaled centre its gain is r (kp - g)
  EndpointFollower follower(scheduled, Model());
  EXPECT_DOUBLE_EQ(follower.applied().mode_hz, r * 3.5);
  EXPECT_DOUBLE_EQ(follower.params().mode_hz, 3.5);
  scheduled.ki_y_per_s2 = 0.0;
  EXPECT_NEAR(std::abs(FollowerFeedbackResponse(scheduled, kDt, 1, r * 3.5)), r * (15.0 - 10.5), 1e-6);
  // the two keys go together
  EndpointFollower::Params half = design;
  half.schedule_resonance_hz = 2.72;
  try {
    half.Validate();
    ADD_FAILURE() << "schedule_resonance_hz without schedule_design_resonance_hz accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("follower.schedule_design_resonance_hz"), std::string::npos) << e.what();
  }
}

// The stiction dither: a zero-mean sine of the set amplitude on the joint's
// speed reference, added after the acceleration limit, and nothing else moves.
TEST(EndpointFollower, DitherIsAZeroMeanSineAfterTheLimits) {
  EndpointFollower::Params p;
  p.dither2_rad_s = 0.04;
  p.dither_hz = 125.0;
  p.limits.max_accel2_rad_s2 = 1.0;  // the dither's 31 rad/s^2 would be clipped if it went through them
  EndpointFollower follower(p, Model());
  const int n = 10 * 10;  // ten periods of 10 ticks
  double sum = 0, peak = 0, peak1 = 0;
  for (int k = 0; k < n; ++k) {
    EndpointFollower::Input in;
    in.encoder2_count = 128;
    const auto out = follower.Step(in);  // beam on the tool point: no motion asked
    EXPECT_EQ(out.qd_motion_rad_s.norm(), 0.0);  // the dither is not part of the motion
    const Eigen::Vector2d drive = out.qd_motion_rad_s + out.dither_rad_s;
    sum += drive.y();
    peak = std::max(peak, std::abs(drive.y()));
    peak1 = std::max(peak1, std::abs(drive.x()));
  }
  EXPECT_NEAR(sum / n, 0.0, 1e-12);
  EXPECT_NEAR(peak, 0.04 * std::sin(2 * M_PI * 0.2), 1e-9);  // the ticks land at 0, 36, 72 ... deg
  EXPECT_EQ(peak1, 0.0);
}

// The flexible axis' model-inverse feed-forward: a constant announced speed
// passes unchanged, and at the model's resonance the gain is the inverse of
// the resonance's, 2 zeta, times the roll-off 1 / (1 + (f / f_r)^2).
TEST(EndpointFollower, FeedForwardInverseUndoesTheModelResonance) {
  EndpointFollower::Params p;
  p.feedforward_gain = 1.0;
  p.feedforward_inverse_mode_hz = 1.0 / (300 * kDt);  // 4.1667 Hz: 300 ticks a period
  p.feedforward_inverse_damping = 0.22;
  p.feedforward_inverse_rolloff_hz = 10.0;
  p.limits.max_accel1_rad_s2 = p.limits.max_accel2_rad_s2 = 1e9;
  p.limits.max_speed1_rad_s = p.limits.max_speed2_rad_s = 1e9;
  EndpointFollower constant(p, Model());
  EndpointFollower::Output out;
  for (int k = 0; k < 2000; ++k) {
    EndpointFollower::Input in;
    in.encoder2_count = 128;
    in.beam_velocity_T_m_s = {0.0, 0.1};
    out = constant.Step(in);
  }
  EXPECT_NEAR(out.v_T_m_s.y(), 0.1, 1e-9);
  EndpointFollower sine(p, Model());
  const double w = 2 * M_PI * p.feedforward_inverse_mode_hz;
  std::complex<double> num = 0, den = 0;
  for (int k = 0; k < 60 * 300; ++k) {
    EndpointFollower::Input in;
    in.encoder2_count = 128;
    in.beam_velocity_T_m_s = {0.0, 0.01 * std::cos(w * k * kDt)};
    out = sine.Step(in);
    if (k >= 30 * 300) {
      const std::complex<double> phasor = std::polar(1.0, -w * k * kDt);
      num += out.v_T_m_s.y() * phasor;
      den += in.beam_velocity_T_m_s.y() * phasor;
    }
  }
  const double ratio = p.feedforward_inverse_mode_hz / p.feedforward_inverse_rolloff_hz;
  EXPECT_NEAR(std::abs(num / den), 2 * 0.22 / (1 + ratio * ratio), 0.01);
}

// The model inverse placed at another resonance runs that design (the same
// commands as a follower built there, from rest), a rescheduled law leaves
// it there, and placed in flight it continues without a jump.
TEST(EndpointFollower, APlacedFeedForwardInverseIsTheOneBuiltThere) {
  EndpointFollower::Params p;
  p.feedforward_gain = 1.0;
  p.feedforward_inverse_mode_hz = 4.1;
  p.schedule_design_resonance_hz = 4.37;
  p.schedule_resonance_hz = 2.72;
  EndpointFollower placed(p, Model());
  placed.PlaceFeedforwardInverse(2.5);
  placed.Reschedule(2.0);
  EndpointFollower::Params there = p;
  there.feedforward_inverse_mode_hz = 2.5;
  there.schedule_resonance_hz = 2.0;
  EndpointFollower built(there, Model());
  EXPECT_DOUBLE_EQ(placed.applied().feedforward_inverse_mode_hz, 2.5);
  for (int k = 0; k < 400; ++k) {
    EndpointFollower::Input in;
    in.encoder2_count = 128;
    in.beam_velocity_T_m_s = {0.0, k < 200 ? 0.0 : 0.02 * std::sin(0.05 * k)};
    ASSERT_EQ(placed.Step(in).v_T_m_s, built.Step(in).v_T_m_s) << "tick " << k;
  }
  EXPECT_THROW(placed.PlaceFeedforwardInverse(0.0), ConfigError);
  // placed in flight, the beam at a constant 0.1 m/s: the command does not
  // jump, whether the model was on (moved) or off (switched on)
  EndpointFollower::Params off = p;
  off.feedforward_inverse_mode_hz = 0.0;
  EndpointFollower moved(p, Model()), switched_on(off, Model());
  EndpointFollower::Input cruising;
  cruising.encoder2_count = 128;
  cruising.beam_velocity_T_m_s = {0.0, 0.1};
  for (int k = 0; k < 2000; ++k) {
    moved.Step(cruising);
    switched_on.Step(cruising);
  }
  moved.PlaceFeedforwardInverse(2.4);
  switched_on.PlaceFeedforwardInverse(2.4);
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(moved.Step(cruising).v_T_m_s.y(), 0.1, 1e-9) << "tick " << k;
    EXPECT_NEAR(switched_on.Step(cruising).v_T_m_s.y(), 0.1, 1e-9) << "tick " << k;
  }
}

// A missed frame feeds back neither the error nor a stale deflection estimate.
TEST(EndpointFollower, AMissedFrameFeedsBackNothing) {
  EndpointFollower::Params p;
  p.kp_y_per_s = 15.0;
  p.damping_gain_y_per_s = 10.5;
  p.mode_hz = 3.5;
  EndpointFollower follower(p, Model());
  for (int k = 0; k < 200; ++k) {
    EndpointFollower::Input in;
    in.encoder2_count = 128;
    in.offset_T_m = {0.0, 1e-4 * std::sin(2 * M_PI * 3.5 * k * kDt)};
    follower.Step(in);
  }
  EndpointFollower::Input miss;
  miss.encoder2_count = 128;
  miss.offset_valid = false;
  miss.offset_T_m = {0.0, 5e-4};  // ignored
  const auto out = follower.Step(miss);
  EXPECT_EQ(out.v_T_m_s.y(), 0.0);
  EXPECT_EQ(out.deflection_T_m.y(), 0.0);
}

TEST(EndpointFollower, BadParametersNameTheField) {
  auto expect_names = [](EndpointFollower::Params p, const std::string& field, NominalModel model = Model()) {
    try {
      EndpointFollower f(p, model);
      ADD_FAILURE() << "no error for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  EndpointFollower::Params p;
  NominalModel bad = Model();
  bad.geometry.link2_length_m = -0.75;
  expect_names(p, "link2_length_m", bad);
  bad = Model();
  bad.encoder2.counts_per_rev = 0;
  expect_names(p, "counts_per_rev", bad);
  p.kp_y_per_s = std::nan("");
  expect_names(p, "kp_y_per_s");
  p = {};
  bad = Model();
  bad.period_s = 0.0;
  expect_names(p, "control_period_s", bad);
  // a frequency the cycle cannot represent names both keys
  bad = Model();
  bad.period_s = 10.0;
  expect_names(p, "follower.feedforward_inverse_rolloff_hz", bad);
  expect_names(p, "control_period_s 10 s", bad);
  p = {};
  p.limits.max_speed2_rad_s = -1.0;
  expect_names(p, "max_speed2_rad_s");
  p = {};
  p.dither_hz = 1000.0;  // above the control rate's Nyquist frequency
  expect_names(p, "dither_hz");
}

}  // namespace
}  // namespace beamguide::control
