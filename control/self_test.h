// Start-up self-test of the flexible axis: the resonance read before the work
// starts, so that the first disturbance of a run already meets the adapted
// law (without it, it meets the robust law, applied at the lowest resonance
// of the envelope, and only the next one the adapted law).
//
// While the beam is still and tracked, at start_s the follower's feedback
// across link 2 is held off and a pulse of tool speed (speed_m_per_s for
// duration_s) is sent across it: the arm, driven open loop on that axis, then
// rings freely at its own coupled resonance (joint-2 drive and link 2
// together), 0.2-0.3 mm peak to peak against a camera's micrometre noise. The
// offset's box means (box_ticks ticks each) from the pulse's end are fitted
// by an AR(2) (control/ar2_fit.h) over window_s, and again over
// check_window_s; the resonance is the fitted ringing mapped by
//   ln f_res = map_a + map_b ln f_ring + map_c cos theta2
// (the open-loop ringing the sensor sees is not the tool-speed -> tip-speed
// resonance `identify` fits: the map's constants were fitted on the arm over
// link-2 modes 4-8 Hz and elbows 30-150 deg, docs/flexible_axis.md section 6).
// The fit is accepted (its confidence) when y swung at least min_swing_m and
// more than x, the damping is in (0, max_damping), the two windows agree
// within max_disagreement and the result is in [min_hz, max_hz]; a test cut by
// a lost measurement gives no estimate. Then the feedback comes back and pulls
// the tool point back onto the beam (the pulse moved it speed x duration).
//
// A run must leave the test its time: the estimate lands at start_s +
// duration_s + window_s (0.75 s with the defaults) and the return has
// settled some 0.4 s later.
#pragma once

#include "beamguide/control/ar2_fit.h"
#include "beamguide/control/resonance_estimator.h"

namespace beamguide::control {

class SelfTest {
 public:
  struct Params {
    bool enabled = false;
    double start_s = 0.2;           // after the dither's ramp and the sensor's first frames
    double speed_m_per_s = 0.01;    // tool speed across link 2 (tool frame +y), then its opposite
    double duration_s = 0.05;        // each half of the doublet
    double window_s = 0.5;          // the fit used, from the pulse's end
    double check_window_s = 0.35;   // the fit that checks it
    int box_ticks = 10;             // 8 ms at 0.8 ms: one period of the 125 Hz dither
    double min_swing_m = 0.1e-3;
    double max_damping = 0.45;
    double max_disagreement = 0.1;
    double min_hz = 2.2, max_hz = 7.5;
    double map_a = 0.2287, map_b = 0.9257, map_c = 0.087;

    template <class V>
    void VisitFields(V& v) {
      v("enabled", enabled);
      v("start_s", start_s);
      v("speed_m_per_s", speed_m_per_s);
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
  };

  SelfTest(const Params& params, double period_s);

  // the test is running: the follower's feedback across link 2 is held off
  bool Active(double time_s) const {
    return p_.enabled && !over_ && time_s >= p_.start_s && time_s < end_s_;
  }
  // the tool speed across link 2 the test adds at this time
  double SpeedAt(double time_s) const {
    if (!p_.enabled || time_s < p_.start_s || time_s >= p_.start_s + 2.0 * p_.duration_s) return 0.0;
    return time_s < p_.start_s + p_.duration_s ? p_.speed_m_per_s : -p_.speed_m_per_s;
  }
  // One control tick (call it every tick from the start). Returns true on the
  // tick the test ends; fit() then holds its outcome.
  bool Tick(double time_s, bool valid, const Eigen::Vector2d& offset_T_m, double theta2_rad);
  const ResonanceEstimator::Fit& fit() const { return fit_; }

 private:
  void Finish(double time_s);

  Params p_;
  double box_s_;
  double window_start_s_, end_s_;
  bool over_ = false, cut_ = false;
  int in_box_ = 0;
  Eigen::Vector2d box_sum_ = Eigen::Vector2d::Zero();
  double z1_ = 0.0, z2_ = 0.0;
  int boxes_ = 0;
  double cos_theta2_ = 0.0;
  Ar2Fit fit_sums_;
  bool check_done_ = false, check_ok_ = false;
  double check_ring_hz_ = 0.0, check_damping_ = 0.0;
  double y_min_ = 0, y_max_ = 0, x_min_ = 0, x_max_ = 0;
  ResonanceEstimator::Fit fit_;
};

}  // namespace beamguide::control
