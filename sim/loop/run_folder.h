// The run folder of DESIGN.md section 7: config.yaml (every default written
// out), timeseries.csv, events.csv, metrics.json, and plots. Every file is
// written atomically (temporary file, then rename).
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

// Runs scripts/plot_run.py on the folder with the configured python; returns
// false (and says why on stderr) if plotting is not possible.
bool PlotRunFolder(const std::string& dir);

// Runs scripts/<script> DIR the same way (for the other commands' plots).
bool RunPlotScript(const std::string& script, const std::string& dir);

}  // namespace beamguide::sim
