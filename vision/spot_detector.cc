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

// Wraps the detector in the scale adapter (vision/adaptive_detector.h) unless
// `adapt_scale: false`, or the config sizes it and does not say `adapt_scale: true`.
template <class D>
std::unique_ptr<SpotDetector> Build(const std::string& name, const YAML::Node& given, const CameraModel& camera) {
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
  // thresholding detectors need a few dozen pixels in their region
  const bool thresholds = name == "vpdot2" || name == "moments-binary";
  std::vector<std::string> sigma_keys;
  if (name == "gauss-mle") sigma_keys = {"sigma_px"};
  if (name == "correlation") sigma_keys = {"template_sigma_px"};
  if (name == "iwcog") sigma_keys = {"weight_sigma_px"};
  return std::make_unique<detail::AdaptiveScaleDetector>(
      name, config, camera, [name, camera](const YAML::Node& c) { return BuildFixed<D>(name, c, camera); },
      thresholds ? 2.5 : detail::AdaptiveScaleDetector::kDesignSigmaPx, sigma_keys);
}

using Builder = std::function<std::unique_ptr<SpotDetector>(const std::string&, const YAML::Node&,
                                                            const CameraModel&)>;

const std::vector<std::pair<std::string, Builder>>& Registry() {
  static const std::vector<std::pair<std::string, Builder>> registry = {
      {"moments-binary", Build<MomentsBinaryDetector>},
      {"cog", Build<CogDetector>},
      {"cog-threshold", Build<CogThresholdDetector>},
      {"iwcog", Build<IwcogDetector>},
      {"gauss-mle", Build<GaussMleDetector>},
      {"correlation", Build<CorrelationDetector>},
      {"blob", Build<BlobDetector>},
      {"vpdot2", Build<VpDot2Detector>},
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
