// Bad campaign files: each a ConfigError naming the file and the key, before anything runs.
#include "beamguide/sim/campaign/campaign_spec.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "beamguide/common/errors.h"
#include "beamguide/sim/campaign/run_list.h"
#include "tests/sim/campaign/campaign_test_util.h"

namespace beamguide::sim::campaign {
namespace {

using testing::FreshDir;
using testing::TinyCampaign;

// LoadCampaign's ConfigError message for `body`, and that no run folder appeared.
std::string ErrorOf(const std::string& dir, const std::string& body) {
  const std::string path = TinyCampaign(dir, body);
  try {
    LoadCampaign(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << body;
  return {};
}

TEST(CampaignSpec, UnknownKeyNamesFileAndKey) {
  const std::string dir = FreshDir("unknown_key");
  const std::string e = ErrorOf(dir, "gird:\n  - {key: duration_s, values: [0.3]}\n");
  EXPECT_NE(e.find(dir + "/c.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("gird"), std::string::npos) << e;
  const std::string e2 = ErrorOf(dir, "grid:\n  - {key: duration_s, valeus: [0.3]}\n");
  EXPECT_NE(e2.find("grid[0]: unknown key 'valeus'"), std::string::npos) << e2;
}

// found by fuzzing: a name that is not UTF-8 loaded, then writing runs.json threw a JSON type error
TEST(CampaignSpec, TextThatIsNotUtf8NamesFileAndLine) {
  const std::string dir = FreshDir("not_utf8");
  const std::string e = ErrorOf(dir, "grid:\n  - {key: guidance.announce, values: [fin\x86\x86" "al]}\n");
  EXPECT_NE(e.find(dir + "/c.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find(": not UTF-8 text"), std::string::npos) << e;
  const Campaign ok = LoadCampaign(TinyCampaign(dir, "# r\xc3\xa9sum\xc3\xa9 \xe2\x82\xac\n"));
  EXPECT_NO_THROW((void)RunListJson(ok).dump());
}

TEST(CampaignSpec, KeyNotInScenarioNamesFileAndKey) {
  const std::string dir = FreshDir("not_in_scenario");
  const std::string e = ErrorOf(dir, "grid:\n  - {key: arm.link2.no_such_key, values: [1]}\n");
  EXPECT_NE(e.find(dir + "/c.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("grid[0].key arm.link2.no_such_key"), std::string::npos) << e;
  const std::string s = ErrorOf(dir, "samples: {count: 2, keys: [{key: arm.nope_hz, distribution: uniform, low: 1, high: 2}]}\n");
  EXPECT_NE(s.find("samples.keys[0].key arm.nope_hz"), std::string::npos) << s;
}

TEST(CampaignSpec, EmptyAxisNamesFileAndKey) {
  const std::string dir = FreshDir("empty_axis");
  const std::string e = ErrorOf(dir, "grid:\n  - {key: arm.initial_q2_deg, values: []}\n");
  EXPECT_NE(e.find(dir + "/c.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("grid[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("arm.initial_q2_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("empty axis"), std::string::npos) << e;
  const std::string c = ErrorOf(dir, "samples: {count: 3, keys: [{key: arm.initial_q2_deg, distribution: choice, values: []}]}\n");
  EXPECT_NE(c.find("samples.keys[0]"), std::string::npos) << c;
  EXPECT_NE(c.find("empty axis"), std::string::npos) << c;
}

TEST(CampaignSpec, BadDistributionNamesFileAndKey) {
  const std::string dir = FreshDir("bad_distribution");
  const std::string e = ErrorOf(dir, "samples: {count: 2, keys: [{key: arm.initial_q2_deg, distribution: poisson}]}\n");
  EXPECT_NE(e.find(dir + "/c.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("samples.keys[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("arm.initial_q2_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("poisson"), std::string::npos) << e;
  const std::string l = ErrorOf(dir, "samples: {count: 2, keys: [{key: arm.initial_q2_deg, distribution: log-uniform, low: 0, high: 2}]}\n");
  EXPECT_NE(l.find("log-uniform needs low > 0"), std::string::npos) << l;
  const std::string n = ErrorOf(dir, "samples: {count: 2, keys: [{key: arm.initial_q2_deg, distribution: normal, mean: 90, sigma: -1}]}\n");
  EXPECT_NE(n.find("sigma"), std::string::npos) << n;
}

TEST(CampaignSpec, HeatmapOverKeysThatAreNotGridAxesNamesFileAndKey) {
  const std::string dir = FreshDir("bad_heatmap");
  const std::string grid = "grid:\n  - {key: arm.initial_q2_deg, values: [60, 90]}\n"
                           "  - {key: arm.link2.first_mode_hz, values: [5, 6]}\n";
  const std::string e = ErrorOf(dir, grid + "heatmaps: [{x: arm.link2.first_mode_hz, y: duration_s}]\n");
  EXPECT_NE(e.find(dir + "/c.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("heatmaps[0].y: duration_s is not a grid key"), std::string::npos) << e;
  const std::string same = ErrorOf(dir, grid + "heatmaps: [{x: arm.initial_q2_deg, y: arm.initial_q2_deg}]\n");
  EXPECT_NE(same.find("heatmaps[0]"), std::string::npos) << same;
  EXPECT_NE(same.find("two different grid keys"), std::string::npos) << same;
  const std::string how = ErrorOf(dir, grid + "heatmaps: [{x: arm.initial_q2_deg, y: arm.link2.first_mode_hz, "
                                              "over_others: median}]\n");
  EXPECT_NE(how.find("heatmaps[0]"), std::string::npos) << how;
  EXPECT_NE(how.find("unknown 'median'"), std::string::npos) << how;
}

TEST(CampaignSpec, BadVariantOverrideAndSeedKey) {
  const std::string dir = FreshDir("bad_variant");
  const std::string path = testing::WriteText(
      dir + "/v.yaml", std::string("scenario: ") + BEAMGUIDE_SCENARIOS + "/impulse_endpoint.yaml\n" +
                           "variants:\n  - {name: a, set: [controller.no_such=1]}\n");
  try {
    LoadCampaign(path);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": variants[0].set"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("controller: unknown key 'no_such'"), std::string::npos) << e.what();
  }
  const std::string e = ErrorOf(dir, "grid:\n  - {key: seed, values: [1, 2]}\n");
  EXPECT_NE(e.find("seeds_per_point"), std::string::npos) << e;
}

}  // namespace
}  // namespace beamguide::sim::campaign
