// What a campaign folder holds beside runs/: campaign.csv (one row per run),
// summary.json (statistics per variant and per axis value), report.md and
// runs.json (the resolved run list). Every file is written atomically.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "beamguide/sim/campaign/run_list.h"
#include "beamguide/sim/campaign/run_record.h"

namespace beamguide::sim::campaign {

// One row per run in campaign order: id, variant, point, seed_index, seed,
// every varied key, every metric, status, exit_status, error, then the two
// columns that measure the machine: wall_time_s, realtime_factor (last, so a
// comparison of two campaigns drops them).
std::string CampaignCsv(const Campaign& campaign, const std::vector<RunRecord>& records);

// Per variant, and per variant and value of each grid axis (and each choice
// sample key): n, mean, p5, p50, p95, max of every metric over its ok runs;
// with two variants, the same of their difference (second - first) run by run.
nlohmann::ordered_json SummaryJson(const Campaign& campaign, const std::vector<RunRecord>& records);

// The Markdown report; `figures` are file names in the campaign folder.
std::string ReportMarkdown(const Campaign& campaign, const std::vector<RunRecord>& records,
                           const std::vector<std::string>& figures);

// runs.json, campaign.csv and summary.json in `out`.
void WriteCampaignTables(const Campaign& campaign, const std::vector<RunRecord>& records, const std::string& out);

}  // namespace beamguide::sim::campaign
