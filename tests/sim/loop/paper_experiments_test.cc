// The paper's experiments, image in the loop, held to the bounds of the
// paper's table (sim/loop/paper_table.h): one test per experiment runs the
// runs it reads and checks every bounded measure, so a run key or a bound is
// written only in the table. What the runs measure today:
// `beamguide paper --out DIR` (DIR/report.md, DIR/summary.json).
//
// The hand-written tests below check mechanisms beside the table; each prints
// what it measured as "[ measured ]" lines:
//   build/release/tests/sim/loop/sim_loop_test --gtest_filter='PaperMechanisms.*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <set>
#include <string>
#include <thread>

#include "beamguide/control/supervisor.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/paper.h"
#include "beamguide/sim/loop/paper_facts.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

const std::string kScenarios = BEAMGUIDE_SCENARIOS;

Scenario Load(PaperRunId id, const std::vector<std::string>& overrides = {}) {
  return LoadScenario(kScenarios + "/" + PaperScenarioFile(id), overrides);
}

void PrintMeasured(const std::string& what, double value, const std::string& unit = "") {
  std::printf("[ measured ] %s: %.4g%s\n", what.c_str(), value, unit.empty() ? "" : (" " + unit).c_str());
}

class PaperExperiment : public ::testing::TestWithParam<std::size_t> {};

TEST_P(PaperExperiment, MeetsTheBoundsOfThePaperTable) {
  const auto& experiment = PaperTable()[GetParam()];
  std::vector<PaperRun> runs = PaperRuns(kScenarios, RunsOf(experiment));
  RunPaper(runs, "", static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  int checked = 0;
  for (const auto& row : experiment.rows) {
    for (const auto& m : row.measures) {
      if (!m.bound.bounded()) continue;
      const double v = m.value(runs);
      EXPECT_TRUE(m.bound.Holds(v)) << m.name << " = " << v << ", expected " << m.bound.ToString() << " ("
                                    << m.bound.why << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 0) << experiment.key << " asserts nothing";
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperExperiment, ::testing::Range<std::size_t>(0, PaperTable().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) { return PaperTable()[info.param].key; });

// The table itself: every cell has one {} per measure, every {fact} exists in
// the loaded scenarios, every summary key is used once, every run is read.
TEST(PaperTable, IsConsistent) {
  const std::vector<PaperRun> loaded = PaperRuns(kScenarios);
  const PaperFacts facts = CollectPaperFacts(loaded);
  std::set<std::string> keys;
  std::set<PaperRunId> read;
  const std::regex placeholder("\\{\\}");
  for (const auto& e : PaperTable()) {
    EXPECT_NO_THROW(FillFacts(e.title, facts)) << e.title;
    for (const auto& row : e.rows) {
      EXPECT_NO_THROW(FillFacts(row.quantity, facts)) << row.quantity;
      if (!row.quantity.empty()) {
        const auto holes = std::distance(std::sregex_iterator(row.cell.begin(), row.cell.end(), placeholder),
                                         std::sregex_iterator());
        EXPECT_EQ(static_cast<std::size_t>(holes), row.measures.size()) << row.quantity;
      }
      for (const auto& m : row.measures) {
        ASSERT_TRUE(m.value) << m.name;
        read.insert(m.runs.begin(), m.runs.end());
        if (!m.summary_key.empty()) {
          EXPECT_TRUE(keys.insert(e.key + "/" + m.summary_key).second) << m.summary_key;
        }
      }
    }
  }
  EXPECT_EQ(read.size(), AllPaperRuns().size());
  EXPECT_THROW(FillFacts("{no_such_fact}", facts), std::logic_error);
}

// Before the impulse nothing moves: the stiction dither is ramped in, so its
// start does not kick the motor; switched on at full amplitude it does (a sine
// started at full amplitude has a mean over its first half period).
TEST(PaperMechanisms, TheDitherStartsWithoutAKick) {
  auto worst_mm = [](const Scenario& s) {
    double worst = 0.0;
    for (const auto& row : RunScenario(s).samples) worst = std::max(worst, std::fabs(row.true_y_m) * 1e3);
    return worst;
  };
  const double ramped = worst_mm(Load(PaperRunId::kImpulseEndpoint, {"duration_s=0.48"}));
  const double kicked =
      worst_mm(Load(PaperRunId::kImpulseEndpoint, {"duration_s=0.48", "controller.follower.dither_ramp_s=0"}));
  PrintMeasured("before the impulse, dither ramped in", ramped, "mm");
  PrintMeasured("before the impulse, dither switched on", kicked, "mm");
  EXPECT_LT(ramped, 0.01);
  EXPECT_GT(kicked, 0.05);
}

// While the beam is lost, Eq. (2) runs on the coarse theta2 (paper: 512
// counts, 4.6 mm at the tip a count). Read between the encoder's edges it
// arrives within 0.5 mm of the announced target without chattering; read at
// the count centre with the same tolerance it chatters and stays millimetres away.
TEST(PaperMechanisms, CoarseEncoderFallbackArrivesWithoutChatter) {
  struct Arrival {
    double worst_mm = 0.0;
    int reversals = 0;
  };
  auto run = [](bool interpolate) {
    const Scenario s = Load(PaperRunId::kReacquisition,
                            {std::string("controller.theta2_interpolation=") + (interpolate ? "true" : "false")});
    const RunResult r = RunScenario(s);
    Arrival a;
    double previous = 0.0;
    for (const auto& row : r.samples) {
      if (row.mode != control::SupervisorMode::kHeadingToTarget) continue;  // the paper's lost phase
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
  PrintMeasured("between the edges: worst distance to the target", fine.worst_mm, "mm");
  PrintMeasured("between the edges: speed reversals", fine.reversals);
  PrintMeasured("count centre: worst distance to the target", coarse.worst_mm, "mm");
  PrintMeasured("count centre: speed reversals", coarse.reversals);
  EXPECT_LT(fine.worst_mm, 0.5);
  EXPECT_LT(fine.reversals, 3);
  EXPECT_GT(coarse.reversals, 50);
  EXPECT_GT(coarse.worst_mm, 1.0);
}

// The smooth move of the tolerance run (0.5 m/s^2 ramps): the model-inverse
// feed-forward of the flexible axis halves the transient.
TEST(PaperMechanisms, ModelInverseFeedForwardHalvesTheRampTransients) {
  const Scenario with = Load(PaperRunId::kToleranceEndpoint);
  const Scenario without = Load(PaperRunId::kToleranceEndpoint, {"controller.follower.feedforward_inverse_mode_hz=0"});
  const double with_mm = ComputeMetrics(with, RunScenario(with)).max_error_mm;
  const double without_mm = ComputeMetrics(without, RunScenario(without)).max_error_mm;
  PrintMeasured("max error with the model-inverse feed-forward", with_mm, "mm");
  PrintMeasured("max error without it", without_mm, "mm");
  EXPECT_LT(with_mm, 0.8);
  EXPECT_GT(without_mm, 1.2);
}

}  // namespace
}  // namespace beamguide::sim
