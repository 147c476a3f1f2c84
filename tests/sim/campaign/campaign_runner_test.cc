// Running a campaign: results independent of thread count, failures recorded,
// resume skipping complete runs.
#include "beamguide/sim/campaign/campaign_runner.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "beamguide/common/atomic_file.h"
#include "beamguide/sim/campaign/campaign_outputs.h"
#include "tests/sim/campaign/campaign_test_util.h"

namespace beamguide::sim::campaign {
namespace {

using testing::FreshDir;
using testing::ReadText;
using testing::TinyCampaign;
using testing::WithoutWallTime;

const char* kGrid = "seeds_per_point: 2\ngrid:\n  - {key: arm.initial_q2_deg, values: [60, 120]}\n";

std::string Csv(const Campaign& c, const std::string& out, int jobs) {
  RunnerOptions o;
  o.jobs = jobs;
  const auto records = RunCampaign(c, out, o);
  for (const RunRecord& r : records) EXPECT_EQ(r.status, "ok") << r.id << ": " << r.error;
  return CampaignCsv(c, records);
}

TEST(CampaignRunner, SameTableOnOneAndTwoWorkers) {
  const std::string dir = FreshDir("jobs");
  const Campaign c = LoadCampaign(TinyCampaign(dir, kGrid));
  ASSERT_EQ(c.runs.size(), 8u);
  const std::string one = Csv(c, dir + "/one", 1);
  const std::string two = Csv(c, dir + "/two", 2);
  EXPECT_EQ(WithoutWallTime(one), WithoutWallTime(two));
  EXPECT_NE(one.find("endpoint-p001-s01,endpoint,1,1,"), std::string::npos) << one;
  // and the run folders hold the same config
  EXPECT_EQ(ReadText(dir + "/one/runs/joint-p001-s00/config.yaml"), ReadText(dir + "/two/runs/joint-p001-s00/config.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/two/runs/joint-p001-s00/metrics.json"));
}

TEST(CampaignRunner, AFailingRunIsRecordedAndTheOthersComplete) {
  const std::string dir = FreshDir("failing");
  // the first value passes the key check; -1 fails when its run loads the scenario
  const Campaign c = LoadCampaign(TinyCampaign(dir, "grid:\n  - {key: metrics.settle_band_m, values: [0.00012, -1]}\n"));
  RunnerOptions o;
  o.jobs = 2;
  const auto records = RunCampaign(c, dir + "/out", o);
  ASSERT_EQ(records.size(), 4u);
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (c.runs[i].values[0].second == "-1") {
      EXPECT_EQ(records[i].status, "failed");
      EXPECT_EQ(records[i].exit_status, 2);
      EXPECT_NE(records[i].error.find("settle_band_m"), std::string::npos) << records[i].error;
    } else {
      EXPECT_EQ(records[i].status, "ok") << records[i].error;
    }
  }
  const std::string csv = CampaignCsv(c, records);
  EXPECT_NE(csv.find(",failed,2,"), std::string::npos) << csv;
  // the failure is on disk too
  EXPECT_EQ(ReadRecord(dir + "/out/runs/joint-p001-s00/result.json", "joint-p001-s00").status, "failed");
  const auto summary = SummaryJson(c, records);
  EXPECT_EQ(summary["failed"], 2);
  EXPECT_EQ(summary["variants"]["joint"]["metrics"]["max_error_mm"]["n"], 1);
  // the one pair where both ran
  EXPECT_EQ(summary["difference"]["of"], "joint - endpoint");
  EXPECT_EQ(summary["difference"]["metrics"]["max_error_mm"]["n"], 1);
  EXPECT_DOUBLE_EQ(summary["difference"]["metrics"]["max_error_mm"]["mean"].get<double>(),
                   records[2].metrics[4] - records[0].metrics[4]);
}

TEST(CampaignRunner, ResumeSkipsCompleteRunsAndRerunsTheOthers) {
  const std::string dir = FreshDir("resume");
  const std::string out = dir + "/out";
  const Campaign c = LoadCampaign(TinyCampaign(dir, kGrid));
  RunnerOptions o;
  o.jobs = 2;
  const std::string first = CampaignCsv(c, RunCampaign(c, out, o));
  Progress last;
  o.resume = true;
  o.progress = [&](const Progress& p) { last = p; };
  const std::string again = CampaignCsv(c, RunCampaign(c, out, o));
  EXPECT_EQ(last.skipped, 8u);
  EXPECT_EQ(last.done, 8u);
  EXPECT_EQ(again, first);  // read back, wall time included
  // a failed run, a missing one and one whose config changed are rerun
  WriteFileAtomic(out + "/runs/endpoint-p000-s00/result.json", "{\"status\": \"failed\"}\n");
  std::filesystem::remove_all(out + "/runs/joint-p001-s01");
  WriteFileAtomic(out + "/runs/joint-p000-s00/config.yaml", "name: edited\n");
  // what --collect sees: the edited folder is not this campaign's run
  const auto seen = ReadRecords(c, out);
  EXPECT_EQ(seen[0].status, "failed");
  EXPECT_EQ(seen[4].status, "missing");
  EXPECT_NE(seen[4].error.find("config.yaml"), std::string::npos);
  EXPECT_EQ(seen[7].status, "missing");
  EXPECT_EQ(seen[1].status, "ok");
  const std::string third = CampaignCsv(c, RunCampaign(c, out, o));
  EXPECT_EQ(last.skipped, 5u);
  EXPECT_EQ(last.done, 8u);
  EXPECT_EQ(WithoutWallTime(third), WithoutWallTime(first));
  // another campaign seed changes every run's config: nothing is skipped
  const std::string text = ReadText(dir + "/c.yaml");
  const Campaign reseeded = LoadCampaign(testing::WriteText(dir + "/r.yaml", std::string(text).replace(text.find("seed: 5"), 7, "seed: 6")));
  RunCampaign(reseeded, out, o);
  EXPECT_EQ(last.skipped, 0u);
}

}  // namespace
}  // namespace beamguide::sim::campaign
