// Expansion of variants x grid x samples x seeds: counts, stable ids, seeds.
#include "beamguide/sim/campaign/run_list.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "tests/sim/campaign/campaign_test_util.h"

namespace beamguide::sim::campaign {
namespace {

using testing::FreshDir;
using testing::TinyCampaign;

const char* kGrid =
    "seeds_per_point: 2\n"
    "grid:\n"
    "  - {key: arm.link2.first_mode_hz, values: [4, 6, 8]}\n"
    "  - {key: arm.initial_q2_deg, values: [60, 120]}\n";

TEST(CampaignRunList, GridTimesVariantsTimesSeeds) {
  const std::string dir = FreshDir("expand");
  const Campaign c = LoadCampaign(TinyCampaign(dir, kGrid));
  ASSERT_EQ(c.points, 6);
  ASSERT_EQ(c.runs.size(), 2u * 6u * 2u);
  std::set<std::string> ids;
  for (const RunSpec& r : c.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), c.runs.size());
  // variant slowest, the first axis slowest, seed index fastest
  EXPECT_EQ(c.runs[0].id, "endpoint-p000-s00");
  EXPECT_EQ(c.runs[1].id, "endpoint-p000-s01");
  EXPECT_EQ(c.runs[2].id, "endpoint-p001-s00");
  EXPECT_EQ(c.runs[12].id, "joint-p000-s00");
  EXPECT_EQ(c.runs[2].values, (std::vector<std::pair<std::string, std::string>>{
                                  {"arm.link2.first_mode_hz", "4"}, {"arm.initial_q2_deg", "120"}}));
  EXPECT_EQ(c.runs[11].values[0].second, "8");
  EXPECT_EQ(c.runs[2].overrides.back(), "seed=" + std::to_string(c.runs[2].seed));
  // the same file expands to the same runs
  const Campaign again = LoadCampaign(TinyCampaign(dir, kGrid, "again.yaml"));
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    EXPECT_EQ(again.runs[i].id, c.runs[i].id);
    EXPECT_EQ(again.runs[i].seed, c.runs[i].seed);
    EXPECT_EQ(again.runs[i].overrides, c.runs[i].overrides);
  }
}

// runs.json names the campaign file by its absolute path (`campaign gather
// DIR` finds it from any folder) and the heatmaps the plotting script draws.
TEST(CampaignRunList, RunListNamesTheFileAndTheHeatmaps) {
  const std::string dir = FreshDir("run_list_json");
  const std::string cwd = std::filesystem::current_path().string();
  std::filesystem::current_path(dir);
  const Campaign two = LoadCampaign(TinyCampaign(".", kGrid));
  std::filesystem::current_path(cwd);
  const nlohmann::json j = RunListJson(two);
  EXPECT_EQ(j["campaign"], std::filesystem::absolute(dir + "/c.yaml").lexically_normal().string());
  // two axes: the first two, the mean over seeds
  ASSERT_EQ(j["heatmaps"].size(), 1u);
  EXPECT_EQ(j["heatmaps"][0]["y"], "arm.link2.first_mode_hz");
  EXPECT_EQ(j["heatmaps"][0]["x"], "arm.initial_q2_deg");
  EXPECT_EQ(j["heatmaps"][0]["over_others"], "mean");
  // a third axis: the worst over it; heatmaps given: exactly those
  const std::string third = std::string(kGrid) + "  - {key: arm.link2.damping_ratio, values: [0.01, 0.05]}\n";
  EXPECT_EQ(RunListJson(LoadCampaign(TinyCampaign(dir, third)))["heatmaps"][0]["over_others"], "worst");
  const nlohmann::json given = RunListJson(LoadCampaign(TinyCampaign(
      dir, third + "heatmaps:\n  - {x: arm.link2.damping_ratio, y: arm.initial_q2_deg, over_others: best}\n"
                   "  - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz}\n")));
  ASSERT_EQ(given["heatmaps"].size(), 2u);
  EXPECT_EQ(given["heatmaps"][0]["x"], "arm.link2.damping_ratio");
  EXPECT_EQ(given["heatmaps"][0]["over_others"], "best");
  EXPECT_EQ(given["heatmaps"][1]["over_others"], "worst");
  // a single axis draws lines, no heatmap
  const std::string one = "grid:\n  - {key: arm.initial_q2_deg, values: [60, 120]}\n";
  EXPECT_TRUE(RunListJson(LoadCampaign(TinyCampaign(dir, one)))["heatmaps"].empty());
}

TEST(CampaignRunList, SeedsPairVariantsAndDifferOverPointsAndSeeds) {
  const std::string dir = FreshDir("seeds");
  const Campaign c = LoadCampaign(TinyCampaign(dir, kGrid));
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(c.runs[i].seed, c.runs[i + 12].seed) << c.runs[i].id;  // endpoint and joint share it
    seeds.insert(c.runs[i].seed);
  }
  EXPECT_EQ(seeds.size(), 12u);
  EXPECT_EQ(c.runs[3].seed, RunSeed(5, 1, 1));
  EXPECT_NE(RunSeed(5, 1, 1), RunSeed(6, 1, 1));
  EXPECT_LT(RunSeed(5, 1, 1), std::uint64_t{1} << 53);
}

TEST(CampaignRunList, SamplesAreDrawnFromTheirOwnSeedWithinTheirRanges) {
  const std::string dir = FreshDir("samples");
  const std::string body =
      "samples:\n  count: 40\n  seed: 3\n  keys:\n"
      "    - {key: arm.link2.damping_ratio, distribution: log-uniform, low: 0.01, high: 0.05}\n"
      "    - {key: arm.initial_q2_deg, distribution: uniform, low: 60, high: 120}\n"
      "    - {key: arm.link2.first_mode_hz, distribution: normal, mean: 6, sigma: 0.5}\n"
      "    - {key: controller.joint_task, distribution: choice, values: [path, hold]}\n";
  const Campaign c = LoadCampaign(TinyCampaign(dir, body));
  ASSERT_EQ(c.runs.size(), 80u);
  std::set<std::string> choices;
  double mean_hz = 0.0;
  for (int i = 0; i < 40; ++i) {
    const auto& v = c.runs[static_cast<std::size_t>(i)].values;
    ASSERT_EQ(v.size(), 4u);
    const double zeta = std::stod(v[0].second), q2 = std::stod(v[1].second);
    EXPECT_GE(zeta, 0.01);
    EXPECT_LT(zeta, 0.05);
    EXPECT_GE(q2, 60.0);
    EXPECT_LT(q2, 120.0);
    mean_hz += std::stod(v[2].second) / 40.0;
    choices.insert(v[3].second);
    EXPECT_EQ(c.runs[static_cast<std::size_t>(i) + 40].values, v);  // the same points for both variants
  }
  EXPECT_NEAR(mean_hz, 6.0, 0.3);
  EXPECT_EQ(choices, (std::set<std::string>{"path", "hold"}));
  // another samples seed, other points; the grid of runs stays the same
  const std::string other = body;
  const Campaign d = LoadCampaign(TinyCampaign(dir, std::string(other).replace(other.find("seed: 3"), 7, "seed: 4"), "d.yaml"));
  EXPECT_NE(d.runs[0].values[1].second, c.runs[0].values[1].second);
  EXPECT_EQ(d.runs[0].id, c.runs[0].id);
  EXPECT_EQ(d.runs[0].seed, c.runs[0].seed);
}

}  // namespace
}  // namespace beamguide::sim::campaign

namespace beamguide::sim::campaign {
namespace {

// Every shipped campaign expands and passes the key check.
TEST(CampaignRunList, ShippedCampaignsLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(BEAMGUIDE_CAMPAIGNS)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Campaign c = LoadCampaign(e.path().string());
    EXPECT_GE(c.runs.size(), 2u);
    ++n;
  }
  EXPECT_GE(n, 2);
}

}  // namespace
}  // namespace beamguide::sim::campaign
