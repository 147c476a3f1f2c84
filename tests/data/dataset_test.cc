// DatasetWriter + dataset reader: bit-for-bit round trip, crash safety, manifest validation.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "data/csv.h"
#include "data/dataset_writer.h"
#include "data/frame_source.h"
#include "tests/data/test_frames.h"

namespace beamguide::data {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::MakeSpotFrame;

DatasetManifest TestManifest() {
  DatasetManifest m;
  m.width_px = 32;
  m.height_px = 24;
  m.bit_depth = 12;
  m.has_truth = true;
  m.extra_columns = {"theta1_rad", "theta2_rad", "mode"};
  m.conditions = {{"a", {{"signal_e", 1000.0}, {"spot_sigma_px", 1.5}}}, {"b", {{"signal_e", 3000.0}}}};
  m.provenance["generator"] = "data_test";
  return m;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Written {
  std::vector<vision::ImageFrame> frames;
  std::vector<vision::SpotTruth> truths;
};

Written WriteFrames(DatasetWriter& w, int n, std::uint64_t seed) {
  Written out;
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    vision::SpotTruth t;
    // sub-pixel positions that do not print short: the CSV must still round-trip
    const double u = 10.0 + i * 0.3137 + 1.0 / 3.0;
    vision::ImageFrame f = MakeSpotFrame(32, 24, u, 11.7 + 0.01 * i, 1.5, 900.0, 100 + i, rng, &t);
    w.Append(f, &t, {FormatDouble(0.1 * i), FormatDouble(-0.2 * i), i % 2 ? "endpoint" : "joint"}, i % 2 ? "b" : "a");
    out.frames.push_back(f);
    out.truths.push_back(t);
  }
  return out;
}

void ExpectSame(const vision::SpotTruth& a, const vision::SpotTruth& b) {
  EXPECT_EQ(a.beam_on, b.beam_on);
  EXPECT_EQ(a.on_active_area, b.on_active_area);
  EXPECT_EQ(a.u_px, b.u_px);
  EXPECT_EQ(a.v_px, b.v_px);
  EXPECT_EQ(a.x_m, b.x_m);
  EXPECT_EQ(a.y_m, b.y_m);
  EXPECT_EQ(a.signal_e, b.signal_e);
  EXPECT_EQ(a.sigma_u_px, b.sigma_u_px);
  EXPECT_EQ(a.sigma_v_px, b.sigma_v_px);
  EXPECT_EQ(a.incidence_rad, b.incidence_rad);
}

class RoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(RoundTrip, PixelsAndTruthComeBackBitForBit) {
  const std::string dir = FreshDir(std::string("roundtrip") + (GetParam() ? "_bg" : "_fg"));
  DatasetWriter::Params p;
  p.background = GetParam();
  Written written;
  {
    DatasetWriter w(dir, TestManifest(), p);
    written = WriteFrames(w, 25, 7);
    EXPECT_EQ(w.Finish(), 25);
  }
  auto src = OpenFrameSource(dir);
  EXPECT_EQ(src->info().kind, "dataset");
  EXPECT_EQ(src->info().frames, 25);
  const DatasetManifest& m = src->info().manifest;
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.bit_depth, 12);
  EXPECT_EQ(m.extra_columns, TestManifest().extra_columns);
  ASSERT_EQ(m.conditions.size(), 2u);
  EXPECT_EQ(m.conditions[0].Get("spot_sigma_px", 0.0), 1.5);
  EXPECT_EQ(m.provenance.at("generator"), "data_test");
  const auto all = ReadAll(*src);
  ASSERT_EQ(all.size(), 25u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const FrameRecord& r = all[i];
    EXPECT_EQ(r.frame.index, written.frames[i].index);
    EXPECT_EQ(r.frame.time_s, written.frames[i].time_s);
    EXPECT_EQ(r.frame.bit_depth, 12);
    ASSERT_EQ(r.frame.image.type(), CV_16UC1);
    EXPECT_EQ(cv::norm(r.frame.image, written.frames[i].image, cv::NORM_INF), 0.0);
    ASSERT_TRUE(r.has_truth);
    ExpectSame(r.truth, written.truths[i]);
    EXPECT_EQ(r.condition, i % 2 ? "b" : "a");
    ASSERT_EQ(r.extras.size(), 3u);
    double q1 = 0.0;
    ASSERT_TRUE(ParseDouble(r.extras[0], q1));
    EXPECT_EQ(q1, 0.1 * static_cast<double>(i));
    EXPECT_EQ(r.extras[2], i % 2 ? "endpoint" : "joint");
  }
  EXPECT_EQ(src->skipped(), 0);
}

INSTANTIATE_TEST_SUITE_P(Writer, RoundTrip, ::testing::Values(false, true));

TEST(DatasetWriter, EightBitFramesWithoutTruth) {
  const std::string dir = FreshDir("eightbit");
  DatasetManifest m;
  m.width_px = 8;
  m.height_px = 4;
  m.bit_depth = 8;
  cv::Mat img(4, 8, CV_8UC1);
  cv::randu(img, 0, 255);
  {
    DatasetWriter w(dir, m);
    vision::ImageFrame f;
    f.image = img;
    w.Append(f, nullptr);
  }
  auto src = OpenFrameSource(dir + "/manifest.yaml");
  FrameRecord r;
  ASSERT_TRUE(src->Next(r));
  EXPECT_FALSE(r.has_truth);
  EXPECT_EQ(r.frame.image.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(r.frame.image, img, cv::NORM_INF), 0.0);
  EXPECT_FALSE(src->Next(r));
}

TEST(DatasetWriter, RejectsMismatchedFramesAndExistingDatasets) {
  const std::string dir = FreshDir("reject");
  DatasetManifest m = TestManifest();
  DatasetWriter w(dir, m);
  Rng rng(1);
  vision::SpotTruth t;
  const auto good = MakeSpotFrame(32, 24, 5, 5, 1, 100, 0, rng, &t);
  const auto wrong = MakeSpotFrame(31, 24, 5, 5, 1, 100, 1, rng, &t);
  EXPECT_THROW(w.Append(wrong, &t, {"1", "2", "joint"}), InputError);
  EXPECT_THROW(w.Append(good, nullptr, {"1", "2", "joint"}), InputError);       // truth required
  EXPECT_THROW(w.Append(good, &t, {"1", "2"}), InputError);                     // extras count
  EXPECT_THROW(w.Append(good, &t, {"1", "2", "a,b"}), InputError);              // not a plain cell
  EXPECT_THROW(w.Append(good, &t, {"1", "2", "joint"}, "nope"), InputError);    // unknown condition
  w.Append(good, &t, {"1", "2", "joint"});
  EXPECT_EQ(w.Finish(), 1);
  EXPECT_THROW(DatasetWriter(dir, m), InputError);  // refuses to overwrite
  DatasetWriter::Params p;
  p.overwrite = true;
  DatasetWriter again(dir, m, p);
  EXPECT_EQ(again.Finish(), 0);
}

// a crash (no Finish, no destructor) leaves a manifest that claims no frame,
// and every row already flushed is readable afterwards
TEST(DatasetWriter, CrashNeverClaimsMissingFrames) {
  const std::string dir = FreshDir("crash");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    DatasetWriter::Params p;
    p.background = false;
    auto* w = new DatasetWriter(dir, TestManifest(), p);  // never destroyed: the "crash"
    Rng rng(3);
    for (int i = 0; i < 7; ++i) {
      vision::SpotTruth t;
      w->Append(MakeSpotFrame(32, 24, 10, 10, 1.5, 500, i, rng, &t), &t, {"0", "0", "joint"});
    }
    std::_Exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const std::string manifest = ReadText(fs::path(dir) / "manifest.yaml");
  EXPECT_NE(manifest.find("complete: false"), std::string::npos);
  EXPECT_NE(manifest.find("frame_count: 0"), std::string::npos);
  // a half-written last row, as a crash in the middle of a write would leave
  {
    std::ofstream csv(fs::path(dir) / "frames.csv", std::ios::app | std::ios::binary);
    csv << "7,0.0056,frames/000007.png,,1,1,10";
  }
  std::vector<std::string> warnings;
  ReadOptions opt;
  opt.warn = [&](const std::string& w) { warnings.push_back(w); };
  auto src = OpenFrameSource(dir, opt);
  const auto all = ReadAll(*src);
  EXPECT_EQ(all.size(), 7u);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("incomplete"), std::string::npos);
  EXPECT_NE(warnings[1].find("cut short"), std::string::npos);
}

TEST(DatasetManifest, ValidationNamesFileAndKey) {
  const DatasetManifest m = TestManifest();
  const std::string good = m.ToYaml();
  EXPECT_NO_THROW(DatasetManifest::FromYaml(good, "x/manifest.yaml"));
  auto message = [](const std::string& text) {
    try {
      DatasetManifest::FromYaml(text, "x/manifest.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(good + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(message(good + "colour: red\n").find("x/manifest.yaml"), std::string::npos);
  std::string v2 = good;
  v2.replace(v2.find("format_version: 1"), 17, "format_version: 2");
  EXPECT_NE(message(v2).find("not supported"), std::string::npos);
  std::string nosize = good;
  nosize.replace(nosize.find("width_px: 32\n"), 13, "");
  EXPECT_NE(message(nosize).find("missing key 'width_px'"), std::string::npos);
  EXPECT_NE(message("format: [").find("not valid YAML"), std::string::npos);
  std::string badnum = good;
  badnum.replace(badnum.find("bit_depth: 12"), 13, "bit_depth: lots");
  EXPECT_NE(message(badnum).find("'bit_depth'"), std::string::npos);
}

TEST(Csv, DoublesRoundTrip) {
  for (double v : {0.0, -0.0, 1.0 / 3.0, 1e-300, 123456789.123456789, -2.5e-7, 0.1 + 0.2}) {
    double back = 1.0;
    ASSERT_TRUE(ParseDouble(FormatDouble(v), back));
    EXPECT_EQ(back, v);
  }
  double x = 0;
  EXPECT_FALSE(ParseDouble("1.5x", x));
  EXPECT_FALSE(ParseDouble("", x));
}

}  // namespace
}  // namespace beamguide::data
