#include "beamguide/control/theta1_estimator.h"

#include <cmath>

namespace beamguide::control {

bool Theta1Estimator::Anchor(const Eigen::Vector2d& p_beam_W, const Eigen::Vector2d& offset_T_m,
                             double theta2_meas_rad) {
  // p_beam = L1 u(theta1) + L2 u(theta12) + R(theta12) e_T = L1 u(theta1) + L2' u(theta12 + alpha)
  // with (L2 + e_x, e_y) = L2' u(alpha): the measured offset lengthens and
  // turns link 2, and the IK of p_beam on the links (L1, L2') gives theta1 and
  // theta2 + alpha directly (the fixed point of iterating the rotation of e_T).
  // With the elbow's cosine c2 and sine s2 on (L1, L2'), the two legs of the
  // IK are a = L1 + L2' c2 = (|p|^2 + L1^2 - L2'^2) / (2 L1) and b = L2' s2 =
  // sqrt(L2'^2 - (a - L1)^2): no division by L2' and no sqrt of it.
  const double l1 = geometry_.link1_length_m;
  const double ax = geometry_.link2_length_m + offset_T_m.x(), ay = offset_T_m.y();
  const double l2_squared = ax * ax + ay * ay;
  const double a = (p_beam_W.squaredNorm() + l1 * l1 - l2_squared) * (0.5 / l1);
  const double b_squared = l2_squared - (a - l1) * (a - l1);
  // out of reach (|c2| > 1 beyond rounding) or not finite (the comparison is false for NaN)
  constexpr double kRounding = 1e-12;
  if (!(b_squared >= -2.0 * kRounding * l2_squared) || !std::isfinite(a)) return false;
  // the branch of the measured theta2 (alpha, |e_T| / L2 < 0.01 rad, moves it off the branch only at theta2 ~ 0)
  double b = std::sqrt(std::fmax(0.0, b_squared));
  if (theta2_meas_rad < 0.0) b = -b;
  // theta1 = angle(p_beam) - angle(a, b) = angle(u)
  const Eigen::Vector2d u(p_beam_W.x() * a + p_beam_W.y() * b, p_beam_W.y() * a - p_beam_W.x() * b);
  theta1_rad_ = AngleOf(u);
  ik_elbow_ = {a - l1, b};  // L2' (c2, s2)
  ik_link2_ = {ax, ay};
  anchored_ = true;
  return true;
}

double Theta1Estimator::AngleOf(const Eigen::Vector2d& u) {
  // theta1 moves little between sightings, so it is the angle of a base
  // direction u0 (one atan2) plus the small angle t from u0 to u:
  // atan(t) = t - t^3/3 + t^5/5 - t^7/7 for |t| <= kMaxStep (the first term
  // left out, t^9/9, is below 1.2e-19 rad), one division instead of atan2.
  // The base is taken again, with atan2, once u has turned by more than that.
  constexpr double kMaxStep = 0.01;
  const double cross = base_u_.x() * u.y() - base_u_.y() * u.x();
  const double dot = base_u_.dot(u);
  if (dot > 0.0 && std::fabs(cross) <= kMaxStep * dot) {
    const double t = cross / dot, t2 = t * t;
    return base_angle_rad_ + t * (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0))));
  }
  base_u_ = u;
  base_angle_rad_ = std::atan2(u.y(), u.x());
  return base_angle_rad_;
}

double Theta1Estimator::theta2_ik_rad() const {
  return std::atan2(ik_elbow_.y(), ik_elbow_.x()) - std::atan2(ik_link2_.y(), ik_link2_.x());
}

}  // namespace beamguide::control
