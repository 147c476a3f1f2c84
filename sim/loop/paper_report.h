// summary.json and report.md ("paper vs beamguide") of `beamguide paper`,
// both written from the rows of paper_table.h.
#pragma once

#include <string>
#include <vector>

#include "beamguide/sim/loop/paper_runs.h"

namespace beamguide::sim {

// summary.json: per experiment of the table, every measure with a summary key.
std::string PaperSummaryJson(const std::vector<PaperRun>& runs, double realtime_factor);

// report.md: the table's rows, the experimental system as the scenarios set it.
std::string PaperReportMarkdown(const std::vector<PaperRun>& runs, double realtime_factor, double wall_s);

}  // namespace beamguide::sim
