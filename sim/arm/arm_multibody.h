// The arm's link side in Bullet: a fixed-base btMultiBody (double precision,
// all joint axes z) built from the calibrated PlanarChain,
//   base -(joint 1)- link 1 -(joint 2)- hub -(spring)- seg 1 - ... -(spring)- seg N + tip body,
// a locked joint being a fixed link at its initial angle. One step is
// Bullet's articulated-body algorithm (velocities) and position update
// (semi-implicit Euler) called directly on the multibody: no dynamics world,
// no constraint solver, no collision, so every actuator, spring, damper and
// friction is a joint torque given by the caller (DESIGN.md s. 6).
// Bullet stays in the .cc file.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>

#include "beamguide/sim/arm/planar_chain.h"

namespace beamguide::sim {

class ArmMultibody {
 public:
  // chain: joint 1, joint 2, then the hinges; q0: the two joint angles at the start.
  ArmMultibody(const PlanarChain& chain, const std::array<bool, 2>& locked, const std::array<double, 2>& q0_rad);
  ~ArmMultibody();
  ArmMultibody(const ArmMultibody&) = delete;
  ArmMultibody& operator=(const ArmMultibody&) = delete;

  // Joint angles and speeds (chain.size() each); a locked joint at its angle, at rest.
  void Read(Eigen::VectorXd& q, Eigen::VectorXd& qd) const;
  // One step of h with the joint torques tau (chain.size(); locked joints' entries unused).
  void Step(const Eigen::VectorXd& tau, double h);
  // The distal end of the last body, from Bullet's own link transform.
  Eigen::Vector2d TipPosition() const;
  // New masses, inertias and centres of mass (same bodies, same lengths, the
  // joint state kept): a payload taken up or put down while the arm runs.
  void SetInertias(const PlanarChain& chain);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beamguide::sim
