#include "beamguide/control/resonance_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/control/controller.h"
#include "controller_fixture.h"
#include "beamguide/control/endpoint_follower.h"

namespace beamguide::control {
namespace {

constexpr double kTick = 0.0008;

// A tool-frame y offset that rings after a knock at 0.5 s: a damped sine of
// the given frequency, damping and amplitude, with white measurement noise
// (1.2 um, a camera's) and a 125 Hz dither ripple; x a tenth of y.
struct Ringing {
  double hz = 3.0, damping = 0.2, amplitude_m = 0.4e-3, noise_m = 1.2e-6;
  Eigen::Vector2d At(double t, Rng& rng) const {
    double y = 2e-6 * std::sin(2.0 * M_PI * 125.0 * t);
    if (t >= 0.5) {
      const double w = 2.0 * M_PI * hz, tau = t - 0.5;
      y += amplitude_m * std::exp(-damping * w * tau) * std::sin(w * std::sqrt(1.0 - damping * damping) * tau);
    }
    return {0.1 * y + noise_m * rng.Normal(), y + noise_m * rng.Normal()};
  }
};

ResonanceEstimator Estimate(const Ringing& r, double theta2_rad, double until_s = 2.0, double valid_until_s = 1e9) {
  ResonanceEstimator est(ResonanceEstimator::Params{}, kTick);
  Rng rng(3);
  for (int k = 0; k * kTick < until_s; ++k) {
    const double t = k * kTick;
    est.Tick(t, t < valid_until_s, r.At(t, rng), theta2_rad);
  }
  return est;
}

// The ringing's frequency comes back from the AR(2) fit to within 3% over the
// envelope's range (2-6 Hz; the map's constants, fitted on the arm, absorb
// what the onset of the ringing inside the window adds), and the resonance is
// the ringing mapped with the elbow's term. The damping comes back low, by up
// to a third: it only tells a ringing from a slow return.
TEST(ResonanceEstimator, FindsTheRingingOfADampedSine) {
  for (const double hz : {2.0, 3.0, 4.5, 6.0}) {
    for (const double damping : {0.1, 0.25}) {
      Ringing r;
      r.hz = hz;
      r.damping = damping;
      const double theta2 = 1.2;
      const ResonanceEstimator est = Estimate(r, theta2);
      const ResonanceEstimator::Fit& f = est.last_fit();
      const double damped_hz = hz * std::sqrt(1.0 - damping * damping);
      std::printf("ringing %.2f Hz, damping %.2f: fit %.4f Hz, damping %.3f, %s\n", damped_hz, damping, f.ring_hz,
                  f.damping, f.accepted ? "accepted" : "rejected");
      ASSERT_TRUE(f.accepted) << hz << " Hz";
      EXPECT_NEAR(f.ring_hz, damped_hz, 0.03 * damped_hz);
      EXPECT_GT(f.damping, 0.6 * damping);
      EXPECT_LT(f.damping, 1.05 * damping);
      const ResonanceEstimator::Params p;
      EXPECT_DOUBLE_EQ(est.resonance_hz(), f.ring_hz * (p.map_k0 + p.map_k1 * std::cos(theta2)));
      EXPECT_EQ(est.accepted(), 1);
    }
  }
}

// What is not a clear decaying oscillation of the flexible axis gives no
// estimate: no excitation at all, a swing too small, a ringing mostly along
// x, an overdamped return, and a window cut by a lost measurement.
TEST(ResonanceEstimator, GivesNoEstimateWithoutAClearRinging) {
  Ringing quiet;
  quiet.amplitude_m = 0.0;
  EXPECT_TRUE(std::isnan(Estimate(quiet, 1.2).resonance_hz()));
  EXPECT_TRUE(std::isnan(Estimate(quiet, 1.2).last_fit().at_s));  // never triggered

  Ringing small;
  small.amplitude_m = 0.1e-3;  // triggers (50 um) but swings less than 0.3 mm
  const ResonanceEstimator s = Estimate(small, 1.2);
  EXPECT_TRUE(std::isnan(s.resonance_hz()));
  EXPECT_EQ(s.rejected(), 1);

  Ringing overdamped;
  overdamped.damping = 0.7;
  overdamped.amplitude_m = 2e-3;
  EXPECT_TRUE(std::isnan(Estimate(overdamped, 1.2).resonance_hz()));

  Ringing cut;
  EXPECT_TRUE(std::isnan(Estimate(cut, 1.2, 2.0, 0.7).resonance_hz()));  // the measurement lost 0.2 s into the window
}

// A second knock after the estimator went quiet again gives a second,
// independent estimate; the first one stands until then.
TEST(ResonanceEstimator, EstimatesAgainAfterTheNextExcitation) {
  ResonanceEstimator est(ResonanceEstimator::Params{}, kTick);
  Rng rng(5);
  Ringing first, second;
  first.hz = 4.4;
  second.hz = 2.8;
  for (int k = 0; k * kTick < 4.0; ++k) {
    const double t = k * kTick;
    const Eigen::Vector2d e = t < 2.0 ? first.At(t, rng) : second.At(t - 2.0, rng);
    est.Tick(t, true, e, 1.57);
    if (std::fabs(t - 1.9) < 0.5 * kTick) {
      EXPECT_NEAR(est.last_fit().ring_hz, 4.4 * std::sqrt(1 - 0.04), 0.03 * 4.4);
    }
  }
  EXPECT_EQ(est.accepted(), 2);
  EXPECT_NEAR(est.last_fit().ring_hz, 2.8 * std::sqrt(1 - 0.04), 0.03 * 2.8);
}

TEST(ResonanceEstimator, BadParametersNameTheirKey) {
  ResonanceEstimator::Params p;
  p.second_window_s = 0.1;
  try {
    ResonanceEstimator est(p, kTick);
    FAIL() << "accepted a second window shorter than the first";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resonance_estimate.second_window_s"), std::string::npos) << e.what();
  }
  p = {};
  p.box_ticks = 0;
  EXPECT_THROW(ResonanceEstimator(p, kTick), ConfigError);
}

}  // namespace
}  // namespace beamguide::control

namespace beamguide::control {
namespace {

// A law rescheduled runs the gains of a law built at that resonance from the
// start (the same commands from the same state), and a change in flight keeps
// the integral.
TEST(EndpointFollowerReschedule, RunsTheGainsOfALawBuiltThere) {
  EndpointFollower::Params p;
  p.schedule_design_resonance_hz = 4.37;
  p.schedule_resonance_hz = 2.72;
  p.ki_y_per_s2 = 20.0;
  p.damping_gain_y_per_s = 7.0;
  EndpointFollower adapted(p, NominalModel{});
  adapted.Reschedule(1.8);
  EndpointFollower::Params built_there = p;
  built_there.schedule_resonance_hz = 1.8;
  const EndpointFollower reference(built_there, NominalModel{});
  EXPECT_DOUBLE_EQ(adapted.applied().kp_y_per_s, reference.applied().kp_y_per_s);
  EXPECT_DOUBLE_EQ(adapted.applied().ki_y_per_s2, reference.applied().ki_y_per_s2);
  EXPECT_DOUBLE_EQ(adapted.applied().damping_gain_y_per_s, reference.applied().damping_gain_y_per_s);
  EXPECT_DOUBLE_EQ(adapted.applied().mode_hz, reference.applied().mode_hz);
  EXPECT_DOUBLE_EQ(adapted.params().schedule_resonance_hz, 2.72);  // as given
  // same inputs from a fresh state: the same commands
  EndpointFollower fresh_adapted(p, NominalModel{});
  fresh_adapted.Reschedule(1.8);
  EndpointFollower fresh_reference(built_there, NominalModel{});
  EndpointFollower::Input in;
  in.encoder2_count = 128;
  for (int k = 0; k < 200; ++k) {
    in.offset_T_m = {1e-4 * std::sin(0.1 * k), 2e-4 * std::cos(0.07 * k)};
    const auto a = fresh_adapted.Step(in), b = fresh_reference.Step(in);
    ASSERT_EQ(a.qd_motion_rad_s, b.qd_motion_rad_s) << "tick " << k;
  }
  // in flight: the integral goes on through the change
  EndpointFollower::Input steady;
  steady.encoder2_count = 128;
  steady.offset_T_m = {1e-4, 2e-4};
  for (int k = 0; k < 100; ++k) fresh_adapted.Step(steady);
  const Eigen::Vector2d integral = fresh_adapted.integral_m();
  ASSERT_GT(integral.y(), 0.0);
  fresh_adapted.Reschedule(3.5);
  EXPECT_EQ(fresh_adapted.integral_m(), integral);
  EndpointFollower::Params unscaled;
  EndpointFollower plain(unscaled, NominalModel{});
  EXPECT_THROW(plain.Reschedule(2.0), ConfigError);
}

}  // namespace
}  // namespace beamguide::control

namespace beamguide::control {
namespace {

// endpoint_control.yaml's law and schedule: designed at 4.37 Hz, applied at
// 2.72 Hz, rescheduled to 0.64 x each accepted estimate
Controller::Params ScheduledParams() {
  Controller::Params p;
  p.follower.schedule_design_resonance_hz = 4.37;
  p.follower.schedule_resonance_hz = 2.72;
  p.resonance_estimate.schedule_ratio = 0.64;
  return p;
}

// The controller's use of the estimate: a decaying ringing reschedules the
// law to schedule_ratio x the estimate; a later ringing that grows (the law
// too bold for the plant) sends it back to the configured robust law.
TEST(ControllerSchedule, AdaptsOnADecayingRingingAndFallsBackOnAGrowingOne) {
  Controller::Params p = ScheduledParams();
  Controller controller = Started(p);
  Controller::Input in = TrackedInput();
  Ringing decaying;  // 3 Hz, damping 0.2, from 0.5 s
  Ringing growing;
  growing.damping = -0.05;
  growing.amplitude_m = 0.3e-3;
  Rng rng(9);
  double law_after_first = 0.0, estimate_after_first = 0.0;
  for (int k = 0; k * kTick < 3.5; ++k) {
    in.time_s = k * kTick;
    in.offset_T_m = in.time_s < 2.0 ? decaying.At(in.time_s, rng) : growing.At(in.time_s - 1.5, rng);
    in.encoder2_count = 128;
    const Controller::Output out = controller.Step(in);
    if (std::fabs(in.time_s - 1.9) < 0.5 * kTick) {
      law_after_first = out.law_resonance_hz;
      estimate_after_first = out.resonance_hz;
    }
    if (k * kTick >= 3.5 - kTick) {
      std::printf("estimate %.3f Hz: law at %.3f Hz; after the growing ringing: law at %.3f Hz (fit %s)\n",
                  estimate_after_first, law_after_first, out.law_resonance_hz,
                  out.resonance_fit_accepted ? "accepted" : "rejected");
      EXPECT_DOUBLE_EQ(out.law_resonance_hz, 2.72);
      EXPECT_FALSE(out.resonance_fit_accepted);
    }
  }
  EXPECT_NEAR(law_after_first, 0.64 * estimate_after_first, 1e-12);
  EXPECT_LT(law_after_first, 2.5);
}

// A second knock inside a window (a small ringing opens it, a big one comes
// 0.3 s later) makes the first fit look like growth but not the longer one:
// the adapted law stays. Only a ringing that grows in both windows sends it back.
TEST(ControllerSchedule, AKnockInsideTheWindowIsNoGrowth) {
  Controller::Params p = ScheduledParams();
  Controller controller = Started(p);
  Controller::Input in = TrackedInput();
  Ringing first;   // 3 Hz from 0.5 s: an accepted estimate, the law adapted at 1.1 s
  Ringing tail;    // a small ringing at 2.0 s opens the next window ...
  tail.amplitude_m = 0.08e-3;
  Ringing knock;   // ... and the knock at 2.3 s lands inside it
  Rng rng(21);
  ResonanceEstimator alongside(p.resonance_estimate, kTick);  // the same offsets, to see the fit itself
  double adapted_hz = 0.0;
  for (int k = 0; k * kTick < 3.5; ++k) {
    in.time_s = k * kTick;
    const double t = in.time_s;
    Eigen::Vector2d e = first.At(t, rng);
    if (t >= 2.0) e += tail.At(t - 1.5, rng) - first.At(t, rng) + knock.At(t - 1.8, rng);
    in.offset_T_m = e;
    alongside.Tick(t, true, e, M_PI / 2);
    const Controller::Output out = controller.Step(in);
    if (std::fabs(t - 1.9) < 0.5 * kTick) adapted_hz = out.law_resonance_hz;
    if (k * kTick >= 3.5 - kTick) {
      std::printf("adapted at %.3f Hz; after the knock in the window: law at %.3f Hz\n", adapted_hz,
                  out.law_resonance_hz);
      EXPECT_DOUBLE_EQ(out.law_resonance_hz, adapted_hz);
    }
  }
  const ResonanceEstimator::Fit& f = alongside.last_fit();
  std::printf("the window's fits: damping %.3f, then %.3f\n", f.damping, f.check_damping);
  EXPECT_EQ(alongside.accepted() + alongside.rejected(), 2);
  EXPECT_LT(f.damping, 0.0);  // the case: the first fit looks like growth
  EXPECT_GE(f.check_damping, 0.0);
  EXPECT_NE(adapted_hz, 2.72);
}

// A schedule that could reach a law the control cycle cannot run is refused
// when the controller is built, naming the key, not mid-run.
TEST(ControllerSchedule, ALawOutOfTheCyclesReachIsRefusedAtTheStart) {
  Controller::Params p = ScheduledParams();
  p.resonance_estimate.law_max_hz = 2000.0;
  try {
    Controller controller(p, NominalModel{});
    FAIL() << "accepted a law the 0.8 ms cycle cannot run";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("law_max_hz"), std::string::npos) << e.what();
  }
  p.follower.schedule_design_resonance_hz = 0.0;
  p.follower.schedule_resonance_hz = 0.0;
  p.resonance_estimate.law_max_hz = 4.37;
  EXPECT_THROW(Controller(p, NominalModel{}), ConfigError);  // no frequency scaling to schedule
}

}  // namespace
}  // namespace beamguide::control
