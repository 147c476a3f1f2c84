#include "beamguide/vision/spot_detector.h"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <utility>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/vision/adaptive_detector.h"
#include "beamguide/vision/detector_registry.h"
#include "beamguide/vision/detectors.h"

namespace beamguide::vision {

namespace {

template <class D>
std::unique_ptr<SpotDetector> BuildFixed(const std::string& name, const YAML::Node& config, const CameraModel& camera) {
  typename D::Params params;
  LoadParams(config, "detector '" + name + "'", params);
  return std::make_unique<D>(params, camera);
}

// The keys that size a detector for its spot: a user who gives one has sized it.
bool SizesTheDetector(const YAML::Node& config) {
  if (!config || !config.IsMap()) return false;
  for (const char* key : {"window_half_px", "sigma_px", "template_sigma_px", "weight_sigma_px", "search_half_px"}) {
    if (config[key]) return true;
  }
  return false;
}

using Builder = std::function<std::unique_ptr<SpotDetector>(const std::string&, const YAML::Node&,
                                                            const CameraModel&)>;

// How the scale adapter sizes a detector: the spot sigma a frame is binned to,
// and the keys that take the binned spot's sigma (vision/adaptive_detector.h).
struct Scaling {
  double target_sigma_px = detail::AdaptiveScaleDetector::kDesignSigmaPx;
  std::vector<std::string> sigma_keys;
  bool reads_window = true;  // false: it keeps image-coordinate state (vpdot2), reads whole frames
};

// `tracking_window_half_px` (the scale adapter's tracking window, 0: off):
// taken out of the config for every detector; one that reads whole frames
// (vpdot2, iso11146, a fixed-size detector) accepts and ignores it, so that
// a scenario can switch detectors by name alone.
int TakeTrackingWindow(const std::string& name, YAML::Node& config) {
  if (!config || !config.IsMap() || !config["tracking_window_half_px"]) return 0;
  int h = 0;
  try {
    h = config["tracking_window_half_px"].as<int>();
  } catch (const YAML::Exception&) {
    throw ConfigError("detector '" + name + "'.tracking_window_half_px: expected an integer");
  }
  if (h != 0 && (h < 4 || h > 1000)) {
    throw ConfigError("detector '" + name + "'.tracking_window_half_px must be 0 (off) or in [4, 1000] (got " +
                      std::to_string(h) + ")");
  }
  config.remove("tracking_window_half_px");
  return h;
}

// A builder that wraps the detector in the scale adapter unless
// `adapt_scale: false`, or the config sizes it and does not say `adapt_scale: true`.
template <class D>
Builder Adaptive(Scaling scaling = {}) {
  return [scaling](const std::string& name, const YAML::Node& given, const CameraModel& camera) {
    YAML::Node config = given && given.IsMap() ? YAML::Clone(given) : given;
    const int window = TakeTrackingWindow(name, config);
    bool adapt = !SizesTheDetector(config);
    if (config && config.IsMap() && config["adapt_scale"]) {
      try {
        adapt = config["adapt_scale"].as<bool>();
      } catch (const YAML::Exception&) {
        throw ConfigError("detector '" + name + "'.adapt_scale: expected true or false");
      }
      config.remove("adapt_scale");
    }
    if (!adapt) return BuildFixed<D>(name, config, camera);
    return std::unique_ptr<SpotDetector>(std::make_unique<detail::AdaptiveScaleDetector>(
        name, config, camera, [name, camera](const YAML::Node& c) { return BuildFixed<D>(name, c, camera); },
        scaling.target_sigma_px, scaling.sigma_keys, scaling.reads_window ? window : 0));
  };
}

// a detector without the scale adapter: the tracking window key is accepted and ignored
template <class D>
std::unique_ptr<SpotDetector> BuildWhole(const std::string& name, const YAML::Node& given, const CameraModel& camera) {
  YAML::Node config = given && given.IsMap() ? YAML::Clone(given) : given;
  (void)TakeTrackingWindow(name, config);
  return BuildFixed<D>(name, config, camera);
}

// thresholding detectors need a few dozen pixels in their region
const Scaling kThresholding{2.5, {}, true};
const Scaling kVpDot2{2.5, {}, false};

const std::vector<std::pair<std::string, Builder>>& Registry() {
  static const std::vector<std::pair<std::string, Builder>> registry = {
      {"moments-binary", Adaptive<MomentsBinaryDetector>(kThresholding)},
      {"cog", Adaptive<CogDetector>()},
      {"cog-threshold", Adaptive<CogThresholdDetector>()},
      {"iwcog", Adaptive<IwcogDetector>({detail::AdaptiveScaleDetector::kDesignSigmaPx, {"weight_sigma_px"}})},
      {"gauss-mle", Adaptive<GaussMleDetector>({detail::AdaptiveScaleDetector::kDesignSigmaPx, {"sigma_px"}})},
      {"correlation",
       Adaptive<CorrelationDetector>({detail::AdaptiveScaleDetector::kDesignSigmaPx, {"template_sigma_px"}})},
      {"blob", Adaptive<BlobDetector>()},
      {"vpdot2", Adaptive<VpDot2Detector>(kVpDot2)},
      {"iso11146", BuildWhole<Iso11146Detector>},  // scale-adaptive by itself
  };
  return registry;
}


}  // namespace

std::vector<std::string> detail::BuiltInDetectorNames() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

// the built-ins, then the detectors plugins registered (vision/detector_registry.h)
std::vector<std::string> SpotDetectorNames() {
  std::vector<std::string> names = detail::BuiltInDetectorNames();
  for (auto& name : RegisteredDetectorNames()) names.push_back(std::move(name));
  return names;
}

std::unique_ptr<SpotDetector> MakeSpotDetector(const std::string& name, const YAML::Node& config,
                                               const CameraModel& camera) {
  for (const auto& entry : Registry()) {
    if (entry.first == name) return entry.second(name, config, camera);
  }
  if (auto registered = MakeRegisteredDetector(name, config, camera)) return registered;
  std::string known;
  for (const auto& n : SpotDetectorNames()) known += (known.empty() ? "" : ", ") + n;
  if (name == "psd" || name == "quad-cell") {
    throw ConfigError("detector '" + name + "' reads " + (name == "psd" ? "PSD" : "quad-cell") +
                      " electrode currents, not camera frames; camera detectors: " + known);
  }
  throw ConfigError("unknown spot detector '" + name + "'; known image detectors: " + known);
}

std::unique_ptr<SpotDetector> MakeSpotDetector(const std::string& name, const CameraModel& camera) {
  return MakeSpotDetector(name, YAML::Node(), camera);
}

}  // namespace beamguide::vision
