#include "beamguide/sim/loop/scenario.h"

#include <algorithm>
#include <set>

#include "beamguide/common/config_reader.h"

namespace beamguide::sim {

void Disturbance::Validate() const {
  if (type != "impulse" && type != "step" && type != "sine") {
    throw ConfigError("disturbances.type must be impulse, step or sine (got '" + type + "')");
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
}

namespace {

// Throws for any key of `node` not in `allowed`.
void CheckKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) throw ConfigError(where + ": expected a map of keys");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(where + ": unknown key '" + key + "' (known keys: " + list + ")");
    }
  }
}

template <class T>
void Read(const YAML::Node& node, const char* key, const std::string& where, T& value) {
  const YAML::Node child = node[key];
  if (!child) return;
  try {
    value = child.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + "." + key + ": cannot read value");
  }
}

// A copy of a map without some keys.
YAML::Node Without(const YAML::Node& node, const std::set<std::string>& drop) {
  YAML::Node out(YAML::NodeType::Map);
  if (!node) return out;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!drop.count(key)) out[key] = kv.second;
  }
  return out;
}

}  // namespace

Scenario ScenarioFromYaml(YAML::Node root, const std::string& where) {
  Scenario s;
  s.source = where;
  if (!root || root.IsNull()) throw ConfigError(where + ": empty scenario");
  CheckKeys(root, where, {"name", "seed", "duration_s", "control_period_s", "arm", "guidance", "sensor",
                          "detector", "controller", "disturbances", "metrics", "log"});
  Read(root, "name", where, s.name);
  Read(root, "seed", where, s.seed);
  Read(root, "duration_s", where, s.duration_s);
  Read(root, "control_period_s", where, s.control_period_s);
  RequirePositive(s.duration_s, where + ": duration_s");
  RequirePositive(s.control_period_s, where + ": control_period_s");

  // arm: a preset, then any of its keys
  const YAML::Node arm = root["arm"];
  CheckKeys(arm, where + ": arm", {"preset", "step_s", "initial_q1_deg", "initial_q2_deg", "geometry", "link1",
                                   "link2", "joint1", "joint2"});
  if (arm) Read(arm, "preset", where + ": arm", s.arm_preset);
  s.arm = ArmPlant::Params::Preset(s.arm_preset);
  LoadParams(Without(arm, {"preset"}), where + ": arm", s.arm);

  const YAML::Node guidance = root["guidance"];
  CheckKeys(guidance, where + ": guidance", {"start_at_tip", "program", "manipulator"});
  if (!guidance || !guidance["program"]) throw ConfigError(where + ": guidance.program is required");
  Read(guidance, "start_at_tip", where + ": guidance", s.start_at_tip);
  s.program = YAML::Clone(guidance["program"]);
  s.manipulator = guidance["manipulator"] ? YAML::Clone(guidance["manipulator"]) : YAML::Node();

  const YAML::Node sensor = root["sensor"];
  CheckKeys(sensor, where + ": sensor", {"type", "camera", "psd", "quad_cell"});
  if (sensor) Read(sensor, "type", where + ": sensor", s.sensor_type);
  if (s.sensor_type != "camera" && s.sensor_type != "psd" && s.sensor_type != "quad-cell") {
    throw ConfigError(where + ": sensor.type must be camera, psd or quad-cell (got '" + s.sensor_type + "')");
  }
  if (sensor) {
    const std::string block = s.sensor_type == "camera" ? "camera" : s.sensor_type == "psd" ? "psd" : "quad_cell";
    // the other types' blocks may stay: a scenario built on a camera scenario inherits its camera block
    if (sensor[block]) s.sensor_params = YAML::Clone(sensor[block]);
  }

  const YAML::Node detector = root["detector"];
  CheckKeys(detector, where + ": detector", {"name", "params"});
  if (detector) {
    Read(detector, "name", where + ": detector", s.detector_name);
    if (detector["params"]) s.detector_params = YAML::Clone(detector["params"]);
  }
  if (s.sensor_type != "camera") s.detector_name = s.sensor_type;

  const YAML::Node controller = root["controller"];
  CheckKeys(controller, where + ": controller",
            {"mode", "joint_task", "theta2_interpolation", "follower", "joint", "supervisor"});
  if (controller) {
    Read(controller, "mode", where + ": controller", s.controller_mode);
    Read(controller, "joint_task", where + ": controller", s.joint_task);
    Read(controller, "theta2_interpolation", where + ": controller", s.theta2_interpolation);
  }
  if (s.controller_mode != "endpoint" && s.controller_mode != "joint") {
    throw ConfigError(where + ": controller.mode must be endpoint or joint (got '" + s.controller_mode + "')");
  }
  if (s.joint_task != "path" && s.joint_task != "hold") {
    throw ConfigError(where + ": controller.joint_task must be path or hold (got '" + s.joint_task + "')");
  }
  // the controllers' nominal model is the arm's nominal geometry and encoder,
  // and they run at the scenario's control period
  control::TwoLinkGeometry nominal{s.arm.geometry.link1_length_m, s.arm.geometry.link2_length_m};
  s.follower.geometry = nominal;
  s.follower.encoder2.counts_per_rev = s.arm.joint2.encoder.counts_per_rev;
  s.joint.geometry = nominal;
  if (controller) {
    // what the plant and the scenario fix cannot be set again in the controller
    const struct {
      const char* block;
      const char* field;
      const char* why;
    } derived[] = {{"follower", "encoder2", "the arm's joint-2 encoder: set arm.joint2.encoder"},
                   {"follower", "period_s", "the control period: set control_period_s"},
                   {"joint", "period_s", "the control period: set control_period_s"}};
    for (const auto& d : derived) {
      const YAML::Node block = controller[d.block];
      if (block && block.IsMap() && block[d.field]) {
        throw ConfigError(where + ": controller." + d.block + "." + d.field + " is " + d.why);
      }
    }
    LoadParams(controller["follower"], where + ": controller.follower", s.follower);
    LoadParams(controller["joint"], where + ": controller.joint", s.joint);
    LoadParams(controller["supervisor"], where + ": controller.supervisor", s.supervisor);
  }
  s.follower.period_s = s.control_period_s;
  s.joint.period_s = s.control_period_s;
  s.follower.Validate();
  s.joint.Validate();

  const YAML::Node dist = root["disturbances"];
  if (dist && !dist.IsNull()) {
    if (!dist.IsSequence()) throw ConfigError(where + ": disturbances must be a list");
    for (size_t i = 0; i < dist.size(); ++i) {
      Disturbance d;
      LoadParams(dist[i], where + ": disturbances[" + std::to_string(i) + "]", d);
      s.disturbances.push_back(d);
    }
  }
  LoadParams(root["metrics"], where + ": metrics", s.metrics);
  const YAML::Node log = root["log"];
  CheckKeys(log, where + ": log", {"decimate"});
  if (log) Read(log, "decimate", where + ": log", s.log_decimate);
  if (s.log_decimate < 1) throw ConfigError(where + ": log.decimate must be >= 1");
  // the time series is kept in memory (about 200 bytes a sample): refuse a run
  // whose log would not fit instead of failing in the middle of it
  constexpr double kMaxLoggedSamples = 2.0e7;
  const double logged = s.duration_s / s.control_period_s / static_cast<double>(s.log_decimate);
  if (!(logged <= kMaxLoggedSamples)) {
    throw ConfigError(where + ": duration_s " + ShortestDouble(s.duration_s).as<std::string>() + " at control_period_s " +
                      ShortestDouble(s.control_period_s).as<std::string>() + " logs " +
                      std::to_string(static_cast<long long>(std::min(logged, 9.0e18))) +
                      " samples, more than 20000000: shorten the run or raise log.decimate");
  }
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
  return Merge(LoadWithBase(base, depth + 1), root);
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = LoadWithBase(path, 0);
  for (const auto& o : overrides) ApplyOverride(root, o);
  return ScenarioFromYaml(root, path);
}

YAML::Node Scenario::Resolved() const {
  YAML::Node out;
  out["name"] = name;
  out["seed"] = seed;
  out["duration_s"] = ShortestDouble(duration_s);
  out["control_period_s"] = ShortestDouble(control_period_s);
  YAML::Node arm_node = SaveParams(arm);
  arm_node["preset"] = arm_preset;
  out["arm"] = arm_node;
  out["guidance"]["start_at_tip"] = start_at_tip;
  out["guidance"]["program"] = program;
  if (manipulator) out["guidance"]["manipulator"] = manipulator;
  out["sensor"]["type"] = sensor_type;
  if (sensor_params) out["sensor"][sensor_type == "quad-cell" ? "quad_cell" : sensor_type] = sensor_params;
  out["detector"]["name"] = detector_name;
  if (detector_params) out["detector"]["params"] = detector_params;
  out["controller"]["mode"] = controller_mode;
  out["controller"]["joint_task"] = joint_task;
  out["controller"]["theta2_interpolation"] = theta2_interpolation;
  // without what the arm and control_period_s fix (re-reading refuses them)
  YAML::Node follower_node = SaveParams(follower);
  follower_node.remove("encoder2");
  follower_node.remove("period_s");
  YAML::Node joint_node = SaveParams(joint);
  joint_node.remove("period_s");
  out["controller"]["follower"] = follower_node;
  out["controller"]["joint"] = joint_node;
  out["controller"]["supervisor"] = SaveParams(supervisor);
  YAML::Node dist(YAML::NodeType::Sequence);
  for (const auto& d : disturbances) dist.push_back(SaveParams(d));
  out["disturbances"] = dist;
  out["metrics"] = SaveParams(metrics);
  out["log"]["decimate"] = log_decimate;
  return out;
}

}  // namespace beamguide::sim
