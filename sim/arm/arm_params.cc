// ArmPlant's parameters: the range checks of every block, Params::Validate()
// (through the shared model, so that a plant built from validated Params
// does not calibrate again) and the presets, which are YAML files in
// <share>/arm_presets (sim/arm/presets in the sources).
#include <algorithm>
#include <filesystem>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/share_dir.h"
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

namespace {

namespace fs = std::filesystem;

std::string PresetDir() {
  const std::string share = ShareDir();
  if (share.empty()) {
    throw InputError("arm presets: the share folder (<prefix>/share/beamguide) is not found; set BEAMGUIDE_SHARE_DIR");
  }
  return share + "/arm_presets";
}

}  // namespace

std::vector<std::string> ArmPlant::Params::PresetNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(PresetDir(), ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

ArmPlant::Params ArmPlant::Params::Preset(const std::string& name) {
  const std::vector<std::string> names = PresetNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("preset: unknown arm preset '" + name + "' (known: " + (known.empty() ? "none" : known) +
                      "; in " + PresetDir() + ")");
  }
  const std::string path = PresetDir() + "/" + name + ".yaml";
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap()) throw ConfigError(path + ": expected a map of arm keys");
  // A key the file leaves out keeps its default (arm_plant.h). Not validated
  // here, as a preset is usually overridden next (scenario, --set) and then
  // validated by LoadParams; the tests build every shipped preset.
  Params p;
  ParamsLoader loader(root, path);
  p.VisitFields(loader);
  loader.Finish();
  return p;
}

}  // namespace beamguide::sim
