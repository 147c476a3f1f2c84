#include "beamguide/sim/arm/arm_multibody.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>

#include <algorithm>
#include <stdexcept>

namespace beamguide::sim {

struct ArmMultibody::Impl {
  PlanarChain chain;
  int n = 0;
  std::array<bool, 2> locked{};
  std::array<double, 2> q_lock{};
  std::unique_ptr<btMultiBody> mb;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;

  bool Locked(int j) const { return j < 2 && locked[static_cast<size_t>(j)]; }
};

namespace {

// Bullet wants all three principal moments; the planar arm only uses izz.
btVector3 LinkInertia(const ChainBody& b) {
  return btVector3(std::max(1e-9, 0.01 * b.izz_kg_m2), std::max(1e-9, b.izz_kg_m2), std::max(1e-9, b.izz_kg_m2));
}

btVector3 ParentComToPivot(const PlanarChain& chain, int j) {
  return j == 0 ? btVector3(0.0, 0.0, 0.0) : btVector3(chain.body(j - 1).length_m - chain.body(j - 1).com_m, 0.0, 0.0);
}

}  // namespace

ArmMultibody::ArmMultibody(const PlanarChain& chain, const std::array<bool, 2>& locked,
                           const std::array<double, 2>& q0_rad)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.chain = chain;
  s.n = chain.size();
  s.locked = locked;
  s.q_lock = q0_rad;
  const int n = s.n;
  s.mb = std::make_unique<btMultiBody>(n, btScalar(1.0), btVector3(1.0, 1.0, 1.0), true, false);
  btMultiBody& mb = *s.mb;
  mb.setLinearDamping(0.0);  // Bullet's default 0.04 would add unmodelled damping
  mb.setAngularDamping(0.0);
  mb.setMaxCoordinateVelocity(1e6);
  mb.setHasSelfCollision(false);
  const btVector3 z(0.0, 0.0, 1.0);
  for (int j = 0; j < n; ++j) {
    const ChainBody& b = chain.body(j);
    const btVector3 inertia = LinkInertia(b);
    const btVector3 parent_com_to_pivot = ParentComToPivot(chain, j);
    const btVector3 pivot_to_com(b.com_m, 0.0, 0.0);
    if (s.Locked(j)) {
      const btQuaternion rot(z, -(b.joint_offset_rad + s.q_lock[static_cast<size_t>(j)]));
      mb.setupFixed(j, b.mass_kg, inertia, j - 1, rot, parent_com_to_pivot, pivot_to_com, true);
    } else {
      const btQuaternion rot(z, -b.joint_offset_rad);  // parent-to-this at q = 0
      mb.setupRevolute(j, b.mass_kg, inertia, j - 1, rot, z, parent_com_to_pivot, pivot_to_com, true);
    }
  }
  mb.finalizeMultiDof();
  for (int j = 0; j < 2; ++j) {
    if (!s.Locked(j)) mb.setJointPos(j, s.q_lock[static_cast<size_t>(j)]);
  }
}

ArmMultibody::~ArmMultibody() = default;

void ArmMultibody::Read(Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  const Impl& s = *impl_;
  for (int j = 0; j < s.n; ++j) {
    if (s.Locked(j)) {
      q[j] = s.q_lock[static_cast<size_t>(j)];
      qd[j] = 0.0;
    } else {
      q[j] = s.mb->getJointPos(j);
      qd[j] = s.mb->getJointVel(j);
    }
  }
}

void ArmMultibody::Step(const Eigen::VectorXd& tau, double h) {
  Impl& s = *impl_;
  s.mb->clearForcesAndTorques();
  for (int j = 0; j < s.n; ++j) {
    if (s.Locked(j)) continue;
    s.mb->addJointTorque(j, tau[j]);
  }
  s.mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(h, s.scratch_r, s.scratch_v, s.scratch_m, false, false,
                                                             false);
  s.mb->stepPositionsMultiDof(h);
}

void ArmMultibody::SetInertias(const PlanarChain& chain) {
  Impl& s = *impl_;
  if (chain.size() != s.n) throw std::logic_error("ArmMultibody::SetInertias: a chain of another size");
  for (int j = 0; j < s.n; ++j) {
    const ChainBody& b = chain.body(j);
    if (b.length_m != s.chain.body(j).length_m) throw std::logic_error("ArmMultibody::SetInertias: a body changed length");
    btMultibodyLink& link = s.mb->getLink(j);
    link.m_mass = b.mass_kg;
    link.m_inertiaLocal = LinkInertia(b);
    link.m_dVector = btVector3(b.com_m, 0.0, 0.0);  // this pivot to this centre of mass
    link.m_eVector = ParentComToPivot(chain, j);
  }
  s.chain = chain;
}

Eigen::Vector2d ArmMultibody::TipPosition() const {
  const Impl& s = *impl_;
  const int last = s.n - 1;
  const ChainBody& b = s.chain.body(last);
  const btVector3 p = s.mb->localPosToWorld(last, btVector3(b.length_m - b.com_m, 0.0, 0.0));
  return {p.x(), p.y()};
}

}  // namespace beamguide::sim
