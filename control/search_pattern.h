// SearchPattern: an expanding square spiral about the place the beam was
// expected, for when the beam is not found there.
//
// Rows: the detector sweeps a strip as wide as its field of view W (the
// smaller side of its active area); consecutive parallel legs are
// d = (1 - overlap_fraction) W apart, so neighbouring strips overlap by
// overlap_fraction W and a spot near a strip's edge, which a detector rejects
// as clipped by the border, is well inside the next strip. The legs run
// d, d, 2d, 2d, 3d, 3d, ... (east, north, west, south, ...), each from rest
// to rest with a trapezoidal profile at speed_m_s and accel_m_s2 (no step of
// speed: the flexible link is not kicked), until a leg's half length would
// pass max_radius_m or the pattern has run max_time_s.
//
// Speed bound (SpeedBound): a spot is first seen at most t_d = frame period +
// readout latency after it enters the field of view; the arm then brakes at
// accel_m_s2 and servoes back to it. The spot stays on the detector if the
// distance run meanwhile is less than the usable width W_u = (1 -
// overlap_fraction) W (the part of W a spot is not clipped in):
//   v t_d + v^2 / (2 a) <= W_u   ->   v <= a (sqrt(t_d^2 + 2 W_u / a) - t_d).
// With the paper's camera (W = 12.8 mm, 0.8 ms frames, 0.3 ms readout), the
// default overlap of 0.3 and 2 m/s^2: 0.187 m/s; the default, 80% of the
// bound (0.150 m/s), leaves a fifth for the arm's lag and the link's bending
// (a PSD or quad cell, smaller, gets its own bound the same way) (2 m/s^2
// bends the 6 Hz link by ~1.3 mm, a tenth of W). Motion blur over an
// exposure of 0.5 ms at that speed is 75 um, half the beam's sigma.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/control/announcement.h"

namespace beamguide::control {

// What the controller knows of its end-effector sensor.
struct SensorModel {
  double fov_m = 12.8e-3;          // the smaller side of the active area
  double frame_period_s = 0.8e-3;  // a measurement every ...
  double latency_s = 0.3e-3;       // ... available this long after it ends
};

class SearchPattern {
 public:
  struct Params {
    double overlap_fraction = 0.3;   // of the field of view, between neighbouring strips
    double speed_m_s = 0.0;          // cruise speed along a leg (<= SpeedBound; 0: 80% of it)
    double accel_m_s2 = 2.0;         // at both ends of every leg
    double max_radius_m = 0.03;      // half side of the square searched
    double max_time_s = 10.0;        // the pattern ends after this long at most

    template <class V>
    void VisitFields(V& v) {
      v("overlap_fraction", overlap_fraction);
      v("speed_m_s", speed_m_s);
      v("accel_m_s2", accel_m_s2);
      v("max_radius_m", max_radius_m);
      v("max_time_s", max_time_s);
    }
    void Validate() const {
      RequireInRange(overlap_fraction, 0.0, 0.9, "reacquisition.search.overlap_fraction");
      RequireNonNegative(speed_m_s, "reacquisition.search.speed_m_s");
      RequirePositive(accel_m_s2, "reacquisition.search.accel_m_s2");
      RequirePositive(max_radius_m, "reacquisition.search.max_radius_m");
      RequirePositive(max_time_s, "reacquisition.search.max_time_s");
    }
    // Also the speed against the sensor's bound (ConfigError naming speed_m_s).
    void Validate(const SensorModel& sensor) const;
  };

  // The largest speed at which a spot crossing the field of view stays on it
  // while the arm stops (see the header comment).
  static double SpeedBound(const Params& params, const SensorModel& sensor);
  // The speed the pattern runs at: speed_m_s, or 80% of the bound when 0.
  static double Speed(const Params& params, const SensorModel& sensor) {
    return params.speed_m_s > 0.0 ? params.speed_m_s : 0.8 * SpeedBound(params, sensor);
  }

  SearchPattern() = default;
  SearchPattern(const Params& params, const SensorModel& sensor, const Eigen::Vector2d& center_W, double t0_s);

  // The reference at time t, and whether the pattern is over.
  BeamState At(double t_s) const;
  bool Done(double t_s) const { return t_s >= t0_s_ + duration_s_; }
  double spacing_m() const { return spacing_m_; }
  double duration_s() const { return duration_s_; }
  double path_length_m() const;  // of the whole pattern
  const std::vector<Eigen::Vector2d>& corners() const { return corners_; }

 private:
  struct Leg {
    double t0_s, length_m, t_accel_s, t_cruise_s, v_peak_m_s;
  };
  Params params_;
  double spacing_m_ = 0.0;
  double t0_s_ = 0.0;
  double duration_s_ = 0.0;
  std::vector<Eigen::Vector2d> corners_;  // the start of each leg, then the end of the last
  std::vector<Leg> legs_;
};

}  // namespace beamguide::control
