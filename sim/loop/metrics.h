// Metrics of a closed-loop run, computed from its logged time series.
#pragma once

#include <vector>

namespace beamguide::sim {

// Time from `from_s` after which |error| stays within `band` for the rest of the
// series; NaN if it is outside the band at the last sample (never settles).
double SettleTime(const std::vector<double>& t_s, const std::vector<double>& error, double from_s,
                  double band);

// Windows [t0, t1] include both ends; a window without a sample gives NaN
// (mean, RMS) or 0 (peak).
// Mean of `error` (signed) over [t0, t1].
double MeanOver(const std::vector<double>& t_s, const std::vector<double>& error, double t0_s, double t1_s);
// Largest |error| over [t0, t1].
double PeakAbsOver(const std::vector<double>& t_s, const std::vector<double>& error, double t0_s,
                   double t1_s);
// Root mean square over [t0, t1].
double RmsOver(const std::vector<double>& t_s, const std::vector<double>& error, double t0_s, double t1_s);

}  // namespace beamguide::sim
