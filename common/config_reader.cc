#include "beamguide/common/config_reader.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace beamguide {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void RejectDuplicateKeys(const YAML::Node& node, const std::string& where) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) {
        // `{a: 1}: 2`, `[a]: 2`, `~: 2`: no key of ours is anything but a name
        throw ConfigError(where + ":" + std::to_string(it->first.Mark().line + 1) +
                          ": a key must be a name, not a map, list or null");
      }
      const std::string key = it->first.Scalar();
      if (!seen.insert(key).second) {
        // yaml-cpp keeps both entries and a lookup sees only the first: refuse it
        throw ConfigError(where + ":" + std::to_string(it->first.Mark().line + 1) + ": key '" + key +
                          "' is given twice in the same map");
      }
      RejectDuplicateKeys(it->second, where);
    }
  } else if (node.IsSequence()) {
    for (const YAML::Node& item : node) RejectDuplicateKeys(item, where);
  }
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open " + path);
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  RejectDuplicateKeys(root, path);
  return root;
}

void ApplyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception&) {
    throw ConfigError("--set " + assignment + ": cannot parse value '" + value + "'");
  }
  // walk the dotted path, creating maps on the way (yaml-cpp nodes are handles)
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) {
    if (k.empty()) throw ConfigError("--set " + assignment + ": empty key in path");
    keys.push_back(k);
  }
  // getline drops a trailing empty key: "a.=1" is not "a=1"
  if (path.back() == '.') throw ConfigError("--set " + assignment + ": empty key in path");
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // a numeric key indexes into a list: disturbances.0.time_s
  auto index_of = [&](const YAML::Node& node, const std::string& key) -> long {
    if (!node.IsSequence()) return -1;
    char* end = nullptr;
    const long i = std::strtol(key.c_str(), &end, 10);
    if (*end != '\0' || i < 0 || static_cast<size_t>(i) >= node.size()) {
      throw ConfigError("--set " + assignment + ": '" + key + "' is not an index of that list (size " +
                        std::to_string(node.size()) + ")");
    }
    return i;
  };
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    const long index = index_of(chain.back(), keys[i]);
    if (index >= 0) {
      chain.push_back(chain.back()[index]);
      continue;
    }
    YAML::Node next = chain.back()[keys[i]];
    if (!next || next.IsNull()) {
      chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[keys[i]];
    }
    if (!next.IsMap() && !next.IsSequence()) throw ConfigError("--set " + assignment + ": " + keys[i] + " is not a map or a list");
    chain.push_back(next);
  }
  const long last = index_of(chain.back(), keys.back());
  if (last >= 0) {
    chain.back()[last] = parsed;
  } else {
    chain.back()[keys.back()] = parsed;
  }
}

ParamsLoader::ParamsLoader(const YAML::Node& node, std::string where)
    : node_(node), where_(std::move(where)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(where_ + ": expected a map of keys");
  }
}

YAML::Node ParamsLoader::Find(const char* key) {
  known_.insert(key);
  if (!node_ || node_.IsNull()) return YAML::Node();
  // operator[] on a const node never inserts
  const YAML::Node& const_node = node_;
  YAML::Node child = const_node[key];
  if (child && child.IsNull()) {
    throw ConfigError(where_ + "." + key + ": value is empty");
  }
  return child;
}

void ParamsLoader::Angle(const char* key_deg, double& field_rad) {
  // a key not given keeps its default exactly (no rad -> deg -> rad round trip)
  if (!Find(key_deg)) return;
  double deg = 0.0;
  (*this)(key_deg, deg);
  field_rad = deg * kPi / 180.0;
}

void ParamsLoader::Finish() const {
  if (!node_ || node_.IsNull()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) throw ConfigError(where_ + ": a key must be a name, not a map, list or null");
    const std::string key = kv.first.Scalar();
    if (!known_.count(key)) {
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(where_ + ": unknown key '" + key + "' (known keys: " + list + ")");
    }
  }
}

std::string ParamsLoader::Describe(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

YAML::Node ShortestDouble(double value) {
  if (!std::isfinite(value)) return YAML::Node(value);
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return YAML::Node(std::string(buf));
}

void ParamsSaver::Angle(const char* key_deg, double field_rad) {
  node_[key_deg] = ShortestDouble(field_rad * 180.0 / kPi);
}

}  // namespace beamguide
