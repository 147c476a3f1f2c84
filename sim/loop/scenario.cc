#include "beamguide/sim/loop/scenario.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "beamguide/common/config_reader.h"
#include "beamguide/sim/loop/announcements.h"
#include "beamguide/sim/loop/sensor_chain.h"

namespace beamguide::sim {

void Disturbance::Validate() const {
  if (type != "impulse" && type != "step" && type != "sine" && type != "payload") {
    throw ConfigError("disturbances.type must be impulse, step, sine or payload (got '" + type + "')");
  }
  if (frame != "tool" && frame != "world") {
    throw ConfigError("disturbances.frame must be tool or world (got '" + frame + "')");
  }
  RequireNonNegative(time_s, "disturbances.time_s");
  RequireFinite(end_s, "disturbances.end_s");
  for (double x : impulse_n_s) RequireFinite(x, "disturbances.impulse_n_s");
  for (double x : force_n) RequireFinite(x, "disturbances.force_n");
  for (double x : amplitude_n) RequireFinite(x, "disturbances.amplitude_n");
  RequirePositive(frequency_hz, "disturbances.frequency_hz");
  RequireFinite(mass_kg, "disturbances.mass_kg");
  if (type == "payload" && mass_kg == 0.0) throw ConfigError("disturbances.mass_kg: a payload needs a mass (got 0)");
}

bool Disturbance::is_force() const { return type == "step" || type == "sine"; }

void GuidanceSetup::Validate() const {
  if (announce != "final" && announce != "segment" && announce != "none") {
    throw ConfigError("guidance.announce must be final, segment or none (got '" + announce + "')");
  }
  for (double x : announce_error_m) RequireFinite(x, "guidance.announce_error_m");
  RequireNonNegative(preview_s, "guidance.preview_s");
  if (preview_s > 0.0 && announce == "none") {
    throw ConfigError("guidance.preview_s needs an announcing guidance system (guidance.announce is none)");
  }
}

void SensorSetup::Validate() const {
  try {
    if (type == "camera") {
      camera.Validate();
    } else if (type == "psd") {
      psd.Validate();
    } else if (type == "quad-cell") {
      quad_cell.Validate();
    }
  } catch (const ConfigError& e) {
    throw ConfigError("sensor." + std::string(type == "quad-cell" ? "quad_cell" : type) + ": " + e.what());
  }
  if (type != "camera" && type != "psd" && type != "quad-cell") {
    throw ConfigError("sensor.type must be camera, psd or quad-cell (got '" + type + "')");
  }
}

control::NominalModel Scenario::NominalModel() const {
  control::NominalModel m;
  m.geometry = {arm.plant.geometry.link1_length_m, arm.plant.geometry.link2_length_m};
  m.encoder1 = arm.plant.joint1.encoder;
  m.encoder2 = arm.plant.joint2.encoder;
  m.period_s = control_period_s;
  return m;
}


void Scenario::Validate() const {
  RequirePositive(duration_s, "duration_s");
  RequirePositive(control_period_s, "control_period_s");
  WithKeyPrefix("arm: ", [&] { arm.plant.Validate(); });
  // the plant integrates a whole number of its fixed steps per control tick
  const double h = arm.plant.step_s;
  const double steps = std::round(control_period_s / h);
  if (steps < 1.0 || std::fabs(steps * h - control_period_s) > 1e-9 * control_period_s) {
    throw ConfigError("control_period_s (" + FormatValue(control_period_s) + " s) must be a whole number of arm.step_s (" +
                      FormatValue(h) + " s)");
  }
  WithKeyPrefix("guidance.manipulator: ", [&] { guidance.manipulator.Validate(); });
  // the program's segments against its limits; the true start is known only
  // at run time (start_at_tip), any start checks the rest
  guidance::PathProgram::Params program = guidance.program;
  if (guidance.start_at_tip) program.start_m = {0.0, 0.0};
  (void)guidance::PathProgram::FromParams(program, "guidance.program");
  WithKeyPrefix("", [&] { sensor.Validate(); });
  WithKeyPrefix("", [&] { CheckDetector(sensor, detector); });
  WithKeyPrefix("", [&] { controller.Validate(); });
  guidance.Validate();
  // the search's speed against what the sensor still catches
  WithKeyPrefix("controller.", [&] { controller.reacquisition.search.Validate(SensorModelOf(sensor)); });
  WithKeyPrefix("controller.", [&] { controller.follower.ValidateFor(control_period_s); });
  if (guidance.preview_s > 0.0 && guidance.preview_s < control_period_s) {
    throw ConfigError("guidance.preview_s (" + FormatValue(guidance.preview_s) +
                      " s) must be 0 or at least one control_period_s (" + FormatValue(control_period_s) + " s)");
  }
  if (controller.control_mode() == control::ControlMode::kJoint && !arm.plant.joint1.encoder_enabled) {
    throw ConfigError("controller.mode joint needs arm.joint1.encoder_enabled: true");
  }
  for (std::size_t i = 0; i < disturbances.size(); ++i) {
    WithKeyPrefix("disturbances[" + std::to_string(i) + "]: ", [&] { disturbances[i].Validate(); });
  }
  for (std::size_t i = 0; i < faults.size(); ++i) {
    WithKeyPrefix("faults[" + std::to_string(i) + "]: ", [&] { faults[i].Validate(); });
    if (controller.control_mode() == control::ControlMode::kJoint && faults[i].kind == "encoder_glitch") {
      throw ConfigError("faults[" + std::to_string(i) + "].kind: encoder_glitch is of endpoint mode's coarse joint-2 encoder");
    }
  }
  // payloads taken up and put down in time order must leave a tip
  {
    std::vector<const Disturbance*> payloads;
    for (const auto& d : disturbances) {
      if (d.type == "payload") payloads.push_back(&d);
    }
    std::stable_sort(payloads.begin(), payloads.end(), [](auto* a, auto* b) { return a->time_s < b->time_s; });
    double tip_kg = ArmPlant::Analyse(arm.plant).tip_mass_kg;
    for (const Disturbance* d : payloads) {
      tip_kg += d->mass_kg;
      if (!(tip_kg > 0.0)) {
        throw ConfigError("disturbances: the payload of " + FormatValue(d->mass_kg) + " kg at " + FormatValue(d->time_s) +
                          " s leaves the tip with " + FormatValue(tip_kg) + " kg");
      }
    }
  }
  // the plant takes one force function, in one frame
  std::string force_frame;
  for (const auto& d : disturbances) {
    if (!d.is_force()) continue;
    if (!force_frame.empty() && d.frame != force_frame) {
      throw ConfigError("disturbances: step and sine forces must all use the same frame");
    }
    force_frame = d.frame;
  }
  metrics.Validate();
  if (log.decimate < 1) throw ConfigError("log.decimate must be >= 1");
  // the time series is kept in memory (about 200 bytes a sample): refuse a run
  // whose log would not fit instead of failing in the middle of it
  constexpr double kMaxLoggedSamples = 2.0e7;
  const double logged = duration_s / control_period_s / static_cast<double>(log.decimate);
  if (!(logged <= kMaxLoggedSamples)) {
    throw ConfigError("duration_s " + FormatValue(duration_s) + " at control_period_s " + FormatValue(control_period_s) +
                      " logs " + std::to_string(static_cast<long long>(std::min(logged, 9.0e18))) +
                      " samples, more than 20000000: shorten the run or raise log.decimate");
  }
}

Scenario ScenarioFromYaml(YAML::Node root, const std::string& where) {
  if (!root || root.IsNull()) throw ConfigError(where + ": empty scenario");
  if (!root.IsMap()) throw ConfigError(where + ": a scenario must be a map of keys");
  Scenario s;
  s.source = where;
  ParamsLoader loader = ParamsLoader::ForFile(root, where);
  s.VisitFields(loader);
  loader.Finish();
  if (s.sensor.type != "camera") s.detector.name = s.sensor.type;  // the sensor's own detector
  ValidateNamed(where, s);
  return s;
}

namespace {

// Deep merge: maps merge key by key, anything else in `over` replaces `base`.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base || !base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? Merge(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

// Drops the sensor blocks of the types that `type` does not choose.
void DropOtherSensorBlocks(YAML::Node sensor, const std::string& type) {
  if (!sensor || !sensor.IsMap()) return;
  const std::string keep = type == "quad-cell" ? "quad_cell" : type;
  for (const std::string block : {"camera", "psd", "quad_cell"}) {
    if (block != keep && sensor[block]) sensor.remove(block);
  }
}

// The sensor.type a scenario tree sets, or "" if it sets none.
std::string SensorTypeOf(const YAML::Node& root) {
  const YAML::Node sensor = root["sensor"];
  if (!sensor || !sensor.IsMap() || !sensor["type"] || !sensor["type"].IsScalar()) return "";
  return sensor["type"].Scalar();
}

// Reads a scenario file and, recursively, the `base:` file it builds on
// (a path relative to the file's folder).
YAML::Node LoadWithBase(const std::string& path, int depth) {
  if (depth > 8) throw ConfigError(path + ": base: nested more than 8 deep (a cycle?)");
  YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap()) throw ConfigError(path + ": a scenario must be a map of keys");
  if (!root["base"]) return root;
  std::string base = root["base"].as<std::string>("");
  if (base.empty()) throw ConfigError(path + ": base: expected a file name");
  if (base[0] != '/') {
    const auto slash = path.find_last_of('/');
    base = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + base;
  }
  root.remove("base");
  YAML::Node inherited = LoadWithBase(base, depth + 1);
  // a file that chooses its sensor inherits no block of another type
  const std::string type = SensorTypeOf(root);
  if (!type.empty()) DropOtherSensorBlocks(inherited["sensor"], type);
  return Merge(inherited, root);
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = LoadWithBase(path, 0);
  for (const auto& o : overrides) {
    ApplyOverride(root, o);
    // --set sensor.type=psd on a camera scenario: its camera block goes
    if (o.rfind("sensor.type=", 0) == 0) DropOtherSensorBlocks(root["sensor"], SensorTypeOf(root));
  }
  return ScenarioFromYaml(root, path);
}

YAML::Node Scenario::Resolved() const { return SaveParams(*this); }

}  // namespace beamguide::sim
