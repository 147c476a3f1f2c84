// A test plugin: "test-peak" (the brightest pixel, found when it stands
// `min_adu` above the frame's median), "test-throws" (its factory throws a
// plain std::runtime_error) and "test-null" (its factory returns nothing). Built by tests/vision/CMakeLists.txt.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_plugin.h"

namespace {

using beamguide::vision::CameraModel;
using beamguide::vision::ImageFrame;
using beamguide::vision::SpotMeasurement;

class PeakDetector : public beamguide::vision::SpotDetector {
 public:
  PeakDetector(double min_adu, const CameraModel& camera) : min_adu_(min_adu), camera_(camera) {}
  SpotMeasurement Detect(const ImageFrame& frame) override {
    if (frame.image.empty() || frame.image.channels() != 1) throw beamguide::InputError("test-peak: bad frame");
    cv::Mat f;
    frame.image.convertTo(f, CV_64F);
    double lo = 0, hi = 0;
    cv::Point at;
    cv::minMaxLoc(f, &lo, &hi, nullptr, &at);
    std::vector<double> values(f.begin<double>(), f.end<double>());
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    SpotMeasurement m;
    m.status = hi - values[values.size() / 2] >= min_adu_ ? beamguide::vision::SpotStatus::kFound
                                                          : beamguide::vision::SpotStatus::kNoSpot;
    m.u_px = at.x;
    m.v_px = at.y;
    camera_.PixelToDetector(m.u_px, m.v_px, m.x_m, m.y_m);
    ++calls;
    return m;
  }
  void Reset() override { calls = 0; }
  std::string name() const override { return "not-its-registered-name"; }
  int calls = 0;

 private:
  double min_adu_;
  CameraModel camera_;
};

void Register(beamguide::vision::DetectorRegistrar& registrar) {
  registrar.Add("test-peak", [](const YAML::Node& config, const CameraModel& camera) {
    double min_adu = 50.0;
    if (config && config.IsMap()) {
      for (const auto& kv : config) {
        const std::string key = kv.first.as<std::string>();
        if (key == "min_adu") min_adu = kv.second.as<double>();
        else if (key != "gain_e_per_adu" && key != "offset_adu" && key != "read_noise_e")
          throw beamguide::ConfigError("unknown key '" + key + "'");
      }
    }
    return std::make_unique<PeakDetector>(min_adu, camera);
  });
  registrar.Add("test-throws", [](const YAML::Node&, const CameraModel&) -> std::unique_ptr<PeakDetector> {
    throw std::runtime_error("no licence for this detector");
  });
  registrar.Add("test-null", [](const YAML::Node&, const CameraModel&) { return nullptr; });
}

}  // namespace

BEAMGUIDE_DETECTOR_PLUGIN(Register)
