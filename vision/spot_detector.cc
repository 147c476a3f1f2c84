#include "beamguide/vision/spot_detector.h"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <utility>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/vision/adaptive_detector.h"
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
};

// A builder that wraps the detector in the scale adapter unless
// `adapt_scale: false`, or the config sizes it and does not say `adapt_scale: true`.
template <class D>
Builder Adaptive(Scaling scaling = {}) {
  return [scaling](const std::string& name, const YAML::Node& given, const CameraModel& camera) {
    YAML::Node config = given && given.IsMap() ? YAML::Clone(given) : given;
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
        scaling.target_sigma_px, scaling.sigma_keys));
  };
}

// thresholding detectors need a few dozen pixels in their region
const Scaling kThresholding{2.5, {}};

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
      {"vpdot2", Adaptive<VpDot2Detector>(kThresholding)},
      {"iso11146", BuildFixed<Iso11146Detector>},  // scale-adaptive by itself
  };
  return registry;
}


}  // namespace

std::vector<std::string> SpotDetectorNames() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<SpotDetector> MakeSpotDetector(const std::string& name, const YAML::Node& config,
                                               const CameraModel& camera) {
  for (const auto& entry : Registry()) {
    if (entry.first == name) return entry.second(name, config, camera);
  }
  std::string known;
  for (const auto& entry : Registry()) known += (known.empty() ? "" : ", ") + entry.first;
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
