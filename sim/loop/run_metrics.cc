#include "beamguide/sim/loop/run_metrics.h"

#include <cmath>
#include <algorithm>
#include <limits>

#include "beamguide/control/supervisor.h"
#include "beamguide/sim/loop/metrics.h"

namespace beamguide::sim {

namespace {

// the loss and re-acquisition numbers, from the modes and the beam's switches
void Recovery(const RunResult& r, RunMetrics& m) {
  using control::SupervisorMode;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double end = r.samples.back().time_s;
  // time without tracking and the worst error then, sample by sample
  bool lost = false;
  double worst = 0.0, untracked = 0.0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const LoopSample& row = r.samples[i];
    if (row.joint_control) return;
    const bool tracking = row.mode == SupervisorMode::kTracking;
    if (!tracking) {
      lost = true;
      worst = std::max(worst, std::hypot(row.true_x_m, row.true_y_m));
      if (i + 1 < r.samples.size()) untracked += r.samples[i + 1].time_s - row.time_s;
    }
    if (row.mode == SupervisorMode::kSearching && i > 0) {
      const LoopSample& before = r.samples[i - 1];
      m.search_path_m += std::hypot(row.tip_x_m - before.tip_x_m, row.tip_y_m - before.tip_y_m);
    }
  }
  m.time_without_tracking_s = untracked;
  m.max_error_untracked_mm = lost ? 1e3 * worst : kNaN;
  // from each return of the beam (after it went off) to the next switch into tracking
  m.return_to_tracking_s = kNaN;
  double off_at = kNaN;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const LoopEvent& e = r.events[i];
    if (e.kind == "mode" && e.to_mode == SupervisorMode::kSafeStop && m.safe_stop_at_s < 0.0) m.safe_stop_at_s = e.time_s;
    if (e.kind == "beam_off") off_at = e.time_s;
    if (e.kind != "beam_on" || std::isnan(off_at)) continue;
    double back = end;
    for (std::size_t j = i + 1; j < r.events.size(); ++j) {
      if (r.events[j].kind == "mode" && r.events[j].to_mode == SupervisorMode::kTracking) {
        back = r.events[j].time_s;
        break;
      }
    }
    const double wait = back - e.time_s;
    m.return_to_tracking_s = std::isnan(m.return_to_tracking_s) ? wait : std::max(m.return_to_tracking_s, wait);
  }
}

}  // namespace

RunMetrics ComputeMetrics(const Scenario& s, const RunResult& r) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  RunMetrics m;
  std::vector<double> t, ex, ey, en;
  for (const auto& row : r.samples) {
    t.push_back(row.time_s);
    ex.push_back(row.true_x_m);
    ey.push_back(row.true_y_m);
    en.push_back(std::hypot(row.true_x_m, row.true_y_m));
  }
  if (t.empty()) return m;
  const double end = t.back();
  const MetricsParams& p = s.metrics;
  double s0 = p.steady_window_s[0], s1 = p.steady_window_s[1];
  if (s0 < 0.0) s0 = end - 0.5, s1 = end;
  // settling is of the vibration about where the tip ends up (the paper's
  // "vibration amplitude less than 0.12 mm"); the offset itself is the steady error
  const double ey_steady = MeanOver(t, ey, s0, s1);
  std::vector<double> vibration(ey.size());
  for (size_t i = 0; i < ey.size(); ++i) vibration[i] = ey[i] - ey_steady;
  m.settle_time_s = SettleTime(t, vibration, p.event_time_s, p.settle_band_m);
  m.steady_error_mm = std::fabs(MeanOver(t, ey, s0, s1)) * 1e3;
  m.steady_vibration_mm = RmsOver(t, vibration, s0, s1) * 1e3;
  m.steady_error_norm_mm = std::hypot(MeanOver(t, ex, s0, s1), MeanOver(t, ey, s0, s1)) * 1e3;
  m.max_error_mm = PeakAbsOver(t, en, p.event_time_s, end) * 1e3;
  m.peak_error_accel_mm = p.accel_window_s[0] >= 0.0
                              ? PeakAbsOver(t, en, p.accel_window_s[0], p.accel_window_s[1]) * 1e3
                              : kNaN;
  m.rms_error_constant_mm =
      p.constant_window_s[0] >= 0.0 ? RmsOver(t, en, p.constant_window_s[0], p.constant_window_s[1]) * 1e3 : kNaN;
  m.lag_constant_mm =
      p.constant_window_s[0] >= 0.0
          ? std::hypot(MeanOver(t, ex, p.constant_window_s[0], p.constant_window_s[1]),
                       MeanOver(t, ey, p.constant_window_s[0], p.constant_window_s[1])) * 1e3
          : kNaN;
  m.lag_constant_x_mm =
      p.constant_window_s[0] >= 0.0 ? MeanOver(t, ex, p.constant_window_s[0], p.constant_window_s[1]) * 1e3 : kNaN;
  m.lag_constant_y_mm =
      p.constant_window_s[0] >= 0.0 ? MeanOver(t, ey, p.constant_window_s[0], p.constant_window_s[1]) * 1e3 : kNaN;
  m.final_error_mm = en.back() * 1e3;
  // losses and re-acquisitions, from the mode switches
  using control::SupervisorMode;
  for (const auto& e : r.events) {
    if (e.kind != "mode") continue;
    if (e.from_mode == SupervisorMode::kTracking && e.to_mode == SupervisorMode::kLost) {
      ++m.losses;
      if (m.lost_at_s < 0.0) m.lost_at_s = e.time_s;
      m.reacquired = false;
    }
    if (e.to_mode == SupervisorMode::kTracking) {
      m.reacquired = true;
      if (m.lost_at_s >= 0.0 && m.reacquired_at_s < 0.0) m.reacquired_at_s = e.time_s;
    }
  }
  Recovery(r, m);
  m.realtime_factor = r.timing.wall_s > 0.0 ? r.timing.simulated_s / r.timing.wall_s : 0.0;
  return m;
}

}  // namespace beamguide::sim
