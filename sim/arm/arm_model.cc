#include "beamguide/sim/arm/arm_model.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <list>
#include <mutex>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

namespace beamguide::sim {

using arm_detail::kPi;
using arm_detail::Num;

namespace arm_detail {
std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace arm_detail

namespace {

constexpr double kStepMargin = 1.1;        // the step is checked at 1.1 x step_s
constexpr double kGrowthTolerance = 1e-6;  // spectral radius above 1 + this is unstable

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

// Hinge stiffness from the static tip stiffness: compliance = sum (L - x_i)^2 / k.
double HingeStiffness(const ArmPlant::Params& p) {
  const int n = p.link2.segments;
  const double l2 = p.geometry.true_link2_m();
  const double seg = l2 / n;
  double sum_sq = 0.0;
  for (int i = 1; i <= n; ++i) sum_sq += std::pow(l2 - (i - 0.5) * seg, 2);
  const double k_tip = p.link2.tip_stiffness_n_per_mm * 1000.0;
  return k_tip * sum_sq;
}

// Tip mass from the first-mode target by bisection (the first mode falls as the tip mass grows).
double SolveTipMass(const ArmPlant::Params& p, double hinge_k) {
  const double w_target = 2.0 * kPi * p.link2.first_mode_hz;
  const double w_bare = FirstModeRadS(p, 0.0, hinge_k);
  if (w_bare < w_target) {
    throw ConfigError("link2.first_mode_hz = " + Num(p.link2.first_mode_hz) + " is above the " +
                      Num(w_bare / (2.0 * kPi)) + " Hz that link2.link_mass_kg = " + Num(p.link2.link_mass_kg) +
                      " reaches with no tip mass at link2.tip_stiffness_n_per_mm = " +
                      Num(p.link2.tip_stiffness_n_per_mm));
  }
  double lo = 0.0, hi = 1.0;
  while (FirstModeRadS(p, hi, hinge_k) > w_target) {
    hi *= 2.0;
    if (hi > 1e7) throw ConfigError("link2.first_mode_hz = " + Num(p.link2.first_mode_hz) + " needs an absurd tip mass");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (FirstModeRadS(p, mid, hinge_k) > w_target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The chain with the solved tip, its locked-joint modes and modal damping, and
// the Derived numbers that follow from them.
void AnalyseModes(const ArmPlant::Params& p, double tip_mass, ArmModel& m) {
  const int n = m.segments;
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
  d.true_link2_m = p.geometry.true_link2_m();
  d.tip_mass_kg = tip_mass;
  d.link2_total_mass_kg = p.link2.hub_mass_kg + p.link2.link_mass_kg + tip_mass;
  d.total_mass_kg = m.chain.TotalMass();
  d.bending_stiffness_n_m2 = m.hinge_k * (d.true_link2_m / n);
  d.hinge_stiffness_n_m_per_rad = m.hinge_k;
  for (int i = 0; i < n; ++i) {
    d.locked_modes_hz.push_back(m.flex_omega[i] / (2.0 * kPi));
    d.modal_damping_ratios.push_back(zeta[i]);
  }
}

// M xdd + C xd + K x = 0 linearised about the initial pose with the gear in
// contact, coordinates [free joints, hinges, motors of free joints].
struct LinearPlant {
  Eigen::MatrixXd mass, damping, stiffness;
};

// Also sets m.gear_c (the contact damping from the reduced inertia).
LinearPlant Linearise(const ArmPlant::Params& p, ArmModel& m) {
  const int n = m.segments;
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
    const int a = f;       // link-side coordinate (free joints come first)
    const int b = nc + f;  // motor coordinate
    mm(b, b) = jp.motor_inertia_kg_m2;
    const double j_link = 1.0 / mc_inv(a, a);  // impulsive inertia of the link side
    const double j_red = jp.motor_inertia_kg_m2 * j_link / (jp.motor_inertia_kg_m2 + j_link);
    m.gear_c[static_cast<size_t>(j)] = 2.0 * jp.gear_damping_ratio * std::sqrt(jp.gear_stiffness_n_m_per_rad * j_red);
    const double kg = jp.gear_stiffness_n_m_per_rad, cg = m.gear_c[static_cast<size_t>(j)];
    kk(a, a) += kg; kk(b, b) += kg; kk(a, b) -= kg; kk(b, a) -= kg;
    cc(a, a) += cg; cc(b, b) += cg; cc(a, b) -= cg; cc(b, a) -= cg;
    // speed loop: P acts as damping to ground, I as stiffness to ground
    cc(b, b) += jp.velocity_gain_n_m_s_per_rad;
    kk(b, b) += jp.velocity_integral_gain_n_m_per_rad;
    // regularised link friction acts as viscous damping below its smoothing speed
    cc(a, a) += jp.link_friction_n_m / jp.link_friction_smoothing_rad_s;
  }
  return {mm, cc, kk};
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

// Stiffest mode, the largest stable step (bisection) and the check of step_s.
void CheckStep(const ArmPlant::Params& p, const LinearPlant& lin, ArmPlant::Derived& d) {
  {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(lin.stiffness, lin.mass, Eigen::EigenvaluesOnly);
    d.stiffest_mode_hz = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())) / (2.0 * kPi);
  }
  const Eigen::MatrixXd minv = lin.mass.inverse();
  const Eigen::MatrixXd minv_k = minv * lin.stiffness, minv_c = minv * lin.damping;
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
}

// The bits of every field, in VisitFields order: equal keys, equal models.
class KeyWriter {
 public:
  template <class T>
  void operator()(const char* /*key*/, const T& field) {
    static_assert(std::is_arithmetic_v<T>, "a Params field the model key does not know");
    char bytes[sizeof(T)];
    std::memcpy(bytes, &field, sizeof(T));
    key_.append(bytes, sizeof(T));
  }
  void Angle(const char* key, const double& field_rad) { (*this)(key, field_rad); }
  template <class P>
  void Child(const char* /*key*/, P& params) {
    params.VisitFields(*this);
  }
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

std::string ModelKey(ArmPlant::Params p) {
  KeyWriter w;
  p.VisitFields(w);
  return w.key();
}

}  // namespace

ArmModel BuildArmModel(const ArmPlant::Params& p) {
  ValidateFields(p);
  ArmModel m;
  m.segments = p.link2.segments;
  m.hinge_k = HingeStiffness(p);
  AnalyseModes(p, SolveTipMass(p, m.hinge_k), m);
  CheckStep(p, Linearise(p, m), m.derived);
  return m;
}

ArmModel WithExtraTipMass(const ArmPlant::Params& p, const ArmModel& m, double extra_tip_mass_kg) {
  const double tip_mass = m.derived.tip_mass_kg + extra_tip_mass_kg;
  if (!std::isfinite(extra_tip_mass_kg) || !(tip_mass > 0.0)) {
    throw ConfigError("a payload of " + Num(extra_tip_mass_kg) + " kg would leave the tip with " + Num(tip_mass) +
                      " kg (it has " + Num(m.derived.tip_mass_kg) + " kg)");
  }
  ArmModel out = m;
  out.derived = ArmPlant::Derived{};  // AnalyseModes appends the mode lists
  AnalyseModes(p, tip_mass, out);
  CheckStep(p, Linearise(p, out), out.derived);
  return out;
}

std::shared_ptr<const ArmModel> SharedArmModel(const ArmPlant::Params& p) {
  constexpr std::size_t kEntries = 16;  // most recently used first
  static std::mutex mutex;
  static std::list<std::pair<std::string, std::shared_ptr<const ArmModel>>> cache;
  const std::string key = ModelKey(p);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (it->first == key) {
        cache.splice(cache.begin(), cache, it);
        return cache.front().second;
      }
    }
  }
  auto model = std::make_shared<const ArmModel>(BuildArmModel(p));  // throws for bad Params: nothing cached
  const std::lock_guard<std::mutex> lock(mutex);
  cache.emplace_front(key, model);
  if (cache.size() > kEntries) cache.pop_back();
  return model;
}

}  // namespace beamguide::sim
