// The detectors added at run time (by plugins, vision/plugin_loader.h):
// MakeSpotDetector and SpotDetectorNames consult them after the built-ins.
// Registration happens before any detector is built (the tool loads plugins
// first); a mutex makes lookups from worker threads safe all the same.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "beamguide/vision/detector_plugin.h"

namespace beamguide::vision {

// ConfigError (naming `origin`, e.g. "detector plugin 'libmine.so'") unless
// `name` is a valid detector name (letters, digits, '-', '_', '.', starting
// with a letter or digit) that no built-in, reserved word (all, psd,
// quad-cell) or registered detector already has.
void CheckNewDetectorName(const std::string& name, const std::string& origin);

// Registers `factory` as the detector `name`; `origin` says where it came from
// in messages. Throws as CheckNewDetectorName does, or for an empty factory.
void RegisterSpotDetector(const std::string& name, SpotDetectorFactory factory, const std::string& origin);

// The registered names, in registration order.
std::vector<std::string> RegisteredDetectorNames();

// The registered detector `name` built from `config` (nullptr: no such name),
// less the built-ins' `tracking_window_half_px` (accepted and ignored, so a
// scenario switches to a plugin's detector by name alone).
// A ConfigError or InputError the factory throws gets the detector and its
// origin in front; any other exception, or a null detector, becomes a
// ConfigError saying so. The detector reports `name` as its name().
std::unique_ptr<SpotDetector> MakeRegisteredDetector(const std::string& name, const YAML::Node& config,
                                                     const CameraModel& camera);

namespace detail {
// The built-in detector names (vision/spot_detector.cc).
std::vector<std::string> BuiltInDetectorNames();
}  // namespace detail

}  // namespace beamguide::vision
