// Detector plugins loaded into this process (vision/plugin_loader.h): the test
// plugins of tests/vision/plugins, each a shared library built beside this test.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_registry.h"
#include "beamguide/vision/plugin_loader.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::vision {
namespace {

CameraModel Camera() { return CameraModel(CameraModel::Params{}); }

bool Has(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The message of the exception E that f throws ("" if it throws none or another).
template <class E, class F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (...) {
    return "(another exception)";
  }
  return "(nothing thrown)";
}

TEST(DetectorPlugin, RegistersItsDetectorsAfterTheBuiltInsAndDetects) {
  const std::size_t built_in = SpotDetectorNames().size();
  const LoadedDetectorPlugin p = LoadDetectorPlugin(TEST_GOOD_PLUGIN);
  EXPECT_EQ(p.detectors, (std::vector<std::string>{"test-peak", "test-throws", "test-null"}));
  const auto names = SpotDetectorNames();
  ASSERT_EQ(names.size(), built_in + 3);
  EXPECT_EQ(names[built_in], "test-peak");
  EXPECT_EQ(names[0], "moments-binary");
  // the same file again: nothing new
  EXPECT_EQ(LoadDetectorPlugin(TEST_GOOD_PLUGIN).detectors, p.detectors);
  EXPECT_EQ(SpotDetectorNames().size(), built_in + 3);
  EXPECT_EQ(LoadedDetectorPlugins().size(), 1u);

  // a 128 x 128 frame at 100 ADU with one bright pixel at (37, 81)
  ImageFrame frame;
  frame.image = cv::Mat(128, 128, CV_16UC1, cv::Scalar(100));
  frame.image.at<std::uint16_t>(81, 37) = 400;
  YAML::Node config;
  config["min_adu"] = 250.0;
  config["gain_e_per_adu"] = 1.0;
  auto detector = MakeSpotDetector("test-peak", config, Camera());
  EXPECT_EQ(detector->name(), "test-peak");  // the registered name, whatever the plugin says
  const SpotMeasurement m = detector->Detect(frame);
  EXPECT_TRUE(m.found());
  EXPECT_DOUBLE_EQ(m.u_px, 37.0);
  EXPECT_DOUBLE_EQ(m.v_px, 81.0);
  EXPECT_NEAR(m.x_m, (37.0 - 63.5) * 12.8e-3 / 128, 1e-12);
  // 300 ADU above the median is not 350
  config["min_adu"] = 350.0;
  EXPECT_FALSE(MakeSpotDetector("test-peak", config, Camera())->Detect(frame).found());
  // the built-ins' tracking-window key is not passed on (the plugin rejects unknown keys)
  config["tracking_window_half_px"] = 12;
  EXPECT_FALSE(MakeSpotDetector("test-peak", config, Camera())->Detect(frame).found());
  // the plugin's own InputError passes through
  EXPECT_EQ(MessageOf<InputError>([&] { detector->Detect(ImageFrame{}); }), "test-peak: bad frame");
}

TEST(DetectorPlugin, FactoryErrorsNameTheDetectorAndThePlugin) {
  const std::string path = LoadDetectorPlugin(TEST_GOOD_PLUGIN).path;
  YAML::Node config;
  config["min_adu"] = 1.0;
  config["window"] = 3;
  EXPECT_EQ(MessageOf<ConfigError>([&] { MakeSpotDetector("test-peak", config, Camera()); }),
            "detector 'test-peak' (detector plugin '" + path + "'): unknown key 'window'");
  EXPECT_EQ(MessageOf<ConfigError>([&] { MakeSpotDetector("test-throws", Camera()); }),
            "detector 'test-throws' (detector plugin '" + path + "'): its factory threw: no licence for this detector");
  EXPECT_EQ(MessageOf<ConfigError>([&] { MakeSpotDetector("test-null", Camera()); }),
            "detector 'test-null' (detector plugin '" + path + "'): its factory returned no detector");
  // an unknown name lists the plugin's detectors with the built-ins
  const std::string unknown = MessageOf<ConfigError>([&] { MakeSpotDetector("nope", Camera()); });
  EXPECT_NE(unknown.find("unknown spot detector 'nope'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("iso11146, test-peak, test-throws, test-null"), std::string::npos) << unknown;
}

TEST(DetectorPlugin, MissingFileIsAnInputError) {
  EXPECT_EQ(MessageOf<InputError>([] { LoadDetectorPlugin("/nonexistent/libmine.so"); }),
            "detector plugin '/nonexistent/libmine.so': no such file");
  EXPECT_EQ(MessageOf<InputError>([] { LoadDetectorPlugin(BEAMGUIDE_SOURCE_DIR "/tests"); }),
            "detector plugin '" BEAMGUIDE_SOURCE_DIR "/tests': not a regular file");
}

TEST(DetectorPlugin, AFileThatIsNoSharedLibraryCannotBeLoaded) {
  const std::string message =
      MessageOf<InputError>([] { LoadDetectorPlugin(BEAMGUIDE_SOURCE_DIR "/vision/detector_plugin.h"); });
  EXPECT_EQ(message.rfind("detector plugin '" BEAMGUIDE_SOURCE_DIR "/vision/detector_plugin.h': cannot be loaded: ", 0),
            0u)
      << message;
}

TEST(DetectorPlugin, ALibraryWithoutTheEntryPointIsNotOurs) {
  const std::string message = MessageOf<ConfigError>([] { LoadDetectorPlugin(TEST_NOT_A_PLUGIN); });
  EXPECT_EQ(message, std::string("detector plugin '") + TEST_NOT_A_PLUGIN +
                         "' is not a beamguide detector plugin: it does not define beamguide_detector_plugin_v1"
                         " (write BEAMGUIDE_DETECTOR_PLUGIN(register_function), beamguide/vision/detector_plugin.h)");
}

TEST(DetectorPlugin, AnotherVersionNamesBoth) {
  const std::string message = MessageOf<ConfigError>([] { LoadDetectorPlugin(TEST_WRONG_VERSION_PLUGIN); });
  EXPECT_EQ(message, std::string("detector plugin '") + TEST_WRONG_VERSION_PLUGIN +
                         "' was built against beamguide 0.0.9, this is beamguide " BEAMGUIDE_VERSION
                         ": rebuild it against this version's installed package");
  EXPECT_TRUE(LoadedDetectorPlugins().empty());
}

TEST(DetectorPlugin, ABuiltInNameFailsTheWholePlugin) {
  const std::string message = MessageOf<ConfigError>([] { LoadDetectorPlugin(TEST_BUILTIN_NAME_PLUGIN); });
  EXPECT_EQ(message, std::string("detector plugin '") + TEST_BUILTIN_NAME_PLUGIN +
                         "': detector 'cog' has the name of a built-in detector");
  EXPECT_FALSE(Has(SpotDetectorNames(), "test-extra"));
  EXPECT_TRUE(LoadedDetectorPlugins().empty());
}

TEST(DetectorRegistry, NamesMustBeNewAndPlain) {
  const auto make = [](const YAML::Node&, const CameraModel& camera) { return MakeSpotDetector("cog", camera); };
  EXPECT_EQ(MessageOf<ConfigError>([&] { RegisterSpotDetector("a,b", make, "here"); }),
            "here: detector name 'a,b' is not a name (letters, digits, '-', '_', '.', at most 64, starting with a "
            "letter or digit)");
  EXPECT_EQ(MessageOf<ConfigError>([&] { RegisterSpotDetector("all", make, "here"); }),
            "here: detector 'all' has a reserved name (all, psd, quad-cell)");
  RegisterSpotDetector("cog-again", make, "first");
  EXPECT_EQ(MessageOf<ConfigError>([&] { RegisterSpotDetector("cog-again", make, "second"); }),
            "second: detector 'cog-again' is already registered by first");
  EXPECT_EQ(RegisteredDetectorNames(), std::vector<std::string>{"cog-again"});
  // a registered detector reports its registered name
  EXPECT_EQ(MakeSpotDetector("cog-again", Camera())->name(), "cog-again");
}

}  // namespace
}  // namespace beamguide::vision
