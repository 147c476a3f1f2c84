// The run folder of DESIGN.md section 7: config.yaml (every default written
// out), timeseries.csv, events.csv and metrics.json; the `beamguide` tool
// draws the plots from them. Every file is written atomically (temporary file,
// then rename).
#pragma once

#include <string>

#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_metrics.h"

namespace beamguide::sim {

// Writes the folder (created if needed). Throws InputError naming a file it cannot write.
void WriteRunFolder(const std::string& dir, const Scenario& scenario, const RunResult& result,
                    const RunMetrics& metrics);

// events.csv's content (timeseries.csv's: sim/loop/timeseries.h).
std::string EventsCsv(const RunResult& result);

// metrics.json's content.
std::string MetricsJson(const Scenario& scenario, const RunResult& result, const RunMetrics& metrics);

}  // namespace beamguide::sim
