// `beamguide arm inspect`: builds the simulated arm and measures it
// (free-vibration modes and damping, static tip stiffness, speed).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/sim/arm/arm_inspect.h"

namespace beamguide::apps {
namespace {

struct ArmOptions {
  std::string preset = "koren1987";
  std::vector<std::string> sets;
  bool json = false;
};

int RunInspect(const ArmOptions& o) {
  sim::ArmPlant::Params p = sim::ArmPlant::Params::Preset(o.preset);
  YAML::Node overrides(YAML::NodeType::Map);
  for (const auto& s : o.sets) ApplyOverride(overrides, s);
  LoadParams(overrides, "arm (--set)", p);  // unknown keys and bad values: ConfigError
  const sim::ArmInspection r = sim::InspectArm(p);
  if (o.json) {
    nlohmann::json j;
    j["preset"] = o.preset;
    j["first_mode_hz"] = r.first_mode_hz;
    j["second_mode_hz"] = r.second_mode_hz;
    j["damping_ratio"] = r.damping_ratio;
    j["tip_stiffness_n_per_mm"] = r.tip_stiffness_n_per_mm;
    j["deflection_5n_mm"] = r.deflection_5n_mm;
    j["step_s"] = r.step_s;
    j["us_per_sim_ms"] = r.us_per_sim_ms;
    j["total_mass_kg"] = r.total_mass_kg;
    j["tip_mass_kg"] = r.tip_mass_kg;
    j["design_modes_hz"] = r.derived.locked_modes_hz;
    j["stiffest_mode_hz"] = r.derived.stiffest_mode_hz;
    j["step_limit_s"] = r.derived.step_limit_s;
    j["bending_stiffness_n_m2"] = r.derived.bending_stiffness_n_m2;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const auto& d = r.derived;
  std::printf("arm preset %s (measured in simulation, joints locked)\n", o.preset.c_str());
  std::printf("  first mode          %8.3f Hz   (design %.3f)\n", r.first_mode_hz, d.locked_modes_hz.at(0));
  std::printf("  second mode         %8.3f Hz   (design %.3f)\n", r.second_mode_hz,
              d.locked_modes_hz.size() > 1 ? d.locked_modes_hz[1] : 0.0);
  std::printf("  damping ratio       %8.4f      (configured %.4f)\n", r.damping_ratio, p.link2.damping_ratio);
  std::printf("  tip stiffness       %8.3f N/mm\n", r.tip_stiffness_n_per_mm);
  std::printf("  deflection at 5 N   %8.4f mm\n", r.deflection_5n_mm);
  std::printf("  total mass          %8.3f kg   tip mass %.3f kg\n", r.total_mass_kg, r.tip_mass_kg);
  std::printf("  step                %8.2e s    (stable up to %.2e s; stiffest mode %.0f Hz)\n", r.step_s,
              d.step_limit_s, d.stiffest_mode_hz);
  std::printf("  computation         %8.2f us per simulated ms\n", r.us_per_sim_ms);
  return 0;
}

const CommandRegistrar kArm("arm", "The simulated arm (Bullet SCARA with a compliant link 2)", [](CLI::App& sub) {
  auto opts = std::make_shared<ArmOptions>();
  sub.require_subcommand(1);
  CLI::App* inspect = sub.add_subcommand("inspect", "Measure modes, damping, tip stiffness and speed of a preset");
  inspect->add_option("--preset", opts->preset, "arm preset: koren1987 or koren1987-rigid")->capture_default_str();
  inspect->add_option("--set", opts->sets, "override a parameter, key.path=value (repeatable)");
  inspect->add_flag("--json", opts->json, "print one JSON object");
  return [opts, inspect]() -> int {
    if (inspect->parsed()) return RunInspect(*opts);
    return 2;
  };
});

}  // namespace
}  // namespace beamguide::apps
