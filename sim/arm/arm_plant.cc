#include "beamguide/sim/arm/arm_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "beamguide/sim/arm/planar_chain.h"

namespace beamguide::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStepMargin = 1.1;      // the step is checked at 1.1 x step_s
constexpr double kGrowthTolerance = 1e-6;  // spectral radius above 1 + this is unstable

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

Eigen::Matrix2d Rot(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// The calibrated linear model shared by Analyse() and the plant.
struct Model {
  PlanarChain chain;                 // link 1, hub, N segments (tip lumped in the last)
  int segments = 0;
  double hinge_k = 0.0;              // N m / rad, every spring joint
  Eigen::MatrixXd flex_mass;         // N x N, locked joints, straight link
  Eigen::MatrixXd flex_modes;        // Phi, mass-normalised columns
  Eigen::VectorXd flex_omega;        // rad/s
  Eigen::MatrixXd flex_damping;      // C = M Phi diag(2 zeta w) Phi^T M
  double gear_c[2] = {0.0, 0.0};     // N m s / rad, gear contact damping
  ArmPlant::Derived derived;
};

const ArmPlant::JointParams& Joint(const ArmPlant::Params& p, int j) { return j == 0 ? p.joint1 : p.joint2; }

std::vector<ChainBody> BuildBodies(const ArmPlant::Params& p, double tip_mass_kg) {
  const double l1 = p.geometry.true_link1_m();
  const double l2 = p.geometry.true_link2_m();
  const int n = p.link2.segments;
  const double seg = l2 / n;
  const double mu = p.link2.link_mass_kg / l2;
  std::vector<ChainBody> bodies;

  // link 1: uniform rod plus the elbow housing at its end
  {
    ChainBody b;
    const double m1 = p.link1.mass_kg, me = p.link1.elbow_mass_kg;
    b.length_m = l1;
    b.mass_kg = m1 + me;
    b.com_m = (m1 * 0.5 * l1 + me * l1) / b.mass_kg;
    b.izz_kg_m2 = m1 * l1 * l1 / 12.0 + m1 * std::pow(0.5 * l1 - b.com_m, 2) + me * std::pow(l1 - b.com_m, 2) +
                  p.link1.elbow_inertia_kg_m2;
    bodies.push_back(b);
  }
  // hub: output flange at the axis plus the beam up to the first spring joint
  {
    ChainBody b;
    const double len = 0.5 * seg, mb = mu * len;
    b.length_m = len;
    b.mass_kg = p.link2.hub_mass_kg + mb;
    b.com_m = mb * 0.5 * len / b.mass_kg;
    b.izz_kg_m2 = p.link2.hub_inertia_kg_m2 + p.link2.hub_mass_kg * b.com_m * b.com_m + mb * len * len / 12.0 +
                  mb * std::pow(0.5 * len - b.com_m, 2);
    b.joint_offset_rad = p.geometry.link_angle_error_rad;
    bodies.push_back(b);
  }
  // segments between spring joints; the last is half long and carries the tip body
  for (int i = 0; i < n; ++i) {
    ChainBody b;
    const double len = (i == n - 1) ? 0.5 * seg : seg;
    const double ms = mu * len;
    if (i == n - 1) {
      b.mass_kg = ms + tip_mass_kg;
      b.com_m = (ms * 0.5 * len + tip_mass_kg * len) / b.mass_kg;
      b.izz_kg_m2 = ms * len * len / 12.0 + ms * std::pow(0.5 * len - b.com_m, 2) + p.link2.tip_inertia_kg_m2 +
                    tip_mass_kg * std::pow(len - b.com_m, 2);
    } else {
      b.mass_kg = ms;
      b.com_m = 0.5 * len;
      b.izz_kg_m2 = ms * len * len / 12.0;
    }
    b.length_m = len;
    bodies.push_back(b);
  }
  return bodies;
}

// Locked-joint flexible model: mass matrix of the segments about their hinges.
Eigen::MatrixXd FlexMass(const ArmPlant::Params& p, double tip_mass_kg) {
  std::vector<ChainBody> all = BuildBodies(p, tip_mass_kg);
  std::vector<ChainBody> segs(all.begin() + 2, all.end());
  segs.front().joint_offset_rad = 0.0;
  PlanarChain flex(segs);
  return flex.MassMatrix(Eigen::VectorXd::Zero(flex.size()));
}

double FirstModeRadS(const ArmPlant::Params& p, double tip_mass_kg, double hinge_k) {
  const Eigen::MatrixXd m = FlexMass(p, tip_mass_kg);
  const Eigen::MatrixXd k = hinge_k * Eigen::MatrixXd::Identity(m.rows(), m.cols());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m, Eigen::EigenvaluesOnly);
  return std::sqrt(es.eigenvalues()[0]);
}

void ValidateFields(const ArmPlant::Params& p) {
  RequirePositive(p.step_s, "step_s");
  if (p.step_s > 0.01) throw ConfigError("step_s must be <= 0.01 s (got " + Num(p.step_s) + ")");
  RequireFinite(p.initial_q1_rad, "initial_q1_deg");
  RequireFinite(p.initial_q2_rad, "initial_q2_deg");
  p.geometry.Validate();
  p.link1.Validate();
  p.link2.Validate();
  p.joint1.Validate("joint1");
  p.joint2.Validate("joint2");
}

// Spectral radius of one semi-implicit Euler step of M xdd + C xd + K x = 0.
double GrowthFactor(const Eigen::MatrixXd& minv_k, const Eigen::MatrixXd& minv_c, double h) {
  const int n = static_cast<int>(minv_k.rows());
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd a(2 * n, 2 * n);
  const Eigen::MatrixXd vv = id - h * minv_c;
  a.topLeftCorner(n, n) = id - h * h * minv_k;
  a.topRightCorner(n, n) = h * vv;
  a.bottomLeftCorner(n, n) = -h * minv_k;
  a.bottomRightCorner(n, n) = vv;
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

Model BuildModel(const ArmPlant::Params& p) {
  ValidateFields(p);
  Model m;
  const int n = p.link2.segments;
  const double l2 = p.geometry.true_link2_m();
  const double seg = l2 / n;
  m.segments = n;

  // hinge stiffness from the static tip stiffness: compliance = sum (L - x_i)^2 / k
  double sum_sq = 0.0;
  for (int i = 1; i <= n; ++i) sum_sq += std::pow(l2 - (i - 0.5) * seg, 2);
  const double k_tip = p.link2.tip_stiffness_n_per_mm * 1000.0;
  m.hinge_k = k_tip * sum_sq;
  const double ei = m.hinge_k * seg;

  // tip mass from the first-mode target (the first mode falls as the tip mass grows)
  const double w_target = 2.0 * kPi * p.link2.first_mode_hz;
  const double w_bare = FirstModeRadS(p, 0.0, m.hinge_k);
  if (w_bare < w_target) {
    throw ConfigError("link2.first_mode_hz = " + Num(p.link2.first_mode_hz) + " is above the " +
                      Num(w_bare / (2.0 * kPi)) + " Hz that link2.link_mass_kg = " + Num(p.link2.link_mass_kg) +
                      " reaches with no tip mass at link2.tip_stiffness_n_per_mm = " +
                      Num(p.link2.tip_stiffness_n_per_mm));
  }
  double lo = 0.0, hi = 1.0;
  while (FirstModeRadS(p, hi, m.hinge_k) > w_target) {
    hi *= 2.0;
    if (hi > 1e7) throw ConfigError("link2.first_mode_hz = " + Num(p.link2.first_mode_hz) + " needs an absurd tip mass");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (FirstModeRadS(p, mid, m.hinge_k) > w_target ? lo : hi) = mid;
  }
  const double tip_mass = 0.5 * (lo + hi);

  m.chain = PlanarChain(BuildBodies(p, tip_mass));
  m.flex_mass = FlexMass(p, tip_mass);
  {
    const Eigen::MatrixXd k = m.hinge_k * Eigen::MatrixXd::Identity(n, n);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m.flex_mass);
    m.flex_modes = es.eigenvectors();
    m.flex_omega = es.eigenvalues().cwiseSqrt();
  }
  Eigen::VectorXd zeta(n);
  for (int i = 0; i < n; ++i) zeta[i] = i == 0 ? p.link2.damping_ratio : p.link2.higher_modes_damping_ratio;
  const Eigen::MatrixXd mphi = m.flex_mass * m.flex_modes;
  m.flex_damping = mphi * (2.0 * zeta.cwiseProduct(m.flex_omega)).asDiagonal() * mphi.transpose();

  ArmPlant::Derived& d = m.derived;
  d.true_link1_m = p.geometry.true_link1_m();
  d.true_link2_m = l2;
  d.tip_mass_kg = tip_mass;
  d.link2_total_mass_kg = p.link2.hub_mass_kg + p.link2.link_mass_kg + tip_mass;
  d.total_mass_kg = m.chain.TotalMass();
  d.bending_stiffness_n_m2 = ei;
  d.hinge_stiffness_n_m_per_rad = m.hinge_k;
  for (int i = 0; i < n; ++i) {
    d.locked_modes_hz.push_back(m.flex_omega[i] / (2.0 * kPi));
    d.modal_damping_ratios.push_back(zeta[i]);
  }

  // full linearised plant about the initial pose, gear in contact: coordinates
  // [free joints, hinges, motors of free joints]
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n + 2);
  q0[0] = p.initial_q1_rad;
  q0[1] = p.initial_q2_rad;
  const Eigen::MatrixXd mc = m.chain.MassMatrix(q0);
  std::vector<int> chain_idx;
  std::vector<int> free_joints;
  for (int j = 0; j < 2; ++j) {
    if (!Joint(p, j).locked) {
      chain_idx.push_back(j);
      free_joints.push_back(j);
    }
  }
  for (int i = 0; i < n; ++i) chain_idx.push_back(2 + i);
  const int nc = static_cast<int>(chain_idx.size());
  const int nm = static_cast<int>(free_joints.size());
  const int nt = nc + nm;
  Eigen::MatrixXd mm = Eigen::MatrixXd::Zero(nt, nt), kk = mm, cc = mm;
  for (int a = 0; a < nc; ++a)
    for (int b = 0; b < nc; ++b) mm(a, b) = mc(chain_idx[static_cast<size_t>(a)], chain_idx[static_cast<size_t>(b)]);
  const Eigen::MatrixXd mc_inv = mm.topLeftCorner(nc, nc).inverse();
  kk.block(nc - n, nc - n, n, n) = m.hinge_k * Eigen::MatrixXd::Identity(n, n);
  cc.block(nc - n, nc - n, n, n) = m.flex_damping;
  for (int f = 0; f < nm; ++f) {
    const int j = free_joints[static_cast<size_t>(f)];
    const ArmPlant::JointParams& jp = Joint(p, j);
    const int a = f;         // link-side coordinate (free joints come first)
    const int b = nc + f;    // motor coordinate
    mm(b, b) = jp.motor_inertia_kg_m2;
    const double j_link = 1.0 / mc_inv(a, a);  // impulsive inertia of the link side
    const double j_red = jp.motor_inertia_kg_m2 * j_link / (jp.motor_inertia_kg_m2 + j_link);
    m.gear_c[j] = 2.0 * jp.gear_damping_ratio * std::sqrt(jp.gear_stiffness_n_m_per_rad * j_red);
    const double kg = jp.gear_stiffness_n_m_per_rad, cg = m.gear_c[j];
    kk(a, a) += kg; kk(b, b) += kg; kk(a, b) -= kg; kk(b, a) -= kg;
    cc(a, a) += cg; cc(b, b) += cg; cc(a, b) -= cg; cc(b, a) -= cg;
    // speed loop: P acts as damping to ground, I as stiffness to ground
    cc(b, b) += jp.velocity_gain_n_m_s_per_rad;
    kk(b, b) += jp.velocity_integral_gain_n_m_per_rad;
    // regularised link friction acts as viscous damping below its smoothing speed
    cc(a, a) += jp.link_friction_n_m / jp.link_friction_smoothing_rad_s;
  }
  {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(kk, mm, Eigen::EigenvaluesOnly);
    d.stiffest_mode_hz = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())) / (2.0 * kPi);
  }
  const Eigen::MatrixXd minv = mm.inverse();
  const Eigen::MatrixXd minv_k = minv * kk, minv_c = minv * cc;
  auto stable = [&](double h) { return GrowthFactor(minv_k, minv_c, kStepMargin * h) <= 1.0 + kGrowthTolerance; };
  {
    double a = 0.0, b = 4.0 / (2.0 * kPi * std::max(d.stiffest_mode_hz, 1e-3));
    while (stable(b) && b < 1.0) b *= 2.0;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (a + b);
      (stable(mid) ? a : b) = mid;
    }
    d.step_limit_s = a;
  }
  if (!stable(p.step_s)) {
    throw ConfigError("step_s = " + Num(p.step_s) + " s is unstable for the stiffest mode of the plant (" +
                      Num(d.stiffest_mode_hz) + " Hz; link 2 hinges, gear contact, speed loops): use step_s <= " +
                      Num(d.step_limit_s) + " s (10% margin) or fewer link2.segments");
  }
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------
// parameters

void ArmPlant::GeometryParams::Validate() const {
  RequirePositive(link1_length_m, "geometry.link1_length_m");
  RequirePositive(link2_length_m, "geometry.link2_length_m");
  RequireFinite(link1_length_error_m, "geometry.link1_length_error_m");
  RequireFinite(link2_length_error_m, "geometry.link2_length_error_m");
  if (!(true_link1_m() > 0.0)) throw ConfigError("geometry.link1_length_error_m makes link 1 non-positive");
  if (!(true_link2_m() > 0.0)) throw ConfigError("geometry.link2_length_error_m makes link 2 non-positive");
  RequireInRange(joint1_zero_offset_rad, -kPi, kPi, "geometry.joint1_zero_offset_deg");
  RequireInRange(joint2_zero_offset_rad, -kPi, kPi, "geometry.joint2_zero_offset_deg");
  RequireInRange(link_angle_error_rad, -kPi, kPi, "geometry.link_angle_error_deg");
  RequireFinite(tip_height_m, "geometry.tip_height_m");
}

void ArmPlant::Link1Params::Validate() const {
  RequirePositive(mass_kg, "link1.mass_kg");
  RequireNonNegative(elbow_mass_kg, "link1.elbow_mass_kg");
  RequireNonNegative(elbow_inertia_kg_m2, "link1.elbow_inertia_kg_m2");
}

void ArmPlant::Link2Params::Validate() const {
  if (segments < 1 || segments > 32) {
    throw ConfigError("link2.segments must be in [1, 32] (got " + std::to_string(segments) + ")");
  }
  RequirePositive(link_mass_kg, "link2.link_mass_kg");
  RequireNonNegative(hub_mass_kg, "link2.hub_mass_kg");
  RequirePositive(hub_inertia_kg_m2, "link2.hub_inertia_kg_m2");
  RequireNonNegative(tip_inertia_kg_m2, "link2.tip_inertia_kg_m2");
  RequirePositive(first_mode_hz, "link2.first_mode_hz");
  RequirePositive(tip_stiffness_n_per_mm, "link2.tip_stiffness_n_per_mm");
  RequireInRange(damping_ratio, 0.0, 1.0, "link2.damping_ratio");
  RequireInRange(higher_modes_damping_ratio, 0.0, 1.0, "link2.higher_modes_damping_ratio");
}

void ArmPlant::JointParams::Validate(const std::string& prefix) const {
  RequirePositive(motor_inertia_kg_m2, prefix + ".motor_inertia_kg_m2");
  RequirePositive(torque_limit_n_m, prefix + ".torque_limit_n_m");
  RequireNonNegative(velocity_gain_n_m_s_per_rad, prefix + ".velocity_gain_n_m_s_per_rad");
  RequireNonNegative(velocity_integral_gain_n_m_per_rad, prefix + ".velocity_integral_gain_n_m_per_rad");
  RequirePositive(gear_stiffness_n_m_per_rad, prefix + ".gear_stiffness_n_m_per_rad");
  RequireInRange(gear_damping_ratio, 0.0, 1.0, prefix + ".gear_damping_ratio");
  RequireInRange(backlash_rad, 0.0, 10.0 * kPi / 180.0, prefix + ".backlash_deg");
  RequireNonNegative(motor_friction_n_m, prefix + ".motor_friction_n_m");
  RequireNonNegative(link_friction_n_m, prefix + ".link_friction_n_m");
  RequirePositive(link_friction_smoothing_rad_s, prefix + ".link_friction_smoothing_rad_s");
  try {
    encoder.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(prefix + "." + e.what());
  }
}

void ArmPlant::Params::Validate() const { BuildModel(*this); }

std::vector<std::string> ArmPlant::Params::PresetNames() { return {"koren1987", "koren1987-rigid"}; }

ArmPlant::Params ArmPlant::Params::Preset(const std::string& name) {
  Params p;
  // joint 1: stiff, no backlash, no encoder in endpoint mode (paper)
  p.joint1.motor_inertia_kg_m2 = 0.3;
  p.joint1.torque_limit_n_m = 150.0;
  p.joint1.velocity_gain_n_m_s_per_rad = 400.0;
  p.joint1.velocity_integral_gain_n_m_per_rad = 8000.0;
  p.joint1.gear_stiffness_n_m_per_rad = 2.0e5;
  p.joint1.gear_damping_ratio = 0.2;
  p.joint1.backlash_rad = 0.0;
  p.joint1.motor_friction_n_m = 2.0;
  p.joint1.link_friction_n_m = 1.0;
  p.joint1.link_friction_smoothing_rad_s = 0.01;
  p.joint1.encoder_enabled = false;
  // joint 2: 512-count encoder on the motor side, backlash in the transmission
  p.joint2.motor_inertia_kg_m2 = 0.08;
  p.joint2.torque_limit_n_m = 60.0;
  p.joint2.velocity_gain_n_m_s_per_rad = 150.0;
  p.joint2.velocity_integral_gain_n_m_per_rad = 3000.0;
  p.joint2.gear_stiffness_n_m_per_rad = 1.0e5;
  p.joint2.gear_damping_ratio = 0.2;
  // a 0.08 mm dead band at the tip: a visible steady error under joint control,
  // small enough that 5 N under joint control stays at the paper's ~0.6 mm
  // (0.60 link + 0.04 half dead band + 0.03 gear)
  p.joint2.backlash_rad = 0.006 * kPi / 180.0;
  p.joint2.motor_friction_n_m = 1.0;
  p.joint2.link_friction_n_m = 0.5;
  p.joint2.link_friction_smoothing_rad_s = 0.05;
  p.joint2.encoder_enabled = true;
  p.joint2.encoder.counts_per_rev = 512;
  // a lightly damped aluminium link: joint control's impulse vibration then
  // takes about the paper's 1.2 s to fall inside 0.12 mm
  p.link2.damping_ratio = 0.02;
  p.link2.higher_modes_damping_ratio = 0.02;
  if (name == "koren1987") {
    p.link2.first_mode_hz = 6.0;
    p.link2.tip_stiffness_n_per_mm = 5.0 / 0.6;  // 5 N -> 0.6 mm
  } else if (name == "koren1987-rigid") {
    // the original arm: 20 Hz with the same masses, so the stiffness scales with (20/6)^2
    p.link2.first_mode_hz = 20.0;
    p.link2.segments = 2;  // its stiffer hinges would need a smaller step with 4
    p.link2.tip_stiffness_n_per_mm = 5.0 / 0.6 * (20.0 / 6.0) * (20.0 / 6.0);
  } else {
    std::string names;
    for (const auto& n : PresetNames()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError("preset: unknown arm preset '" + name + "' (known: " + names + ")");
  }
  return p;
}

ArmPlant::Derived ArmPlant::Analyse(const Params& p) { return BuildModel(p).derived; }

// ---------------------------------------------------------------------------
// the plant

struct ArmPlant::Impl {
  Params p;
  Model m;
  int n = 0;  // chain coordinates: q1, q2, N hinges
  std::unique_ptr<btMultiBody> mb;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  bool locked[2] = {false, false};
  double q_lock[2] = {0.0, 0.0};
  double zero_offset[2] = {0.0, 0.0};
  // motor side (joint units)
  double th_m[2] = {0.0, 0.0};
  double thd_m[2] = {0.0, 0.0};
  double integ[2] = {0.0, 0.0};
  double w_ref[2] = {0.0, 0.0};
  double u[2] = {0.0, 0.0};
  double tg[2] = {0.0, 0.0};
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
      : p(params), m(BuildModel(params)), enc1(params.joint1.encoder), enc2(params.joint2.encoder) {
    n = m.chain.size();
    q = Eigen::VectorXd::Zero(n);
    qd = Eigen::VectorXd::Zero(n);
    tau = Eigen::VectorXd::Zero(n);
    locked[0] = p.joint1.locked;
    locked[1] = p.joint2.locked;
    q_lock[0] = p.initial_q1_rad;
    q_lock[1] = p.initial_q2_rad;
    zero_offset[0] = p.geometry.joint1_zero_offset_rad;
    zero_offset[1] = p.geometry.joint2_zero_offset_rad;

    mb = std::make_unique<btMultiBody>(n, btScalar(1.0), btVector3(1.0, 1.0, 1.0), true, false);
    mb->setLinearDamping(0.0);   // Bullet's default 0.04 would add unmodelled damping
    mb->setAngularDamping(0.0);
    mb->setMaxCoordinateVelocity(1e6);
    mb->setHasSelfCollision(false);
    const btVector3 z(0.0, 0.0, 1.0);
    for (int j = 0; j < n; ++j) {
      const ChainBody& b = m.chain.body(j);
      const btVector3 inertia(std::max(1e-9, 0.01 * b.izz_kg_m2), std::max(1e-9, b.izz_kg_m2), std::max(1e-9, b.izz_kg_m2));
      const btVector3 parent_com_to_pivot =
          j == 0 ? btVector3(0.0, 0.0, 0.0) : btVector3(m.chain.body(j - 1).length_m - m.chain.body(j - 1).com_m, 0.0, 0.0);
      const btVector3 pivot_to_com(b.com_m, 0.0, 0.0);
      if (j < 2 && locked[j]) {
        const btQuaternion rot(z, -(b.joint_offset_rad + q_lock[j]));
        mb->setupFixed(j, b.mass_kg, inertia, j - 1, rot, parent_com_to_pivot, pivot_to_com, true);
      } else {
        const btQuaternion rot(z, -b.joint_offset_rad);  // parent-to-this at q = 0
        mb->setupRevolute(j, b.mass_kg, inertia, j - 1, rot, z, parent_com_to_pivot, pivot_to_com, true);
      }
    }
    mb->finalizeMultiDof();
    for (int j = 0; j < 2; ++j) {
      if (!locked[j]) mb->setJointPos(j, q_lock[j]);
      // motor side starts centred in the backlash: true angle = motor + offset
      th_m[j] = q_lock[j] - zero_offset[j];
    }
    ReadState();
  }

  void ReadState() {
    for (int j = 0; j < n; ++j) {
      if (j < 2 && locked[j]) {
        q[j] = q_lock[j];
        qd[j] = 0.0;
      } else {
        q[j] = mb->getJointPos(j);
        qd[j] = mb->getJointVel(j);
      }
    }
  }

  Eigen::Vector2d ToWorld(const Eigen::Vector2d& f, ForceFrame frame, double end_angle) const {
    return frame == ForceFrame::kTool ? Eigen::Vector2d(Rot(end_angle) * f) : f;
  }

  double Penetration(int j) const {
    const double delta = th_m[j] + zero_offset[j] - q[j];
    const double half = 0.5 * Joint(p, j).backlash_rad;
    if (delta > half) return delta - half;
    if (delta < -half) return delta + half;
    return 0.0;
  }

  void Step() {
    const double h = p.step_s;
    const double t = static_cast<double>(step) * h;
    tau.setZero();

    // tip disturbance
    Eigen::Vector2d f_W = Eigen::Vector2d::Zero();
    if (f_const.squaredNorm() > 0.0 || f_fn || impulse_pending) {
      const double a_end = m.chain.EndAngle(q);
      f_W += ToWorld(f_const, f_const_frame, a_end);
      if (f_fn) f_W += ToWorld(f_fn(t), f_fn_frame, a_end);
      if (impulse_pending) {
        f_W += ToWorld(impulse / h, impulse_frame, a_end);
        impulse_pending = false;
      }
      if (f_W.squaredNorm() > 0.0) tau += m.chain.EndForceToJointTorques(q, f_W);
    }
    last_force_W = f_W;

    // bending springs and modal damping on the hinge coordinates
    const int ns = m.segments;
    tau.tail(ns) -= m.hinge_k * q.tail(ns) + m.flex_damping * qd.tail(ns);

    // motors, transmissions
    for (int j = 0; j < 2; ++j) {
      if (locked[j]) {
        u[j] = tg[j] = 0.0;
        continue;
      }
      const JointParams& jp = Joint(p, j);
      const double pen = Penetration(j);
      double torque_g = 0.0;
      if (pen != 0.0) {
        torque_g = jp.gear_stiffness_n_m_per_rad * pen + m.gear_c[j] * (thd_m[j] - qd[j]);
        if (torque_g * pen < 0.0) torque_g = 0.0;  // a contact pushes, never pulls
      }
      // speed loop: PI with the torque limit and conditional integration
      const double ev = w_ref[j] - thd_m[j];
      const double raw = jp.velocity_gain_n_m_s_per_rad * ev + jp.velocity_integral_gain_n_m_per_rad * integ[j];
      const double lim = jp.torque_limit_n_m;
      const double cmd = std::clamp(raw, -lim, lim);
      if (cmd == raw || (raw > lim && ev < 0.0) || (raw < -lim && ev > 0.0)) integ[j] += ev * h;
      // motor side with exact Coulomb stick-slip
      const double v_free = thd_m[j] + h * (cmd - torque_g) / jp.motor_inertia_kg_m2;
      const double dv_fric = h * jp.motor_friction_n_m / jp.motor_inertia_kg_m2;
      double v_new = 0.0;
      if (v_free > dv_fric) {
        v_new = v_free - dv_fric;
      } else if (v_free < -dv_fric) {
        v_new = v_free + dv_fric;
      }
      thd_m[j] = v_new;
      th_m[j] += h * v_new;
      // link side: gear torque and bearing friction
      const double fl = jp.link_friction_n_m * std::clamp(qd[j] / jp.link_friction_smoothing_rad_s, -1.0, 1.0);
      tau[j] += torque_g - fl;
      u[j] = cmd;
      tg[j] = torque_g;
    }

    // Bullet: velocities by the articulated-body algorithm, then positions
    mb->clearForcesAndTorques();
    for (int j = 0; j < n; ++j) {
      if (j < 2 && locked[j]) continue;
      mb->addJointTorque(j, tau[j]);
    }
    mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(h, scratch_r, scratch_v, scratch_m, false, false, false);
    mb->stepPositionsMultiDof(h);
    ++step;
    ReadState();
  }
};

ArmPlant::ArmPlant(const Params& p) : impl_(std::make_unique<Impl>(p)) {}
ArmPlant::~ArmPlant() = default;

void ArmPlant::SetJointSpeedReference(double qd1_rad_s, double qd2_rad_s) {
  if (!std::isfinite(qd1_rad_s) || !std::isfinite(qd2_rad_s)) {
    throw InputError("ArmPlant::SetJointSpeedReference: speed reference is not finite");
  }
  impl_->w_ref[0] = qd1_rad_s;
  impl_->w_ref[1] = qd2_rad_s;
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
  ArmState out;
  out.step = s.step;
  out.time_s = static_cast<double>(s.step) * s.p.step_s;
  out.q_rad = s.q.head<2>();
  out.qd_rad_s = s.qd.head<2>();
  out.motor_angle_rad = {s.th_m[0], s.th_m[1]};
  out.motor_speed_rad_s = {s.thd_m[0], s.thd_m[1]};
  out.encoder2_counts = s.p.joint2.encoder_enabled ? s.enc2.Count(s.th_m[1]) : 0;
  out.encoder1_enabled = s.p.joint1.encoder_enabled;
  out.encoder1_counts = s.p.joint1.encoder_enabled ? s.enc1.Count(s.th_m[0]) : 0;

  std::vector<Eigen::Vector2d> hinges;
  std::vector<double> angles;
  s.m.chain.Kinematics(s.q, &hinges, &angles);
  const Eigen::Vector2d p_tip = hinges.back();
  const double a_tip = angles.back();
  Eigen::VectorXd q_rigid = s.q;
  q_rigid.tail(s.m.segments).setZero();
  out.p_WT_rigid = s.m.chain.EndPoint(q_rigid);
  const double a_hub = angles[1];
  const Eigen::Vector2d y_rigid(-std::sin(a_hub), std::cos(a_hub));
  out.tip_deflection_m = (p_tip - out.p_WT_rigid).dot(y_rigid);
  out.X_WT = Eigen::Isometry3d::Identity();
  out.X_WT.linear() = Eigen::AngleAxisd(a_tip, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.X_WT.translation() = Eigen::Vector3d(p_tip.x(), p_tip.y(), s.p.geometry.tip_height_m);
  out.motor_torque_n_m = {s.u[0], s.u[1]};
  out.transmission_torque_n_m = {s.tg[0], s.tg[1]};
  out.tip_force_W_n = s.last_force_W;
  return out;
}

ArmPlant::Energy ArmPlant::ComputeEnergy() const {
  const Impl& s = *impl_;
  Energy e;
  e.link_kinetic_j = s.m.chain.KineticEnergy(s.q, s.qd);
  e.bending_j = 0.5 * s.m.hinge_k * s.q.tail(s.m.segments).squaredNorm();
  for (int j = 0; j < 2; ++j) {
    if (s.locked[j]) continue;
    const JointParams& jp = Joint(s.p, j);
    e.motor_kinetic_j += 0.5 * jp.motor_inertia_kg_m2 * s.thd_m[j] * s.thd_m[j];
    const double pen = s.Penetration(j);
    e.gear_j += 0.5 * jp.gear_stiffness_n_m_per_rad * pen * pen;
  }
  e.total_j = e.link_kinetic_j + e.motor_kinetic_j + e.bending_j + e.gear_j;
  return e;
}

Eigen::VectorXd ArmPlant::FlexAngles() const { return impl_->q.tail(impl_->m.segments); }

Eigen::VectorXd ArmPlant::ModalCoordinates() const {
  return impl_->m.flex_modes.transpose() * (impl_->m.flex_mass * FlexAngles());
}

Eigen::Vector2d ArmPlant::TipPositionFromBullet() const {
  const Impl& s = *impl_;
  const int last = s.n - 1;
  const ChainBody& b = s.m.chain.body(last);
  const btVector3 p = s.mb->localPosToWorld(last, btVector3(b.length_m - b.com_m, 0.0, 0.0));
  return {p.x(), p.y()};
}

double ArmPlant::step_s() const { return impl_->p.step_s; }
std::int64_t ArmPlant::steps() const { return impl_->step; }
const ArmPlant::Params& ArmPlant::params() const { return impl_->p; }
const ArmPlant::Derived& ArmPlant::derived() const { return impl_->m.derived; }

}  // namespace beamguide::sim
