// The flexible axis' measured frequency response and the margins of the
// shipped compensator on it (sim/loop/identify.h), and the margin arithmetic
// itself on a loop whose margins are known in closed form.
#include "beamguide/sim/loop/identify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

namespace beamguide::sim {
namespace {

Scenario Load(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/" + name + ".yaml", overrides);
}

// L = k / (s (1 + s tau)): |L| = 1 at w_c with w_c^2 (1 + w_c^2 tau^2) = k^2,
// phase margin 90 deg - atan(w_c tau); arg L never reaches -180 deg.
TEST(LoopMargins, MatchTheClosedFormOfAFirstOrderLoop) {
  const double k = 20.0, tau = 0.05;
  std::vector<FrequencyResponsePoint> pts;
  for (int i = 0; i < 400; ++i) {
    FrequencyResponsePoint p;
    p.frequency_hz = 0.1 * std::pow(10.0, 3.0 * i / 399.0);
    const std::complex<double> s(0.0, 2 * M_PI * p.frequency_hz);
    p.loop = k / (s * (1.0 + s * tau));
    p.sensitivity = 1.0 / (1.0 + p.loop);
    pts.push_back(p);
  }
  const LoopMargins m = ComputeMargins(pts);
  const double wc = std::sqrt((-1.0 + std::sqrt(1.0 + 4.0 * k * k * tau * tau)) / (2.0 * tau * tau));
  EXPECT_NEAR(m.crossover_hz, wc / (2 * M_PI), 0.01 * wc / (2 * M_PI));
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - std::atan(wc * tau) * 180.0 / M_PI, 0.5);
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
  EXPECT_EQ(m.crossovers, 1);
  EXPECT_LT(m.loop_gain_at_top, 1.0);
  // a sweep that stops below the crossover says so instead of reporting none
  const std::vector<FrequencyResponsePoint> low(pts.begin(), pts.begin() + 100);  // up to ~0.6 Hz
  const LoopMargins cut = ComputeMargins(low);
  EXPECT_EQ(cut.crossovers, 0);
  EXPECT_GT(cut.loop_gain_at_top, 1.0);
  // adding a delay brings arg L through -180 deg: a finite gain margin
  for (auto& p : pts) p.loop *= std::polar(1.0, -2 * M_PI * p.frequency_hz * 0.02);
  EXPECT_TRUE(std::isfinite(ComputeMargins(pts).gain_margin_db));
}

// Sliding (a bias above the sine's amplitude), tool speed command -> tip
// speed across link 2 is 1 at low frequency and peaks near 4 Hz: the soft
// drive speed loop with the 6 Hz link (not the 6 Hz of the locked joint).
TEST(Identify, TheFlexibleAxisResonatesNearFourHertzWhileSliding) {
  FrequencyResponseParams p;
  p.min_frequency_hz = 0.5;
  p.max_frequency_hz = 12.0;
  p.points = 16;
  const FrequencyResponse r = MeasureFrequencyResponse(Load("tracking_improved_across"), p);
  EXPECT_NEAR(std::abs(r.points.front().h), 1.0, 0.03);
  EXPECT_GT(r.margins.resonance_hz, 3.5);
  EXPECT_LT(r.margins.resonance_hz, 4.8);
  EXPECT_GT(r.margins.resonance_gain, 1.8);
  EXPECT_LT(r.margins.resonance_gain, 3.0);
  EXPECT_LT(std::abs(r.points.back().h), 0.4);  // well past it
  // a second-order resonance describes it (the fit is printed)
  std::printf("across link 2: resonance %.2f Hz, fit %.2f Hz, damping %.3f\n", r.margins.resonance_hz,
              r.fit.frequency_hz, r.fit.damping_ratio);
  EXPECT_GT(r.fit.frequency_hz, 3.8);
  EXPECT_LT(r.fit.frequency_hz, 4.8);
  EXPECT_GT(r.fit.damping_ratio, 0.15);
  EXPECT_LT(r.fit.damping_ratio, 0.3);
  EXPECT_LT(r.fit.rms_residual, 0.25);
  EXPECT_NEAR(r.delay_s, 0.5 * 0.0005 + 0.0003 + 0.0008, 1e-12);  // camera: exposure/2 + readout + a tick
}

// Along link 2 the arm follows the command up to ~15 Hz.
TEST(Identify, AlongLinkTwoTheArmFollowsTheCommand) {
  FrequencyResponseParams p;
  p.axis = 0;
  p.min_frequency_hz = 0.5;
  p.max_frequency_hz = 10.0;
  p.points = 6;
  for (const auto& pt : MeasureFrequencyResponse(Load("tracking_improved_along"), p).points) {
    EXPECT_NEAR(std::abs(pt.h), 1.0, 0.1) << pt.frequency_hz;
  }
}

// At rest, 1 mm/s of command never breaks the drive's Coulomb friction: the
// linear design has no plant there (why the follower dithers joint 2).
TEST(Identify, AtRestASmallCommandSticks) {
  FrequencyResponseParams p;
  p.bias_speed_m_s = 0.0;
  p.amplitude_m_s = 0.001;
  p.min_frequency_hz = 1.5;
  p.max_frequency_hz = 4.0;
  p.points = 3;
  for (const auto& pt : MeasureFrequencyResponse(Load("tracking_improved_across"), p).points) {
    EXPECT_LT(std::abs(pt.h), 0.05) << pt.frequency_hz;
  }
}

// The shipped compensator has margins on the measured plant; the earlier,
// swept gains (kp 10, g 10 at 6 Hz) had a sensitivity peak near 3.3 Hz, the
// frequency the tracking runs rang at.
TEST(Identify, TheShippedCompensatorHasMarginsTheSweptOneLacked) {
  FrequencyResponseParams p;
  p.min_frequency_hz = 0.5;
  p.max_frequency_hz = 20.0;
  p.points = 30;
  const LoopMargins shipped = MeasureFrequencyResponse(Load("tracking_improved_across"), p).margins;
  EXPECT_LT(shipped.peak_sensitivity, 1.8);
  EXPECT_GT(shipped.gain_margin_db, 6.0);
  EXPECT_GT(shipped.phase_margin_deg, 40.0);
  const LoopMargins swept =
      MeasureFrequencyResponse(Load("tracking_improved_across",
                                    {"controller.follower.kp_y_per_s=10", "controller.follower.damping_gain_y_per_s=10",
                                     "controller.follower.mode_hz=6", "controller.follower.bandpass_q=1"}),
                               p)
          .margins;
  EXPECT_GT(swept.peak_sensitivity, 3.0);
  EXPECT_GT(swept.peak_sensitivity_hz, 2.8);
  EXPECT_LT(swept.peak_sensitivity_hz, 3.8);
  EXPECT_LT(swept.gain_margin_db, 4.0);
}

// The envelope's one law (endpoint_control.yaml: the design applied at the
// lowest resonance of the envelope, 2.72 Hz) keeps its margins on the measured
// plants of the envelope's extreme cells, at 2 ms of camera latency; the law
// of the paper's arm alone does not hold the heavy arm. The whole table:
// docs/flexible_axis.md, section 5.
TEST(Identify, TheEnvelopeLawKeepsItsMarginsOnTheHeaviestAndLightestArms) {
  FrequencyResponseParams p;
  p.min_frequency_hz = 0.5;
  p.max_frequency_hz = 20.0;
  p.points = 24;
  const std::vector<std::vector<std::string>> cells = {
      {"arm.link2.first_mode_hz=4", "arm.initial_q2_deg=30", "arm.link2.damping_ratio=0.01"},
      {"arm.link2.first_mode_hz=8", "arm.initial_q2_deg=150", "arm.link2.damping_ratio=0.05"}};
  for (std::vector<std::string> cell : cells) {
    cell.push_back("sensor.camera.readout_latency_s=0.002");
    const FrequencyResponse r = MeasureFrequencyResponse(Load("impulse_endpoint", cell), p);
    std::printf("[ measured ] %s: resonance %.2f Hz, gain margin %.1f dB, phase margin %.0f deg, peak |S| %.2f\n",
                cell[0].c_str(), r.fit.frequency_hz, r.margins.gain_margin_db, r.margins.phase_margin_deg,
                r.margins.peak_sensitivity);
    EXPECT_GT(r.margins.gain_margin_db, 8.0) << cell[0];
    EXPECT_GT(r.margins.phase_margin_deg, 44.0) << cell[0];
    EXPECT_LT(r.margins.peak_sensitivity, 1.85) << cell[0];
  }
  const LoopMargins paper_arm_law =
      MeasureFrequencyResponse(Load("impulse_endpoint", {"arm.link2.first_mode_hz=4", "arm.initial_q2_deg=30",
                                                         "controller.follower.schedule_resonance_hz=4.37"}),
                               p)
          .margins;
  EXPECT_LT(paper_arm_law.gain_margin_db, 0.0);  // unstable on the heavy arm
}

TEST(Identify, BadParametersAreErrors) {
  FrequencyResponseParams p;
  p.max_frequency_hz = 0.1;  // below min
  EXPECT_THROW(MeasureFrequencyResponse(Load("tracking_improved_across"), p), ConfigError);
  p = {};
  p.max_frequency_hz = 400.0;  // above a quarter of the 1250 Hz control rate
  EXPECT_THROW(MeasureFrequencyResponse(Load("tracking_improved_across"), p), ConfigError);
  p = {};
  p.amplitude_m_s = -1.0;
  EXPECT_THROW(MeasureFrequencyResponse(Load("tracking_improved_across"), p), ConfigError);
}

}  // namespace
}  // namespace beamguide::sim
