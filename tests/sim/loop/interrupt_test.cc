// A run stopped early by its interrupt flag returns what it simulated, with an
// "interrupted" event last and no event it did not reach.
#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_folder.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

TEST(Interrupt, TheRunStopsAtTheFlagAndKeepsWhatRan) {
  // the impulse at 0.5 s of a 3 s run; a second one at 2.5 s the run never reaches
  const Scenario s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/impulse_endpoint.yaml",
                                  {"disturbances=[{type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.08], frame: tool}, "
                                   "{type: impulse, time_s: 2.5, impulse_n_s: [0.0, 0.08], frame: tool}]"});
  std::atomic<bool> stop{false};
  // progress reports every 1/20 of the run or so: the flag goes up at the first past 40 %
  double raised_at_s = -1.0;
  const RunResult r = RunScenario(s, [&](double f) {
    if (f >= 0.4 && !stop) {
      stop = true;
      raised_at_s = f * s.duration_s;
    }
  }, {}, nullptr, &stop);
  ASSERT_TRUE(r.interrupted);
  ASSERT_GT(raised_at_s, 1.1);
  // the tick after the one that raised it does not run
  EXPECT_NEAR(r.timing.simulated_s, raised_at_s + s.control_period_s, 1e-9);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LT(r.samples.back().time_s, r.timing.simulated_s);
  EXPECT_GT(r.samples.back().time_s, r.timing.simulated_s - 2 * s.log.decimate * s.control_period_s);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().kind, "interrupted");
  int disturbances = 0;
  for (const LoopEvent& e : r.events) {
    EXPECT_LE(e.time_s, r.timing.simulated_s) << e.kind << ": " << e.detail;
    disturbances += e.kind == "disturbance";
  }
  EXPECT_EQ(disturbances, 1);  // 0.5 s happened, 2.5 s did not
  // the impulse at 0.5 s was felt and measured in what ran
  const RunMetrics m = ComputeMetrics(s, r);
  EXPECT_GT(m.max_error_mm, 0.1);
  const std::string metrics = MetricsJson(s, r, m);
  EXPECT_NE(metrics.find("\"complete\": false"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"interrupted_at_s\": " + std::to_string(r.timing.simulated_s).substr(0, 4)), std::string::npos)
      << metrics;
}

TEST(Interrupt, AFlagThatStaysDownChangesNothing) {
  const Scenario s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/impulse_endpoint.yaml", {"duration_s=0.8"});
  std::atomic<bool> stop{false};
  const RunResult with = RunScenario(s, {}, {}, nullptr, &stop);
  const RunResult without = RunScenario(s);
  EXPECT_FALSE(with.interrupted);
  ASSERT_EQ(with.samples.size(), without.samples.size());
  EXPECT_EQ(with.samples.back().true_y_m, without.samples.back().true_y_m);
  EXPECT_DOUBLE_EQ(with.timing.simulated_s, 0.8);
  EXPECT_NE(MetricsJson(s, with, ComputeMetrics(s, with)).find("\"complete\": true"), std::string::npos);
}

}  // namespace
}  // namespace beamguide::sim
