// ComputeMetrics on hand-made runs whose numbers are known analytically:
// a regulation run (an impulse decaying onto an offset, then a small limit
// cycle), a tracking run (a bump while accelerating, a lag with a ripple at
// constant speed) and the supervisor's mode switches (losses, re-acquisition).
#include "beamguide/sim/loop/run_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "beamguide/control/supervisor.h"

namespace beamguide::sim {
namespace {

// Samples (e_x, e_y)(t) at t = i / 1000, i = 0..n-1.
RunResult MakeRun(int n, const std::function<void(double, double&, double&)>& f) {
  RunResult r;
  for (int i = 0; i < n; ++i) {
    LoopSample row;
    row.time_s = i / 1000.0;
    f(row.time_s, row.true_x_m, row.true_y_m);
    r.samples.push_back(row);
  }
  return r;
}

// e_y = c + A exp(-(t - 1) / tau) after the event at 1 s, plus from 2 s on a
// limit cycle B sin(2 pi 10 t) inside the band; e_x = d after the event.
TEST(ComputeMetrics, RegulationRunAgainstItsAnalyticNumbers) {
  const double a = 1e-3, tau = 0.1, c = 0.05e-3, d = 0.03e-3, b = 0.02e-3, t0 = 1.0;
  const RunResult r = MakeRun(3001, [&](double t, double& ex, double& ey) {
    ex = t < t0 ? 0.0 : d;
    ey = t < t0 ? 0.0 : c + a * std::exp(-(t - t0) / tau);
    if (t >= 2.0) ey += b * std::sin(2 * M_PI * 10.0 * t);
  });
  Scenario s;
  s.metrics.event_time_s = t0;  // default band 0.12 mm, steady window: the last 0.5 s
  const RunMetrics m = ComputeMetrics(s, r);

  // steady window [2.5, 3.0]: 501 samples, 5 whole periods plus sin(60 pi) = 0,
  // so the mean is c (the exponential is down by e^-15) and the RMS of the
  // vibration about it is B sqrt(250 / 501)
  EXPECT_NEAR(m.steady_error_mm, c * 1e3, 1e-6);
  EXPECT_NEAR(m.steady_error_norm_mm, std::hypot(c, d) * 1e3, 1e-6);
  EXPECT_NEAR(m.steady_vibration_mm, b * std::sqrt(250.0 / 501.0) * 1e3, 1e-6);
  // settling is of e_y about its steady value: A exp(-(t - 1) / tau) reaches
  // the band after tau ln(A / band) = 0.2120 s (the limit cycle starts later
  // and stays inside), rounded up to the next sample
  const double crossing = tau * std::log(a / s.metrics.settle_band_m);
  EXPECT_GE(m.settle_time_s, crossing - 1e-6);
  EXPECT_LE(m.settle_time_s, crossing + 1e-3 + 1e-6);
  // largest |e| after the event: at the event, hypot(d, c + A)
  EXPECT_NEAR(m.max_error_mm, std::hypot(d, c + a) * 1e3, 1e-12);
  // |e| at the last sample: sin(60 pi) = 0, the exponential is e^-20
  EXPECT_NEAR(m.final_error_mm, std::hypot(d, c) * 1e3, 1e-6);
  // no tracking windows given: NaN
  EXPECT_TRUE(std::isnan(m.peak_error_accel_mm));
  EXPECT_TRUE(std::isnan(m.lag_constant_mm));
  EXPECT_TRUE(std::isnan(m.rms_error_constant_mm));
  EXPECT_TRUE(std::isnan(m.lag_constant_x_mm));
  EXPECT_TRUE(std::isnan(m.lag_constant_y_mm));
  EXPECT_EQ(m.losses, 0);
  EXPECT_EQ(m.lost_at_s, -1.0);
  EXPECT_EQ(m.reacquired_at_s, -1.0);
  EXPECT_EQ(m.realtime_factor, 0.0);  // no wall time recorded

  // a limit cycle larger than the band never settles
  const RunResult ringing = MakeRun(3001, [&](double t, double& ex, double& ey) {
    ex = 0.0;
    ey = 0.2e-3 * std::sin(2 * M_PI * 2.7 * t + 0.3);
  });
  EXPECT_TRUE(std::isnan(ComputeMetrics(s, ringing).settle_time_s));
}

// A triangular bump of 2 mm along link 2 peaking at 0.3 s while accelerating;
// at constant speed a lag (Lx, Ly) with a ripple B sin(2 pi 10 t) along x.
TEST(ComputeMetrics, TrackingWindows) {
  const double peak = 2e-3, lx = 0.4e-3, ly = -0.1e-3, b = 0.05e-3;
  const RunResult r = MakeRun(2001, [&](double t, double& ex, double& ey) {
    ex = 0.0, ey = 0.0;
    if (std::fabs(t - 0.3) < 0.1) ex = peak * (1.0 - std::fabs(t - 0.3) / 0.1);
    if (t >= 0.5 && t < 1.0) ex = lx + b * std::sin(2 * M_PI * 10.0 * t), ey = ly;
  });
  Scenario s;
  s.metrics.accel_window_s = {0.2, 0.4};
  s.metrics.constant_window_s = {0.5, 0.9995};  // 500 samples: five periods of the ripple
  const RunMetrics m = ComputeMetrics(s, r);
  EXPECT_NEAR(m.peak_error_accel_mm, peak * 1e3, 1e-12);
  EXPECT_NEAR(m.lag_constant_x_mm, lx * 1e3, 1e-12);
  EXPECT_NEAR(m.lag_constant_y_mm, ly * 1e3, 1e-12);  // signed
  EXPECT_NEAR(m.lag_constant_mm, std::hypot(lx, ly) * 1e3, 1e-12);
  // RMS of |e|: lag and ripple together, sqrt(Lx^2 + Ly^2 + B^2 / 2)
  EXPECT_NEAR(m.rms_error_constant_mm, std::sqrt(lx * lx + ly * ly + 0.5 * b * b) * 1e3, 1e-12);
  EXPECT_NEAR(m.max_error_mm, peak * 1e3, 1e-12);  // event_time_s 0: the whole run
  EXPECT_EQ(m.final_error_mm, 0.0);
}

LoopEvent Mode(double t, control::SupervisorMode from, control::SupervisorMode to) {
  LoopEvent e;
  e.time_s = t;
  e.kind = "mode";
  e.from_mode = from;
  e.to_mode = to;
  return e;
}

TEST(ComputeMetrics, LossesAndReacquisitionFromModeSwitches) {
  using control::SupervisorMode;
  RunResult r = MakeRun(10, [](double, double& ex, double& ey) { ex = ey = 0.0; });
  r.timing.simulated_s = 3.0;
  r.timing.wall_s = 1.5;
  LoopEvent disturbance = Mode(0.5, SupervisorMode::kTracking, SupervisorMode::kLost);
  disturbance.kind = "disturbance";  // only kind "mode" counts
  r.events = {disturbance,
              Mode(1.0, SupervisorMode::kTracking, SupervisorMode::kLost),
              Mode(1.5, SupervisorMode::kLost, SupervisorMode::kReacquiring),
              Mode(1.8, SupervisorMode::kReacquiring, SupervisorMode::kTracking),
              Mode(2.2, SupervisorMode::kTracking, SupervisorMode::kLost)};
  Scenario s;
  RunMetrics m = ComputeMetrics(s, r);
  EXPECT_EQ(m.losses, 2);
  EXPECT_FALSE(m.reacquired);  // lost again at 2.2 s and not back
  EXPECT_EQ(m.lost_at_s, 1.0);
  EXPECT_EQ(m.reacquired_at_s, 1.8);  // the first return after the first loss
  EXPECT_EQ(m.realtime_factor, 2.0);

  r.events.push_back(Mode(2.6, SupervisorMode::kLost, SupervisorMode::kTracking));
  m = ComputeMetrics(s, r);
  EXPECT_EQ(m.losses, 2);
  EXPECT_TRUE(m.reacquired);
  EXPECT_EQ(m.reacquired_at_s, 1.8);

  // without a loss, a switch into tracking still reads as reacquired (as documented)
  r.events = {Mode(0.1, SupervisorMode::kReacquiring, SupervisorMode::kTracking)};
  m = ComputeMetrics(s, r);
  EXPECT_EQ(m.losses, 0);
  EXPECT_TRUE(m.reacquired);
  EXPECT_EQ(m.reacquired_at_s, -1.0);

  // a safe stop from lost is not a loss, and not a return to tracking
  r.events = {Mode(1.0, SupervisorMode::kTracking, SupervisorMode::kLost),
              Mode(1.4, SupervisorMode::kLost, SupervisorMode::kSafeStop)};
  m = ComputeMetrics(s, r);
  EXPECT_EQ(m.losses, 1);
  EXPECT_FALSE(m.reacquired);
  EXPECT_EQ(m.reacquired_at_s, -1.0);
}

TEST(ComputeMetrics, ARunWithoutSamplesGivesTheDefaults) {
  const RunMetrics m = ComputeMetrics(Scenario{}, RunResult{});
  EXPECT_EQ(m.settle_time_s, 0.0);
  EXPECT_EQ(m.max_error_mm, 0.0);
  EXPECT_EQ(m.losses, 0);
  EXPECT_EQ(m.lost_at_s, -1.0);
}

}  // namespace
}  // namespace beamguide::sim
