// The columns of a run's time series (timeseries.csv), declared once: the
// CSV writer, its header and the Python reader (beamguide.run) all take them
// from here. Every column is in SI units (the unit is the name's suffix).
#pragma once

#include <string>
#include <vector>

#include "beamguide/sim/loop/closed_loop.h"

namespace beamguide::sim {

struct TimeSeriesColumn {
  const char* name;         // CSV header, e.g. "true_y_m"
  const char* unit;         // "m", "rad", "rad/s", "s", "count", or "" (a flag or a name)
  const char* description;  // one line
  bool numeric;             // false: a name (mode, meas_status)
  std::string (*cell)(const LoopSample&);
};

const std::vector<TimeSeriesColumn>& TimeSeriesColumns();

// timeseries.csv's content: the header, then one row per logged tick.
std::string TimeSeriesCsv(const RunResult& result);

}  // namespace beamguide::sim
