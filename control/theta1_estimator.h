// Theta1Estimator: joint 1 without an encoder (the paper's section 2 and [8]).
//
// While the beam is seen, the guidance system knows where the beam is in W
// (p_beam_W) and the sensor measures the tool point's offset from it (e_T), so
// the tool point is p_W = p_beam_W - R(theta12) e_T. Inverse kinematics of p_W
// on the branch of the measured theta2 then gives theta1 (Anchor). After the
// beam is lost, theta1 is propagated by integrating the joint-1 speed
// (Propagate): the measured motor speed where a tachometer exists, otherwise
// the speed reference.
//
// Drift: the anchored value errs by the sensor's offset error over the arm's
// reach (~1e-5 m / 0.8 m, negligible) plus the effect of theta2's
// quantisation on the IK (the IK uses p_W, not the encoder's theta2, so it is
// exact for a perfect geometry; a geometry error dL gives about dL / r rad).
// Propagation adds the integral of the speed error: with the speed reference
// and a velocity loop that lags by tau, the drift is about tau * (speed change)
// per manoeuvre (bounded, not growing), plus any scale error (e.g. 1% of the
// angle moved); with a tachometer, its bias times the time lost. During a loss
// of T seconds moving by dtheta, expect |error| <~ tau |dtheta1_dot| + 0.01 |dtheta| + b T.
#pragma once

#include <Eigen/Core>

#include "beamguide/control/kinematics.h"

namespace beamguide::control {

class Theta1Estimator {
 public:
  explicit Theta1Estimator(const TwoLinkGeometry& geometry) : geometry_(geometry) { geometry_.Validate(); }

  // Anchors theta1 from a sighting, in closed form (the offset is part of
  // link 2 for the IK; no iteration on theta12). theta2_meas selects the IK
  // branch. Returns false when p_W is out of reach of the nominal geometry
  // (estimate unchanged).
  bool Anchor(const Eigen::Vector2d& p_beam_W, const Eigen::Vector2d& offset_T_m, double theta2_meas_rad);
  // Integrates the joint-1 speed over dt.
  void Propagate(double theta1_dot_rad_s, double dt_s) { theta1_rad_ += theta1_dot_rad_s * dt_s; }
  void Set(double theta1_rad) { theta1_rad_ = theta1_rad; anchored_ = true; }

  double theta1_rad() const { return theta1_rad_; }
  bool anchored() const { return anchored_; }
  // theta2 from the same inverse kinematics (a finer value than the encoder's).
  double theta2_ik_rad() const;

 private:
  TwoLinkGeometry geometry_;
  double theta1_rad_ = 0.0;
  // the last anchoring's IK, for theta2_ik_rad() (computed when read)
  Eigen::Vector2d ik_elbow_ = Eigen::Vector2d::UnitX();  // L2' (cos, sin) of theta2 + alpha
  Eigen::Vector2d ik_link2_ = Eigen::Vector2d::UnitX();  // (L2 + e_x, e_y)
  // the angle of u, from the base direction below (see the .cc)
  double AngleOf(const Eigen::Vector2d& u);
  Eigen::Vector2d base_u_ = Eigen::Vector2d::Zero();  // zero: the first sighting takes a base
  double base_angle_rad_ = 0.0;
  bool anchored_ = false;
};

}  // namespace beamguide::control
