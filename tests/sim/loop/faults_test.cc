// Faults in the loop (sim/loop/fault_spec.h): each has a defined outcome, and
// through all of them the arm gets no NaN and no speed beyond its limits.
// The base run: the beam at 0.1 m/s along link 2 from 0.3 s (tracking_loss
// without its interruption: the guidance system announces its segment).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

struct Outcome {
  RunResult r;
  Scenario s;
  // the true beam offset's largest magnitude over [from_s, to_s), mm
  double MaxErrorMm(double from_s, double to_s) const {
    double e = 0.0;
    for (const LoopSample& x : r.samples) {
      if (x.time_s >= from_s && x.time_s < to_s) e = std::max(e, 1e3 * std::hypot(x.true_x_m, x.true_y_m));
    }
    return e;
  }
  bool HasEvent(const std::string& kind, const std::string& detail_prefix) const {
    return std::any_of(r.events.begin(), r.events.end(), [&](const LoopEvent& e) {
      return e.kind == kind && e.detail.rfind(detail_prefix, 0) == 0;
    });
  }
  double tracking_again_s = -1.0;  // first tick tracking at or after the fault's end (-1: never)
  bool left_tracking = false;      // a mode other than tracking during the fault
  bool commands_ok = true;         // finite and within the joint speed limits, every tick
  std::vector<std::string> rejected;  // details of "rejected" events
};

Outcome RunWithFault(const std::string& fault, std::vector<std::string> set = {}, double start_s = 1.0, double end_s = 1.05) {
  set.insert(set.begin(), "guidance.program.interruptions=[]");
  set.push_back("faults=[" + fault + "]");
  Outcome o;
  o.s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/tracking_loss.yaml", set);
  o.r = RunScenario(o.s);
  const auto& limits = o.s.controller.follower.limits;
  for (const LoopSample& x : o.r.samples) {
    if (x.time_s >= start_s && x.time_s < end_s && x.mode != control::SupervisorMode::kTracking) o.left_tracking = true;
    if (o.tracking_again_s < 0 && x.time_s >= end_s && x.mode == control::SupervisorMode::kTracking) {
      o.tracking_again_s = x.time_s;
    }
    const double q1 = x.qd1_motion_rad_s, q2 = x.qd2_motion_rad_s;
    if (!std::isfinite(q1 + q2 + x.qd1_dither_rad_s + x.qd2_dither_rad_s) ||
        std::fabs(q1) > limits.max_speed1_rad_s * (1 + 1e-9) || std::fabs(q2) > limits.max_speed2_rad_s * (1 + 1e-9)) {
      o.commands_ok = false;
    }
  }
  for (const LoopEvent& e : o.r.events) {
    if (e.kind == "rejected") o.rejected.push_back(e.detail);
  }
  return o;
}

bool Has(const std::vector<std::string>& v, const std::string& prefix) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& s) { return s.rfind(prefix, 0) == 0; });
}

TEST(Faults, NoFaultGivesTheRunWithoutTheInjector) {
  const Outcome o = RunWithFault("", {}, 1.0, 1.05);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(o.rejected.empty()) << o.rejected.front();
  EXPECT_EQ(o.r.measurements_rejected, 0);
  EXPECT_EQ(o.r.encoder2_counts_rejected, 0);
  EXPECT_FALSE(o.left_tracking);
  EXPECT_LT(o.MaxErrorMm(1.0, 2.5), 0.03);
}

// The bounds below are the outcomes measured on this scenario (in
// docs/faults.md) with a margin; the fault-free run's largest error after
// 1 s is 0.016 mm.

// 60 ms without frames: the last sighting goes stale, the arm follows the
// announced segment, and tracks again as soon as frames return
TEST(Faults, DroppedFramesGoStaleThenThePredictionBridges) {
  const Outcome o = RunWithFault("{kind: frame_drop, start_s: 1.0, end_s: 1.06}", {}, 1.0, 1.06);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(Has(o.rejected, "stale")) << (o.rejected.empty() ? "none" : o.rejected.front());
  EXPECT_TRUE(o.left_tracking);
  EXPECT_GE(o.tracking_again_s, 1.06);
  EXPECT_LT(o.tracking_again_s, 1.06 + 0.01);
  // the follower coasts through: no hand-over to the joint law and back, which
  // cost 0.55 mm here (reacquisition.coast_s=0)
  EXPECT_LT(o.MaxErrorMm(1.0, 1.6), 0.03);  // measured 0.013
  EXPECT_LT(o.MaxErrorMm(1.6, 2.5), 0.03);  // measured 0.016
  const Outcome switched = RunWithFault("{kind: frame_drop, start_s: 1.0, end_s: 1.06}",
                                        {"controller.reacquisition.coast_s=0"}, 1.0, 1.06);
  EXPECT_GT(switched.MaxErrorMm(1.0, 1.6), 10 * o.MaxErrorMm(1.0, 1.6));
}

// 20 ms late for 0.1 s: late frames are stale on arrival and never steer
TEST(Faults, ALatencySpikeIsBridgedLikeADrop) {
  const Outcome o = RunWithFault("{kind: latency_spike, start_s: 1.0, end_s: 1.1, extra_latency_s: 0.02}", {}, 1.0, 1.1);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(Has(o.rejected, "stale"));
  EXPECT_GE(o.tracking_again_s, 1.1);
  EXPECT_LT(o.tracking_again_s, 1.1 + 0.03);
  EXPECT_LT(o.MaxErrorMm(1.0, 1.6), 0.03);  // measured 0.012 (0.75 with coast_s=0)
  EXPECT_LT(o.MaxErrorMm(1.6, 2.5), 0.03);  // measured 0.016
}

// a false spot 6 mm away in two frames: refused by the innovation gate, the
// arm runs as without it (with the gate off, the error is 4-7 times larger)
TEST(Faults, AFalseSpotIsRefusedByTheInnovationGate) {
  const std::string fault = "{kind: false_spot, start_s: 1.0, end_s: 1.0016, offset_m: [0.0, 0.006]}";
  const Outcome o = RunWithFault(fault, {}, 1.0, 1.0016);
  const Outcome none = RunWithFault("", {}, 1.0, 1.0016);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(Has(o.rejected, "outlier"));
  EXPECT_EQ(o.r.measurements_rejected, 2);
  EXPECT_FALSE(o.left_tracking);
  EXPECT_LT(o.MaxErrorMm(1.0, 1.3), none.MaxErrorMm(1.0, 1.3) + 0.005);
  const Outcome open = RunWithFault(fault, {"controller.gate.innovation_gate_m=0"}, 1.0, 1.0016);
  EXPECT_EQ(open.r.measurements_rejected, 0);
  EXPECT_GT(open.MaxErrorMm(1.0, 1.3), 3 * o.MaxErrorMm(1.0, 1.3));
}

// NaN centres for 10 ms: never reach Eq. (1); bridged like dropped frames
TEST(Faults, NanMeasurementsNeverReachTheLaw) {
  const Outcome o = RunWithFault("{kind: nan_measurement, start_s: 1.0, end_s: 1.01}", {}, 1.0, 1.01);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(Has(o.rejected, "non-finite"));
  EXPECT_GE(o.r.measurements_rejected, 12);
  EXPECT_LT(o.tracking_again_s, 1.01 + 0.01);
  EXPECT_LT(o.MaxErrorMm(1.0, 1.6), 0.03);  // measured 0.012 (0.49 with coast_s=0)
  EXPECT_LT(o.MaxErrorMm(1.6, 2.5), 0.03);  // measured 0.016
}

// saturated frames for 10 ms: no centre, misses; the loss law bridges them
TEST(Faults, SaturatedFramesAreMisses) {
  const Outcome o = RunWithFault("{kind: saturated_frame, start_s: 1.0, end_s: 1.01}", {}, 1.0, 1.01);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(o.left_tracking);
  EXPECT_LT(o.tracking_again_s, 1.01 + 0.01);
  EXPECT_LT(o.MaxErrorMm(1.0, 1.6), 0.03);  // measured 0.012
}

// a frozen image for 50 ms: the repeated centre is found out after a few
// frames and the follower coasts on the prediction; with the check off, Eq. (1)
// steers on the frozen offset (docs/faults.md)
TEST(Faults, AFrozenImageIsFoundOut) {
  const std::string fault = "{kind: frozen_frame, start_s: 1.0, end_s: 1.05}";
  const Outcome o = RunWithFault(fault, {}, 1.0, 1.05);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(Has(o.rejected, "frozen"));
  EXPECT_TRUE(o.left_tracking);
  EXPECT_LT(o.tracking_again_s, 1.05 + 0.01);
  EXPECT_LT(o.MaxErrorMm(1.0, 1.6), 0.03);  // measured 0.013
  EXPECT_LT(o.MaxErrorMm(1.6, 2.5), 0.03);
  const Outcome blind = RunWithFault(fault, {"controller.gate.frozen_after_frames=0"}, 1.0, 1.05);
  EXPECT_FALSE(blind.left_tracking);
  EXPECT_FALSE(Has(blind.rejected, "frozen"));
}

// the joint-2 count 40 counts (28 deg) off for 5 ms: held at the last
// plausible count; with the hold off, Eq. (1) uses the wrong elbow angle
TEST(Faults, AnEncoderGlitchIsHeld) {
  const std::string fault = "{kind: encoder_glitch, start_s: 1.0, end_s: 1.005, counts: 40}";
  const Outcome o = RunWithFault(fault, {}, 1.0, 1.005);
  const Outcome none = RunWithFault("", {}, 1.0, 1.005);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_GE(o.r.encoder2_counts_rejected, 6);
  EXPECT_FALSE(o.left_tracking);
  EXPECT_LT(o.MaxErrorMm(1.0, 1.3), none.MaxErrorMm(1.0, 1.3) + 0.005);
  const Outcome open = RunWithFault(fault, {"controller.gate.encoder2_max_held_ticks=0"}, 1.0, 1.005);
  EXPECT_EQ(open.r.encoder2_counts_rejected, 0);
  EXPECT_GT(open.MaxErrorMm(1.0, 1.3), 3 * o.MaxErrorMm(1.0, 1.3));
}

// joint 2's drive at 10 % of its torque for 0.3 s while the beam runs: the
// speed loop cannot follow and the beam is lost (6.6 mm); afterwards the arm
// tracks again
TEST(Faults, ATorqueSaturatedDriveRecovers) {
  const Outcome o = RunWithFault(
      "{kind: torque_saturation, start_s: 1.0, end_s: 1.3, joint: 2, torque_limit_fraction: 0.1}", {}, 1.0, 1.3);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_GT(o.MaxErrorMm(1.0, 1.3), 3.0);
  EXPECT_GE(o.tracking_again_s, 1.3);
  EXPECT_LT(o.tracking_again_s, 1.3 + 0.2);  // measured 1.355
  EXPECT_LT(o.MaxErrorMm(2.0, 2.5), 0.15);   // measured 0.076
}

// joint 1 seized for 0.2 s: the beam runs off the sensor. With no joint-1
// encoder the controller dead-reckons theta1 from the speed it sends, which
// the seized joint did not turn: its estimate is off by what it sent, too far
// for the search to find the beam, and the arm comes to a safe stop
TEST(Faults, AStuckJointOneEndsInASafeStop) {
  const Outcome o = RunWithFault("{kind: stuck_joint, start_s: 1.0, end_s: 1.2, joint: 1}", {"duration_s=8"}, 1.0, 1.2);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_TRUE(o.left_tracking);
  EXPECT_GT(o.MaxErrorMm(1.0, 1.2), 5.0);
  EXPECT_TRUE(o.HasEvent("mode", "heading_to_target -> searching"));
  EXPECT_TRUE(o.HasEvent("mode", "searching -> safe_stop"));
  const LoopSample& last = o.r.samples.back();
  EXPECT_EQ(last.mode, control::SupervisorMode::kSafeStop);
  EXPECT_LT(std::hypot(last.qd1_motion_rad_s, last.qd2_motion_rad_s), 1e-6);
}

// joint 2 seized for 0.2 s: its encoder sees it, so theta2 stays right; the
// beam is lost and found again once the joint frees
TEST(Faults, AStuckJointTwoIsCaughtUpWith) {
  const Outcome o = RunWithFault("{kind: stuck_joint, start_s: 1.0, end_s: 1.2, joint: 2}", {}, 1.0, 1.2);
  EXPECT_TRUE(o.commands_ok);
  EXPECT_GT(o.MaxErrorMm(1.0, 1.2), 5.0);
  EXPECT_GE(o.tracking_again_s, 1.2);
  EXPECT_LT(o.tracking_again_s, 1.2 + 1.0);
  EXPECT_LT(o.MaxErrorMm(2.2, 2.5), 0.35);  // measured 0.22: still settling 1 s after
}

TEST(Faults, BadFaultsNameTheirKey) {
  auto error_of = [](const std::string& fault) -> std::string {
    try {
      LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/tracking_loss.yaml", {"faults=[" + fault + "]"});
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("{kind: gremlins, start_s: 1, end_s: 2}").find("faults[0]: kind: unknown fault 'gremlins'"),
            std::string::npos) << error_of("{kind: gremlins, start_s: 1, end_s: 2}");
  EXPECT_NE(error_of("{kind: frame_drop, start_s: 2, end_s: 1}").find("faults[0]: end_s: must be after start_s"),
            std::string::npos);
  EXPECT_NE(error_of("{kind: stuck_joint, start_s: 1, end_s: 2, joint: 3}").find("faults[0]: joint: 1 or 2"), std::string::npos);
  EXPECT_NE(error_of("{kind: frame_drop, start_s: 1, end_s: 2, when: now}").find("when"), std::string::npos);
}

}  // namespace
}  // namespace beamguide::sim
