#include "beamguide/sim/arm/planar_chain.h"

#include <cmath>

namespace beamguide::sim {

namespace {
Eigen::Vector2d Dir(double a) { return {std::cos(a), std::sin(a)}; }
// z x r for a planar vector r
Eigen::Vector2d ZCross(const Eigen::Vector2d& r) { return {-r.y(), r.x()}; }
}  // namespace

void PlanarChain::Kinematics(const Eigen::VectorXd& q, std::vector<Eigen::Vector2d>* hinges,
                             std::vector<double>* angles) const {
  const int n = size();
  hinges->assign(static_cast<size_t>(n + 1), Eigen::Vector2d::Zero());
  angles->assign(static_cast<size_t>(n), 0.0);
  double a = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int j = 0; j < n; ++j) {
    a += bodies_[static_cast<size_t>(j)].joint_offset_rad + q[j];
    (*hinges)[static_cast<size_t>(j)] = p;
    (*angles)[static_cast<size_t>(j)] = a;
    p += bodies_[static_cast<size_t>(j)].length_m * Dir(a);
  }
  (*hinges)[static_cast<size_t>(n)] = p;
}

Eigen::Vector2d PlanarChain::EndPoint(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Vector2d> h;
  std::vector<double> a;
  Kinematics(q, &h, &a);
  return h.back();
}

void PlanarChain::EndPose(const Eigen::VectorXd& q, Eigen::Vector2d* end, double* angle) const {
  double a = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int j = 0; j < size(); ++j) {
    a += bodies_[static_cast<size_t>(j)].joint_offset_rad + q[j];
    p += bodies_[static_cast<size_t>(j)].length_m * Dir(a);
  }
  *end = p;
  *angle = a;
}

double PlanarChain::EndAngle(const Eigen::VectorXd& q) const {
  double a = 0.0;
  for (int j = 0; j < size(); ++j) a += bodies_[static_cast<size_t>(j)].joint_offset_rad + q[j];
  return a;
}

Eigen::VectorXd PlanarChain::EndForceToJointTorques(const Eigen::VectorXd& q, const Eigen::Vector2d& f_W) const {
  std::vector<Eigen::Vector2d> h;
  std::vector<double> a;
  Kinematics(q, &h, &a);
  Eigen::VectorXd tau(size());
  // tau_k = (z x (p_end - h_k)) . f
  for (int k = 0; k < size(); ++k) tau[k] = ZCross(h.back() - h[static_cast<size_t>(k)]).dot(f_W);
  return tau;
}

Eigen::MatrixXd PlanarChain::MassMatrix(const Eigen::VectorXd& q) const {
  const int n = size();
  std::vector<Eigen::Vector2d> h;
  std::vector<double> a;
  Kinematics(q, &h, &a);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd jv(2, n);
  for (int j = 0; j < n; ++j) {
    const ChainBody& b = bodies_[static_cast<size_t>(j)];
    const Eigen::Vector2d com = h[static_cast<size_t>(j)] + b.com_m * Dir(a[static_cast<size_t>(j)]);
    jv.setZero();
    for (int k = 0; k <= j; ++k) jv.col(k) = ZCross(com - h[static_cast<size_t>(k)]);
    m += b.mass_kg * jv.transpose() * jv;
    m.topLeftCorner(j + 1, j + 1).array() += b.izz_kg_m2;
  }
  return m;
}

double PlanarChain::KineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  return 0.5 * qd.dot(MassMatrix(q) * qd);
}

double PlanarChain::TotalMass() const {
  double m = 0.0;
  for (const auto& b : bodies_) m += b.mass_kg;
  return m;
}

}  // namespace beamguide::sim
