#include "beamguide/control/self_test.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/control/controller.h"
#include "controller_fixture.h"

namespace beamguide::control {
namespace {

constexpr double kTick = 0.0008;

SelfTest::Params Enabled() {
  SelfTest::Params p;
  p.enabled = true;
  return p;
}

// The free ringing after the doublet (it ends at start_s + 2 duration_s =
// 0.3 s): a damped sine with a camera's 1.2 um noise and a 125 Hz ripple.
struct FreeRinging {
  double hz = 3.0, damping = 0.2, amplitude_m = 0.25e-3;
  Eigen::Vector2d At(double t, Rng& rng) const {
    double y = 2e-6 * std::sin(2.0 * M_PI * 125.0 * t);
    if (t >= 0.3) {
      const double w = 2.0 * M_PI * hz, tau = t - 0.3;
      y += amplitude_m * std::exp(-damping * w * tau) * std::sin(w * std::sqrt(1.0 - damping * damping) * tau);
    }
    return {0.05 * y + 1.2e-6 * rng.Normal(), y + 1.2e-6 * rng.Normal()};
  }
};

ResonanceEstimator::Fit RunTest(const FreeRinging& r, double theta2_rad, double lost_at_s = -1.0) {
  SelfTest test(Enabled(), kTick);
  Rng rng(11);
  for (int k = 0; k * kTick < 1.0; ++k) {
    const double t = k * kTick;
    const bool tracked = std::fabs(t - lost_at_s) > 0.5 * kTick;
    if (test.Tick(t, tracked, r.At(t, rng), theta2_rad)) return test.fit();
  }
  ADD_FAILURE() << "the test never ended";
  return {};
}

// From the first tracked tick at or after start_s: +speed for duration_s,
// -speed for as long (the tool point ends where it started), then nothing;
// the feedback across link 2 is off from the doublet's start to the end of
// the fit's window. Disabled, it does nothing.
TEST(SelfTest, SendsADoubletAndHoldsTheFeedbackOffUntilItsFit) {
  SelfTest test(Enabled(), kTick);
  const Eigen::Vector2d still = Eigen::Vector2d::Zero();
  const int first_tracked = 320;  // the beam is tracked only from 0.256 s: the test waits for it
  const double t0 = first_tracked * kTick;
  double ended_s = -1.0;
  for (int k = 0; k * kTick < 1.0; ++k) {
    const double t = k * kTick;
    if (test.Tick(t, k >= first_tracked, still, 1.0) && ended_s < 0.0) ended_s = t;
    const double speed = test.SpeedAt(t);
    const double into = t - t0;
    if (into < -1e-9) {
      EXPECT_EQ(speed, 0.0) << t;
      EXPECT_FALSE(test.Active()) << t;
    } else if (into < 0.05 - 1e-9) {
      EXPECT_EQ(speed, 0.01) << t;
    } else if (into < 0.10 - 1e-9) {
      EXPECT_EQ(speed, -0.01) << t;
    } else {
      EXPECT_EQ(speed, 0.0) << t;
    }
    if (into > -1e-9 && into < 0.6 - 1e-9) {
      EXPECT_TRUE(test.Active()) << t;
    }
  }
  EXPECT_NEAR(ended_s, t0 + 0.6, 1e-9);  // the doublet's end + window_s
  EXPECT_FALSE(test.Active());
  SelfTest off(SelfTest::Params{}, kTick);
  EXPECT_FALSE(off.Tick(0.3, true, still, 1.0));
  EXPECT_FALSE(off.Active());
  EXPECT_EQ(off.SpeedAt(0.3), 0.0);
}

// The ringing's frequency comes back from the fit within 3% over the
// envelope's open-loop range (2-6 Hz), and the resonance is its map.
TEST(SelfTest, ReadsTheFreeRingingAfterItsDoublet) {
  const SelfTest::Params p = Enabled();
  for (const double hz : {2.2, 3.5, 5.5}) {
    FreeRinging r;
    r.hz = hz;
    const ResonanceEstimator::Fit f = RunTest(r, 1.0);
    const double damped_hz = hz * std::sqrt(1.0 - r.damping * r.damping);
    std::printf("ringing %.3f Hz: fit %.4f Hz, damping %.3f, resonance %.3f Hz, %s\n", damped_hz, f.ring_hz,
                f.damping, f.resonance_hz, f.accepted ? "accepted" : "rejected");
    ASSERT_TRUE(f.accepted) << hz;
    EXPECT_NEAR(f.ring_hz, damped_hz, 0.03 * damped_hz);
    EXPECT_NEAR(f.at_s, 0.8, 1e-9);  // start_s + 2 duration_s + window_s
    EXPECT_NEAR(f.resonance_hz, std::exp(p.map_a + p.map_b * std::log(f.ring_hz) + p.map_c * std::cos(1.0)), 1e-12);
  }
}

// No ringing, a ringing too small, or the beam lost (in the doublet or in the
// window): no estimate, and a lost beam ends the test at once.
TEST(SelfTest, GivesNoEstimateWithoutAWholeClearRinging) {
  FreeRinging none;
  none.amplitude_m = 0.0;
  EXPECT_FALSE(RunTest(none, 1.0).accepted);
  FreeRinging small;
  small.amplitude_m = 0.03e-3;  // 60 um peak to peak: under min_swing_m
  EXPECT_FALSE(RunTest(small, 1.0).accepted);
  FreeRinging clear;
  EXPECT_TRUE(RunTest(clear, 1.0).accepted);
  const ResonanceEstimator::Fit lost_in_window = RunTest(clear, 1.0, 0.5);
  EXPECT_FALSE(lost_in_window.accepted);
  EXPECT_NEAR(lost_in_window.at_s, 0.5, 1e-9);
  const ResonanceEstimator::Fit lost_in_doublet = RunTest(clear, 1.0, 0.26);
  EXPECT_FALSE(lost_in_doublet.accepted);
  EXPECT_NEAR(lost_in_doublet.at_s, 0.26, 1e-9);
}

TEST(SelfTest, BadParametersNameTheirKey) {
  SelfTest::Params p = Enabled();
  p.check_window_s = 0.8;
  try {
    SelfTest t(p, kTick);
    FAIL() << "accepted a check window longer than the fit's";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.self_test.window_s"), std::string::npos) << e.what();
  }
  auto names = [&](const SelfTest::Params& bad, const std::string& key) {
    try {
      SelfTest t(bad, kTick);
      ADD_FAILURE() << "accepted a bad " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("controller.self_test." + key), std::string::npos) << e.what();
    }
  };
  p = Enabled();
  p.duration_s = 0.0;
  names(p, "duration_s");
  p = Enabled();
  p.speed_m_s = 0.0;
  names(p, "speed_m_s");
  p = Enabled();
  p.check_window_s = 0.03;  // fewer boxes than the fit needs
  names(p, "check_window_s");
  Controller::Params c;
  c.mode = "joint";
  c.self_test.enabled = true;
  try {
    c.Validate();
    ADD_FAILURE() << "a self-test in joint mode was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.self_test"), std::string::npos) << e.what();
  }
}

// endpoint_control.yaml's law and schedule with the self-test on
Controller::Params SelfTestedParams() {
  Controller::Params p;
  p.follower.schedule_design_resonance_hz = 4.37;
  p.follower.schedule_resonance_hz = 2.72;
  p.resonance_estimate.schedule_ratio = 0.64;
  p.self_test.enabled = true;
  return p;
}

// In the controller: while the test runs, the offset across link 2 does not
// reach the drives (two offsets, the same commands); after it, the law is
// applied at schedule_ratio x the test's estimate, and the estimator does not
// read the test's own tail as a new excitation.
TEST(ControllerSelfTest, DrivesOpenLoopAcrossLink2AndSchedulesTheLawOnItsFit) {
  const Controller::Params p = SelfTestedParams();
  Controller with_offset = Started(p), without = Started(p);
  Controller::Input in = TrackedInput();
  FreeRinging ringing;
  ringing.hz = 3.0;
  ringing.amplitude_m = 0.8e-3;  // still 0.12 mm at the test's end: above the estimator's trigger
  Rng rng(13);
  int ticks_compared = 0;
  double law_hz = 0.0, estimate_hz = 0.0, last_fit_hz = 0.0;
  for (int k = 0; k * kTick < 1.5; ++k) {
    in.time_s = k * kTick;
    Controller::Input shifted = in;
    in.offset_T_m = ringing.At(in.time_s, rng);
    shifted.offset_T_m = in.offset_T_m + Eigen::Vector2d(0.0, 0.2e-3);
    const Controller::Output a = without.Step(in), b = with_offset.Step(shifted);
    if (in.time_s >= 0.2 && in.time_s < 0.79) {
      ASSERT_EQ(a.mode, SupervisorMode::kTracking);
      ASSERT_EQ(b.mode, SupervisorMode::kTracking);
      ASSERT_EQ(a.qd_motion_rad_s, b.qd_motion_rad_s) << "t = " << in.time_s;
      ++ticks_compared;
    }
    if (in.time_s > 1.0 && in.time_s < 1.0 + kTick) {
      EXPECT_NE(a.qd_motion_rad_s, b.qd_motion_rad_s);  // the feedback is back
    }
    law_hz = a.law_resonance_hz;
    estimate_hz = a.resonance_hz;
    last_fit_hz = a.resonance_fit_hz;
  }
  EXPECT_GT(ticks_compared, 700);
  std::printf("self-test estimate %.3f Hz: law at %.3f Hz\n", estimate_hz, law_hz);
  ASSERT_FALSE(std::isnan(estimate_hz));
  EXPECT_NEAR(law_hz, std::clamp(0.64 * estimate_hz, 1.7, 4.37), 1e-12);
  EXPECT_NE(law_hz, 2.72);
  EXPECT_EQ(last_fit_hz, estimate_hz);  // no second fit, on the tail, by 1.5 s
}

// The beam lost in the middle of the test: the test ends there (a rejected
// fit, the law unchanged) and the feedback across link 2 is back at once.
TEST(ControllerSelfTest, ALossEndsTheTestAndBringsTheFeedbackBack) {
  const Controller::Params p = SelfTestedParams();
  Controller a = Started(p), b = Started(p);
  Controller::Input in = TrackedInput();
  bool fed_back = false;
  Rng rng(17);
  for (int k = 0; k * kTick < 0.8; ++k) {
    in.time_s = k * kTick;
    const bool lost = in.time_s >= 0.4 && in.time_s < 0.45;  // 50 ms without the spot
    in.detection_valid = in.detection_fresh = !lost;
    // a camera's noise (an offset repeated to the last bit is a frozen frame to the gate)
    in.offset_T_m = 1.2e-6 * Eigen::Vector2d(rng.Normal(), rng.Normal());
    Controller::Input shifted = in;
    shifted.offset_T_m.y() += 0.2e-3;
    const Controller::Output oa = a.Step(in), ob = b.Step(shifted);
    if (in.time_s > 0.5 && oa.mode == SupervisorMode::kTracking && ob.mode == SupervisorMode::kTracking &&
        oa.qd_motion_rad_s != ob.qd_motion_rad_s) {
      fed_back = true;
    }
    if (in.time_s > 0.79) {
      EXPECT_FALSE(oa.resonance_fit_accepted);
      EXPECT_TRUE(std::isnan(oa.resonance_hz));
      EXPECT_DOUBLE_EQ(oa.law_resonance_hz, 2.72);
    }
  }
  EXPECT_TRUE(fed_back) << "the offset across link 2 never reached the drives after the loss";
}

}  // namespace
}  // namespace beamguide::control
