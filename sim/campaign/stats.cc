#include "beamguide/sim/campaign/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace beamguide::sim::campaign {

double Percentile(const std::vector<double>& sorted, double p) {
  const double rank = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (rank - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Stats ComputeStats(const std::vector<double>& values) {
  Stats s;
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
    else ++s.n_nan;
  }
  s.n = static_cast<int>(finite.size());
  if (finite.empty()) {
    s.mean = s.p5 = s.p50 = s.p95 = s.max = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  std::sort(finite.begin(), finite.end());
  double sum = 0.0;
  for (double v : finite) sum += v;
  s.mean = sum / static_cast<double>(finite.size());
  s.p5 = Percentile(finite, 5.0);
  s.p50 = Percentile(finite, 50.0);
  s.p95 = Percentile(finite, 95.0);
  s.max = finite.back();
  return s;
}

}  // namespace beamguide::sim::campaign
