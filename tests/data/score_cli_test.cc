// `beamguide score` and the frozen benchmark: a replay's detections scored by
// score give bench's numbers for that detector; missing rows are stated; bad
// files and options fail with the documented exit codes; the plots are drawn;
// `record --preset benchmark-v1` writes the same bytes twice, with the
// checksum the documentation publishes.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <map>
#include <sstream>

#include "tests/data/cli_run.h"
#include "tests/data/test_frames.h"

namespace beamguide::data {
namespace {

namespace fs = std::filesystem;
using testing::Cli;
using testing::FreshDir;
using testing::ReadText;
using testing::Result;
using testing::WriteText;

const char* kSweep =
    "seed: 7\n"
    "frames_per_condition: 10\n"
    "range_px: 6\n"
    "renderer: {camera: {width_px: 48, height_px: 40}, read_noise_e: 4}\n"
    "sweep: {spot_sigma_px: [1.5], signal_e: [400, 4000], background_e_per_px: [10], read_noise_e: [4]}\n";

// bench.csv rows of `detector`, without the detector and the two timing cells
std::vector<std::string> Rows(const std::string& csv, const std::string& detector) {
  std::vector<std::string> rows;
  std::stringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(detector + ",", 0) != 0) continue;
    line = line.substr(detector.size());
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    rows.push_back(line);
  }
  return rows;
}

// a recorded sweep and cog's replay of it, once per test process. Replay gives
// its detector the manifest's read noise, bench the condition's: the sweep
// keeps them equal so that both run the same detector.
struct Recorded {
  std::string dir, dataset, detections;
};
const Recorded& Recording() {
  static const Recorded r = [] {
    Recorded x;
    x.dir = FreshDir("score_" + std::to_string(::getpid()));
    x.dataset = x.dir + "/ds";
    WriteText(x.dir + "/sweep.yaml", kSweep);
    const Result rec = Cli("record --scenario '" + x.dir + "/sweep.yaml' --out '" + x.dataset + "' --format raw");
    EXPECT_EQ(rec.code, 0) << rec.err;
    const Result rep = Cli("replay '" + x.dataset + "' --detector cog --quiet --out '" + x.dir + "/rep'");
    EXPECT_EQ(rep.code, 0) << rep.err;
    x.detections = x.dir + "/rep/detections.csv";
    return x;
  }();
  return r;
}

TEST(Score, AReplaysDetectionsScoreAsBenchScoresTheDetector) {
  const Recorded& r = Recording();
  const Result s = Cli("score '" + r.dataset + "' '" + r.detections + "' --name mine --compare cog,gauss-mle --no-plots "
                       "--quiet --out '" + r.dir + "/score'");
  ASSERT_EQ(s.code, 0) << s.err;
  const Result b = Cli("bench --dataset '" + r.dataset + "' --detectors cog --no-plots --quiet --out '" + r.dir + "/bench'");
  ASSERT_EQ(b.code, 0) << b.err;
  const std::string score = ReadText(r.dir + "/score/bench.csv");
  const auto mine = Rows(score, "mine");
  ASSERT_EQ(mine.size(), 2u) << score;
  EXPECT_EQ(mine, Rows(score, "cog"));
  EXPECT_EQ(mine, Rows(ReadText(r.dir + "/bench/bench.csv"), "cog"));
  EXPECT_EQ(Rows(score, "gauss-mle").size(), 2u);
  // and the same per-frame errors (errors.csv) as bench's cog
  std::string errors = ReadText(r.dir + "/score/errors.csv"), mine_errors, cog_errors;
  std::stringstream lines(errors);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("mine,", 0) == 0) mine_errors += line.substr(line.find(',')) + "\n";
    if (line.rfind("cog,", 0) == 0) cog_errors += line.substr(line.find(',')) + "\n";
  }
  EXPECT_GT(mine_errors.size(), 100u);
  EXPECT_EQ(mine_errors, cog_errors);
  const auto j = nlohmann::json::parse(ReadText(r.dir + "/score/bench.json"));
  EXPECT_EQ(j["missing_frames"].get<int>(), 0);
  EXPECT_EQ(j["matched_by"], "frame");
  EXPECT_TRUE(j["results"][0]["us_per_frame"].is_null());
  EXPECT_EQ(j["results"][0]["detector"], "mine");
  EXPECT_NE(s.out.find("every one of the 20 frames has a row"), std::string::npos) << s.out;
}

// a dataset without truth (real camera frames): the external detector's
// centres are compared with the iso11146 detector's like a built-in's, and
// cog's own detections, scored as "mine", agree exactly as cog does
TEST(Score, WithoutTruthTheAgreementTableHasTheExternalDetector) {
  const std::string dir = FreshDir("score_no_truth_" + std::to_string(::getpid()));
  const std::string frames = std::string("'") + BEAMGUIDE_SAMPLES_DIR + "/realdata/fokuspokus-real1'";
  const Result rep = Cli("replay " + frames + " --detector cog --quiet --out '" + dir + "/rep'");
  ASSERT_EQ(rep.code, 0) << rep.err;
  const Result s = Cli("score " + frames + " '" + dir + "/rep/detections.csv' --name mine --compare cog --no-plots "
                       "--quiet --out '" + dir + "/score'");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("Without truth: distance to the iso11146 centre"), std::string::npos) << s.out;
  // agreement.csv: mine's row is cog's from detection_rate to max_distance_d4sigma
  std::map<std::string, std::vector<std::string>> rows;
  std::stringstream in(ReadText(dir + "/score/agreement.csv"));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    if (!cells.empty()) rows[cells[0]] = cells;
  }
  ASSERT_EQ(rows.count("mine"), 1u);
  ASSERT_EQ(rows.count("cog"), 1u);
  ASSERT_GE(rows["mine"].size(), 9u);
  for (std::size_t k = 1; k <= 7; ++k) EXPECT_EQ(rows["mine"][k], rows["cog"][k]) << "column " << k;
  EXPECT_GT(std::stod(rows["mine"][3]), 0.0);  // frames compared with the reference
  EXPECT_EQ(rows["mine"][8], "");    // repeatability: not run here (empty in CSV)
  EXPECT_EQ(rows["cog"][8], "yes");
  const auto j = nlohmann::json::parse(ReadText(dir + "/score/bench.json"));
  EXPECT_EQ(j["without_truth"]["results"][0]["detector"], "mine");
  EXPECT_TRUE(j["without_truth"]["results"][0]["external"].get<bool>());
  EXPECT_TRUE(j["without_truth"]["results"][0]["us_per_frame"].is_null());
}

TEST(Score, AFrameWithoutARowCountsAsNotFoundAndIsStated) {
  const Recorded& r = Recording();
  std::string text = ReadText(r.detections);
  // drop the rows of frames 3 and 4 (lines 5 and 6)
  std::stringstream in(text);
  std::string kept;
  int n = 0;
  for (std::string line; std::getline(in, line); ++n) {
    if (n != 4 && n != 5) kept += line + "\n";
  }
  WriteText(r.dir + "/cut.csv", kept);
  const Result s = Cli("score '" + r.dataset + "' '" + r.dir + "/cut.csv' --no-plots --quiet --out '" + r.dir + "/cut'");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("2 of the 20 frames have no row in " + r.dir + "/cut.csv and count as not found (frames 3, 4)"),
            std::string::npos)
      << s.out;
  EXPECT_NE(ReadText(r.dir + "/cut/bench.md").find("count as not found"), std::string::npos);
  const auto j = nlohmann::json::parse(ReadText(r.dir + "/cut/bench.json"));
  EXPECT_EQ(j["missing_frames"].get<int>(), 2);
  // condition c000 (frames 0..9) lost two detections
  EXPECT_LE(j["results"][0]["detection_rate"].get<double>(), 0.8);
}

TEST(Score, ABadDetectionsFileExitsThreeNamingFileAndLine) {
  const Recorded& r = Recording();
  WriteText(r.dir + "/bad.csv", "frame,found,u_px,v_px\n0,1,20,20\n0,1,20,20\n");
  const Result s = Cli("score '" + r.dataset + "' '" + r.dir + "/bad.csv' --no-plots --quiet --out '" + r.dir + "/bad'");
  EXPECT_EQ(s.code, 3);
  EXPECT_NE(s.err.find(r.dir + "/bad.csv line 3: frame 0 (frames.raw#0) is given twice"), std::string::npos) << s.err;
  const Result none = Cli("score '" + r.dataset + "' '" + r.dir + "/absent.csv' --no-plots --quiet");
  EXPECT_EQ(none.code, 3);
  EXPECT_NE(none.err.find("absent.csv: cannot open"), std::string::npos) << none.err;
}

TEST(Score, UsageErrorsExitTwo) {
  const Recorded& r = Recording();
  const std::string base = "score '" + r.dataset + "' '" + r.detections + "' --no-plots --quiet --out '" + r.dir + "/u'";
  const Result same = Cli(base + " --name cog --compare cog");
  EXPECT_EQ(same.code, 2);
  EXPECT_NE(same.err.find("--name 'cog' is also in --compare"), std::string::npos) << same.err;
  EXPECT_EQ(Cli(base + " --compare nosuch").code, 2);
  EXPECT_EQ(Cli(base + " --compare cog,cog").code, 2);
  EXPECT_EQ(Cli("score '" + r.dataset + "'").code, 2);  // no detections file
}

TEST(Score, DrawsTheBenchPlotsWithTheExternalDetector) {
  const Recorded& r = Recording();
  const Result s = Cli("score '" + r.dataset + "' '" + r.detections + "' --compare gauss-mle --quiet --out '" + r.dir +
                       "/plots'");
  ASSERT_EQ(s.code, 0) << s.err;
  if (s.err.find("warning") != std::string::npos) GTEST_SKIP() << "no plotting interpreter: " << s.err;
  for (const char* png : {"rmse_vs_signal.png", "error_hist.png", "time_per_frame.png"}) {
    EXPECT_GT(fs::file_size(r.dir + "/plots/" + png), 1000u) << png;
  }
}

// the checksum line `record --preset` prints
std::string Checksum(const std::string& out) {
  std::smatch m;
  return std::regex_search(out, m, std::regex("benchmark-v1 sha256 ([0-9a-f]{64}) \\((\\d+) bytes")) ? m[1].str() + " " + m[2].str()
                                                                                                    : "";
}

TEST(FrozenBenchmark, RecordsTheSameBytesTwiceWithThePublishedChecksum) {
  const std::string dir = FreshDir("frozen_" + std::to_string(::getpid()));
  const Result a = Cli("record --preset benchmark-v1 --threads 2 --out '" + dir + "/a'");
  ASSERT_EQ(a.code, 0) << a.err;
  const Result b = Cli("record --preset benchmark-v1 --threads 1 --out '" + dir + "/b'");
  ASSERT_EQ(b.code, 0) << b.err;
  const std::string sum = Checksum(a.out);
  ASSERT_FALSE(sum.empty()) << a.out;
  EXPECT_EQ(sum, Checksum(b.out));
  EXPECT_NE(a.out.find("this is the published benchmark-v1 checksum"), std::string::npos) << a.out << a.err;
  const std::string hex = sum.substr(0, 64), bytes = sum.substr(65);
  for (const char* doc : {"/data/FORMAT.md", "/README.md"}) {
    const std::string text = ReadText(std::string(BEAMGUIDE_SOURCE_DIR) + doc);
    EXPECT_NE(text.find("benchmark-v1 sha256 " + hex + " (" + bytes + " bytes)"), std::string::npos) << doc;
  }
  EXPECT_EQ(ReadText(dir + "/a/frames.raw"), ReadText(dir + "/b/frames.raw"));
  // the preset is fixed: no other sweep, seed, size or storage with it
  EXPECT_EQ(Cli("record --preset benchmark-v1 --seed 3 --out '" + dir + "/c'").code, 2);
  EXPECT_EQ(Cli("record --preset benchmark-v2 --out '" + dir + "/d'").code, 2);
}

}  // namespace
}  // namespace beamguide::data
