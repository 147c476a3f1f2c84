// ArmPlant's parameters: the range checks of every block, Params::Validate()
// (through the shared model, so that a plant built from validated Params
// does not calibrate again) and the presets.
#include "beamguide/sim/arm/arm_model.h"
#include "beamguide/sim/arm/arm_plant.h"

namespace beamguide::sim {

using arm_detail::kPi;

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

// The range checks need no model; the tip-mass solution and the step's
// stability do, so Validate() builds it (once: the plant takes it from the cache).
void ArmPlant::Params::Validate() const { SharedArmModel(*this); }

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

}  // namespace beamguide::sim
