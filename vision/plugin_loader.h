// Loads detector plugins (vision/detector_plugin.h) into this process: dlopen
// (RTLD_NOW | RTLD_LOCAL), the entry point beamguide_detector_plugin_v1, the
// checks, then the plugin's registration into vision/detector_registry.h.
// A loaded plugin stays loaded until the process ends (its detectors' code
// lives in it).
//
// Errors, like a YAML file's: a file that is missing or cannot be loaded is an
// InputError (with dlerror's words); a file that loads but is not a beamguide
// detector plugin, was built against another beamguide version (both
// versions named) or with other type sizes, registers no detector or a name
// already taken, or whose registration throws, is a ConfigError. Each message
// starts with "detector plugin 'PATH'".
#pragma once

#include <string>
#include <vector>

namespace beamguide::vision {

struct LoadedDetectorPlugin {
  std::string path;                    // absolute, as opened
  std::vector<std::string> detectors;  // the names it registered
};

// Loads the plugin at `path` (a file path; no library search). Loading the
// same file again returns what the first load registered and does nothing else.
LoadedDetectorPlugin LoadDetectorPlugin(const std::string& path);

// The plugins loaded so far, in load order.
std::vector<LoadedDetectorPlugin> LoadedDetectorPlugins();

}  // namespace beamguide::vision
