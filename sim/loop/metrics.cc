#include "beamguide/sim/loop/metrics.h"

#include <cmath>
#include <limits>

namespace beamguide::sim {

double SettleTime(const std::vector<double>& t, const std::vector<double>& e, double from_s, double band) {
  if (t.empty() || std::fabs(e.back()) > band) return std::numeric_limits<double>::quiet_NaN();
  // the first sample after the last one outside the band (the error is inside
  // from then on; e.back() is inside, so that sample exists)
  double settled = from_s;
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i] >= from_s && std::fabs(e[i]) > band) settled = t[i + 1];
  }
  return settled - from_s;
}

namespace {
template <class F>
void ForWindow(const std::vector<double>& t, double t0, double t1, F f) {
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0 && t[i] <= t1) f(i);
  }
}
}  // namespace

double MeanOver(const std::vector<double>& t, const std::vector<double>& e, double t0, double t1) {
  double sum = 0.0;
  int n = 0;
  ForWindow(t, t0, t1, [&](size_t i) { sum += e[i], ++n; });
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double PeakAbsOver(const std::vector<double>& t, const std::vector<double>& e, double t0, double t1) {
  double peak = 0.0;
  ForWindow(t, t0, t1, [&](size_t i) { peak = std::fmax(peak, std::fabs(e[i])); });
  return peak;
}

double RmsOver(const std::vector<double>& t, const std::vector<double>& e, double t0, double t1) {
  double sum = 0.0;
  int n = 0;
  ForWindow(t, t0, t1, [&](size_t i) { sum += e[i] * e[i], ++n; });
  return n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace beamguide::sim
