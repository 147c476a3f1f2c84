// Distribution statistics of a metric over runs.
#pragma once

#include <vector>

namespace beamguide::sim::campaign {

struct Stats {
  int n = 0;        // finite values
  int n_nan = 0;    // values that are NaN or infinite (a metric that never held, or does not apply)
  double mean = 0.0, p5 = 0.0, p50 = 0.0, p95 = 0.0, max = 0.0;  // NaN when n == 0
};

// The p-th percentile (0..100) of `sorted` (ascending, not empty), linearly
// interpolated between the closest ranks (numpy's default).
double Percentile(const std::vector<double>& sorted, double p);

// The statistics of the finite values of `values`.
Stats ComputeStats(const std::vector<double>& values);

}  // namespace beamguide::sim::campaign
