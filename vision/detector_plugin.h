// Detector plugins: a SpotDetector compiled outside beamguide, against its
// installed package, and loaded at run time by `--detector-plugin libmine.so`
// (replay, bench, run, campaign; docs/detector_plugins.md). This is the one
// header a plugin's author includes. A plugin is a shared library that
// defines its entry point with BEAMGUIDE_DETECTOR_PLUGIN:
//
//   #include <beamguide/vision/detector_plugin.h>
//
//   void RegisterMine(beamguide::vision::DetectorRegistrar& registrar) {
//     registrar.Add("mine", [](const YAML::Node& config, const beamguide::vision::CameraModel& camera) {
//       return std::make_unique<MineDetector>(config, camera);
//     });
//   }
//   BEAMGUIDE_DETECTOR_PLUGIN(RegisterMine)
//
// The entry point is one extern "C" function, beamguide_detector_plugin_v1,
// returning a DetectorPluginInfo: the plugin interface version, the beamguide
// version the plugin was compiled against, the sizes of the types that cross
// the boundary, and the function that registers its detectors. The loader
// (vision/plugin_loader.h) reads the interface version first, refuses a plugin
// built against another beamguide version or with other type sizes (C++ classes
// cross the boundary: nothing short of the same headers is safe), and only
// then calls the registration.
//
// A factory gets the detector's config map (null or a map: the keys a user
// gave, and the camera calibration the host adds: gain_e_per_adu, offset_adu,
// read_noise_e) and the camera model. It throws ConfigError for a bad key;
// Detect follows the SpotDetector contract (vision/spot_detector.h).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "beamguide/vision/spot_detector.h"

#ifndef BEAMGUIDE_VERSION
#error "BEAMGUIDE_VERSION is undefined: link the plugin to beamguide::vision (find_package(beamguide))"
#endif

namespace beamguide::vision {

// Builds one detector from its config map and the camera model.
using SpotDetectorFactory =
    std::function<std::unique_ptr<SpotDetector>(const YAML::Node& config, const CameraModel& camera)>;

// What a plugin's registration function adds its detectors to.
class DetectorRegistrar {
 public:
  // Adds the detector `name` (letters, digits, '-', '_', '.'; not a built-in's
  // name nor one another plugin registered: a ConfigError at load).
  virtual void Add(const std::string& name, SpotDetectorFactory factory) = 0;

 protected:
  ~DetectorRegistrar() = default;
};

// The version of DetectorPluginInfo's layout; `abi` is its first field, so a
// newer or older loader can always read it.
constexpr int kDetectorPluginAbi = 1;

// Sizes of the types a plugin and the tool exchange, as each side compiled them.
struct DetectorPluginLayout {
  std::size_t spot_measurement = 0;
  std::size_t image_frame = 0;
  std::size_t camera_model = 0;
  std::size_t factory = 0;
  std::size_t std_string = 0;  // differs between libstdc++'s two string ABIs

  static constexpr DetectorPluginLayout Compiled() {
    return {sizeof(SpotMeasurement), sizeof(ImageFrame), sizeof(CameraModel), sizeof(SpotDetectorFactory),
            sizeof(std::string)};
  }
};

struct DetectorPluginInfo {
  int abi = 0;                              // kDetectorPluginAbi as the plugin compiled it
  const char* beamguide_version = nullptr;  // BEAMGUIDE_VERSION as the plugin compiled it
  DetectorPluginLayout layout;
  void (*register_detectors)(DetectorRegistrar& registrar) = nullptr;
};

}  // namespace beamguide::vision

// The entry point's name, for dlsym.
#define BEAMGUIDE_DETECTOR_PLUGIN_SYMBOL "beamguide_detector_plugin_v1"

// Defines the plugin's entry point; `register_function` is a
// `void(beamguide::vision::DetectorRegistrar&)`. Use it once per plugin.
#define BEAMGUIDE_DETECTOR_PLUGIN(register_function)                                                       \
  extern "C" __attribute__((visibility("default"))) const ::beamguide::vision::DetectorPluginInfo*          \
  beamguide_detector_plugin_v1() {                                                                        \
    static const ::beamguide::vision::DetectorPluginInfo info{                                            \
        ::beamguide::vision::kDetectorPluginAbi, BEAMGUIDE_VERSION,                                        \
        ::beamguide::vision::DetectorPluginLayout::Compiled(), &(register_function)};                      \
    return &info;                                                                                         \
  }
