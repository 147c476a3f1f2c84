// The paper's experiments (Koren & Shoham 1987, section 4), each run with
// joint control and with endpoint control, and the numbers of "paper vs
// beamguide".
#pragma once

#include <string>
#include <vector>

#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {

struct PaperRun {
  std::string key;       // folder name, e.g. "impulse_joint"
  std::string scenario;  // file in the scenario folder
  Scenario loaded;
  RunMetrics metrics;
  double wall_s = 0.0;
};

// The runs of `beamguide paper`, in order.
std::vector<PaperRun> PaperRuns(const std::string& scenario_dir);

// Runs them (on up to `threads` threads) and writes each run folder under `out`.
void RunPaper(std::vector<PaperRun>& runs, const std::string& out, int threads, bool plots);

// summary.json (the schema) and report.md ("paper vs beamguide").
std::string PaperSummaryJson(const std::vector<PaperRun>& runs, double realtime_factor);
std::string PaperReportMarkdown(const std::vector<PaperRun>& runs, double realtime_factor, double wall_s);

// Predicted miss of joint control from the tolerance scenario's geometry errors (m).
double PredictedToleranceMiss(const Scenario& joint_scenario);

}  // namespace beamguide::sim
