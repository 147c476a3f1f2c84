// Kinematics of the planar two-link (SCARA) arm of the paper's Fig. 2.
//
// Joint angles q = (theta1, theta2); theta2 is the angle of link 2 relative to
// link 1. The tool frame T sits at the tip of link 2 with x along link 2
// outward and y perpendicular in the plane (the flexible axis), so T is rotated
// by theta12 = theta1 + theta2 from the world frame W.
//
//   p_W = (L1 c1 + L2 c12,  L1 s1 + L2 s12)
//   J_W = [ -L1 s1 - L2 s12   -L2 s12 ]        J_T = R(theta12)^T J_W
//         [  L1 c1 + L2 c12    L2 c12 ]            = [ L1 s2        0  ]
//                                                    [ L2 + L1 c2   L2 ]
// det J_W = det J_T = L1 L2 s2: singular at theta2 = 0 and pi.
#pragma once

#include <Eigen/Core>

#include "beamguide/common/errors.h"
#include "beamguide/control/sincos_table.h"

namespace beamguide::control {

struct TwoLinkGeometry {
  double link1_length_m = 0.30;
  double link2_length_m = 0.75;

  template <class V>
  void VisitFields(V& v) {
    v("link1_length_m", link1_length_m);
    v("link2_length_m", link2_length_m);
  }
  void Validate() const {
    RequirePositive(link1_length_m, "link1_length_m");
    RequirePositive(link2_length_m, "link2_length_m");
  }
};

enum class ElbowBranch { kPositive, kNegative };  // sign of theta2 in (-pi, pi]

// Tool point position in W.
Eigen::Vector2d ForwardKinematics(const TwoLinkGeometry& g, const Eigen::Vector2d& q);

// Inverse kinematics on one branch. Returns false (q untouched) when the point
// is out of reach (|c2| > 1 beyond rounding).
bool InverseKinematics(const TwoLinkGeometry& g, const Eigen::Vector2d& p_W, ElbowBranch branch,
                       Eigen::Vector2d* q);

Eigen::Matrix2d JacobianWorld(const TwoLinkGeometry& g, const Eigen::Vector2d& q);
Eigen::Matrix2d JacobianTool(const TwoLinkGeometry& g, double theta2_rad);
// Same from sin and cos of theta2 (e.g. from the encoder's look-up table).
Eigen::Matrix2d JacobianTool(const TwoLinkGeometry& g, double s2, double c2);

// Eq. (1): joint speeds from the tool-point velocity expressed in T. Needs only
// sin and cos of theta2 (no theta1: no joint-1 encoder). Not defined at s2 = 0.
Eigen::Vector2d Eq1ToolRateToJointRate(const TwoLinkGeometry& g, double s2, double c2,
                                       const Eigen::Vector2d& v_T);

// Eq. (2): joint speeds from the tool-point velocity expressed in W.
Eigen::Vector2d Eq2WorldRateToJointRate(const TwoLinkGeometry& g, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& v_W);

// Rotates a world-frame vector into the tool frame at theta12 = theta1 + theta2.
Eigen::Vector2d WorldToTool(double theta12_rad, const Eigen::Vector2d& v_W);
Eigen::Vector2d ToolToWorld(double theta12_rad, const Eigen::Vector2d& v_T);
// Same from sin and cos of theta12 (e.g. TableSinCos, control/sincos_table.h).
inline Eigen::Vector2d WorldToTool(const SinCos& t12, const Eigen::Vector2d& v_W) {
  return {t12.cos * v_W.x() + t12.sin * v_W.y(), -t12.sin * v_W.x() + t12.cos * v_W.y()};
}
inline Eigen::Vector2d ToolToWorld(const SinCos& t12, const Eigen::Vector2d& v_T) {
  return {t12.cos * v_T.x() - t12.sin * v_T.y(), t12.sin * v_T.x() + t12.cos * v_T.y()};
}

}  // namespace beamguide::control
