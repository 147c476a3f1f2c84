// The --detector-plugin option of replay, bench, run and campaign: shared
// libraries with detectors built outside beamguide (vision/detector_plugin.h,
// docs/detector_plugins.md), loaded before anything else reads a detector name.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "beamguide/vision/plugin_loader.h"

namespace beamguide::apps {

// Adds the repeatable `--detector-plugin PATH` (one path per occurrence).
inline CLI::Option* AddDetectorPluginOption(CLI::App& sub, std::vector<std::string>& paths) {
  return sub
      .add_option("--detector-plugin", paths,
                  "load the detectors of a plugin, a shared library built against the installed beamguide "
                  "(repeatable; docs/detector_plugins.md)")
      ->allow_extra_args(false)
      ->type_name("PATH");
}

// Loads each plugin in turn (errors: vision/plugin_loader.h).
inline std::vector<vision::LoadedDetectorPlugin> LoadDetectorPlugins(const std::vector<std::string>& paths) {
  std::vector<vision::LoadedDetectorPlugin> loaded;
  for (const std::string& path : paths) loaded.push_back(vision::LoadDetectorPlugin(path));
  return loaded;
}

// The plugin that registered the detector `name` ("" for a built-in).
inline std::string PluginOfDetector(const std::string& name) {
  for (const auto& p : vision::LoadedDetectorPlugins()) {
    for (const auto& d : p.detectors) {
      if (d == name) return p.path;
    }
  }
  return "";
}

}  // namespace beamguide::apps
