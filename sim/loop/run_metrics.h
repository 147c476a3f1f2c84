// The numbers a run is judged by, from its time series and events.
#pragma once

#include <string>

#include "beamguide/sim/loop/closed_loop.h"

namespace beamguide::sim {

struct RunMetrics {
  double settle_time_s = 0.0;        // from metrics.event_time_s until |e_y - steady e_y| stays in the
                                     // band (the paper's vibration amplitude; NaN: never)
  double steady_error_mm = 0.0;      // |mean e_y| over the steady window (flexible axis)
  double steady_error_norm_mm = 0.0; // |mean e| (both axes) over the steady window
  double steady_vibration_mm = 0.0;  // RMS of e_y about that mean: a limit cycle the mean hides
  double max_error_mm = 0.0;         // max |e| after event_time_s
  double peak_error_accel_mm = 0.0;  // max |e| in the acceleration window (NaN if none)
  double lag_constant_mm = 0.0;         // |mean e| in the constant-speed window: the tracking lag (NaN if none)
  double rms_error_constant_mm = 0.0;   // RMS of |e| there: lag and vibration together (NaN if none)
  double lag_constant_x_mm = 0.0;       // mean e_x there (along link 2; NaN if none)
  double lag_constant_y_mm = 0.0;       // mean e_y there (across it)
  double final_error_mm = 0.0;       // |e| at the end
  int losses = 0;                    // tracking -> lost transitions
  bool reacquired = false;           // back to tracking after the last loss (also true without a
                                     // loss when the run ever switched into tracking)
  double lost_at_s = -1.0;           // first loss (-1: none)
  double reacquired_at_s = -1.0;     // first return to tracking after it (-1: none)
  double realtime_factor = 0.0;      // simulated seconds per wall second
  // loss and re-acquisition (docs/reacquisition.md)
  double time_without_tracking_s = 0.0;  // summed over every loss: from the loss to tracking again (or the end)
  double max_error_untracked_mm = 0.0;   // worst |e| while not tracking, after the first loss (NaN: no loss)
  double return_to_tracking_s = 0.0;     // longest wait from the beam coming back on to tracking
                                         // (NaN: it never came back; past the end counts to the end)
  double search_path_m = 0.0;            // path of the true tip while searching
  double safe_stop_at_s = -1.0;          // first safe stop (-1: none)
};

// A run without samples gives the defaults above (all 0, no loss).
RunMetrics ComputeMetrics(const Scenario& scenario, const RunResult& result);

}  // namespace beamguide::sim
