// Planar serial chain of rigid bodies joined by revolute joints about z: the
// linear-algebra twin of the Bullet multibody in arm_plant.cc.
//
// Body j has its proximal hinge at its origin and x along the body; its distal
// hinge (the next body's proximal hinge) is at (length_m, 0) and its centre of
// mass at (com_m, 0). Absolute angle: alpha_j = alpha_{j-1} + joint_offset_rad_j
// + q_j. The plant uses it for calibration (mass and stiffness matrices), the
// stability check of its step, the rigid-link prediction of the tip, the tip
// force Jacobian and the energy; the Bullet multibody does the time
// integration. Bullet never appears here.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace beamguide::sim {

struct ChainBody {
  double length_m = 0.0;          // proximal hinge to distal hinge
  double com_m = 0.0;             // proximal hinge to centre of mass, along the body
  double mass_kg = 0.0;
  double izz_kg_m2 = 0.0;         // about the centre of mass
  double joint_offset_rad = 0.0;  // fixed rotation of the body at q_j = 0
};

class PlanarChain {
 public:
  PlanarChain() = default;
  explicit PlanarChain(std::vector<ChainBody> bodies) : bodies_(std::move(bodies)) {}

  int size() const { return static_cast<int>(bodies_.size()); }
  const ChainBody& body(int j) const { return bodies_[static_cast<size_t>(j)]; }

  // Hinge positions (size()+1 points; the last is the distal end of the last
  // body) and absolute body angles (size()).
  void Kinematics(const Eigen::VectorXd& q, std::vector<Eigen::Vector2d>* hinges,
                  std::vector<double>* angles) const;
  Eigen::Vector2d EndPoint(const Eigen::VectorXd& q) const;
  // The end point and the last body's angle, bit for bit those of
  // Kinematics, without its lists (the loop asks every physics step).
  void EndPose(const Eigen::VectorXd& q, Eigen::Vector2d* end, double* angle) const;
  double EndAngle(const Eigen::VectorXd& q) const;

  // Joint torques equivalent to the planar force f_W applied at the end point.
  Eigen::VectorXd EndForceToJointTorques(const Eigen::VectorXd& q, const Eigen::Vector2d& f_W) const;

  // Joint-space mass matrix M(q) (size() x size()).
  Eigen::MatrixXd MassMatrix(const Eigen::VectorXd& q) const;
  double KineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  double TotalMass() const;

 private:
  std::vector<ChainBody> bodies_;
};

}  // namespace beamguide::sim
