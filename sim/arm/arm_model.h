// The calibrated linear model of the arm (after Pinocchio's model/data split:
// built once from ArmPlant::Params, then read by every plant made from them).
// Pure linear algebra, no Bullet (DESIGN.md s. 5):
// - calibration: hinge stiffness k = EI / l from the static tip stiffness, tip
//   mass by bisection on the locked-joint first mode;
// - mode analysis: locked-joint modes Phi (mass-normalised), modal damping
//   C = M Phi diag(2 zeta w) Phi^T M on the hinge coordinates;
// - step limit: the largest step that the linearised plant (hinges, gear
//   contact, speed loops, regularised friction) integrates stably, 10% margin.
// Internal to sim/arm (installed only because the folder's headers are).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "beamguide/sim/arm/arm_plant.h"
#include "beamguide/sim/arm/planar_chain.h"

namespace beamguide::sim {

struct ArmModel {
  PlanarChain chain;            // link 1, hub, N segments (tip lumped in the last)
  int segments = 0;
  double hinge_k = 0.0;         // N m / rad, every spring joint
  Eigen::MatrixXd flex_mass;    // N x N, locked joints, straight link
  Eigen::MatrixXd flex_modes;   // Phi, mass-normalised columns
  Eigen::VectorXd flex_omega;   // rad/s
  Eigen::MatrixXd flex_damping; // C = M Phi diag(2 zeta w) Phi^T M
  std::array<double, 2> gear_c = {0.0, 0.0};  // N m s / rad, gear contact damping per joint
  ArmPlant::Derived derived;
};

// Checks every field, calibrates and checks the step; throws ConfigError naming the key.
ArmModel BuildArmModel(const ArmPlant::Params& p);

// The same arm carrying extra_tip_mass_kg more at the tip (a payload picked
// up or, negative, put down): the chain, modes and modal damping redone for
// the new tip; the step limit re-checked. ConfigError if the tip mass would
// not stay positive.
ArmModel WithExtraTipMass(const ArmPlant::Params& p, const ArmModel& m, double extra_tip_mass_kg);

// BuildArmModel through a small cache keyed by every field's bits, so that
// Params::Validate() at load and the plant's construction build it once.
std::shared_ptr<const ArmModel> SharedArmModel(const ArmPlant::Params& p);

namespace arm_detail {
constexpr double kPi = 3.14159265358979323846;
std::string Num(double v);  // 6 significant digits, for messages
}  // namespace arm_detail

}  // namespace beamguide::sim
