// Loss and re-acquisition beyond the paper's case (docs/reacquisition.md):
// prediction through gaps, search, safe stop, at each announcement level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "beamguide/control/supervisor.h"
#include "beamguide/control/search_pattern.h"
#include "beamguide/sim/loop/announcements.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

using control::SupervisorMode;
const std::string kScenarios = BEAMGUIDE_SCENARIOS;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LoopRun {
  Scenario scenario;
  RunResult result;
  RunMetrics metrics;
};

LoopRun RunFile(const std::string& file, const std::vector<std::string>& overrides = {}) {
  LoopRun r;
  r.scenario = LoadScenario(kScenarios + "/" + file, overrides);
  r.result = RunScenario(r.scenario);
  r.metrics = ComputeMetrics(r.scenario, r.result);
  return r;
}

// One interruption of the beam as the run lived it.
struct Gap {
  double off_s = kNaN, on_s = kNaN;
  double tracking_s = kNaN;  // first switch into tracking after the beam came back
  double worst_mm = 0.0;     // worst |e| from the beam going off to tracking again
};

std::vector<Gap> Gaps(const RunResult& r) {
  std::vector<Gap> gaps;
  for (const auto& e : r.events) {
    if (e.kind == "beam_off") gaps.push_back({e.time_s});
    if (e.kind == "beam_on" && !gaps.empty()) gaps.back().on_s = e.time_s;
    if (e.kind == "mode" && e.to_mode == SupervisorMode::kTracking && !gaps.empty() &&
        std::isnan(gaps.back().tracking_s) && e.time_s >= gaps.back().on_s) {
      gaps.back().tracking_s = e.time_s;
    }
  }
  for (Gap& g : gaps) {
    const double until = std::isnan(g.tracking_s) ? 1e9 : g.tracking_s;
    for (const auto& row : r.samples) {
      if (row.time_s >= g.off_s && row.time_s <= until) {
        g.worst_mm = std::max(g.worst_mm, 1e3 * std::hypot(row.true_x_m, row.true_y_m));
      }
    }
  }
  return gaps;
}

double FirstEvent(const RunResult& r, SupervisorMode to) {
  for (const auto& e : r.events) {
    if (e.kind == "mode" && e.to_mode == to) return e.time_s;
  }
  return kNaN;
}

void Print(const char* what, double value, const char* unit) { std::printf("  [measured] %s: %.4g %s\n", what, value, unit); }

// The case: the circle at 0.15 m/s, gaps of 0.1 s and 0.6 s. With
// the current segment announced the arm is on the beam when it comes back.
TEST(Reacquisition, CircleWithTheSegmentAnnouncedTracksAgainAtOnce) {
  const LoopRun run = RunFile("circle_gaps.yaml");
  const std::vector<Gap> gaps = Gaps(run.result);
  ASSERT_EQ(gaps.size(), 2u);
  for (const Gap& g : gaps) {
    Print("beam back on to tracking", 1e3 * (g.tracking_s - g.on_s), "ms");
    Print("worst error in the gap", g.worst_mm, "mm");
    EXPECT_LE(g.tracking_s - g.on_s, 0.05);
  }
  EXPECT_LE(gaps[0].worst_mm, 2.0);  // the 0.1 s gap
  EXPECT_LE(gaps[1].worst_mm, 3.0);  // the 0.6 s gap (the drift of theta1 dead-reckoned through the deceleration)
  EXPECT_NEAR(run.metrics.time_without_tracking_s, 0.1 + 0.6, 0.02);
}

// Nothing announced: the predictor's arc carries the arm through the 0.1 s gap.
TEST(Reacquisition, CircleWithNothingAnnouncedPredictsFromTheSightings) {
  const LoopRun run = RunFile("circle_gaps_none.yaml");
  const std::vector<Gap> gaps = Gaps(run.result);
  ASSERT_GE(gaps.size(), 2u);
  Print("0.1 s gap: beam back on to tracking", 1e3 * (gaps[0].tracking_s - gaps[0].on_s), "ms");
  Print("0.1 s gap: worst error", gaps[0].worst_mm, "mm");
  EXPECT_LE(gaps[0].tracking_s - gaps[0].on_s, 0.1);
  EXPECT_LE(gaps[0].worst_mm, 2.0);
  // the 0.6 s gap: the beam decelerates to the circle's end unseen; found on its return all the same
  Print("0.6 s gap: beam back on to tracking", 1e3 * (gaps[1].tracking_s - gaps[1].on_s), "ms");
  EXPECT_LE(gaps[1].tracking_s - gaps[1].on_s, 0.1);
  // the follower's feed-forward is the velocity seen: tracking stays as good as announced
  EXPECT_LT(run.metrics.final_error_mm, 0.1);
}

// The paper's announcement on the same circle: the arm heads for the end point
// while the beam goes on around, and is found again only after the second gap.
TEST(Reacquisition, CircleWithTheFinalLocationOnlyIsLostForLong) {
  const LoopRun run = RunFile("circle_gaps.yaml", {"guidance.announce=final"});
  Print("paper: time without tracking", run.metrics.time_without_tracking_s, "s");
  Print("paper: beam back on to tracking (longest)", run.metrics.return_to_tracking_s, "s");
  EXPECT_GT(run.metrics.time_without_tracking_s, 1.1);
  EXPECT_GT(run.metrics.return_to_tracking_s, 1.0);  // the first gap's beam, back at 1.0 s
  EXPECT_GT(run.metrics.max_error_untracked_mm, 50.0);
}

// The beam comes back 20 mm from the announced target: the search finds it.
TEST(Reacquisition, ABeamAwayFromTheTargetIsFoundByTheSearch) {
  const LoopRun run = RunFile("reacquisition_displaced.yaml");
  const double search = FirstEvent(run.result, SupervisorMode::kSearching);
  const double found = FirstEvent(run.result, SupervisorMode::kReacquiring);
  ASSERT_FALSE(std::isnan(search));
  Print("search to found", found - search, "s");
  Print("search path", run.metrics.search_path_m, "m");
  Print("time without tracking", run.metrics.time_without_tracking_s, "s");
  EXPECT_LE(found - search, 2.0);
  EXPECT_GT(run.metrics.search_path_m, 0.1);  // it did move: 20 mm is two rows out
  EXPECT_TRUE(run.metrics.reacquired);
  EXPECT_LT(run.metrics.final_error_mm, 0.1);
  EXPECT_LT(run.metrics.safe_stop_at_s, 0.0);
}

// A beam that never comes back: a safe stop when the search is over, within
// the stated bound (docs/reacquisition.md), with an event.
TEST(Reacquisition, ABeamThatNeverReturnsEndsInASafeStop) {
  const LoopRun run = RunFile("reacquisition_never.yaml");
  const double stop = run.metrics.safe_stop_at_s;
  Print("safe stop at", stop, "s");
  Print("search path", run.metrics.search_path_m, "m");
  ASSERT_GT(stop, 0.0);
  const auto& j = run.scenario.controller.joint;
  const auto& rq = run.scenario.controller.reacquisition;
  const double pattern_s =
      control::SearchPattern(rq.search, SensorModelOf(run.scenario.sensor), Eigen::Vector2d::Zero(), 0.0).duration_s();
  // the loss at 0.8 s + the rest of the 0.15 m move at cruise and its stop + wait + the pattern
  const double bound = 0.8 + 0.15 / j.max_tool_speed_m_s + j.max_tool_speed_m_s / j.max_tool_accel_m_s2 +
                       rq.search_wait_s + pattern_s;
  Print("stated bound", bound, "s");
  EXPECT_LT(stop, bound);
  EXPECT_GT(run.metrics.search_path_m, 0.3);
  // at rest after it
  const LoopSample& last = run.result.samples.back();
  EXPECT_EQ(last.mode, SupervisorMode::kSafeStop);
  EXPECT_LT(std::hypot(last.qd1_motion_rad_s, last.qd2_motion_rad_s), 1e-6);
}

// A 0.1 s loss in the paper's tracking test (0.1 m/s) and a 0.35 s one over a
// square's corner. With nothing announced the loss at the corner is seen as
// a beam at 0.05 m/s: the prediction runs on for its 0.15 s horizon (7.5 mm)
// while the beam stops 2.5 mm on, and stops there; the beam, back 5 mm
// away, is still in view.
TEST(Reacquisition, LossesDuringAVelocityStepAndAtACorner) {
  for (const char* announce : {"segment", "none"}) {
    for (const char* file : {"tracking_loss.yaml", "square_corner_loss.yaml"}) {
      const LoopRun run = RunFile(file, {std::string("guidance.announce=") + announce});
      const std::vector<Gap> gaps = Gaps(run.result);
      ASSERT_EQ(gaps.size(), 1u);
      std::printf("  %s, announce %s:\n", file, announce);
      Print("beam back on to tracking", 1e3 * (gaps[0].tracking_s - gaps[0].on_s), "ms");
      Print("worst error", gaps[0].worst_mm, "mm");
      EXPECT_LE(gaps[0].tracking_s - gaps[0].on_s, 0.05) << file << " " << announce;
      const bool corner_unannounced = std::string(file) == "square_corner_loss.yaml" && std::string(announce) == "none";
      EXPECT_LE(gaps[0].worst_mm, corner_unannounced ? 8.0 : 2.0) << file << " " << announce;
    }
  }
}

// A short cut on a straight line is coasted by Eq. (1) (no hand-over to the joint
// law and back); one on a curve is not: there the drives' speed loops lag, and only
// the joint law's position feedback makes that up while the beam is unseen.
TEST(Reacquisition, AStraightCutIsCoastedACurveIsNot) {
  const struct {
    const char* what;
    const char* file;
    const char* other_choice;  // the law the default does not take here
    double bound_mm;           // the default's worst error (measured 0.017 and 0.06 mm)
    double other_factor;       // how much worse the other choice is, at least
  } cases[] = {
      {"straight cut (coasted; other: joint law)", "tracking_loss.yaml", "controller.reacquisition.coast_s=0", 0.03, 5},
      {"0.1 s cut on a circle (joint law; other: coasted)", "circle_one_gap.yaml",
       "controller.reacquisition.coast_max_accel_m_s2=100", 0.15, 3},
  };
  for (const auto& c : cases) {
    const std::vector<Gap> chosen = Gaps(RunFile(c.file).result);
    const std::vector<Gap> other = Gaps(RunFile(c.file, {c.other_choice}).result);
    ASSERT_FALSE(chosen.empty() || other.empty()) << c.file;
    std::printf("  %s:\n", c.what);
    Print("worst error, default", chosen[0].worst_mm, "mm");
    Print("worst error, the other choice", other[0].worst_mm, "mm");
    EXPECT_LT(chosen[0].worst_mm, c.bound_mm) << c.file;
    EXPECT_GT(other[0].worst_mm, c.other_factor * chosen[0].worst_mm) << c.file;
  }
}

// With integral action on both axes a straight cut is still coasted and
// costs a fraction of what the joint law costs (measured 0.048 mm against
// 0.27 mm at ki 40 /s^2, from the loss to tracking again).
TEST(Reacquisition, ACoastWorksWithIntegralAction) {
  const std::vector<std::string> ki = {"controller.follower.ki_x_per_s2=40", "controller.follower.ki_y_per_s2=40"};
  std::vector<std::string> joint_law = ki;
  joint_law.push_back("controller.reacquisition.coast_s=0");
  const std::vector<Gap> coasted = Gaps(RunFile("tracking_loss.yaml", ki).result);
  const std::vector<Gap> handed_over = Gaps(RunFile("tracking_loss.yaml", joint_law).result);
  ASSERT_FALSE(coasted.empty() || handed_over.empty());
  Print("worst error in the cut, coasted", coasted[0].worst_mm, "mm");
  Print("worst error in the cut, joint law", handed_over[0].worst_mm, "mm");
  EXPECT_LT(coasted[0].worst_mm, 0.1);
  EXPECT_GT(handed_over[0].worst_mm, 4.0 * coasted[0].worst_mm);
}

// The paper's own case keeps its numbers: the new levels add, they do not change it.
TEST(Reacquisition, ThePaperCaseIsUnchanged) {
  const LoopRun run = RunFile("reacquisition.yaml");
  Print("final error", run.metrics.final_error_mm, "mm");
  EXPECT_LT(run.metrics.final_error_mm, 0.01);
  EXPECT_NEAR(run.metrics.reacquired_at_s, 2.604, 0.002);
  EXPECT_TRUE(std::isnan(FirstEvent(run.result, SupervisorMode::kSearching)));
  EXPECT_TRUE(std::isnan(FirstEvent(run.result, SupervisorMode::kPredicting)));
}

TEST(Reacquisition, BadKeysNameThemselves) {
  auto error_of = [](const std::vector<std::string>& overrides) {
    try {
      LoadScenario(kScenarios + "/circle_gaps.yaml", overrides);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({"guidance.announce=all"}).find("guidance.announce"), std::string::npos);
  EXPECT_NE(error_of({"controller.reacquisition.search.speed_m_s=0.5"}).find("search.speed_m_s"), std::string::npos);
  EXPECT_NE(error_of({"controller.reacquisition.prediction_horizon_s=-1"}).find("prediction_horizon_s"),
            std::string::npos);
}

}  // namespace
}  // namespace beamguide::sim
