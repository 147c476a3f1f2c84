// A YAML map given on the command line either as a file or inline:
//
//   --detector-config cog.yaml
//   --detector-config '{window_half_px: 4}'
//
// An existing file is read as a file; otherwise a value that starts with '{'
// or holds a ':' is read as inline YAML; anything else is a file that is not
// there. Errors name the command and the option.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"

namespace beamguide::apps {

inline bool LooksLikeInlineYaml(const std::string& value) {
  const auto first = value.find_first_not_of(" \t");
  return (first != std::string::npos && value[first] == '{') || value.find(':') != std::string::npos;
}

// The map `value` of `option` ("--detector-config") of `command` ("replay"); an
// empty file or inline value is an empty map. Throws ConfigError when it is
// malformed or not a map, InputError when the file cannot be read.
inline YAML::Node YamlMapOption(const std::string& value, const std::string& option, const std::string& command) {
  const std::string prefix = command + ": " + option + " ";
  YAML::Node node;
  if (std::filesystem::is_regular_file(value)) {
    try {
      node = LoadYamlFile(value);
    } catch (const ConfigError& e) {
      throw ConfigError(prefix + e.what());
    }
  } else if (LooksLikeInlineYaml(value)) {
    try {
      node = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw ConfigError(prefix + "'" + value + "': malformed inline YAML map: " + e.msg);
    }
  } else {
    throw InputError(prefix + "'" + value + "': no such file (nor an inline YAML map such as '{key: value}')");
  }
  if (node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) throw ConfigError(prefix + "'" + value + "': expected a YAML map of keys");
  return node;
}

}  // namespace beamguide::apps
