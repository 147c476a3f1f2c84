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
// defaults included, for the resolved configuration of a run. Beside plain
// fields, a visitor understands:
//   v.List("segments", segments);                 // a YAML list of Params
//   v.Block("camera", camera, type == "camera");  // a block that exists only when chosen
//   v.Preset("preset", preset_name, make);        // a named starting point for the fields after it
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
  // A loader for a whole file: its keys are named "file: key.sub".
  static ParamsLoader ForFile(const YAML::Node& node, const std::string& file) {
    ParamsLoader loader(node, file);
    loader.file_root_ = true;
    return loader;
  }

  template <class T>
  void operator()(const char* key, T& field) {
    const YAML::Node child = Find(key);
    if (!child) return;
    try {
      field = child.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(Key(key) + ": cannot read value '" + Describe(child) + "'");
    }
  }
  void operator()(const char* key, YAML::Node& field) {
    const YAML::Node child = Find(key);
    if (child) field = YAML::Clone(child);
  }
  void Angle(const char* key_deg, double& field_rad);
  template <class P>
  void Child(const char* key, P& params) {
    const YAML::Node child = Find(key);
    if (!child) return;
    ParamsLoader sub(child, Key(key));
    params.VisitFields(sub);
    sub.Finish();
  }
  template <class P>
  void List(const char* key, std::vector<P>& items) {
    const YAML::Node child = Find(key);
    if (!child) return;
    if (!child.IsSequence()) throw ConfigError(Key(key) + ": expected a list");
    items.clear();
    for (std::size_t i = 0; i < child.size(); ++i) {
      P item;
      LoadItem(child[i], Key(key) + "[" + std::to_string(i) + "]", item);
      items.push_back(std::move(item));
    }
  }
  // A block that may be given only when `chosen` (e.g. the camera block of a
  // camera sensor); `why` completes "given but ..." in the error.
  template <class P>
  void Block(const char* key, P& params, bool chosen, const std::string& why) {
    if (!chosen && Find(key)) throw ConfigError(Key(key) + ": given but " + why);
    if (chosen) Child(key, params);
  }
  // `make(name)` replaces the whole struct with the named preset before the
  // keys visited after this one are read over it.
  template <class Make>
  void Preset(const char* key, std::string& name, Make&& make) {
    (*this)(key, name);
    make(name);
  }
  // Throws ConfigError for every key present in the node but never asked for.
  void Finish() const;

 private:
  YAML::Node Find(const char* key);
  std::string Key(const char* key) const { return where_ + (file_root_ ? ": " : ".") + key; }
  static std::string Describe(const YAML::Node& node);
  template <class P>
  static void LoadItem(const YAML::Node& node, const std::string& where, P& item) {
    if (!node.IsMap()) throw ConfigError(where + ": expected a map of keys");
    ParamsLoader loader(node, where);
    item.VisitFields(loader);
    loader.Finish();
    try {
      item.Validate();
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());
    }
  }

  YAML::Node node_;
  std::string where_;
  std::set<std::string> known_;
  bool file_root_ = false;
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
  void operator()(const char* key, const YAML::Node& field) {
    YAML::Node copy = YAML::Clone(field);
    copy.SetStyle(YAML::EmitterStyle::Flow);  // as it reads back, so a re-save gives the same bytes
    node_[key] = copy;
  }
  template <class P>
  void Child(const char* key, const P& params) {
    ParamsSaver sub;
    const_cast<P&>(params).VisitFields(sub);
    node_[key] = sub.node();
  }
  template <class P>
  void List(const char* key, const std::vector<P>& items) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (const P& item : items) {
      ParamsSaver sub;
      const_cast<P&>(item).VisitFields(sub);
      seq.push_back(sub.node());
    }
    node_[key] = seq;
  }
  template <class P>
  void Block(const char* key, const P& params, bool chosen, const std::string& /*why*/) {
    if (chosen) Child(key, params);
  }
  template <class Make>
  void Preset(const char* key, const std::string& name, Make&& /*make*/) {
    node_[key] = name;
  }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

// params.Validate(), its message prefixed by `where`.
template <class P>
void ValidateNamed(const std::string& where, const P& params) {
  try {
    params.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());  // name the file and the block
  }
}

// Reads `node` into `params` (keys not given keep their defaults), then Validate()s.
template <class P>
void LoadParams(const YAML::Node& node, const std::string& where, P& params) {
  if (node && !node.IsNull()) {
    if (!node.IsMap()) throw ConfigError(where + ": expected a map of keys");
    ParamsLoader loader(node, where);
    params.VisitFields(loader);
    loader.Finish();
  }
  ValidateNamed(where, params);
}

// Reads a whole file's tree into `params` (keys named "file: key"), then Validate()s.
template <class P>
void LoadParamsFromFile(const YAML::Node& root, const std::string& file, P& params) {
  if (!root.IsMap()) throw ConfigError(file + ": expected a map of keys");
  ParamsLoader loader = ParamsLoader::ForFile(root, file);
  params.VisitFields(loader);
  loader.Finish();
  ValidateNamed(file, params);
}

template <class P>
YAML::Node SaveParams(const P& params) {
  ParamsSaver saver;
  const_cast<P&>(params).VisitFields(saver);
  return saver.node();
}

}  // namespace beamguide
