#include "beamguide/sim/loop/paper_runs.h"

#include <stdexcept>
#include <utility>

#include "beamguide/sim/loop/closed_loop.h"

namespace beamguide::sim {

namespace {

struct RunName {
  PaperRunId id;
  std::string key;
};

const std::vector<RunName>& Names() {
  static const std::vector<RunName> names = {
      {PaperRunId::kImpulseJoint, "impulse_joint"},
      {PaperRunId::kImpulseEndpoint, "impulse_endpoint"},
      {PaperRunId::kLoadJoint, "load_joint"},
      {PaperRunId::kLoadEndpoint, "load_endpoint"},
      {PaperRunId::kTrackingPaperAlong, "tracking_paper_along"},
      {PaperRunId::kTrackingPaperAcross, "tracking_paper_across"},
      {PaperRunId::kTrackingImprovedAlong, "tracking_improved_along"},
      {PaperRunId::kTrackingImprovedAcross, "tracking_improved_across"},
      {PaperRunId::kReacquisition, "reacquisition"},
      {PaperRunId::kToleranceJoint, "tolerance_joint"},
      {PaperRunId::kToleranceEndpoint, "tolerance_endpoint"},
  };
  return names;
}

}  // namespace

const std::vector<PaperRunId>& AllPaperRuns() {
  static const std::vector<PaperRunId> ids = [] {
    std::vector<PaperRunId> all;
    for (const auto& n : Names()) all.push_back(n.id);
    return all;
  }();
  return ids;
}

const std::string& PaperRunKey(PaperRunId id) {
  for (const auto& n : Names()) {
    if (n.id == id) return n.key;
  }
  throw std::logic_error("paper: run id " + std::to_string(static_cast<int>(id)) + " has no key");
}

std::string PaperScenarioFile(PaperRunId id) { return PaperRunKey(id) + ".yaml"; }

std::vector<PaperRun> PaperRuns(const std::string& dir, const std::vector<PaperRunId>& ids) {
  std::vector<PaperRun> runs;
  for (const PaperRunId id : ids) {
    PaperRun r;
    r.id = id;
    r.key = PaperRunKey(id);
    r.scenario = dir + "/" + PaperScenarioFile(id);
    r.loaded = LoadScenario(r.scenario);  // every block checked: errors surface before any run
    runs.push_back(std::move(r));
  }
  return runs;
}

const PaperRun& FindPaperRun(const std::vector<PaperRun>& runs, PaperRunId id) {
  for (const auto& r : runs) {
    if (r.id == id) return r;
  }
  throw std::logic_error("paper: no run " + PaperRunKey(id));
}

}  // namespace beamguide::sim
