#include "beamguide/control/beam_predictor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace beamguide::control {

void BeamPredictor::Observe(double t_s, const Eigen::Vector2d& p_W, bool after_gap) {
  if (after_gap) {
    sightings_.clear();
    moments_kept_ = false;
  }
  sightings_.push_back({t_s, p_W});
  if (moments_kept_) AddMoments(sightings_.back(), 1.0);
  while (sightings_.size() > 2 && t_s - sightings_.front().t_s > params_.fit_window_s) {
    if (moments_kept_) AddMoments(sightings_.front(), -1.0);
    sightings_.pop_front();
  }
  // the origin is the oldest sighting at the last rebuild: rebuilt a window later
  if (moments_kept_ && t_s - moments_.origin_s > 2.0 * params_.fit_window_s) RebuildMoments();
  stale_ = true;
}

void BeamPredictor::AddMoments(const Sighting& s, double sign) const {
  const double u = (s.t_s - moments_.origin_s) / params_.fit_window_s;
  const Eigen::Vector2d dp = s.p_W - moments_.origin_W;
  double uk = sign;
  for (int k = 0; k <= 6; ++k) {
    moments_.u_pow[k] += uk;
    if (k <= 3) moments_.u_pow_p[k] += uk * dp;
    uk *= u;
  }
}

void BeamPredictor::RebuildMoments() const {
  moments_ = Moments{};
  moments_.origin_s = sightings_.front().t_s;
  moments_.origin_W = sightings_.front().p_W;
  for (std::size_t i = 0; i < sightings_.size(); ++i) AddMoments(sightings_[i], 1.0);
}

const BeamPredictor::Fit& BeamPredictor::fit() const {
  if (stale_) Refit();
  return fit_;
}

void BeamPredictor::Refit() const {
  stale_ = false;
  if (!moments_kept_) {
    // first read since the start or a gap: from now on the sums follow every sighting
    RebuildMoments();
    moments_kept_ = true;
  }
  const Sighting& last = sightings_.back();
  fit_ = Fit{};
  fit_.valid = true;
  fit_.t_s = last.t_s;
  fit_.p0_W = last.p_W;
  const std::size_t n = sightings_.size();
  if (n < 2) return;
  // least squares: a polynomial in u of degree up to 3 (a cubic keeps the
  // jerk of an arc, v w^2, out of the velocity and acceleration), from its
  // normal equations; fixed-size, at most 4 x 4
  const int order = static_cast<int>(std::min<std::size_t>(3, n - 1));
  using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using Rhs = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, 4, 2>;
  Normal N(order + 1, order + 1);
  Rhs r(order + 1, 2);
  for (int j = 0; j <= order; ++j) {
    for (int k = 0; k <= order; ++k) N(j, k) = moments_.u_pow[j + k];
    r.row(j) = moments_.u_pow_p[j].transpose();
  }
  const Rhs c = N.ldlt().solve(r);
  // velocity and acceleration at the last sighting, back in seconds
  const double T = params_.fit_window_s;
  const double u = (last.t_s - moments_.origin_s) / T;
  Eigen::Vector2d v0 = Eigen::Vector2d::Zero(), a0 = Eigen::Vector2d::Zero();
  double u_k1 = 1.0;  // u^(k-1)
  for (int k = 1; k <= order; ++k) {
    v0 += k * u_k1 * c.row(k).transpose();
    u_k1 *= u;
  }
  double u_k2 = 1.0;  // u^(k-2)
  for (int k = 2; k <= order; ++k) {
    a0 += k * (k - 1) * u_k2 * c.row(k).transpose();
    u_k2 *= u;
  }
  v0 /= T;
  a0 /= T * T;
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
