// On-line estimate of the flexible axis' coupled resonance from what the
// end-effector sensor sees: the frequency of the tool-frame y offset's ringing
// after any excitation (an impulse, a knock, a velocity step), by a
// second-order autoregressive (Prony) fit, mapped to the resonance of the
// tool-speed -> tip-speed response that `identify` measures and that the
// follower's frequency scaling is defined on (docs/flexible_axis.md,
// sections 5-6).
//
// Per tick: the measured offset is summed into boxes of box_ticks ticks (the
// box also cancels the follower's dither when box_ticks ticks are whole
// periods of it). Idle, a slow baseline follows the box means; a box further
// than trigger_m from it starts a window. In the window the least-squares
// sums of z_j = a1 z_(j-1) + a2 z_(j-2) + c are kept (ten multiply-adds a box);
// at first_window_s the fit gives the poles, so the ringing's frequency and
// damping, and at second_window_s a second fit checks it. The resonance is
//   f_res = f_ring (map_k0 + map_k1 cos theta2)
// (the ringing the sensor sees is at 0.75-0.90 of the fitted resonance, by
// the elbow angle). The fit is accepted only when it is believable (its
// confidence): y swung at least min_swing_m and more than x, the damping is
// in (0, max_damping), both windows agree within max_disagreement, and the
// result is in [min_hz, max_hz]. A rejected fit leaves the last accepted
// estimate as it was. After a window the estimator waits for quiet_s of a
// still offset before it can trigger again.
//
// The estimate is observed (the controller's output, the run's time series);
// with schedule_ratio > 0 the controller also applies the follower's law at
// it, and with feedforward_ratio > 0 places the feed-forward's model there.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "beamguide/control/ar2_fit.h"

namespace beamguide::control {

class ResonanceEstimator {
 public:
  struct Params {
    bool enabled = true;
    int box_ticks = 10;               // 8 ms at the paper's 0.8 ms tick: 1 period of the 125 Hz dither
    double trigger_m = 50e-6;         // a box this far from the baseline starts a window
    double baseline_time_s = 0.2;     // the idle baseline's time constant
    double quiet_s = 0.2;             // still (within trigger_m / 2) this long before the next window
    double first_window_s = 0.3;      // the fit used
    double second_window_s = 0.6;     // the fit that checks it
    double min_swing_m = 0.3e-3;      // peak to peak of y over the first window, at least
    double max_damping = 0.4;
    double max_disagreement = 0.06;   // of the two windows' frequencies
    double min_hz = 2.2, max_hz = 7.5;
    double map_k0 = 1.1425, map_k1 = 0.1027;  // f_res = f_ring (k0 + k1 cos theta2), fitted on the envelope
    // The controller's use of it (control/controller.h): 0 observes only; > 0
    // applies the follower's law at schedule_ratio x each accepted estimate,
    // within [law_min_hz, law_max_hz]; a fit that finds a ringing growing over
    // both windows returns the law to the configured follower.schedule_resonance_hz.
    double schedule_ratio = 0.0;
    double law_min_hz = 1.7, law_max_hz = 4.37;
    // > 0: the feed-forward's model inverse (follower.feedforward_inverse_*)
    // is placed at feedforward_ratio x each accepted estimate (the peak of the
    // measured response sits below the 2nd-order fit's resonance)
    double feedforward_ratio = 0.0;

    template <class V>
    void VisitFields(V& v) {
      v("enabled", enabled);
      v("box_ticks", box_ticks);
      v("trigger_m", trigger_m);
      v("baseline_time_s", baseline_time_s);
      v("quiet_s", quiet_s);
      v("first_window_s", first_window_s);
      v("second_window_s", second_window_s);
      v("min_swing_m", min_swing_m);
      v("max_damping", max_damping);
      v("max_disagreement", max_disagreement);
      v("min_hz", min_hz);
      v("max_hz", max_hz);
      v("map_k0", map_k0);
      v("map_k1", map_k1);
      v("schedule_ratio", schedule_ratio);
      v("law_min_hz", law_min_hz);
      v("law_max_hz", law_max_hz);
      v("feedforward_ratio", feedforward_ratio);
    }
    void Validate() const;
    RingingGates Gates() const { return {min_swing_m, max_damping, max_disagreement, min_hz, max_hz}; }
  };

  // One window's outcome.
  struct Fit {
    double resonance_hz = std::numeric_limits<double>::quiet_NaN();  // mapped (NaN: no oscillation found)
    double ring_hz = std::numeric_limits<double>::quiet_NaN();
    double damping = std::numeric_limits<double>::quiet_NaN();
    double check_damping = std::numeric_limits<double>::quiet_NaN();  // of the window that checks it
    bool accepted = false;
    double at_s = std::numeric_limits<double>::quiet_NaN();  // when it was made
  };

  ResonanceEstimator(const Params& params, double period_s);

  // One control tick. `valid`: the offset is a measurement in use; a tick
  // without one drops the box and any window (the loss's own motion is no
  // free ringing).
  void Tick(double time_s, bool valid, const Eigen::Vector2d& offset_T_m, double theta2_rad);

  // A fit made elsewhere (the start-up self-test, control/self_test.h) taken
  // as this estimator's own: last_fit(), the estimate and the counts. The
  // estimator then waits for a still offset, as after a window of its own.
  void Record(const Fit& fit);

  // the last accepted estimate (NaN: none yet)
  double resonance_hz() const { return estimate_hz_; }
  const Fit& last_fit() const { return last_fit_; }
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }

 private:
  enum class State { kIdle, kWindow, kQuiet };
  void Box(double time_s, const Eigen::Vector2d& mean_m, double theta2_rad);
  void Count(const Fit& fit);
  void Restart();

  Params p_;
  double box_s_;
  double baseline_follow_;  // the baseline's step toward each idle box (box_s / baseline_time_s)
  // the box being filled
  int in_box_ = 0;
  Eigen::Vector2d box_sum_ = Eigen::Vector2d::Zero();
  double box_theta2_sum_ = 0.0;
  // box means before this one (z_(j-1), z_(j-2)); how many are known
  double z1_ = 0.0, z2_ = 0.0;
  int boxes_ = 0;
  double baseline_ = 0.0;
  State state_ = State::kIdle;
  // the window: its start, the fit's sums, the swings, the first fit
  double window_start_s_ = 0.0, window_cos_theta2_ = 0.0;
  Ar2Fit fit_;
  Swing swing_;
  bool first_done_ = false, first_ok_ = false;
  double first_ring_hz_ = 0.0, first_damping_ = 0.0;
  Eigen::Vector2d first_swing_m_ = Eigen::Vector2d::Zero();
  double quiet_since_s_ = 0.0;

  double estimate_hz_ = std::numeric_limits<double>::quiet_NaN();
  Fit last_fit_;
  int accepted_ = 0, rejected_ = 0;
};

}  // namespace beamguide::control
