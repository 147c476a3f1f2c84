#include "beamguide/control/search_pattern.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace beamguide::control {

double SearchPattern::SpeedBound(const Params& p, const SensorModel& sensor) {
  const double td = sensor.frame_period_s + sensor.latency_s;
  const double usable = (1.0 - p.overlap_fraction) * sensor.fov_m;
  return p.accel_m_s2 * (std::sqrt(td * td + 2.0 * usable / p.accel_m_s2) - td);
}

void SearchPattern::Params::Validate(const SensorModel& sensor) const {
  Validate();
  const double bound = SpeedBound(*this, sensor);
  if (speed_m_s > bound) {
    throw ConfigError("reacquisition.search.speed_m_s: " + std::to_string(speed_m_s) +
                      " m/s is above the speed at which the detector still catches a spot crossing it (" +
                      std::to_string(bound) + " m/s for this field of view, frame period and accel_m_s2)");
  }
}

SearchPattern::SearchPattern(const Params& params, const SensorModel& sensor, const Eigen::Vector2d& center_W,
                             double t0_s)
    : params_(params), spacing_m_((1.0 - params.overlap_fraction) * sensor.fov_m), t0_s_(t0_s) {
  params_.Validate(sensor);
  const Eigen::Vector2d dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const double a = params_.accel_m_s2, vmax = Speed(params_, sensor);
  Eigen::Vector2d p = center_W;
  corners_.push_back(p);
  double t = 0.0;
  // legs d, d, 2d, 2d, ... until a leg's half length passes max_radius_m
  for (int i = 0;; ++i) {
    const int k = i / 2 + 1;
    const double length = k * spacing_m_;
    if (0.5 * length > params_.max_radius_m) break;
    Leg leg{t, length, 0.0, 0.0, 0.0};
    // rest to rest: triangular when the leg is too short to reach the speed
    leg.v_peak_m_s = std::min(vmax, std::sqrt(a * length));
    leg.t_accel_s = leg.v_peak_m_s / a;
    leg.t_cruise_s = (length - leg.v_peak_m_s * leg.t_accel_s) / leg.v_peak_m_s;
    const double leg_time = 2.0 * leg.t_accel_s + leg.t_cruise_s;
    if (t + leg_time > params_.max_time_s) break;
    legs_.push_back(leg);
    t += leg_time;
    p += length * dirs[i % 4];
    corners_.push_back(p);
  }
  duration_s_ = t;
}

double SearchPattern::path_length_m() const {
  double sum = 0.0;
  for (const Leg& leg : legs_) sum += leg.length_m;
  return sum;
}

BeamState SearchPattern::At(double t_s) const {
  BeamState b;
  b.p_W = corners_.back();
  const double t = t_s - t0_s_;
  if (legs_.empty() || t >= duration_s_) return b;
  if (t <= 0.0) {
    b.p_W = corners_.front();
    return b;
  }
  // the leg that runs at t
  std::size_t i = 0;
  while (i + 1 < legs_.size() && legs_[i + 1].t0_s <= t) ++i;
  const Leg& leg = legs_[i];
  const Eigen::Vector2d dir = (corners_[i + 1] - corners_[i]) / leg.length_m;
  const double a = params_.accel_m_s2, tau = t - leg.t0_s;
  double s = 0.0, v = 0.0;
  if (tau < leg.t_accel_s) {
    s = 0.5 * a * tau * tau, v = a * tau;
  } else if (tau < leg.t_accel_s + leg.t_cruise_s) {
    s = 0.5 * leg.v_peak_m_s * leg.t_accel_s + leg.v_peak_m_s * (tau - leg.t_accel_s), v = leg.v_peak_m_s;
  } else {
    const double td = std::min(tau - leg.t_accel_s - leg.t_cruise_s, leg.t_accel_s);
    s = leg.length_m - 0.5 * a * (leg.t_accel_s - td) * (leg.t_accel_s - td);
    v = a * (leg.t_accel_s - td);
  }
  b.p_W = corners_[i] + s * dir;
  b.v_W = v * dir;
  return b;
}

}  // namespace beamguide::control
