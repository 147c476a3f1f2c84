// The plant: one fixed step of the whole arm (tip disturbance, bending springs
// and modal damping, the two drives, the Bullet multibody) and the state put
// out after it. The model it runs is built once from the Params (arm_model.h);
// the drives are Drive blocks (drive.h); Bullet is in arm_multibody.cc.
#include "beamguide/sim/arm/arm_plant.h"

#include <array>
#include <cmath>

#include "beamguide/sim/arm/arm_model.h"
#include "beamguide/sim/arm/arm_multibody.h"
#include "beamguide/sim/arm/drive.h"

namespace beamguide::sim {

using arm_detail::Num;

namespace {

Eigen::Matrix2d Rot(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// The detector's pose in W: at the end of the chain, turned with the last body, at the tip's height.
Eigen::Isometry3d TipPoseAt(const Eigen::Vector2d& end, double end_angle_rad, double height_m) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = Eigen::AngleAxisd(end_angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  x.translation() = Eigen::Vector3d(end.x(), end.y(), height_m);
  return x;
}

const ArmPlant::JointParams& Joint(const ArmPlant::Params& p, int j) { return j == 0 ? p.joint1 : p.joint2; }

Drive::Params DriveParams(const ArmPlant::Params& p, const ArmModel& m, int j) {
  const ArmPlant::JointParams& jp = Joint(p, j);
  Drive::Params d;
  d.step_s = p.step_s;
  d.motor_inertia_kg_m2 = jp.motor_inertia_kg_m2;
  d.torque_limit_n_m = jp.torque_limit_n_m;
  d.velocity_gain_n_m_s_per_rad = jp.velocity_gain_n_m_s_per_rad;
  d.velocity_integral_gain_n_m_per_rad = jp.velocity_integral_gain_n_m_per_rad;
  d.gear_stiffness_n_m_per_rad = jp.gear_stiffness_n_m_per_rad;
  d.gear_damping_n_m_s_per_rad = m.gear_c[static_cast<size_t>(j)];
  d.backlash_rad = jp.backlash_rad;
  d.motor_friction_n_m = jp.motor_friction_n_m;
  d.link_friction_n_m = jp.link_friction_n_m;
  d.link_friction_smoothing_rad_s = jp.link_friction_smoothing_rad_s;
  d.zero_offset_rad = j == 0 ? p.geometry.joint1_zero_offset_rad : p.geometry.joint2_zero_offset_rad;
  return d;
}

}  // namespace

struct ArmPlant::Impl {
  Params p;
  std::shared_ptr<const ArmModel> model;
  const ArmModel* mp;  // *model; replaced when a payload changes the tip
  int n = 0;  // chain coordinates: q1, q2, N hinges
  std::array<bool, 2> locked{};
  std::array<Drive, 2> drives;
  ArmMultibody body;
  std::array<double, 2> w_ref{};
  std::array<Drive::Output, 2> drive_out{};  // of the last step (zero for a locked joint)
  // disturbances
  Eigen::Vector2d f_const = Eigen::Vector2d::Zero();
  ForceFrame f_const_frame = ForceFrame::kWorld;
  std::function<Eigen::Vector2d(double)> f_fn;
  ForceFrame f_fn_frame = ForceFrame::kWorld;
  Eigen::Vector2d impulse = Eigen::Vector2d::Zero();
  ForceFrame impulse_frame = ForceFrame::kWorld;
  bool impulse_pending = false;
  Eigen::Vector2d last_force_W = Eigen::Vector2d::Zero();
  std::int64_t step = 0;
  control::Encoder enc1, enc2;
  // work vectors
  Eigen::VectorXd q, qd, tau;

  explicit Impl(const Params& params)
      : p(params),
        model(SharedArmModel(params)),
        mp(model.get()),
        locked{params.joint1.locked, params.joint2.locked},
        // the motor side starts centred in the backlash: true angle = motor + offset
        drives{Drive(DriveParams(params, *model, 0), params.initial_q1_rad),
               Drive(DriveParams(params, *model, 1), params.initial_q2_rad)},
        body(model->chain, locked, {params.initial_q1_rad, params.initial_q2_rad}),
        enc1(params.joint1.encoder),
        enc2(params.joint2.encoder) {
    n = mp->chain.size();
    q = Eigen::VectorXd::Zero(n);
    qd = Eigen::VectorXd::Zero(n);
    tau = Eigen::VectorXd::Zero(n);
    body.Read(q, qd);
  }

  Eigen::Vector2d ToWorld(const Eigen::Vector2d& f, ForceFrame frame, double end_angle) const {
    return frame == ForceFrame::kTool ? Eigen::Vector2d(Rot(end_angle) * f) : f;
  }

  void Step() {
    const double h = p.step_s;
    const double t = static_cast<double>(step) * h;
    tau.setZero();

    // tip disturbance
    Eigen::Vector2d f_W = Eigen::Vector2d::Zero();
    if (f_const.squaredNorm() > 0.0 || f_fn || impulse_pending) {
      const double a_end = mp->chain.EndAngle(q);
      f_W += ToWorld(f_const, f_const_frame, a_end);
      if (f_fn) f_W += ToWorld(f_fn(t), f_fn_frame, a_end);
      if (impulse_pending) {
        f_W += ToWorld(impulse / h, impulse_frame, a_end);
        impulse_pending = false;
      }
      if (f_W.squaredNorm() > 0.0) tau += mp->chain.EndForceToJointTorques(q, f_W);
    }
    last_force_W = f_W;

    // bending springs and modal damping on the hinge coordinates
    const int ns = mp->segments;
    tau.tail(ns) -= mp->hinge_k * q.tail(ns) + mp->flex_damping * qd.tail(ns);

    // motors, transmissions, from the link state at the step start
    for (int j = 0; j < 2; ++j) {
      Drive::Output& out = drive_out[static_cast<size_t>(j)];
      if (locked[static_cast<size_t>(j)]) {
        out = Drive::Output{};
        continue;
      }
      out = drives[static_cast<size_t>(j)].Step({w_ref[static_cast<size_t>(j)], q[j], qd[j]});
      tau[j] += out.link_torque_n_m;
    }

    body.Step(tau, h);
    ++step;
    body.Read(q, qd);
  }
};

ArmPlant::ArmPlant(const Params& p) : impl_(std::make_unique<Impl>(p)) {}
ArmPlant::~ArmPlant() = default;

ArmPlant::Derived ArmPlant::Analyse(const Params& p) { return SharedArmModel(p)->derived; }

void ArmPlant::SetJointSpeedReference(double qd1_rad_s, double qd2_rad_s) {
  if (!std::isfinite(qd1_rad_s) || !std::isfinite(qd2_rad_s)) {
    throw InputError("ArmPlant::SetJointSpeedReference: speed reference is not finite");
  }
  impl_->w_ref = {qd1_rad_s, qd2_rad_s};
}

void ArmPlant::SetTipForce(const Eigen::Vector2d& f_n, ForceFrame frame) {
  if (!f_n.allFinite()) throw InputError("ArmPlant::SetTipForce: force is not finite");
  impl_->f_const = f_n;
  impl_->f_const_frame = frame;
}

void ArmPlant::SetTipForceFunction(std::function<Eigen::Vector2d(double)> f, ForceFrame frame) {
  impl_->f_fn = std::move(f);
  impl_->f_fn_frame = frame;
}

void ArmPlant::ClearTipForces() {
  impl_->f_const.setZero();
  impl_->f_fn = nullptr;
  impl_->impulse_pending = false;
}

void ArmPlant::ApplyTipImpulse(const Eigen::Vector2d& impulse_n_s, ForceFrame frame) {
  if (!impulse_n_s.allFinite()) throw InputError("ArmPlant::ApplyTipImpulse: impulse is not finite");
  impl_->impulse = impulse_n_s;
  impl_->impulse_frame = frame;
  impl_->impulse_pending = true;
}

void ArmPlant::AddTipMass(double mass_kg) {
  Impl& s = *impl_;
  s.model = std::make_shared<const ArmModel>(WithExtraTipMass(s.p, *s.mp, mass_kg));
  s.mp = s.model.get();
  s.body.SetInertias(s.mp->chain);
}

void ArmPlant::SetDriveFault(int joint, double torque_limit_fraction, bool seized) {
  if (joint != 1 && joint != 2) throw ConfigError("drive fault: joint must be 1 or 2 (got " + std::to_string(joint) + ")");
  if (!(torque_limit_fraction > 0.0 && torque_limit_fraction <= 1.0)) {
    throw ConfigError("drive fault: torque_limit_fraction must be in (0, 1] (got " + FormatValue(torque_limit_fraction) + ")");
  }
  Drive& d = impl_->drives[static_cast<std::size_t>(joint - 1)];
  d.set_torque_limit_fraction(torque_limit_fraction);
  d.set_seized(seized);
}

void ArmPlant::Step() { impl_->Step(); }

void ArmPlant::Advance(double duration_s) {
  const double h = impl_->p.step_s;
  const double steps = std::round(duration_s / h);
  if (!(steps >= 0.0) || std::fabs(steps * h - duration_s) > 1e-6 * h) {
    throw ConfigError("ArmPlant::Advance(" + Num(duration_s) + " s) is not a whole number of step_s = " + Num(h) + " s");
  }
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(steps); ++i) impl_->Step();
}

ArmState ArmPlant::State() const {
  const Impl& s = *impl_;
  const Drive::State& m1 = s.drives[0].state();
  const Drive::State& m2 = s.drives[1].state();
  ArmState out;
  out.step = s.step;
  out.time_s = static_cast<double>(s.step) * s.p.step_s;
  out.q_rad = s.q.head<2>();
  out.qd_rad_s = s.qd.head<2>();
  out.motor_angle_rad = {m1.motor_angle_rad, m2.motor_angle_rad};
  out.motor_speed_rad_s = {m1.motor_speed_rad_s, m2.motor_speed_rad_s};
  out.encoder2_counts = s.p.joint2.encoder_enabled ? s.enc2.Count(m2.motor_angle_rad) : 0;
  out.encoder1_enabled = s.p.joint1.encoder_enabled;
  out.encoder1_counts = s.p.joint1.encoder_enabled ? s.enc1.Count(m1.motor_angle_rad) : 0;

  // the true tip, and where it would be with a rigid link 2 at the same joint angles
  std::vector<Eigen::Vector2d> hinges;
  std::vector<double> angles;
  s.mp->chain.Kinematics(s.q, &hinges, &angles);
  const Eigen::Vector2d p_tip = hinges.back();
  const double a_tip = angles.back();
  Eigen::VectorXd q_rigid = s.q;
  q_rigid.tail(s.mp->segments).setZero();
  out.p_WT_rigid = s.mp->chain.EndPoint(q_rigid);
  const double a_hub = angles[1];
  const Eigen::Vector2d y_rigid(-std::sin(a_hub), std::cos(a_hub));
  out.tip_deflection_m = (p_tip - out.p_WT_rigid).dot(y_rigid);
  out.X_WT = TipPoseAt(p_tip, a_tip, s.p.geometry.tip_height_m);
  out.motor_torque_n_m = {s.drive_out[0].motor_torque_n_m, s.drive_out[1].motor_torque_n_m};
  out.transmission_torque_n_m = {s.drive_out[0].gear_torque_n_m, s.drive_out[1].gear_torque_n_m};
  out.tip_force_W_n = s.last_force_W;
  return out;
}

Eigen::Isometry3d ArmPlant::TipPose() const {
  const Impl& s = *impl_;
  Eigen::Vector2d p_tip;
  double a_tip = 0.0;
  s.mp->chain.EndPose(s.q, &p_tip, &a_tip);
  return TipPoseAt(p_tip, a_tip, s.p.geometry.tip_height_m);
}

ArmPlant::Energy ArmPlant::ComputeEnergy() const {
  const Impl& s = *impl_;
  Energy e;
  e.link_kinetic_j = s.mp->chain.KineticEnergy(s.q, s.qd);
  e.bending_j = 0.5 * s.mp->hinge_k * s.q.tail(s.mp->segments).squaredNorm();
  for (int j = 0; j < 2; ++j) {
    if (s.locked[static_cast<size_t>(j)]) continue;
    e.motor_kinetic_j += s.drives[static_cast<size_t>(j)].MotorKineticEnergy();
    e.gear_j += s.drives[static_cast<size_t>(j)].GearEnergy(s.q[j]);
  }
  e.total_j = e.link_kinetic_j + e.motor_kinetic_j + e.bending_j + e.gear_j;
  return e;
}

Eigen::VectorXd ArmPlant::FlexAngles() const { return impl_->q.tail(impl_->mp->segments); }

Eigen::VectorXd ArmPlant::ModalCoordinates() const {
  return impl_->mp->flex_modes.transpose() * (impl_->mp->flex_mass * FlexAngles());
}

Eigen::Vector2d ArmPlant::TipPositionFromBullet() const { return impl_->body.TipPosition(); }

double ArmPlant::step_s() const { return impl_->p.step_s; }
std::int64_t ArmPlant::steps() const { return impl_->step; }
const ArmPlant::Params& ArmPlant::params() const { return impl_->p; }
const ArmPlant::Derived& ArmPlant::derived() const { return impl_->mp->derived; }

}  // namespace beamguide::sim
