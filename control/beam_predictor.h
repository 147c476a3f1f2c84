// BeamPredictor: where the beam will be while it is not seen, from the
// beam's own recent motion (the guidance level `none`: nothing announced).
//
// At every fresh sighting the controller knows where the beam is on the work
// plane (the same position that anchors theta1, theta1_estimator.h). Over the
// last fit_window_s of sightings a least-squares cubic in time gives the
// beam's velocity v0 and acceleration a0 at the last sighting, hence its
// speed s0 = |v0|, its tangential acceleration a_t = a0 . v0 / s0 and its
// path curvature k = (v0 x a0) / s0^3. The prediction keeps the curvature
// (an arc stays an arc, a line a line) and lets the speed fall with a_t < 0
// until the beam stops (a program decelerating into a corner stops there);
// a positive a_t is not extrapolated: a program speeds up to a cruise speed
// the controller does not know, and holding the speed errs by a t^2 / 2 at
// most instead of growing without bound. Along the path, at time tau after
// the last sighting:
//   d(tau) = s0 tau + a_t tau^2 / 2   (a_t <= 0, until the speed reaches 0)
//   psi(d) = psi0 + k d,   p = p0 + [sin(psi) - sin(psi0), cos(psi0) - cos(psi)] / k.
// Error (constant-speed arc): only the fit's error, ~0 for the noise-free
// beam positions the guidance system reports; for an unknown change of
// speed or heading, ~ |delta a| tau^2 / 2 (0.5 m/s^2 over 0.1 s: 2.5 mm).
#pragma once

#include <Eigen/Core>

#include "beamguide/common/errors.h"
#include "beamguide/control/announcement.h"
#include "beamguide/control/ring_buffer.h"

namespace beamguide::control {

class BeamPredictor {
 public:
  struct Params {
    double fit_window_s = 0.04;       // sightings used for the fit
    double max_curvature_per_m = 200; // |k| above this (radius below 5 mm) is taken as noise

    template <class V>
    void VisitFields(V& v) {
      v("fit_window_s", fit_window_s);
      v("max_curvature_per_m", max_curvature_per_m);
    }
    void Validate() const {
      RequirePositive(fit_window_s, "reacquisition.predictor.fit_window_s");
      RequirePositive(max_curvature_per_m, "reacquisition.predictor.max_curvature_per_m");
    }
  };

  // The motion at the last sighting.
  struct Fit {
    bool valid = false;  // at least one sighting
    double t_s = 0.0;    // of the last sighting
    Eigen::Vector2d p0_W = Eigen::Vector2d::Zero();
    double speed_m_s = 0.0;
    double heading_rad = 0.0;
    double tangential_accel_m_s2 = 0.0;
    double curvature_per_m = 0.0;
  };

  explicit BeamPredictor(const Params& params) : params_((params.Validate(), params)) {}

  // A fresh sighting: the beam was at p_W at time t. `after_gap`: the first
  // one after the beam was lost (the fit starts over from it).
  void Observe(double t_s, const Eigen::Vector2d& p_W, bool after_gap = false);
  // The beam at time t, extrapolated from the last sightings (valid() first).
  BeamState Predict(double t_s) const;
  bool valid() const { return !sightings_.empty(); }
  const Fit& fit() const;
  double last_sighting_s() const { return sightings_.empty() ? 0.0 : sightings_.back().t_s; }
  const Eigen::Vector2d& last_sighting_W() const { return sightings_.empty() ? fit_.p0_W : sightings_.back().p_W; }

 private:
  // The fit is made when it is read, not at every sighting: while tracking
  // with an announced path the controller never reads it, and the sums below
  // are not kept. With nothing announced it is read every tick: from the
  // first read on, its normal equations are kept as running sums over the
  // window (O(1) a sighting, no allocation).
  void Refit() const;

  struct Sighting {
    double t_s;
    Eigen::Vector2d p_W;
  };
  // Sums over the window of u^k (k = 0..6) and u^k (p - origin_W) (k = 0..3),
  // u = (t - origin_s) / fit_window_s: scaled so that the cubic's normal
  // matrix stays well conditioned (u within [0, 2]). Rebuilt from the
  // sightings whenever the origin falls two windows behind the newest
  // sighting, which bounds the rounding that adding and removing terms leaves.
  struct Moments {
    double origin_s = 0.0;
    Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();
    double u_pow[7] = {0, 0, 0, 0, 0, 0, 0};
    Eigen::Vector2d u_pow_p[4] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                  Eigen::Vector2d::Zero()};
  };
  void AddMoments(const Sighting& s, double sign) const;
  void RebuildMoments() const;

  Params params_;
  RingBuffer<Sighting> sightings_;
  mutable Moments moments_;
  mutable bool moments_kept_ = false;  // moments_ follow the sightings (since the first read)
  mutable Fit fit_;
  mutable bool stale_ = false;  // sightings came since fit_ was made
};

}  // namespace beamguide::control
