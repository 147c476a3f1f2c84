// The outcome of one campaign run, as the run folder's result.json keeps it:
// written last, so a folder with a result.json of status "ok" is complete.
#pragma once

#include <string>
#include <vector>

#include "beamguide/sim/loop/run_metrics.h"

namespace beamguide::sim::campaign {

// The metrics of RunMetrics a campaign tabulates, as numbers (booleans 0/1).
// realtime_factor is not one of them: it measures the machine, not the run,
// and is kept beside the wall time.
struct MetricColumn {
  const char* name;
  double (*get)(const RunMetrics&);
};
const std::vector<MetricColumn>& MetricColumns();

struct RunRecord {
  std::string id;
  std::string status = "missing";  // ok | failed | missing (never ran, or its task died)
  int exit_status = 0;             // the tool's codes: 2 config, 3 input, 1 internal
  std::string error;
  double wall_time_s = 0.0;
  double realtime_factor = 0.0;
  std::vector<double> metrics;     // MetricColumns() order; empty unless ok
};

// The record of a run that ran to the end.
RunRecord OkRecord(const std::string& id, const RunMetrics& m, double wall_time_s);

// result.json's content, and the record read back from `path` (status
// "missing" when the file is absent or unreadable: the run is then rerun).
std::string RecordJson(const RunRecord& record);
RunRecord ReadRecord(const std::string& path, const std::string& id);

}  // namespace beamguide::sim::campaign
