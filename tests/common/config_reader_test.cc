// The YAML loader: a key given twice in one map is an error naming the file,
// the line and the key (yaml-cpp keeps both and a lookup sees only the first).
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"

namespace beamguide {
namespace {

std::string WriteYaml(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(LoadYamlFile, DuplicateKeysNameFileLineAndKey) {
  const std::string top = WriteYaml("dup_top", "seed: 1\nduration_s: 2.0\nseed: 3\n");
  try {
    LoadYamlFile(top);
    ADD_FAILURE() << "a duplicate key was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(top + ":3"), std::string::npos) << what;
    EXPECT_NE(what.find("'seed'"), std::string::npos) << what;
  }
  // nested maps and maps inside lists too
  const std::string nested = WriteYaml("dup_nested", "arm:\n  link2: {mass_kg: 1, mass_kg: 2}\n");
  EXPECT_THROW(LoadYamlFile(nested), ConfigError);
  const std::string listed = WriteYaml("dup_list", "segments:\n  - {type: dwell, type: line}\n");
  EXPECT_THROW(LoadYamlFile(listed), ConfigError);
  // the same key in different maps is fine
  const std::string ok = WriteYaml("dup_ok", "a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n");
  EXPECT_EQ(LoadYamlFile(ok)["b"]["x"].as<int>(), 2);
  for (const auto& p : {top, nested, listed, ok}) std::remove(p.c_str());
}

}  // namespace
}  // namespace beamguide
