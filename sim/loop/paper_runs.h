// The runs of `beamguide paper`: the paper's section-4 experiments (and the
// tolerance claim of section 2), each with joint and with endpoint control.
// A run is named by its id in code and by its key on disk; the key is written
// only in paper_runs.cc.
#pragma once

#include <string>
#include <vector>

#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {

enum class PaperRunId {
  kImpulseJoint,
  kImpulseEndpoint,
  kLoadJoint,
  kLoadEndpoint,
  kTrackingPaperAlong,
  kTrackingPaperAcross,
  kTrackingImprovedAlong,
  kTrackingImprovedAcross,
  kReacquisition,
  kToleranceJoint,
  kToleranceEndpoint,
};

// Every run, in the order `beamguide paper` runs them.
const std::vector<PaperRunId>& AllPaperRuns();

// The run's folder name under --out, e.g. "impulse_joint".
const std::string& PaperRunKey(PaperRunId id);

// Its scenario file: <key>.yaml in the scenario folder.
std::string PaperScenarioFile(PaperRunId id);

struct PaperRun {
  PaperRunId id = PaperRunId::kImpulseJoint;
  std::string key;       // PaperRunKey(id)
  std::string scenario;  // path of the scenario file
  Scenario loaded;
  RunMetrics metrics;
  double wall_s = 0.0;
};

// Loads `ids` (default: every run) from `scenario_dir` and checks every
// block, so all configuration errors surface before any run.
std::vector<PaperRun> PaperRuns(const std::string& scenario_dir, const std::vector<PaperRunId>& ids = AllPaperRuns());

// The run `id` of `runs`; throws std::logic_error if it is not there.
const PaperRun& FindPaperRun(const std::vector<PaperRun>& runs, PaperRunId id);

}  // namespace beamguide::sim
