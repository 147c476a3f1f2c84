// The Slurm backend without a cluster: the script's content, the chunking,
// and the script run task by task then collected giving the local table.
#include "beamguide/sim/campaign/slurm_script.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "beamguide/common/errors.h"
#include "tests/sim/campaign/campaign_test_util.h"

namespace beamguide::sim::campaign {
namespace {

using testing::FreshDir;
using testing::ReadText;
using testing::TinyCampaign;
using testing::WithoutWallTime;

TEST(CampaignSlurm, ChunksCoverEveryRunOnce) {
  for (std::size_t runs : {1u, 7u, 8u, 100u}) {
    for (int tasks : {1, 3, 8}) {
      std::size_t next = 0;
      for (int k = 0; k < tasks; ++k) {
        const auto [b, e] = ChunkRange(runs, tasks, k);
        EXPECT_EQ(b, next);
        EXPECT_LE(e - b, runs / static_cast<std::size_t>(tasks) + 1);
        next = e;
      }
      EXPECT_EQ(next, runs);
    }
  }
  SlurmParams p;
  EXPECT_EQ(TaskCount(18, p), 3);  // 8 runs per task
  p.tasks = 50;
  EXPECT_EQ(TaskCount(18, p), 18);  // never more tasks than runs
  p.runs_per_task = 0;
  EXPECT_THROW(p.Validate(), ConfigError);
}

TEST(CampaignSlurm, ScriptNamesTheArrayTheChunksAndThePaths) {
  const std::string dir = FreshDir("script");
  const Campaign c = LoadCampaign(TinyCampaign(dir, "grid:\n  - {key: arm.initial_q2_deg, values: [60, 90, 120]}\n"));
  SlurmParams p;
  p.runs_per_task = 4;
  p.max_parallel = 2;
  p.cpus_per_task = 2;
  p.partition = "short";
  p.time = "00:10:00";
  p.mem = "1G";
  const std::string s = SbatchScript(c, p, "/opt/bg/bin/beamguide", "/data/c.yaml", "/shared/out");
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("#SBATCH --array=0-1%2\n"), std::string::npos) << s;  // 6 runs, 4 per task
  EXPECT_NE(s.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --partition=short\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --time=00:10:00\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --mem=1G\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --output=/shared/out/slurm/task-%a.out\n"), std::string::npos) << s;
  EXPECT_NE(s.find("exec '/opt/bg/bin/beamguide' campaign '/data/c.yaml' --out '/shared/out' "
                   "--task \"$SLURM_ARRAY_TASK_ID\" --of 2 --jobs 2 --resume"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("shares"), std::string::npos) << s;  // says the folder must be shared
  p.partition.clear();
  p.max_parallel = 0;
  const std::string plain = SbatchScript(c, p, "bg", "c.yaml", "out");
  EXPECT_EQ(plain.find("--partition"), std::string::npos);
  EXPECT_NE(plain.find("#SBATCH --array=0-1\n"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("--detector-plugin"), std::string::npos) << plain;
  // each task loads the campaign's detector plugins, and the collect hint names them
  const std::string with = SbatchScript(c, p, "bg", "c.yaml", "out", {"/shared/libmine.so", "/shared/my lib.so"});
  EXPECT_NE(with.find("exec 'bg' campaign 'c.yaml' --out 'out' --detector-plugin '/shared/libmine.so' "
                      "--detector-plugin '/shared/my lib.so' --task"),
            std::string::npos)
      << with;
  EXPECT_NE(with.find("--out out --detector-plugin '/shared/libmine.so' --detector-plugin '/shared/my lib.so' --collect`"),
            std::string::npos)
      << with;
}

// `campaign`'s exit code when it ran and some runs failed
constexpr int kRunsFailed = 5;

int ExitCode(int wait_status) { return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1; }

int Cli(const std::string& args, const std::string& log) {
  return std::system((std::string(BEAMGUIDE_CLI) + " campaign " + args + " > " + log + " 2>&1").c_str());
}

// The generated script run once per array task id, then --collect: the local table (minus wall time).
TEST(CampaignSlurm, ArrayTasksOneByOneThenCollectGiveTheLocalTable) {
  const std::string dir = FreshDir("chunks");
  // with failing runs, whose error messages name the scenario file, here one
  // beside the campaign by a relative name
  testing::WriteText(dir + "/joint.yaml", std::string("base: ") + BEAMGUIDE_SCENARIOS + "/impulse_joint.yaml\n");
  const std::string file = TinyCampaign(dir,
                                        "grid:\n  - {key: arm.initial_q2_deg, values: [60, 120]}\n"
                                        "  - {key: metrics.settle_band_m, values: [0.00012, -1]}\n",
                                        "c.yaml", "joint.yaml");
  const std::string log = dir + "/log.txt";
  // the local run from the campaign's folder, by a relative path; the tasks get the absolute one
  // a campaign with failed runs writes all its outputs and exits 5
  ASSERT_EQ(ExitCode(std::system(("cd " + dir + " && " + BEAMGUIDE_CLI +
                                  " campaign c.yaml --out local --jobs 2 --no-plots --quiet > " + log + " 2>&1")
                                     .c_str())),
            kRunsFailed)
      << ReadText(log);
  ASSERT_EQ(Cli(file + " --out " + dir + "/slurm --backend slurm --no-submit --slurm-runs-per-task 3 --no-plots", log), 0)
      << ReadText(log);
  const std::string script = ReadText(dir + "/slurm/campaign.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos) << script;  // 8 runs, 3 per task
  EXPECT_NE(script.find("--of 3"), std::string::npos) << script;
  EXPECT_NE(ReadText(dir + "/slurm/runs.json").find("\"joint-p003-s00\""), std::string::npos);
  // each array task as Slurm would start it: the script itself, with its task id, in any order
  ASSERT_EQ(std::system(("bash -n " + dir + "/slurm/campaign.sbatch").c_str()), 0) << script;
  // every chunk of 3 holds a failing run (every other point): every task exits 5, which Slurm records
  for (int k = 2; k >= 0; --k) {
    ASSERT_EQ(ExitCode(std::system(("SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " bash " + dir +
                                    "/slurm/campaign.sbatch > " + log + " 2>&1")
                                       .c_str())),
              kRunsFailed)
        << ReadText(log);
  }
  ASSERT_EQ(ExitCode(Cli(file + " --out " + dir + "/slurm --collect --no-plots", log)), kRunsFailed) << ReadText(log);
  const std::string local = ReadText(dir + "/local/campaign.csv");
  ASSERT_NE(local.find(",failed,2,"), std::string::npos) << local;
  EXPECT_NE(local.find(dir + "/joint.yaml"), std::string::npos) << local;
  EXPECT_EQ(WithoutWallTime(ReadText(dir + "/slurm/campaign.csv")), WithoutWallTime(local));
  EXPECT_EQ(ReadText(dir + "/slurm/summary.json").size() > 100, true);
  // a task that never ran leaves its runs missing, named by --collect
  const std::string partial = dir + "/partial";
  ASSERT_EQ(ExitCode(Cli(file + " --out " + partial + " --task 0 --of 3 --quiet", log)), kRunsFailed) << ReadText(log);
  ASSERT_EQ(ExitCode(Cli(file + " --out " + partial + " --collect --no-plots", log)), kRunsFailed) << ReadText(log);
  EXPECT_NE(ReadText(log).find("1 ok, 1 failed, 6 missing"), std::string::npos) << ReadText(log);
}

// `campaign gather DIR` from any folder: the campaign file through runs.json, the same tables as --collect
TEST(CampaignSlurm, GatherFindsTheCampaignFileAndRefusesAFolderItDidNotMake) {
  const std::string dir = FreshDir("gather");
  const std::string file = TinyCampaign(dir, "grid:\n  - {key: arm.initial_q2_deg, values: [60, 120]}\n");
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(Cli(file + " --out " + dir + "/out --jobs 2 --no-plots --quiet", log), 0) << ReadText(log);
  const std::string before = ReadText(dir + "/out/campaign.csv");
  std::filesystem::remove(dir + "/out/campaign.csv");
  const std::string gather = "cd / && " + std::string(BEAMGUIDE_CLI) + " campaign gather " + dir + "/out";
  ASSERT_EQ(std::system((gather + " --no-plots > " + log + " 2>&1").c_str()), 0) << ReadText(log);
  EXPECT_NE(ReadText(log).find("4 runs, 4 ok, 0 failed, 0 missing"), std::string::npos) << ReadText(log);
  EXPECT_EQ(ReadText(dir + "/out/campaign.csv"), before);
  // not a campaign folder; a campaign file edited since: exit 3, one line naming the file
  const int not_campaign = Cli("gather " + dir + " --no-plots", log);
  EXPECT_EQ(ExitCode(not_campaign), 3) << ReadText(log);
  EXPECT_NE(ReadText(log).find(dir + "/runs.json is missing"), std::string::npos) << ReadText(log);
  TinyCampaign(dir, "grid:\n  - {key: arm.initial_q2_deg, values: [60, 90]}\n");
  EXPECT_EQ(ExitCode(std::system((gather + " > " + log + " 2>&1").c_str())), 3) << ReadText(log);
  EXPECT_NE(ReadText(log).find(file + " has changed since the campaign"), std::string::npos) << ReadText(log);
}

TEST(CampaignSlurm, BadCampaignIsExitTwoWithOneLine) {
  const std::string dir = FreshDir("cli_bad");
  const std::string file = TinyCampaign(dir, "grid:\n  - {key: arm.no_such_hz, values: [1]}\n");
  const std::string log = dir + "/log.txt";
  const int status = Cli(file + " --out " + dir + "/out", log);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string text = ReadText(log);
  EXPECT_NE(text.find("arm.no_such_hz"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/runs"));
}

}  // namespace
}  // namespace beamguide::sim::campaign

namespace beamguide::sim::campaign {
namespace {

// The local command end to end: tables, report, figures, and --resume.
TEST(CampaignCli, LocalCampaignWritesTablesReportAndFigures) {
  const std::string dir = testing::FreshDir("cli_local");
  const std::string file = testing::TinyCampaign(dir,
                                                 "grid:\n  - {key: arm.link2.first_mode_hz, values: [5, 7]}\n"
                                                 "  - {key: arm.initial_q2_deg, values: [60, 120]}\n"
                                                 "heatmaps:\n  - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz}\n"
                                                 "  - {x: arm.link2.first_mode_hz, y: arm.initial_q2_deg, "
                                                 "over_others: best}\n");
  const std::string out = dir + "/out", log = dir + "/log.txt";
  ASSERT_EQ(std::system((std::string(BEAMGUIDE_CLI) + " campaign " + file + " --out " + out + " --jobs 2 > " + log +
                         " 2>&1").c_str()),
            0)
      << testing::ReadText(log);
  const std::string text = testing::ReadText(log);
  EXPECT_NE(text.find("campaign: 8/8 done, 0 failed"), std::string::npos) << text;
  const std::string summary = testing::ReadText(out + "/summary.json");
  EXPECT_NE(summary.find("\"by_axis\""), std::string::npos);
  EXPECT_NE(summary.find("\"arm.link2.first_mode_hz\""), std::string::npos);
  const std::string report = testing::ReadText(out + "/report.md");
  EXPECT_NE(report.find("| max_error_mm | joint | 4 |"), std::string::npos) << report;
  if (text.find("plots skipped") == std::string::npos) {  // a python with matplotlib
    EXPECT_TRUE(std::filesystem::exists(out + "/heatmap_max_error_mm.png")) << text;
    // the second heatmap, its axes swapped, is named by them
    EXPECT_TRUE(std::filesystem::exists(out + "/heatmap_max_error_mm__arm-initial_q2_deg__arm-link2-first_mode_hz.png"))
        << text;
    EXPECT_NE(report.find("(heatmap_max_error_mm.png)"), std::string::npos) << report;
  }
  ASSERT_EQ(std::system((std::string(BEAMGUIDE_CLI) + " campaign " + file + " --out " + out + " --resume --no-plots > " +
                         log + " 2>&1").c_str()),
            0);
  EXPECT_NE(testing::ReadText(log).find("8/8 done, 0 failed, 8 complete before"), std::string::npos)
      << testing::ReadText(log);
}

}  // namespace
}  // namespace beamguide::sim::campaign
