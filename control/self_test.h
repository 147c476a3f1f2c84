// Start-up self-test of the flexible axis: the resonance read before the work
// starts, so that the first disturbance of a run already meets the adapted
// law (without it, it meets the robust law, applied at the lowest resonance
// of the envelope, and only the next one the adapted law).
//
// At the first tick at or after start_s with the beam tracked, the follower's
// feedback across link 2 is held off and a tool-speed doublet is sent across
// it: +speed for duration_s, then -speed for as long, so that the tool point
// ends where it started. The arm, driven open loop on that axis, then rings
// freely at its own coupled resonance (joint-2 drive and link 2 together).
// The offset's box means (box_ticks ticks each) from the doublet's end are
// fitted by an AR(2) (control/ar2_fit.h) over window_s, and again over
// check_window_s; the resonance is the fitted ringing mapped by
//   ln f_res = map_a + map_b ln f_ring + map_c cos theta2
// (the open-loop ringing the sensor sees is not the tool-speed -> tip-speed
// resonance `identify` fits: the map's constants were fitted on the arm over
// link-2 modes 4-8 Hz, elbows 30-150 deg, link damping 0.01-0.05 and joint-2
// backlash 0-0.02 deg, docs/flexible_axis.md section 6). The fit is accepted
// (its confidence) when y swung at least min_swing_m and more than x, the
// damping is in (0, max_damping), the two windows agree within
// max_disagreement and the result is in [min_hz, max_hz]. A tick without a
// tracked measurement anywhere in the test ends it at once, with the feedback
// back and a rejected fit: the arm is never left open loop on a beam it may
// have lost.
//
// A run must leave the test its time: the estimate lands at start_s +
// 2 duration_s + window_s (0.8 s with the defaults). The doublet's swing must
// stay inside the sensor's measuring range (a quad cell's is about its beam's
// radius).
#pragma once

#include <limits>

#include "beamguide/control/ar2_fit.h"
#include "beamguide/control/resonance_estimator.h"

namespace beamguide::control {

class SelfTest {
 public:
  struct Params {
    bool enabled = false;
    double start_s = 0.2;          // after the dither's ramp and the sensor's first frames
    double speed_m_s = 0.01;       // tool speed across link 2 (tool frame +y), then its opposite
    double duration_s = 0.05;      // each half of the doublet
    double window_s = 0.5;         // the fit used, from the doublet's end
    double check_window_s = 0.35;  // the fit that checks it
    int box_ticks = 10;            // 8 ms at 0.8 ms: one period of the 125 Hz dither
    double min_swing_m = 0.1e-3;
    double max_damping = 0.45;
    double max_disagreement = 0.1;
    double min_hz = 2.2, max_hz = 7.5;
    double map_a = 0.2287, map_b = 0.9257, map_c = 0.087;

    template <class V>
    void VisitFields(V& v) {
      v("enabled", enabled);
      v("start_s", start_s);
      v("speed_m_s", speed_m_s);
      v("duration_s", duration_s);
      v("window_s", window_s);
      v("check_window_s", check_window_s);
      v("box_ticks", box_ticks);
      v("min_swing_m", min_swing_m);
      v("max_damping", max_damping);
      v("max_disagreement", max_disagreement);
      v("min_hz", min_hz);
      v("max_hz", max_hz);
      v("map_a", map_a);
      v("map_b", map_b);
      v("map_c", map_c);
    }
    void Validate() const;
    RingingGates Gates() const { return {min_swing_m, max_damping, max_disagreement, min_hz, max_hz}; }
  };

  SelfTest(const Params& params, double period_s);

  // One control tick, every tick from the start (`tracked`: a measurement in
  // use while the follower tracks). Returns true on the tick the test ends;
  // fit() then holds its outcome.
  bool Tick(double time_s, bool tracked, const Eigen::Vector2d& offset_T_m, double theta2_rad);
  // the test is running: the follower's feedback across link 2 is held off
  bool Active() const { return state_ == State::kDoublet || state_ == State::kWindow; }
  // the tool speed across link 2 the test adds at this time
  double SpeedAt(double time_s) const {
    if (state_ != State::kDoublet) return 0.0;
    return time_s < doublet_start_s_ + p_.duration_s ? p_.speed_m_s : -p_.speed_m_s;
  }
  const ResonanceEstimator::Fit& fit() const { return fit_; }

 private:
  enum class State { kWaiting, kDoublet, kWindow, kDone };
  void AddBox(const Eigen::Vector2d& mean_m, double theta2_rad);
  void Finish(double time_s, bool whole);

  Params p_;
  double box_s_;
  State state_;
  double doublet_start_s_ = 0.0, window_start_s_ = 0.0;
  int in_box_ = 0;
  Eigen::Vector2d box_sum_ = Eigen::Vector2d::Zero();
  double z1_ = 0.0, z2_ = 0.0;
  int boxes_ = 0;
  double cos_theta2_ = 0.0;
  Ar2Fit fit_sums_;
  bool check_done_ = false, check_ok_ = false;
  double check_ring_hz_ = 0.0, check_damping_ = 0.0;
  Swing swing_;
  ResonanceEstimator::Fit fit_;
};

}  // namespace beamguide::control
