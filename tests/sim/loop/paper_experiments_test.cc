// The paper's four experiments, image in the loop, asserted against the
// paper's numbers (and, where beamguide does not reach the target,
// against what it measures, stated beside the target).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "beamguide/control/kinematics.h"
#include "beamguide/control/supervisor.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/paper.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

RunMetrics RunPaperScenario(const std::string& name) {
  const Scenario s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/" + name + ".yaml");
  return ComputeMetrics(s, RunScenario(s));
}

// Section 4.1: joint control rings for about the paper's 1.2 s (measured
// 1.14 s); endpoint control settles faster by more than the paper's ratio
// 1.2 / 0.75 = 1.6 (measured 0.38 s, ratio 3.0) and ends without the
// backlash's steady error (measured 0.0000 mm against 0.024 mm).
TEST(PaperExperiments, ImpulseEndpointSettlesFasterThanJointControl) {
  const RunMetrics joint = RunPaperScenario("impulse_joint");
  const RunMetrics endpoint = RunPaperScenario("impulse_endpoint");
  EXPECT_GT(joint.settle_time_s, 1.0);
  EXPECT_LT(joint.settle_time_s, 1.4);
  ASSERT_TRUE(std::isfinite(endpoint.settle_time_s));
  EXPECT_GE(joint.settle_time_s / endpoint.settle_time_s, 1.6);
  EXPECT_LT(endpoint.steady_error_mm, 0.02);
  // and no limit cycle hides behind that mean (a dither smaller than the
  // backlash left a 2.7 Hz cycle of 0.03 mm RMS; measured 0.0001 mm)
  EXPECT_LT(endpoint.steady_vibration_mm, 0.01);
  EXPECT_GT(joint.max_error_mm, 0.2);  // the impulse really moved the tip
}

// Before the impulse nothing moves: the stiction dither is ramped in, so its
// start does not kick the motor (switched on at full amplitude it dipped the
// tip by 0.13 mm; measured 0.0003 mm).
TEST(PaperExperiments, TheDitherStartsWithoutAKick) {
  const Scenario s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/impulse_endpoint.yaml", {"duration_s=0.48"});
  double worst_mm = 0.0;
  for (const auto& row : RunScenario(s).samples) worst_mm = std::max(worst_mm, std::fabs(row.true_y_m) * 1e3);
  EXPECT_LT(worst_mm, 0.01);
}

// Section 4.2: 5 N along the flexible axis. Joint control: 0.6 +- 0.1 mm
// (measured 0.68: link 0.60, half the backlash 0.04, gear 0.03). Endpoint
// control pulls the tip back under 0.05 mm (measured 0.0000 mm at 2.5-3 s).
TEST(PaperExperiments, ConstantLoadIsCancelledByEndpointControl) {
  const RunMetrics joint = RunPaperScenario("load_joint");
  const RunMetrics endpoint = RunPaperScenario("load_endpoint");
  EXPECT_NEAR(joint.steady_error_mm, 0.6, 0.1);
  EXPECT_LT(endpoint.steady_error_mm, 0.05);
  EXPECT_LT(endpoint.steady_vibration_mm, 0.01);  // measured 0.0004 mm
}

// Section 4.3: the beam accelerates to 0.1 m/s. The 1987 proportional law
// along link 2: about 1 to 3 mm while accelerating (measured 1.17) and 0.3 to
// 0.7 mm at constant speed (measured 0.66 lag, 0.68 RMS; paper: 2 and
// 0.5 mm). The improved law (integral + announced velocity as feed-forward,
// with the flexible-axis compensator designed on the measured response)
// stays under the 0.05 mm at constant speed in both directions, lag
// and RMS alike (measured RMS 0.006 along, 0.018 across; before the design
// the 3.3 Hz ringing left 0.20 and 0.46 mm).
TEST(PaperExperiments, TrackingTheMovingBeam) {
  const RunMetrics paper = RunPaperScenario("tracking_paper_along");
  EXPECT_GT(paper.peak_error_accel_mm, 1.0);
  EXPECT_LT(paper.peak_error_accel_mm, 3.0);
  EXPECT_GT(paper.lag_constant_mm, 0.3);
  EXPECT_LT(paper.lag_constant_mm, 0.7);
  EXPECT_EQ(paper.losses, 0);
  for (const char* name : {"tracking_improved_along", "tracking_improved_across"}) {
    const RunMetrics improved = RunPaperScenario(name);
    EXPECT_LT(improved.lag_constant_mm, 0.05) << name;
    EXPECT_LT(improved.rms_error_constant_mm, 0.05) << name;
    EXPECT_EQ(improved.losses, 0) << name;
  }
}

// Section 4.4: the beam is cut during a move; the arm carries on through
// Eq. (2) with the coarse theta2 and estimated theta1, the beam is found at
// the final location and endpoint control ends within 0.1 mm (measured 0.033).
TEST(PaperExperiments, ReacquiresTheBeamAndEndsOnTarget) {
  const RunMetrics m = RunPaperScenario("reacquisition");
  EXPECT_EQ(m.losses, 1);
  EXPECT_TRUE(m.reacquired);
  EXPECT_NEAR(m.lost_at_s, 0.8, 0.01);      // the interruption starts at 0.8 s
  EXPECT_GE(m.reacquired_at_s, 2.6);        // and ends at 2.6 s
  EXPECT_LT(m.reacquired_at_s, 2.7);
  EXPECT_LT(m.final_error_mm, 0.1);
}

// Section 2: links 1 mm long and joint 2's zero 0.5 deg off. Joint control
// misses by what the geometry predicts (measured 5.63 mm against 5.63 mm);
// endpoint control does not care: within 0.1 mm (measured 0.026 mm).
TEST(PaperExperiments, ToleranceErrorsHurtJointControlOnly) {
  const Scenario joint = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/tolerance_joint.yaml");
  const double predicted_mm = PredictedToleranceMiss(joint) * 1e3;
  const RunMetrics jm = ComputeMetrics(joint, RunScenario(joint));
  EXPECT_NEAR(jm.final_error_mm, predicted_mm, 0.05 * predicted_mm);
  EXPECT_LT(RunPaperScenario("tolerance_endpoint").final_error_mm, 0.1);
}

// While the beam is lost, Eq. (2) runs on the coarse 512-count theta2 (4.6 mm
// at the tip a count). Read between the encoder's edges it arrives within
// 0.5 mm of the announced target without chattering (measured 0-0.3 mm, no
// speed reversal); read at the count centre with the same 0.2 mm tolerance it
// chatters (hundreds of reversals) and stays millimetres away.
TEST(PaperExperiments, CoarseEncoderFallbackArrivesWithoutChatter) {
  struct Arrival {
    double worst_mm = 0.0;
    int reversals = 0;
  };
  auto run = [](bool interpolate) {
    const Scenario s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/reacquisition.yaml",
                                    {std::string("controller.theta2_interpolation=") + (interpolate ? "true" : "false")});
    const RunResult r = RunScenario(s);
    Arrival a;
    double previous = 0.0;
    for (const auto& row : r.samples) {
      if (row.mode != control::SupervisorMode::kLost) continue;
      if (row.time_s > 2.3) {  // the interruption ends at 2.6 s; the move ends ~2.0 s
        a.worst_mm = std::max(a.worst_mm, 1e3 * std::hypot(row.tip_x_m - row.target_x_m, row.tip_y_m - row.target_y_m));
      }
      const double qd2_ref = row.qd2_motion_rad_s + row.qd2_dither_rad_s;  // what the drive gets
      if (previous * qd2_ref < 0.0 && std::fabs(qd2_ref - previous) > 0.01) ++a.reversals;
      previous = qd2_ref;
    }
    return a;
  };
  const Arrival fine = run(true);
  const Arrival coarse = run(false);
  EXPECT_LT(fine.worst_mm, 0.5);
  EXPECT_LT(fine.reversals, 3);
  EXPECT_GT(coarse.reversals, 50);
  EXPECT_GT(coarse.worst_mm, 1.0);
}

// The smooth move of the tolerance run (0.5 m/s^2 ramps): the model-inverse
// feed-forward of the flexible axis halves the transient (measured 0.64 mm
// against 1.6 mm without it).
TEST(PaperExperiments, ModelInverseFeedForwardHalvesTheRampTransients) {
  const std::string file = std::string(BEAMGUIDE_SCENARIOS) + "/tolerance_endpoint.yaml";
  const Scenario with = LoadScenario(file);
  const Scenario without = LoadScenario(file, {"controller.follower.feedforward_inverse_mode_hz=0"});
  const double with_mm = ComputeMetrics(with, RunScenario(with)).max_error_mm;
  const double without_mm = ComputeMetrics(without, RunScenario(without)).max_error_mm;
  EXPECT_LT(with_mm, 0.8);
  EXPECT_GT(without_mm, 1.2);
}

}  // namespace
}  // namespace beamguide::sim
