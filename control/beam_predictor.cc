#include "beamguide/control/beam_predictor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace beamguide::control {

void BeamPredictor::Observe(double t_s, const Eigen::Vector2d& p_W, bool after_gap) {
  if (after_gap) sightings_.clear();
  sightings_.push_back({t_s, p_W});
  while (sightings_.size() > 2 && t_s - sightings_.front().t_s > params_.fit_window_s) sightings_.pop_front();
  stale_ = true;
}

const BeamPredictor::Fit& BeamPredictor::fit() const {
  if (stale_) Refit();
  return fit_;
}

void BeamPredictor::Refit() const {
  stale_ = false;
  const Sighting& last = sightings_.back();
  fit_ = Fit{};
  fit_.valid = true;
  fit_.t_s = last.t_s;
  fit_.p0_W = last.p_W;
  const std::size_t n = sightings_.size();
  if (n < 2) return;
  // least squares in tau = t - t_last: a polynomial of degree up to 3 (a
  // cubic keeps the jerk of an arc, v w^2, out of the velocity and acceleration)
  const int order = static_cast<int>(std::min<std::size_t>(3, n - 1));
  Eigen::MatrixXd A(static_cast<Eigen::Index>(n), order + 1);
  Eigen::MatrixXd b(static_cast<Eigen::Index>(n), 2);
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = sightings_[i].t_s - last.t_s;
    const auto r = static_cast<Eigen::Index>(i);
    for (int k = 0; k <= order; ++k) A(r, k) = std::pow(tau, k);
    b.row(r) = sightings_[i].p_W.transpose();
  }
  const Eigen::MatrixXd c = A.colPivHouseholderQr().solve(b);
  const Eigen::Vector2d v0 = c.row(1).transpose();
  const Eigen::Vector2d a0 = order >= 2 ? Eigen::Vector2d(2.0 * c.row(2).transpose()) : Eigen::Vector2d::Zero();
  fit_.speed_m_s = v0.norm();
  // below 1 mm/s the heading is noise: the beam stands still
  if (fit_.speed_m_s < 1e-3) {
    fit_.speed_m_s = 0.0;
    return;
  }
  fit_.heading_rad = std::atan2(v0.y(), v0.x());
  fit_.tangential_accel_m_s2 = a0.dot(v0) / fit_.speed_m_s;
  const double k = (v0.x() * a0.y() - v0.y() * a0.x()) / std::pow(fit_.speed_m_s, 3);
  fit_.curvature_per_m = std::clamp(k, -params_.max_curvature_per_m, params_.max_curvature_per_m);
}

BeamState BeamPredictor::Predict(double t_s) const {
  const Fit& f = fit();
  BeamState b;
  b.p_W = f.p0_W;
  if (!f.valid || f.speed_m_s == 0.0) return b;
  const double tau = std::max(0.0, t_s - f.t_s);
  // speed: falls with a negative tangential acceleration until the beam stops
  const double a = std::min(0.0, f.tangential_accel_m_s2);
  const double t_stop = a < 0.0 ? -f.speed_m_s / a : std::numeric_limits<double>::infinity();
  const double tm = std::min(tau, t_stop);
  const double d = f.speed_m_s * tm + 0.5 * a * tm * tm;
  const double speed = tau < t_stop ? f.speed_m_s + a * tau : 0.0;
  const double k = f.curvature_per_m;
  const double psi0 = f.heading_rad, psi = psi0 + k * d;
  if (std::fabs(k * d) < 1e-9) {
    b.p_W += d * Eigen::Vector2d(std::cos(psi0), std::sin(psi0));
  } else {
    b.p_W += Eigen::Vector2d(std::sin(psi) - std::sin(psi0), std::cos(psi0) - std::cos(psi)) / k;
  }
  b.v_W = speed * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  return b;
}

}  // namespace beamguide::control
