// The physical arm of the paper simulated in Bullet: a SCARA with a rigid
// link 1 and a compliant link 2, driven by two velocity-controlled motors
// through transmissions with backlash and friction (DESIGN.md s. 5-6).
//
// Structure (a fixed-base btMultiBody, double precision, all joint axes z):
//   base -(joint 1)- link 1 -(joint 2)- hub -(spring)- seg 1 - ... -(spring)- seg N + tip body
// Link 2 is a hub plus N rigid segments joined by revolute spring joints at
// x_i = (i - 1/2) L2 / N, so it bends in the horizontal plane (along the
// flexible axis y of the tool frame T). The tip body (detector and payload) is
// lumped into the last segment.
//
// Calibration from physical targets (no hand-tuned constants): the hinge
// stiffness k = EI / l is set so that the static tip compliance of the chain,
// sum_i (L2 - x_i)^2 / k, equals 1 / link2.tip_stiffness_n_per_mm; the tip mass
// is then solved so that the first mode with both joints locked equals
// link2.first_mode_hz (given the distributed link mass). Damping is modal:
// tau = -C phidot with C = M Phi diag(2 zeta_i w_i) Phi^T M on the hinge
// coordinates (locked-joint modes); Bullet's own link damping is zero.
//
// Actuation per joint, in joint units (torques at the joint, inertias
// reflected through the gear):
//   motor side:  J_m thdd_m = u - tau_g - f_m,  u = sat(Kp (w_ref - thd_m) + Ki integral, torque_limit)
//   transmission: tau_g = k_g e + c_g (thd_m - qd) while in contact, e the twist beyond the
//                 backlash dead band (+-backlash/2); zero in the gap (never pulls)
//   link side:   joint torque tau_g - f_l(qd) on the Bullet joint, with the output-bearing
//                friction f_l = link_friction_n_m * clamp(qd / link_friction_smoothing_rad_s, -1, 1)
//                (Coulomb, regularised to viscous below the smoothing speed so that the explicit
//                step stays stable; it is what stops the link somewhere inside the dead band)
// The motor side is integrated by one Drive block per joint (drive.h; its
// Coulomb friction f_m with exact stick-slip); the link side is Bullet's
// (arm_multibody.h). Encoders read the motor side,
// so joint feedback cannot see the backlash. The rotor's inertial reaction on
// link 1 is neglected (J_m2 is small against joint 1's inertia).
//
// Time stepping: one fixed step = forces from the state at the step start, then
// Bullet's articulated-body algorithm (velocities) and position update
// (semi-implicit Euler) called directly on the multibody: there is no
// dynamics world, no constraint solver and no collision, so the Bullet
// pitfalls of DESIGN.md section 6 (ignored motors, uncleared forces, impulse
// limits) do not arise: every actuator, spring, damper and friction is a joint
// torque computed here each step. The constructor refuses a step that the
// linearised plant (modes, gear contact, velocity loop, damping) cannot
// integrate stably with a 10% margin.
//
// The backlash contact is a penalty spring evaluated at the step start: with
// gear_damping_ratio = 0 its impacts gain energy (a few % per second at the
// default step); with the presets' 0.2 they dissipate (tested).
//
// Presets (Params::Preset): YAML files in <prefix>/share/beamguide/arm_presets
// (sim/arm/presets in the sources), found through common/share_dir.h. Both
// shipped ones have L1 = 0.30 m, L2 = 0.75 m, link 1 4 kg + 3 kg elbow, link 2
// 2 kg beam + 1 kg hub, step 0.2 ms, zeta = 0.02, q0 = (0, 90 deg),
// joint 1: J_m 0.3 kg m^2, 150 N m, no backlash, no encoder; joint 2: J_m 0.08 kg m^2,
// 60 N m, Kp 150 N m s/rad, Ki 3000 N m/rad, gear 1e5 N m/rad, backlash 0.006 deg,
// 512-count encoder.
//   koren1987:       6 Hz, 8.333 N/mm (5 N -> 0.6 mm), 4 segments  -> tip mass 5.38 kg
//   koren1987-rigid: 20 Hz, 92.59 N/mm (same masses), 2 segments   -> tip mass 5.39 kg
// (tip masses: `beamguide arm inspect --preset NAME --json`, tip_mass_kg)
//
// Files: arm_model.h (calibration, modes, step limit; no Bullet), drive.h
// (motor, gear, backlash, friction), arm_multibody.h (Bullet), arm_params.cc
// (checks, presets), arm_plant.cc (the step and the state put out).
//
// Manufacturing tolerances: the plant's true link lengths, joint zero offsets
// and link-2 mounting angle differ from the nominal control::TwoLinkGeometry by
// the geometry.*_error and *_zero_offset fields.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/control/encoder.h"

namespace beamguide::sim {

enum class ForceFrame { kWorld, kTool };

// Everything the plant puts out after a step.
struct ArmState {
  std::int64_t step = 0;
  double time_s = 0.0;
  Eigen::Vector2d q_rad = Eigen::Vector2d::Zero();      // true link-side joint angles
  Eigen::Vector2d qd_rad_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d motor_angle_rad = Eigen::Vector2d::Zero();  // motor side, joint units, as the encoders see it
  Eigen::Vector2d motor_speed_rad_s = Eigen::Vector2d::Zero();
  std::int64_t encoder2_counts = 0;  // coarse joint-2 encoder (motor side)
  bool encoder1_enabled = false;
  std::int64_t encoder1_counts = 0;  // only if joint1.encoder_enabled
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // true tip (detector) pose incl. bending
  Eigen::Vector2d p_WT_rigid = Eigen::Vector2d::Zero();    // tip position if link 2 were rigid (same q)
  double tip_deflection_m = 0.0;  // along the flexible axis, relative to the rigid-link prediction
  Eigen::Vector2d motor_torque_n_m = Eigen::Vector2d::Zero();         // applied (after the limit)
  Eigen::Vector2d transmission_torque_n_m = Eigen::Vector2d::Zero();  // gear torque on the link side
  Eigen::Vector2d tip_force_W_n = Eigen::Vector2d::Zero();            // disturbance applied in the last step
};

class ArmPlant {
 public:
  struct GeometryParams {
    double link1_length_m = 0.30;  // nominal (what control::TwoLinkGeometry uses)
    double link2_length_m = 0.75;
    double link1_length_error_m = 0.0;  // true = nominal + error
    double link2_length_error_m = 0.0;
    double joint1_zero_offset_rad = 0.0;  // true link angle minus motor reading (transmission centred)
    double joint2_zero_offset_rad = 0.0;
    double link_angle_error_rad = 0.0;  // link 2's axis relative to joint 2's zero (angle between links)
    double tip_height_m = 0.0;          // z of the detector in W

    template <class V>
    void VisitFields(V& v) {
      v("link1_length_m", link1_length_m);
      v("link2_length_m", link2_length_m);
      v("link1_length_error_m", link1_length_error_m);
      v("link2_length_error_m", link2_length_error_m);
      v.Angle("joint1_zero_offset_deg", joint1_zero_offset_rad);
      v.Angle("joint2_zero_offset_deg", joint2_zero_offset_rad);
      v.Angle("link_angle_error_deg", link_angle_error_rad);
      v("tip_height_m", tip_height_m);
    }
    void Validate() const;
    double true_link1_m() const { return link1_length_m + link1_length_error_m; }
    double true_link2_m() const { return link2_length_m + link2_length_error_m; }
  };

  struct Link1Params {
    double mass_kg = 4.0;              // uniform rigid link
    double elbow_mass_kg = 3.0;        // joint-2 motor and gear housing at the elbow
    double elbow_inertia_kg_m2 = 0.01;

    template <class V>
    void VisitFields(V& v) {
      v("mass_kg", mass_kg);
      v("elbow_mass_kg", elbow_mass_kg);
      v("elbow_inertia_kg_m2", elbow_inertia_kg_m2);
    }
    void Validate() const;
  };

  struct Link2Params {
    int segments = 4;                  // N rigid segments (N spring joints)
    double link_mass_kg = 2.0;         // distributed beam mass
    double hub_mass_kg = 1.0;          // output flange at joint 2
    double hub_inertia_kg_m2 = 0.005;
    double tip_inertia_kg_m2 = 0.005;  // detector + payload about its centre (its mass is derived)
    double first_mode_hz = 6.0;        // target, both joints locked
    double tip_stiffness_n_per_mm = 25.0 / 3.0;  // target static stiffness along the flexible axis
    double damping_ratio = 0.04;                 // first mode
    double higher_modes_damping_ratio = 0.04;

    template <class V>
    void VisitFields(V& v) {
      v("segments", segments);
      v("link_mass_kg", link_mass_kg);
      v("hub_mass_kg", hub_mass_kg);
      v("hub_inertia_kg_m2", hub_inertia_kg_m2);
      v("tip_inertia_kg_m2", tip_inertia_kg_m2);
      v("first_mode_hz", first_mode_hz);
      v("tip_stiffness_n_per_mm", tip_stiffness_n_per_mm);
      v("damping_ratio", damping_ratio);
      v("higher_modes_damping_ratio", higher_modes_damping_ratio);
    }
    void Validate() const;
  };

  struct JointParams {
    bool locked = false;                      // built as a fixed joint at the initial angle
    double motor_inertia_kg_m2 = 0.08;        // rotor + gear input, reflected to the joint
    double torque_limit_n_m = 60.0;
    double velocity_gain_n_m_s_per_rad = 150.0;     // Kp of the speed loop
    double velocity_integral_gain_n_m_per_rad = 3000.0;  // Ki of the speed loop
    double gear_stiffness_n_m_per_rad = 1.0e5;
    double gear_damping_ratio = 0.2;          // of the gear contact (reduced inertia)
    double backlash_rad = 0.0;                // full dead band between motor and link side
    double motor_friction_n_m = 1.0;          // Coulomb, motor side (exact stick-slip)
    double link_friction_n_m = 0.5;           // Coulomb, output bearing, regularised
    double link_friction_smoothing_rad_s = 0.05;  // speed at which link friction saturates
    bool encoder_enabled = true;
    control::Encoder::Params encoder;

    template <class V>
    void VisitFields(V& v) {
      v("locked", locked);
      v("motor_inertia_kg_m2", motor_inertia_kg_m2);
      v("torque_limit_n_m", torque_limit_n_m);
      v("velocity_gain_n_m_s_per_rad", velocity_gain_n_m_s_per_rad);
      v("velocity_integral_gain_n_m_per_rad", velocity_integral_gain_n_m_per_rad);
      v("gear_stiffness_n_m_per_rad", gear_stiffness_n_m_per_rad);
      v("gear_damping_ratio", gear_damping_ratio);
      v.Angle("backlash_deg", backlash_rad);
      v("motor_friction_n_m", motor_friction_n_m);
      v("link_friction_n_m", link_friction_n_m);
      v("link_friction_smoothing_rad_s", link_friction_smoothing_rad_s);
      v("encoder_enabled", encoder_enabled);
      v.Child("encoder", encoder);
    }
    void Validate(const std::string& prefix) const;
  };

  struct Params {
    double step_s = 0.0002;  // fixed physics step; 4 steps per 0.8 ms control period
    double initial_q1_rad = 0.0;
    double initial_q2_rad = 1.5707963267948966;  // links at 90 degrees, as in the paper's tests
    GeometryParams geometry;
    Link1Params link1;
    Link2Params link2;
    JointParams joint1;
    JointParams joint2;

    template <class V>
    void VisitFields(V& v) {
      v("step_s", step_s);
      v.Angle("initial_q1_deg", initial_q1_rad);
      v.Angle("initial_q2_deg", initial_q2_rad);
      v.Child("geometry", geometry);
      v.Child("link1", link1);
      v.Child("link2", link2);
      v.Child("joint1", joint1);
      v.Child("joint2", joint2);
    }
    // Checks every field, calibrates the link and checks the step for stability.
    // The model this builds is cached (keyed by every field), so an ArmPlant
    // made from validated Params does not calibrate again.
    void Validate() const;

    // A preset file from the share folder: "koren1987" (flexible link 2),
    // "koren1987-rigid" (the original arm), or any other *.yaml there.
    // Unknown name: ConfigError listing the known ones.
    static Params Preset(const std::string& name);
    static std::vector<std::string> PresetNames();
  };

  // What the calibration derived from Params (pure linear algebra, no Bullet).
  struct Derived {
    double true_link1_m = 0.0;
    double true_link2_m = 0.0;
    double tip_mass_kg = 0.0;              // detector + payload, solved from the first-mode target
    double link2_total_mass_kg = 0.0;      // hub + beam + tip
    double total_mass_kg = 0.0;            // moving mass of the arm
    double bending_stiffness_n_m2 = 0.0;   // EI of the equivalent beam
    double hinge_stiffness_n_m_per_rad = 0.0;
    std::vector<double> locked_modes_hz;   // design modes with both joints locked
    std::vector<double> modal_damping_ratios;
    double stiffest_mode_hz = 0.0;         // of the full linearised plant (gear contact, motors)
    double step_limit_s = 0.0;             // largest stable step with the 10% margin
  };

  struct Energy {
    double link_kinetic_j = 0.0;
    double motor_kinetic_j = 0.0;
    double bending_j = 0.0;  // hinge springs
    double gear_j = 0.0;     // transmission contact springs
    double total_j = 0.0;
  };

  // Calibration and stability analysis only (throws ConfigError naming the key).
  static Derived Analyse(const Params& p);

  explicit ArmPlant(const Params& p);
  ~ArmPlant();
  ArmPlant(const ArmPlant&) = delete;
  ArmPlant& operator=(const ArmPlant&) = delete;

  // Joint speed references (joint units) into the motors' velocity loops.
  void SetJointSpeedReference(double qd1_rad_s, double qd2_rad_s);
  // Constant tip force (N) in the horizontal plane, in W or in the tip frame T.
  void SetTipForce(const Eigen::Vector2d& f_n, ForceFrame frame);
  // Time-function tip force, added to the constant one (t is the plant time).
  void SetTipForceFunction(std::function<Eigen::Vector2d(double t_s)> f, ForceFrame frame);
  void ClearTipForces();
  // Impulse (N s) delivered over the next step.
  void ApplyTipImpulse(const Eigen::Vector2d& impulse_n_s, ForceFrame frame);
  // A payload taken up at the tip (negative: put down), from the next step:
  // the tip's mass, inertia about the joints, modes and modal damping change;
  // the state is kept (the mass moves with the tip). derived() then describes
  // the arm with it. ConfigError if the tip mass would not stay positive.
  void AddTipMass(double mass_kg);
  // A drive fault on joint 1 or 2 from the next step (Drive::set_*): the
  // fraction (0..1] of its torque limit it can give, and whether it is seized.
  // ConfigError for another joint or fraction. (1, false) ends the fault.
  void SetDriveFault(int joint, double torque_limit_fraction, bool seized);

  void Step();
  // A whole number of steps; throws ConfigError if duration_s is not one.
  void Advance(double duration_s);

  ArmState State() const;
  // State().X_WT alone (the same bits), for a caller that needs only the tip.
  Eigen::Isometry3d TipPose() const;
  Energy ComputeEnergy() const;
  // Hinge angles of link 2 and their modal coordinates (locked-joint modes,
  // mass-normalised: eta = Phi^T M phi).
  Eigen::VectorXd FlexAngles() const;
  Eigen::VectorXd ModalCoordinates() const;

  // The tip position taken from Bullet's own link transforms (a cross-check of
  // the chain kinematics that State() uses; equal to X_WT's x, y).
  Eigen::Vector2d TipPositionFromBullet() const;

  double step_s() const;
  std::int64_t steps() const;
  const Params& params() const;
  const Derived& derived() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beamguide::sim
