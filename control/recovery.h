// Recovery: what the arm does while it does not track the beam, phase by
// phase (the supervisor's Lost, Predicting, HeadingToTarget, Searching; the
// laws are all Eq. (2) in the world frame, on the coarse theta2 and the
// theta1 estimated from the last sighting, control/theta1_estimator.h).
//
//   lost        the supervisor declared the loss. With the announced final
//               location only (guidance.announce: final), the paper: head
//               there (Eq. (2), JointFeedbackController::MoveTo). With the
//               current segment announced, or nothing announced: predict.
//   predicting  follow where the beam will be, JointFeedbackController::Track
//               along the announced segment (its geometry and timing: exact
//               but for the guidance system's own errors) or, with nothing
//               announced, along the beam's motion extrapolated from the last
//               sightings (control/beam_predictor.h). After a horizon
//               from the last sighting the prediction is not trusted: head
//               to the announced target (or, with nothing announced, stop at
//               the last prediction). The horizons differ: the announced
//               segment is exact but for the dead-reckoned joint angles
//               (prediction_horizon_s, 1 s); an extrapolation errs by
//               a tau^2 / 2 for a change of acceleration a it did not see
//               (extrapolation_horizon_s, 0.15 s: a 0.5 m/s^2 stop unseen
//               leaves the beam 5.6 mm from the prediction, still inside
//               half the paper camera's 12.8 mm when it comes back there).
//   heading     Eq. (2) toward that place. Once the tip is within a quarter
//               of the detector's field of view of it and the beam has not
//               been seen there for search_wait_s, the beam is not where it
//               was expected: search.
//   searching   an expanding square spiral about that place
//               (control/search_pattern.h), then safe stop.
// A beam seen while predicting or searching is servoed to where it is seen
// (Track toward the last sighting, in the frame of the controller's own
// estimates, moving at the predicted velocity) until the supervisor's
// hysteresis hands over to the follower.
//
// Bound for a beam that never returns: safe stop at most
//   horizon + (distance to the target) / max_tool_speed_m_s
//   + max_tool_speed_m_s / max_tool_accel_m_s2 + search_wait_s + (the pattern's duration <= search.max_time_s)
// after the last sighting (and never later than supervisor.lost_timeout_s).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "beamguide/control/announcement.h"
#include "beamguide/control/beam_predictor.h"
#include "beamguide/control/search_pattern.h"
#include "beamguide/control/supervisor.h"

namespace beamguide::control {

class Recovery {
 public:
  struct Params {
    double prediction_horizon_s = 1.0;     // trust the announced segment this long after the last sighting
    double extrapolation_horizon_s = 0.15; // ... and the sightings' extrapolation this long
    double search_wait_s = 1.0;            // at the expected place without the beam this long: search
    // A gap shorter than this, of a beam last seen within a tenth of the field
    // of view of the tool point, is bridged by Eq. (1) alone, on the predicted
    // beam velocity with its integral held (the follower coasts); only a longer
    // one, or a beam that ran off the sensor, goes to the joint law of Eq. (2). Switching laws for a few
    // milliseconds cost more than the gap: the joint law works in the frame of
    // the coarse theta2, a few tenths of a millimetre from the follower's.
    double coast_s = 0.1;
    // ... and only while the beam is expected to move at constant velocity: on
    // a curve or a speed ramp the drives' speed loops lag the command, which
    // only the joint law's position feedback makes up while nothing is seen
    double coast_max_accel_m_s2 = 0.05;
    BeamPredictor::Params predictor;
    SearchPattern::Params search;

    template <class V>
    void VisitFields(V& v) {
      v("prediction_horizon_s", prediction_horizon_s);
      v("extrapolation_horizon_s", extrapolation_horizon_s);
      v("search_wait_s", search_wait_s);
      v("coast_s", coast_s);
      v("coast_max_accel_m_s2", coast_max_accel_m_s2);
      v.Child("predictor", predictor);
      v.Child("search", search);
    }
    void Validate() const {
      RequireNonNegative(prediction_horizon_s, "reacquisition.prediction_horizon_s");
      RequireNonNegative(extrapolation_horizon_s, "reacquisition.extrapolation_horizon_s");
      RequireNonNegative(search_wait_s, "reacquisition.search_wait_s");
      RequireNonNegative(coast_s, "reacquisition.coast_s");
      RequireNonNegative(coast_max_accel_m_s2, "reacquisition.coast_max_accel_m_s2");
      predictor.Validate();
      search.Validate();
    }
  };

  // What the guidance system announced this tick (NaN / not announced as its level says).
  struct Announced {
    Eigen::Vector2d target_W = NotAnnounced();
    const SegmentAnnouncement* segment = nullptr;  // nullptr: not announced
  };

  Recovery(const Params& params, const SensorModel& sensor);

  // A fresh sighting of the beam at p_W (the guidance system's position,
  // for the prediction) and seen_W (where the controller's own estimates put
  // it: the tool point from theta1, coarse theta2, plus the measured offset;
  // servoing to it closes the loop on the measurement itself).
  void Observe(double t_s, const Eigen::Vector2d& p_W, const Eigen::Vector2d& seen_W);
  // The same while tracking, without seen_W: only a sighting after a loss is
  // ever servoed to (Reference, HeadingTarget read it after one), and every
  // one after the loss comes through Observe() before it is read.
  void ObserveTracking(double t_s, const Eigen::Vector2d& p_W);
  // Moves the supervisor through the recovery phases; tip_W is where the
  // controller's estimates put the tip (read only while Recovering(supervisor.mode())).
  void Plan(double t_s, const Announced& a, const Eigen::Vector2d& tip_W, Supervisor& supervisor);
  // The world-frame reference of the law `law` in mode `mode`.
  BeamState Reference(double t_s, const Announced& a, ActiveLaw law, SupervisorMode mode) const;
  // Where kFallback heads: the announced target, or what replaces it.
  Eigen::Vector2d HeadingTarget(const Announced& a) const;
  // Whether the follower may coast through the gap at time t: the beam expected
  // to move at constant velocity (coast_max_accel_m_s2), within coast_s of the loss.
  bool MayCoast(double t_s, double gap_start_s, const Announced& a) const;
  // The beam's velocity now as the controller knows it (feed-forward with
  // nothing announced): the segment's, else extrapolated, else zero.
  Eigen::Vector2d BeamVelocity(double t_s, const Announced& a) const;

  // Whether the follower may take over: always, but for a beam found by the
  // search, which is first brought within a tenth of the field of view of
  // the tool point (at the search's speed a spot seen at the edge would be
  // lost again by the follower's first move).
  bool ReadyToTrack(const Eigen::Vector2d& offset_T_m) const { return !searched_ || ReadyToTrackNear(offset_T_m); }
  // The spot within a tenth of the field of view of the tool point.
  bool ReadyToTrackNear(const Eigen::Vector2d& offset_T_m) const { return offset_T_m.norm() <= 0.1 * sensor_.fov_m; }

  const BeamPredictor& predictor() const { return predictor_; }
  const SearchPattern& search() const { return search_; }
  const SensorModel& sensor() const { return sensor_; }

 private:
  bool CanPredict(const Announced& a) const;
  double Horizon(const Announced& a) const {
    return a.segment ? params_.prediction_horizon_s : params_.extrapolation_horizon_s;
  }

  Params params_;
  SensorModel sensor_;
  BeamPredictor predictor_;
  SearchPattern search_;
  bool in_gap_ = false;          // lost since the last sighting: the next one restarts the fit
  bool sighted_in_gap_ = false;  // a sighting since the loss (a glimpse while reacquiring)
  bool searched_ = false;        // a search ran since the last tracking
  Eigen::Vector2d hold_W_ = Eigen::Vector2d::Zero();  // heading target when none is announced
  double arrived_s_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d seen_W_ = Eigen::Vector2d::Zero();  // the last sighting in the estimates' frame
  double seen_s_ = 0.0;
};

}  // namespace beamguide::control
