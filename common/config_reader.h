// Reading and writing Params structs from YAML with strict key checking.
//
// A Params struct lists its fields once, in a VisitFields template:
//
//   template <class V> void VisitFields(V& v) {
//     v("link1_length_m", link1_length_m);
//     v.Angle("zero_offset_deg", zero_offset_rad);   // degrees in files, radians inside
//     v.Child("motor", motor);                       // nested Params
//   }
//
// LoadParams() reads a YAML map into it (a key the struct does not list is a
// ConfigError naming the key and the file), SaveParams() writes every field,
// defaults included, for the resolved configuration of a run.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <set>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"

namespace beamguide {

// Loads a YAML file. Missing file: InputError; malformed YAML, or a key given
// twice in one map: ConfigError with the line.
YAML::Node LoadYamlFile(const std::string& path);

// Throws ConfigError naming `where`, the line and the key for a key that a map
// holds twice (yaml-cpp accepts it and a lookup sees only the first).
void RejectDuplicateKeys(const YAML::Node& node, const std::string& where);

// Applies `key.path=value` (value parsed as YAML) to `root`, creating maps as needed.
// Throws ConfigError on a malformed assignment.
void ApplyOverride(YAML::Node& root, const std::string& assignment);

class ParamsLoader {
 public:
  // `where` names the file and the key path of `node`, e.g. "scn.yaml: arm".
  ParamsLoader(const YAML::Node& node, std::string where);

  template <class T>
  void operator()(const char* key, T& field) {
    const YAML::Node child = Find(key);
    if (!child) return;
    try {
      field = child.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where_ + "." + key + ": cannot read value '" + Describe(child) + "'");
    }
  }
  void Angle(const char* key_deg, double& field_rad);
  template <class P>
  void Child(const char* key, P& params) {
    const YAML::Node child = Find(key);
    if (!child) return;
    ParamsLoader sub(child, where_ + "." + key);
    params.VisitFields(sub);
    sub.Finish();
  }
  // Throws ConfigError for every key present in the node but never asked for.
  void Finish() const;

 private:
  YAML::Node Find(const char* key);
  static std::string Describe(const YAML::Node& node);

  YAML::Node node_;
  std::string where_;
  std::set<std::string> known_;
};

// A YAML scalar for a double with the fewest digits that read back exactly
// (0.0008, not yaml-cpp's 0.00080000000000000004).
YAML::Node ShortestDouble(double value);

class ParamsSaver {
 public:
  template <class T>
  void operator()(const char* key, const T& field) {
    node_[key] = field;
  }
  void operator()(const char* key, double field) { node_[key] = ShortestDouble(field); }
  template <std::size_t N>
  void operator()(const char* key, const std::array<double, N>& field) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (double x : field) seq.push_back(ShortestDouble(x));
    seq.SetStyle(YAML::EmitterStyle::Flow);
    node_[key] = seq;
  }
  void Angle(const char* key_deg, double field_rad);
  template <class P>
  void Child(const char* key, const P& params) {
    ParamsSaver sub;
    const_cast<P&>(params).VisitFields(sub);
    node_[key] = sub.node();
  }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

// Reads `node` into `params` (keys not given keep their defaults), then Validate()s.
template <class P>
void LoadParams(const YAML::Node& node, const std::string& where, P& params) {
  if (node && !node.IsNull()) {
    if (!node.IsMap()) throw ConfigError(where + ": expected a map of keys");
    ParamsLoader loader(node, where);
    params.VisitFields(loader);
    loader.Finish();
  }
  try {
    params.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());  // name the file and the block
  }
}

template <class P>
YAML::Node SaveParams(const P& params) {
  ParamsSaver saver;
  const_cast<P&>(params).VisitFields(saver);
  return saver.node();
}

}  // namespace beamguide
