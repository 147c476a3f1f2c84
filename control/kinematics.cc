#include "beamguide/control/kinematics.h"

#include <cmath>

namespace beamguide::control {

Eigen::Vector2d ForwardKinematics(const TwoLinkGeometry& g, const Eigen::Vector2d& q) {
  const double q12 = q[0] + q[1];
  return {g.link1_length_m * std::cos(q[0]) + g.link2_length_m * std::cos(q12),
          g.link1_length_m * std::sin(q[0]) + g.link2_length_m * std::sin(q12)};
}

bool InverseKinematics(const TwoLinkGeometry& g, const Eigen::Vector2d& p_W, ElbowBranch branch,
                       Eigen::Vector2d* q) {
  const double l1 = g.link1_length_m, l2 = g.link2_length_m;
  double c2 = (p_W.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  constexpr double kRounding = 1e-12;
  if (!std::isfinite(c2) || std::fabs(c2) > 1.0 + kRounding) return false;
  c2 = std::fmax(-1.0, std::fmin(1.0, c2));
  double theta2 = std::acos(c2);
  if (branch == ElbowBranch::kNegative) theta2 = -theta2;
  const double theta1 =
      std::atan2(p_W.y(), p_W.x()) - std::atan2(l2 * std::sin(theta2), l1 + l2 * c2);
  *q = {std::remainder(theta1, 2.0 * M_PI), theta2};
  return true;
}

Eigen::Matrix2d JacobianWorld(const TwoLinkGeometry& g, const Eigen::Vector2d& q) {
  const double l1 = g.link1_length_m, l2 = g.link2_length_m;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  Eigen::Matrix2d j;
  j << -l1 * s1 - l2 * s12, -l2 * s12,  //
      l1 * c1 + l2 * c12, l2 * c12;
  return j;
}

Eigen::Matrix2d JacobianTool(const TwoLinkGeometry& g, double theta2_rad) {
  return JacobianTool(g, std::sin(theta2_rad), std::cos(theta2_rad));
}

Eigen::Matrix2d JacobianTool(const TwoLinkGeometry& g, double s2, double c2) {
  const double l1 = g.link1_length_m, l2 = g.link2_length_m;
  Eigen::Matrix2d j;
  j << l1 * s2, 0.0,  //
      l2 + l1 * c2, l2;
  return j;
}

Eigen::Vector2d Eq1ToolRateToJointRate(const TwoLinkGeometry& g, double s2, double c2,
                                       const Eigen::Vector2d& v_T) {
  const double l1 = g.link1_length_m, l2 = g.link2_length_m;
  const double inv_det = 1.0 / (l1 * l2 * s2);
  return {inv_det * (l2 * v_T.x()),  //
          inv_det * ((-l2 - l1 * c2) * v_T.x() + l1 * s2 * v_T.y())};
}

Eigen::Vector2d Eq2WorldRateToJointRate(const TwoLinkGeometry& g, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& v_W) {
  const double l1 = g.link1_length_m, l2 = g.link2_length_m;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
  const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  const double inv_det = 1.0 / (l1 * l2 * std::sin(q[1]));
  return {inv_det * (l2 * c12 * v_W.x() + l2 * s12 * v_W.y()),
          inv_det * ((-l1 * c1 - l2 * c12) * v_W.x() + (-l1 * s1 - l2 * s12) * v_W.y())};
}

Eigen::Vector2d WorldToTool(double theta12_rad, const Eigen::Vector2d& v_W) {
  const double c = std::cos(theta12_rad), s = std::sin(theta12_rad);
  return {c * v_W.x() + s * v_W.y(), -s * v_W.x() + c * v_W.y()};
}

Eigen::Vector2d ToolToWorld(double theta12_rad, const Eigen::Vector2d& v_T) {
  const double c = std::cos(theta12_rad), s = std::sin(theta12_rad);
  return {c * v_T.x() - s * v_T.y(), s * v_T.x() + c * v_T.y()};
}

}  // namespace beamguide::control
