#include "beamguide/control/recovery.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace beamguide::control {

namespace {
// a constant, not std::nan(""), which parses its string at every call (every tick here)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fixed(double value, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, value);
  return buf;
}
}  // namespace

Recovery::Recovery(const Params& params, const SensorModel& sensor)
    : params_(params), sensor_(sensor), predictor_(params.predictor) {
  params_.Validate();
  params_.search.Validate(sensor_);
}

void Recovery::Observe(double t_s, const Eigen::Vector2d& p_W, const Eigen::Vector2d& seen_W) {
  predictor_.Observe(t_s, p_W, in_gap_);
  seen_W_ = seen_W;
  seen_s_ = t_s;
  if (in_gap_) sighted_in_gap_ = true;
  in_gap_ = false;
}

void Recovery::ObserveTracking(double t_s, const Eigen::Vector2d& p_W) {
  Observe(t_s, p_W, Eigen::Vector2d::Constant(kNaN));  // NaN: never read (see the header)
}

bool Recovery::CanPredict(const Announced& a) const {
  // the paper's level (a target, no segment) heads to the target as the paper does
  return a.segment != nullptr || !IsAnnounced(a.target_W);
}

Eigen::Vector2d Recovery::HeadingTarget(const Announced& a) const {
  // after a search, the place the beam was last glimpsed beats the announcement
  if (searched_ && sighted_in_gap_) return seen_W_;
  return IsAnnounced(a.target_W) ? a.target_W : hold_W_;
}

void Recovery::Plan(double t_s, const Announced& a, const Eigen::Vector2d& tip_W, Supervisor& sup) {
  const SupervisorMode mode = sup.mode();
  if (mode == SupervisorMode::kTracking) {
    in_gap_ = sighted_in_gap_ = searched_ = false;
    arrived_s_ = kNaN;
    return;
  }
  if (!Recovering(mode)) return;
  in_gap_ = true;
  const double since_sighting = t_s - predictor_.last_sighting_s();
  switch (mode) {
    case SupervisorMode::kLost:
      if (CanPredict(a) && predictor_.valid() && since_sighting < Horizon(a) && !searched_) {
        sup.Enter(t_s, SupervisorMode::kPredicting,
                  a.segment ? "along the announced segment" : "from the last sightings");
      } else {
        hold_W_ = predictor_.valid() ? predictor_.last_sighting_W() : tip_W;
        arrived_s_ = kNaN;
        sup.Enter(t_s, SupervisorMode::kHeadingToTarget,
                  IsAnnounced(a.target_W) && !(searched_ && sighted_in_gap_) ? "to the announced final location"
                                                                           : "to the last sighting");
      }
      break;
    case SupervisorMode::kPredicting:
      if (since_sighting >= Horizon(a)) {
        hold_W_ = Reference(t_s, a, ActiveLaw::kPredict, mode).p_W;
        arrived_s_ = kNaN;
        sup.Enter(t_s, SupervisorMode::kHeadingToTarget,
                  "prediction horizon " + Fixed(Horizon(a), "%.3g") + " s passed: " +
                      (IsAnnounced(a.target_W) ? "to the announced final location" : "to the last prediction"));
      }
      break;
    case SupervisorMode::kHeadingToTarget: {
      const Eigen::Vector2d target = HeadingTarget(a);
      if ((tip_W - target).norm() > 0.25 * sensor_.fov_m) {
        arrived_s_ = kNaN;
      } else if (std::isnan(arrived_s_)) {
        arrived_s_ = t_s;
      } else if (t_s - arrived_s_ >= params_.search_wait_s) {
        search_ = SearchPattern(params_.search, sensor_, target, t_s);
        searched_ = true;
        sighted_in_gap_ = false;
        sup.Enter(t_s, SupervisorMode::kSearching,
                  "no beam at the expected place for " + Fixed(params_.search_wait_s, "%.3g") +
                      " s: square spiral, rows " + Fixed(1e3 * search_.spacing_m(), "%.1f") + " mm apart, " +
                      Fixed(search_.path_length_m(), "%.3f") + " m in " + Fixed(search_.duration_s(), "%.2f") +
                      " s");
      }
      break;
    }
    case SupervisorMode::kSearching:
      if (search_.Done(t_s)) {
        sup.Enter(t_s, SupervisorMode::kSafeStop,
                  "search over without the beam (" + Fixed(search_.path_length_m(), "%.3f") + " m)");
      }
      break;
    default: break;
  }
}

BeamState Recovery::Reference(double t_s, const Announced& a, ActiveLaw law, SupervisorMode mode) const {
  if (law == ActiveLaw::kSearch) return search_.At(t_s);
  if (law == ActiveLaw::kFallback) return {HeadingTarget(a), Eigen::Vector2d::Zero()};
  // seen again: where it is seen, moving as predicted
  if (mode == SupervisorMode::kReacquiring && sighted_in_gap_) {
    BeamState b;
    b.v_W = BeamVelocity(t_s, a);
    b.p_W = seen_W_ + b.v_W * (t_s - seen_s_);
    return b;
  }
  return a.segment ? a.segment->At(t_s) : predictor_.Predict(t_s);
}

bool Recovery::MayCoast(double t_s, double gap_start_s, const Announced& a) const {
  if (t_s - gap_start_s >= params_.coast_s) return false;
  // the expected acceleration, from the velocity 1 ms either side
  constexpr double kH = 1e-3;
  const Eigen::Vector2d dv = BeamVelocity(t_s + kH, a) - BeamVelocity(t_s - kH, a);
  return dv.norm() <= params_.coast_max_accel_m_s2 * 2.0 * kH;
}

Eigen::Vector2d Recovery::BeamVelocity(double t_s, const Announced& a) const {
  if (a.segment) return a.segment->At(t_s).v_W;
  return predictor_.valid() ? predictor_.Predict(t_s).v_W : Eigen::Vector2d::Zero();
}

}  // namespace beamguide::control
