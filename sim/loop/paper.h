// `beamguide paper`: the runs of paper_runs.h, run in parallel, each leaving
// its run folder; paper_table.h says what is quoted from them and
// paper_report.h writes summary.json and report.md.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "beamguide/sim/loop/paper_prediction.h"
#include "beamguide/sim/loop/paper_report.h"
#include "beamguide/sim/loop/paper_runs.h"
#include "beamguide/sim/loop/paper_table.h"

namespace beamguide::sim {

// Called on a worker thread when a run's folder is complete (e.g. to plot it).
using PaperRunDone = std::function<void(const PaperRun& run, const std::string& folder)>;

// Runs `runs` on up to `threads` threads, fills their metrics and, unless `out`
// is empty, writes each run folder out/<key> and then calls `on_done`. The
// first error is rethrown once every run in flight has ended.
void RunPaper(std::vector<PaperRun>& runs, const std::string& out, int threads, const PaperRunDone& on_done = {});

}  // namespace beamguide::sim
