// Detector configs (`--detector-config`, a scenario's detector.params): the
// first line names the detector, the rest is its YAML map. A detector that is
// built then measures a small frame with a spot, twice (tracking state), and
// in its read window, as a run would.
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "beamguide/vision/spot_detector.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

beamguide::vision::ImageFrame SpotFrame() {
  beamguide::vision::ImageFrame f;
  f.image = cv::Mat(24, 32, CV_16UC1);
  for (int v = 0; v < f.image.rows; ++v) {
    for (int u = 0; u < f.image.cols; ++u) {
      const double r2 = (u - 14.3) * (u - 14.3) + (v - 11.6) * (v - 11.6);
      f.image.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(100 + 3000 * std::exp(-r2 / 8.0));
    }
  }
  f.bit_depth = 12;
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace beamguide;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto eol = input.find('\n');
  const std::string name = input.substr(0, eol);
  YAML::Node config;
  try {
    config = YAML::Load(eol == std::string::npos ? std::string() : input.substr(eol + 1));
  } catch (const YAML::Exception&) {
    return 0;  // not YAML: the command line refuses it before any detector sees it
  }
  if (config.IsNull()) config = YAML::Node(YAML::NodeType::Map);
  if (!config.IsMap()) return 0;
  vision::CameraModel::Params cp;
  cp.width_px = 32;
  cp.height_px = 24;
  cp.field_of_view_x_m = 3.2e-3;
  const vision::CameraModel camera(cp);
  static const vision::ImageFrame frame = SpotFrame();
  fuzz::ExpectOnlyOurErrors([&] {
    auto detector = vision::MakeSpotDetector(name, config, camera);
    for (int i = 0; i < 2; ++i) (void)detector->Detect(frame);
    (void)detector->ReadWindow();
    (void)detector->DetectInWindow(frame);
    detector->Reset();
    (void)detector->Detect(frame);
  });
  return 0;
}
