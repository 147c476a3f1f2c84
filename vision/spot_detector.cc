#include "beamguide/vision/spot_detector.h"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <utility>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/vision/detectors.h"

namespace beamguide::vision {

namespace {

template <class D>
std::unique_ptr<SpotDetector> Build(const std::string& name, const YAML::Node& config, const CameraModel& camera) {
  typename D::Params params;
  LoadParams(config, "detector '" + name + "'", params);
  return std::make_unique<D>(params, camera);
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
  std::string hint;
  if (name == "psd" || name == "quad-cell") {
    hint = " ('" + name + "' reads electrode currents: build it with MakeElectrodeDetector)";
  }
  throw ConfigError("unknown spot detector '" + name + "'" + hint + "; known image detectors: " + known);
}

std::unique_ptr<SpotDetector> MakeSpotDetector(const std::string& name, const CameraModel& camera) {
  return MakeSpotDetector(name, YAML::Node(), camera);
}

}  // namespace beamguide::vision
