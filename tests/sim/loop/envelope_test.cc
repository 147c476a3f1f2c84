// The endpoint controller over the plant envelope, image in the loop: the
// corners of link 2's first mode (4 and 8 Hz: 2.4x and 0.5x the paper's tip
// mass) and the elbow (30 and 150 deg), each at the damping / backlash
// corners (0.01 with 0.02 deg, 0.05 with none), with ONE configuration
// (endpoint_control.yaml). The full grid is a campaign:
//   beamguide campaign sim/campaign/examples/envelope_impulse.yaml --out DIR
// and docs/flexible_axis.md has its table. Every case prints what it measured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "beamguide/common/task_pool.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

const std::string kScenarios = BEAMGUIDE_SCENARIOS;

struct Case {
  std::string file;
  std::vector<std::string> sets;
  RunMetrics metrics;
  RunResult result = {};  // (aggregate initialisers may leave it out)
};

std::vector<std::string> Cell(double mode_hz, double q2_deg, double damping, double backlash_deg) {
  return {"arm.link2.first_mode_hz=" + std::to_string(mode_hz), "arm.initial_q2_deg=" + std::to_string(q2_deg),
          "arm.link2.damping_ratio=" + std::to_string(damping),
          "arm.joint2.backlash_deg=" + std::to_string(backlash_deg)};
}

void RunAll(std::vector<Case>& cases) {
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  RunTasks(cases.size(), threads, [&](std::size_t i) {
    const Scenario s = LoadScenario(kScenarios + "/" + cases[i].file, cases[i].sets);
    cases[i].result = RunScenario(s);
    cases[i].metrics = ComputeMetrics(s, cases[i].result);
  });
}

std::string Name(const Case& c) {
  std::string n = c.file;
  for (const auto& s : c.sets) n += " " + s;
  return n;
}

// Settling (0.12 mm) after the paper's impulse, endpoint against joint control
// in the same cell, and the vibration left at rest.
TEST(Envelope, ImpulseSettlesFasterThanJointControlAtEveryCorner) {
  struct Corner {
    double mode_hz, q2_deg, damping, backlash_deg;
  };
  std::vector<Corner> corners;
  for (double mode : {4.0, 8.0})
    for (double q2 : {30.0, 150.0})
      for (auto [damping, backlash] : {std::pair{0.01, 0.02}, std::pair{0.05, 0.0}}) corners.push_back({mode, q2, damping, backlash});
  std::vector<Case> cases;
  for (const auto& c : corners) {
    cases.push_back({"impulse_endpoint.yaml", Cell(c.mode_hz, c.q2_deg, c.damping, c.backlash_deg), {}});
    cases.push_back({"impulse_joint.yaml", Cell(c.mode_hz, c.q2_deg, c.damping, c.backlash_deg), {}});
  }
  RunAll(cases);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Corner& c = corners[i];
    const RunMetrics& endpoint = cases[2 * i].metrics;
    const RunMetrics& joint = cases[2 * i + 1].metrics;
    std::printf("[ measured ] %g Hz, %g deg, damping %g, backlash %g deg: settle endpoint %.3f s, joint %.3f s; "
                "vibration %.4f mm\n",
                c.mode_hz, c.q2_deg, c.damping, c.backlash_deg, endpoint.settle_time_s, joint.settle_time_s,
                endpoint.steady_vibration_mm);
    const std::string where = Name(cases[2 * i]);
    EXPECT_EQ(endpoint.losses, 0) << where;
    EXPECT_LE(endpoint.steady_vibration_mm, 0.01) << where;
    if (c.mode_hz > 6.0) {
      EXPECT_LE(endpoint.settle_time_s, 0.6) << where;
    } else {
      // 2.4x the tip mass: the resonance is at 2.72 Hz and the loop's
      // crossover scales with it (docs/flexible_axis.md); measured 0.58-0.91 s
      EXPECT_LE(endpoint.settle_time_s, 0.95) << where;
    }
    if (c.damping < 0.03) {
      EXPECT_LT(endpoint.settle_time_s, joint.settle_time_s) << where;
    } else {
      // a link damped at 0.05 rings down by itself in 0.47 s at 4 Hz under
      // joint control; endpoint control must at least not be far behind
      EXPECT_LT(endpoint.settle_time_s, joint.settle_time_s + 0.2) << where;
    }
  }
}

// The paper's 5 N load at the corners: endpoint control removes the link's
// deflection (0.6 mm at the nominal tip) to within 0.01 mm.
TEST(Envelope, ConstantLoadDeviationStaysBelowTenMicrometres) {
  std::vector<Case> cases;
  for (double mode : {4.0, 8.0})
    for (double q2 : {30.0, 150.0}) cases.push_back({"load_endpoint.yaml", Cell(mode, q2, 0.01, 0.02), {}});
  RunAll(cases);
  for (const auto& c : cases) {
    std::printf("[ measured ] %s: steady deviation %.4f mm, vibration %.4f mm\n", Name(c).c_str(),
                c.metrics.steady_error_mm, c.metrics.steady_vibration_mm);
    EXPECT_LE(c.metrics.steady_error_mm, 0.01) << Name(c);
    EXPECT_LE(c.metrics.steady_vibration_mm, 0.01) << Name(c);
  }
}

// A payload taken up at 1.0 s (6 -> 4.5 Hz) with the knock of the pick-up:
// back inside 0.12 mm within 1 s, no vibration left. The law scaled to the
// paper's arm alone (the previous endpoint_control.yaml) keeps oscillating.
TEST(Envelope, PayloadTakenUpMidRunIsAbsorbed) {
  std::vector<Case> cases = {
      {"payload_pickup.yaml", {}, {}},
      {"payload_pickup.yaml",
       {"controller.follower.schedule_resonance_hz=4.37", "controller.follower.dither2_rad_s=0.08"},
       {}}};
  RunAll(cases);
  const RunMetrics& robust = cases[0].metrics;
  const RunMetrics& tuned_for_nominal = cases[1].metrics;
  std::printf("[ measured ] payload 6 -> 4.5 Hz: settle %.3f s, vibration %.4f mm; law of the nominal arm: settle "
              "%.3f s, vibration %.4f mm\n",
              robust.settle_time_s, robust.steady_vibration_mm, tuned_for_nominal.settle_time_s,
              tuned_for_nominal.steady_vibration_mm);
  EXPECT_LE(robust.settle_time_s, 1.0);
  EXPECT_LE(robust.steady_vibration_mm, 0.01);
  EXPECT_GT(tuned_for_nominal.steady_vibration_mm, 0.05);  // the case this guards against
}

// The controller's on-line resonance estimate after the impulse at the
// corners of mode and elbow, and after the payload is taken up mid-run (6 ->
// 4.5 Hz), against identify's 2nd-order fits of the measured tool-speed ->
// tip-speed response (docs/flexible_axis.md, section 5: 2.69-2.74 Hz at 4 Hz,
// 5.98-6.07 Hz at 8 Hz; 3.13 Hz interpolated for the 4.5 Hz arm). Measured:
// within 3% everywhere (-2.6% to +1.8%).
TEST(Envelope, TheResonanceIsEstimatedOnLine) {
  std::vector<Case> cases = {
      {"impulse_endpoint.yaml", Cell(4, 30, 0.01, 0.02), {}, {}},
      {"impulse_endpoint.yaml", Cell(4, 150, 0.05, 0.0), {}, {}},
      {"impulse_endpoint.yaml", Cell(8, 30, 0.05, 0.0), {}, {}},
      {"impulse_endpoint.yaml", Cell(8, 150, 0.01, 0.02), {}, {}},
      {"payload_pickup.yaml", {}, {}, {}},
  };
  const double truth_hz[] = {2.70, 2.74, 6.00, 6.07, 3.13};
  const double excited_at_s[] = {0.5, 0.5, 0.5, 0.5, 1.0};  // the estimate must come from after this
  RunAll(cases);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const RunResult& r = cases[i].result;
    ASSERT_FALSE(r.samples.empty());
    double first_estimate_s = NAN;
    for (const LoopSample& row : r.samples) {
      if (std::isnan(first_estimate_s) && !std::isnan(row.resonance_est_hz)) first_estimate_s = row.time_s;
    }
    const double estimate_hz = r.samples.back().resonance_est_hz;
    std::printf("[ measured ] %s: estimate %.3f Hz (at %.3f s) against %.2f Hz: %+.1f%%\n", Name(cases[i]).c_str(),
                estimate_hz, first_estimate_s, truth_hz[i], 100.0 * (estimate_hz / truth_hz[i] - 1.0));
    EXPECT_NEAR(estimate_hz, truth_hz[i], 0.05 * truth_hz[i]) << Name(cases[i]);
    EXPECT_GT(first_estimate_s, excited_at_s[i]) << Name(cases[i]);
  }
}

// The law scheduled on that estimate (impulse_adapted_endpoint.yaml: the
// impulse twice, the second judged): at the heavy corners it settles within
// 0.6 s where the robust law left as it is takes 0.5-0.91 s, and beats joint
// control where the link's own damping is low; at the light corner it is
// faster too. The full grid is envelope_adapted.yaml.
TEST(Envelope, AnAdaptedLawSettlesTheHeavyCorners) {
  const std::string fixed = "controller.resonance_estimate.schedule_ratio=0";
  auto with = [](std::vector<std::string> sets, const std::string& more) {
    sets.push_back(more);
    return sets;
  };
  std::vector<Case> cases;
  const std::vector<std::vector<std::string>> cells = {Cell(4, 30, 0.01, 0.02), Cell(4, 150, 0.01, 0.0),
                                                       Cell(8, 30, 0.01, 0.02)};
  for (const auto& cell : cells) {
    cases.push_back({"impulse_adapted_endpoint.yaml", cell, {}});
    cases.push_back({"impulse_adapted_endpoint.yaml", with(cell, fixed), {}});
    cases.push_back({"impulse_adapted_joint.yaml", cell, {}});
  }
  RunAll(cases);
  for (std::size_t i = 0; i < cases.size(); i += 3) {
    const RunMetrics& adapted = cases[i].metrics;
    const RunMetrics& robust = cases[i + 1].metrics;
    const RunMetrics& joint = cases[i + 2].metrics;
    std::printf("[ measured ] %s: second impulse settles in %.3f s adapted, %.3f s fixed, %.3f s joint; vibration "
                "%.4f mm\n",
                Name(cases[i]).c_str(), adapted.settle_time_s, robust.settle_time_s, joint.settle_time_s,
                adapted.steady_vibration_mm);
    EXPECT_LE(adapted.settle_time_s, 0.6) << Name(cases[i]);
    EXPECT_LT(adapted.settle_time_s, robust.settle_time_s) << Name(cases[i]);
    EXPECT_FALSE(joint.settle_time_s <= adapted.settle_time_s) << Name(cases[i]);  // (NaN: joint never settles)
    EXPECT_LE(adapted.steady_vibration_mm, 0.01) << Name(cases[i]);
  }
}

// The start-up self-test (impulse_selftest_endpoint.yaml: a tool-speed
// doublet at 0.2 s, the law adapted at 0.8 s, the paper's impulse once at
// 1.2 s) at the corners of mode and elbow: its estimate within 7% of
// identify's resonance (as in TheResonanceIsEstimatedOnLine), and the FIRST
// impulse settled within 0.6 s and faster than joint control's with the
// impulse at the same time. The full grid is envelope_selftest.yaml.
TEST(Envelope, TheSelfTestAdaptsTheLawBeforeTheFirstImpulse) {
  struct Corner {
    double mode_hz, q2_deg, damping, backlash_deg, truth_hz;
  };
  const std::vector<Corner> corners = {{4, 30, 0.01, 0.02, 2.70}, {4, 150, 0.05, 0.0, 2.74},
                                       {4, 60, 0.01, 0.02, 2.72}, {8, 30, 0.05, 0.0, 6.00},
                                       {8, 150, 0.01, 0.02, 6.07}};
  std::vector<Case> cases;
  for (const auto& c : corners) {
    cases.push_back({"impulse_selftest_endpoint.yaml", Cell(c.mode_hz, c.q2_deg, c.damping, c.backlash_deg), {}});
    cases.push_back({"impulse_selftest_joint.yaml", Cell(c.mode_hz, c.q2_deg, c.damping, c.backlash_deg), {}});
  }
  RunAll(cases);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Case& endpoint = cases[2 * i];
    const RunMetrics& joint = cases[2 * i + 1].metrics;
    // the estimate the law was adapted on: the one in place when the impulse comes
    double estimate_hz = NAN;
    for (const LoopSample& row : endpoint.result.samples) {
      if (row.time_s < 1.2) estimate_hz = row.resonance_est_hz;
    }
    std::printf("[ measured ] %s: self-test %.3f Hz against %.2f Hz (%+.1f%%); first impulse settles in %.3f s, "
                "joint %.3f s; vibration %.4f mm\n",
                Name(endpoint).c_str(), estimate_hz, corners[i].truth_hz,
                100.0 * (estimate_hz / corners[i].truth_hz - 1.0), endpoint.metrics.settle_time_s,
                joint.settle_time_s, endpoint.metrics.steady_vibration_mm);
    EXPECT_NEAR(estimate_hz, corners[i].truth_hz, 0.07 * corners[i].truth_hz) << Name(endpoint);
    EXPECT_EQ(endpoint.metrics.losses, 0) << Name(endpoint);
    EXPECT_LE(endpoint.metrics.settle_time_s, 0.6) << Name(endpoint);
    EXPECT_FALSE(joint.settle_time_s <= endpoint.metrics.settle_time_s) << Name(endpoint);  // (NaN: never settles)
    EXPECT_LE(endpoint.metrics.steady_vibration_mm, 0.01) << Name(endpoint);
  }
}

// 0.1 m/s tracking (the paper's velocity step) along and across link 2 at
// the light-payload corners, with the envelope's configuration.
TEST(Envelope, TrackingAtConstantSpeedAtTheLightCorners) {
  std::vector<Case> cases;
  for (double q2 : {30.0, 150.0}) {
    const std::string q = std::to_string(q2);
    const std::vector<std::string> common = {"arm.link2.first_mode_hz=8", "arm.initial_q2_deg=" + q,
                                             "controller.follower.schedule_resonance_hz=2.72"};
    auto with = [&](double direction_deg) {
      std::vector<std::string> s = common;
      s.push_back("guidance.program.segments.1.direction_deg=" + std::to_string(direction_deg));
      return s;
    };
    // along: inward at 30 deg (outward the arm is 2 cm from full reach)
    cases.push_back({"tracking_improved_along.yaml", with(q2 < 90.0 ? q2 + 180.0 : q2), {}});
    cases.push_back({"tracking_improved_across.yaml", with(q2 + 90.0), {}});
  }
  RunAll(cases);
  for (const auto& c : cases) {
    std::printf("[ measured ] %s: RMS %.4f mm at constant speed\n", Name(c).c_str(), c.metrics.rms_error_constant_mm);
    EXPECT_EQ(c.metrics.losses, 0) << Name(c);
    EXPECT_LE(c.metrics.rms_error_constant_mm, 0.05) << Name(c);
  }
}

// The heavy corners, where the paper's velocity step rings the 4 Hz arm's
// coupled mode into the constant-speed window with the law alone (the
// campaign envelope_tracking.yaml): with the path previewed 0.2 s
// and the resonance read at start-up (tracking_preview_*.yaml) the RMS at
// constant speed is within 0.05 mm, the beam is never lost, and the planned
// offset around the step stays under the half-screen. The full grid is
// envelope_tracking_preview.yaml.
TEST(Envelope, TrackingWithPreviewAtTheHeavyCorners) {
  auto at = [](double mode_hz, double q2_deg, double direction_deg) {
    return std::vector<std::string>{"arm.link2.first_mode_hz=" + std::to_string(mode_hz),
                                    "arm.initial_q2_deg=" + std::to_string(q2_deg),
                                    "guidance.program.segments.1.direction_deg=" + std::to_string(direction_deg)};
  };
  std::vector<Case> cases = {
      {"tracking_preview_across.yaml", at(4, 30, 120), {}},   {"tracking_preview_across.yaml", at(4, 90, 180), {}},
      {"tracking_preview_across.yaml", at(4, 150, 240), {}},  {"tracking_preview_along.yaml", at(4, 90, 90), {}},
      {"tracking_preview_across.yaml", at(8, 150, 240), {}},
  };
  std::vector<std::string> without = at(4, 90, 180);
  without.push_back("controller.follower.schedule_resonance_hz=2.72");
  cases.push_back({"tracking_improved_across.yaml", without, {}});
  RunAll(cases);
  for (std::size_t i = 0; i + 1 < cases.size(); ++i) {
    const Case& c = cases[i];
    std::printf("[ measured ] %s: RMS %.4f mm at constant speed, max %.3f mm\n", Name(c).c_str(),
                c.metrics.rms_error_constant_mm, c.metrics.max_error_mm);
    EXPECT_EQ(c.metrics.losses, 0) << Name(c);
    EXPECT_LE(c.metrics.rms_error_constant_mm, 0.05) << Name(c);
    EXPECT_LE(c.metrics.max_error_mm, 6.0) << Name(c);
  }
  const RunMetrics& law_alone = cases.back().metrics;
  std::printf("[ measured ] without the preview: RMS %.4f mm\n", law_alone.rms_error_constant_mm);
  EXPECT_GT(law_alone.rms_error_constant_mm, 0.05);  // the case this guards against
}

// Every sensor at the heavy corner, and the camera at 2 ms readout latency:
// stable (settles, no vibration left), no start-up loss while the first
// frame is still being read out.
TEST(Envelope, EverySensorAndTwoMillisecondLatencyStayStable) {
  std::vector<Case> cases = {
      {"impulse_endpoint.yaml", {"arm.link2.first_mode_hz=4", "sensor.camera.readout_latency_s=0.002"}, {}},
      {"impulse_endpoint.yaml", {"arm.link2.first_mode_hz=8", "sensor.camera.readout_latency_s=0.002"}, {}},
      {"impulse_endpoint_psd.yaml", {"arm.link2.first_mode_hz=4"}, {}},
      {"impulse_endpoint_quad.yaml", {"arm.link2.first_mode_hz=4"}, {}}};
  RunAll(cases);
  for (const auto& c : cases) {
    std::printf("[ measured ] %s: settle %.3f s, vibration %.4f mm, losses %d\n", Name(c).c_str(),
                c.metrics.settle_time_s, c.metrics.steady_vibration_mm, c.metrics.losses);
    EXPECT_LE(c.metrics.settle_time_s, 0.95) << Name(c);
    EXPECT_LE(c.metrics.steady_vibration_mm, 0.01) << Name(c);
    EXPECT_EQ(c.metrics.losses, 0) << Name(c);
  }
}

}  // namespace
}  // namespace beamguide::sim
