// DatasetWriter + dataset reader: bit-for-bit round trip, crash safety, manifest validation.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <tuple>

#include "beamguide/common/errors.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/data/frame_source.h"
#include "tests/data/test_frames.h"

namespace beamguide::data {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;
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

// (background writer?, frame storage)
class RoundTrip : public ::testing::TestWithParam<std::tuple<bool, FrameStorage>> {};

TEST_P(RoundTrip, PixelsAndTruthComeBackBitForBit) {
  const auto [background, storage] = GetParam();
  const std::string dir =
      FreshDir(std::string("roundtrip") + (background ? "_bg_" : "_fg_") + ToString(storage));
  DatasetWriter::Params p;
  p.background = background;
  DatasetManifest manifest = TestManifest();
  manifest.frame_storage = storage;
  Written written;
  {
    DatasetWriter w(dir, manifest, p);
    written = WriteFrames(w, 25, 7);
    EXPECT_EQ(w.Finish(), 25);
  }
  auto src = OpenFrameSource(dir);
  EXPECT_EQ(src->info().kind, "dataset");
  EXPECT_EQ(src->info().frames, 25);
  const DatasetManifest& m = src->info().manifest;
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.format_version, kFormatVersion);
  EXPECT_EQ(m.frame_storage, storage);
  EXPECT_EQ(m.bit_depth, 12);
  // the storage is what the manifest says, and nothing else
  EXPECT_EQ(fs::exists(fs::path(dir) / "frames.raw"), storage == FrameStorage::kRaw);
  EXPECT_EQ(fs::exists(fs::path(dir) / "frames"), storage == FrameStorage::kPng);
  if (storage == FrameStorage::kRaw) {  // 32-byte header + 25 frames of 32x24 uint16, each with its CRC-32
    EXPECT_EQ(fs::file_size(fs::path(dir) / "frames.raw"), 32u + 25u * (32u * 24u * 2u + 4u));
  }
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
    EXPECT_EQ(r.file, storage == FrameStorage::kRaw ? "frames.raw#" + std::to_string(i)
                                                   : "frames/0000" + std::string(i < 10 ? "0" : "") + std::to_string(i) + ".png");
  }
  EXPECT_EQ(src->skipped(), 0);
}

INSTANTIATE_TEST_SUITE_P(Writer, RoundTrip,
                         ::testing::Combine(::testing::Values(false, true),
                                            ::testing::Values(FrameStorage::kPng, FrameStorage::kRaw)),
                         [](const ::testing::TestParamInfo<RoundTrip::ParamType>& info) {
                           return std::string(std::get<0>(info.param) ? "background_" : "inline_") +
                                  ToString(std::get<1>(info.param));
                         });

// the background writer with a queue smaller than its batch still writes
// every frame, and once finished its thread sleeps instead of spinning
TEST(DatasetWriter, TinyQueueWritesEverythingAndTheFinishedWorkerSleeps) {
  const std::string dir = FreshDir("tiny_queue");
  DatasetWriter::Params p;
  p.queue_frames = 3;
  p.batch_frames = 32;
  DatasetManifest m = TestManifest();
  m.frame_storage = FrameStorage::kRaw;
  DatasetWriter w(dir, m, p);
  const Written written = WriteFrames(w, 40, 5);
  EXPECT_EQ(w.Finish(), 40);
  const auto all = ReadAll(*OpenFrameSource(dir));
  ASSERT_EQ(all.size(), 40u);
  EXPECT_EQ(cv::norm(all[39].frame.image, written.frames[39].image, cv::NORM_INF), 0.0);
  // the writer (and its thread) still alive: 300 ms of wall, next to no CPU
  auto cpu_s = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  const double before = cpu_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LT(cpu_s() - before, 0.1);
}

// raw frames are little-endian uint16 after a 32-byte header, whatever the host
TEST(RawFrames, ByteLayoutIsDocumented) {
  const std::string dir = FreshDir("raw_layout");
  DatasetManifest m;
  m.width_px = 3;
  m.height_px = 2;
  m.bit_depth = 12;
  m.frame_storage = FrameStorage::kRaw;
  cv::Mat img = (cv::Mat_<std::uint16_t>(2, 3) << 0x0102, 0x0304, 0x0fff, 0, 1, 0x0a0b);
  {
    DatasetWriter w(dir, m);
    vision::ImageFrame f;
    f.image = img;
    w.Append(f, nullptr);
    w.Append(f, nullptr);
  }
  const std::string bytes = ReadText(fs::path(dir) / "frames.raw");
  ASSERT_EQ(bytes.size(), 32u + 2u * (12u + 4u));  // each frame and its CRC-32
  EXPECT_EQ(bytes.substr(0, 8), "BGRAWFR2");
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
    return v;
  };
  EXPECT_EQ(u32(8), 3u);   // width_px
  EXPECT_EQ(u32(12), 2u);  // height_px
  EXPECT_EQ(u32(16), 2u);  // bytes per pixel
  EXPECT_EQ(u32(20), 12u); // bit depth
  EXPECT_EQ(static_cast<unsigned char>(bytes[32]), 0x02);  // pixel (0,0) = 0x0102, low byte first
  EXPECT_EQ(static_cast<unsigned char>(bytes[33]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(bytes[32 + 10]), 0x0b);  // pixel (2,1) = 0x0a0b
  EXPECT_EQ(u32(24), 4u);  // trailer bytes: the CRC-32
  EXPECT_EQ(bytes.substr(32, 16), bytes.substr(48, 16));
  // zlib's CRC-32 of the 12 stored bytes, computed by hand: reflected polynomial 0xEDB88320
  std::uint32_t crc = 0xffffffffu;
  for (int i = 0; i < 12; ++i) {
    crc ^= static_cast<unsigned char>(bytes[32 + i]);
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  EXPECT_EQ(u32(44), crc ^ 0xffffffffu);
  const std::string csv = ReadText(fs::path(dir) / "frames.csv");
  EXPECT_NE(csv.find("\n0,0,frames.raw#0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n0,0,frames.raw#1,"), std::string::npos) << csv;
  auto all = ReadAll(*OpenFrameSource(dir));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(cv::norm(all[1].frame.image, img, cv::NORM_INF), 0.0);
}

TEST(RawFrames, EightBitFramesTakeOneBytePerPixel) {
  const std::string dir = FreshDir("raw_eightbit");
  DatasetManifest m;
  m.width_px = 8;
  m.height_px = 4;
  m.bit_depth = 8;
  m.frame_storage = FrameStorage::kRaw;
  cv::Mat img(4, 8, CV_8UC1);
  cv::randu(img, 0, 255);
  {
    DatasetWriter w(dir, m);
    vision::ImageFrame f;
    f.image = img(cv::Rect(0, 0, 8, 4)).clone();
    w.Append(f, nullptr);
  }
  EXPECT_EQ(fs::file_size(fs::path(dir) / "frames.raw"), 32u + 32u + 4u);
  FrameRecord r;
  auto src = OpenFrameSource(dir);
  ASSERT_TRUE(src->Next(r));
  EXPECT_EQ(r.frame.image.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(r.frame.image, img, cv::NORM_INF), 0.0);
}

// a crash in the middle of a raw frame: the torn tail of frames.raw and the
// half row are never claimed; the whole frames before them read back
TEST(RawFrames, CrashLeavesATornTailThatNoRowClaims) {
  const std::string dir = FreshDir("raw_crash");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    DatasetWriter::Params p;
    p.background = false;
    DatasetManifest m = TestManifest();
    m.frame_storage = FrameStorage::kRaw;
    auto* w = new DatasetWriter(dir, m, p);  // never destroyed: the "crash"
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
  EXPECT_NE(ReadText(fs::path(dir) / "manifest.yaml").find("frame_count: 0"), std::string::npos);
  EXPECT_EQ(fs::file_size(fs::path(dir) / "frames.raw"), 32u + 7u * (32u * 24u * 2u + 4u));
  {  // frame 7 was being written: half its pixels, a third of its row
    std::ofstream raw(fs::path(dir) / "frames.raw", std::ios::app | std::ios::binary);
    raw << std::string(700, 'x');
    std::ofstream csv(fs::path(dir) / "frames.csv", std::ios::app | std::ios::binary);
    csv << "7,0.0056,frames.raw#7,,1,1,10";
  }
  std::vector<std::string> warnings;
  ReadOptions opt;
  opt.warn = [&](const std::string& w) { warnings.push_back(w); };
  const auto all = ReadAll(*OpenFrameSource(dir, opt));
  ASSERT_EQ(all.size(), 7u);
  EXPECT_EQ(all[6].file, "frames.raw#6");
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[1].find("cut short"), std::string::npos);
}

// a complete raw dataset whose frames.raw lost its end, or whose rows point
// where no frame is: each an InputError naming the file, the line and the frame
class RawDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir(std::string("raw_damage_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    DatasetManifest m = TestManifest();
    m.frame_storage = FrameStorage::kRaw;
    DatasetWriter w(dir_, m);
    WriteFrames(w, 6, 11);
    ASSERT_EQ(w.Finish(), 6);
    csv_ = ReadText(fs::path(dir_) / "frames.csv");
  }
  std::string Error(bool skip = false, std::vector<std::string>* warnings = nullptr, std::size_t* frames = nullptr) {
    ReadOptions opt;
    opt.skip_bad_frames = skip;
    opt.warn = [warnings](const std::string& w) {
      if (warnings) warnings->push_back(w);
    };
    try {
      auto all = ReadAll(*OpenFrameSource(dir_, opt));
      if (frames) *frames = all.size();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  void ReplaceInCsv(const std::string& from, const std::string& to) {
    std::string t = csv_;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(fs::path(dir_) / "frames.csv", std::ios::binary | std::ios::trunc) << t;
  }
  std::string dir_, csv_;
};

TEST_F(RawDamage, TruncatedContainerNamesFileLineAndFrame) {
  // frames 0..3 whole, frame 4 cut in half, frame 5 gone
  fs::resize_file(fs::path(dir_) / "frames.raw", 32 + 4 * (32 * 24 * 2 + 4) + 700);
  const std::string e = Error();
  EXPECT_NE(e.find("frames.raw (" + dir_ + "/frames.csv line 6): frame 4 is cut short (a torn write): the file holds 4 whole frames"),
            std::string::npos) << e;
  std::vector<std::string> warnings;
  std::size_t frames = 0;
  EXPECT_EQ(Error(true, &warnings, &frames), "no error");
  EXPECT_EQ(frames, 4u);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("frame 4 is cut short"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("line 7): frame 5 is past the end"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[1].find("(skipped)"), std::string::npos);
}

// one flipped bit inside frame 3 (or in its stored checksum): the frame is named, the others read
TEST_F(RawDamage, AFlippedBitIsFoundAndNamesTheFrame) {
  const std::int64_t stride = 32 * 24 * 2 + 4;
  for (const std::int64_t at : {32 + 3 * stride + 777, 32 + 3 * stride + stride - 2}) {
    SetUp();
    {
      std::fstream f(fs::path(dir_) / "frames.raw", std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(at);
      const char c = static_cast<char>(f.get());
      f.seekp(at);
      f.put(static_cast<char>(c ^ 0x10));
    }
    const std::string e = Error();
    EXPECT_NE(e.find("frames.raw (" + dir_ + "/frames.csv line 5): frame 3 is damaged: stored CRC-32 "),
              std::string::npos) << e;
    EXPECT_NE(e.find("a flipped bit"), std::string::npos) << e;
    std::vector<std::string> warnings;
    std::size_t frames = 0;
    EXPECT_EQ(Error(true, &warnings, &frames), "no error");
    EXPECT_EQ(frames, 5u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("frame 3 is damaged"), std::string::npos) << warnings[0];
  }
}

// a version-1 container (no checksums; what a frozen benchmark keeps) still reads, bit for bit
TEST(RawContainer, VersionOneStillReadsBitForBit) {
  const std::string dir = FreshDir("raw_version1");
  DatasetManifest m = TestManifest();
  m.frame_storage = FrameStorage::kRaw;
  DatasetWriter::Params p;
  p.raw_container_version = 1;
  Written written;
  {
    DatasetWriter w(dir, m, p);
    written = WriteFrames(w, 4, 5);
  }
  const std::string bytes = ReadText(fs::path(dir) / "frames.raw");
  EXPECT_EQ(bytes.substr(0, 8), "BGRAWFR1");
  EXPECT_EQ(bytes.size(), 32u + 4u * 32u * 24u * 2u);
  const auto all = ReadAll(*OpenFrameSource(dir));
  ASSERT_EQ(all.size(), 4u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(cv::norm(all[i].frame.image, written.frames[i].image, cv::NORM_INF), 0.0) << i;
  }
  p.raw_container_version = 3;
  EXPECT_THROW(DatasetWriter(dir + "/v3", m, p), ConfigError);
  // a later version this build does not know is named as such
  std::string later = bytes;
  later[7] = '9';
  std::ofstream(fs::path(dir) / "frames.raw", std::ios::binary | std::ios::trunc) << later;
  try {
    ReadAll(*OpenFrameSource(dir));
    ADD_FAILURE() << "read a version-9 container";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("of a version this build does not read (magic BGRAWFR9"), std::string::npos)
        << e.what();
  }
}

TEST_F(RawDamage, ImpossibleFrameIndexNamesTheLine) {
  ReplaceInCsv("frames.raw#3,", "frames.raw#999,");
  EXPECT_NE(Error().find("frames.csv line 5): frame 999 is past the end: the file holds 6 whole frames"), std::string::npos)
      << Error();
  for (const char* bad : {"frames.raw#-1,", "frames.raw#x,", "frames.raw,", "frames.raw#,"}) {
    ReplaceInCsv("frames.raw#3,", bad);
    const std::string e = Error();
    EXPECT_NE(e.find("frames.csv line 5: file '" + std::string(bad).substr(0, std::strlen(bad) - 1) +
                     "' does not name a frame of a raw container"),
              std::string::npos) << e;
  }
  ReplaceInCsv("frames.raw#3,", "../frames.raw#3,");
  EXPECT_NE(Error().find("line 5: file '../frames.raw' points outside the dataset folder"), std::string::npos) << Error();
  ReplaceInCsv("frames.raw#3,", "other.raw#3,");
  EXPECT_NE(Error().find("line 5: frame file " + dir_ + "/other.raw is missing"), std::string::npos) << Error();
}

// 2^61 * 1536 bytes wraps to offset 0 in 64 bits: the slot must be past the end, not frame 0
TEST_F(RawDamage, HugeFrameIndexIsPastTheEndNotAWrappedOffset) {
  for (const std::string slot : {"2305843009213693952", "6004799503160661", "9223372036854775807"}) {
    ReplaceInCsv("frames.raw#3,", "frames.raw#" + slot + ",");
    const std::string e = Error();
    EXPECT_NE(e.find("frames.raw (" + dir_ + "/frames.csv line 5): frame " + slot +
                     " is past the end: the file holds 6 whole frames"),
              std::string::npos) << e;
  }
}

TEST_F(RawDamage, ContainerThatIsNotOursOrOfAnotherSize) {
  {
    std::fstream f(fs::path(dir_) / "frames.raw", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);
    f.put(static_cast<char>(31));  // width 31, the manifest says 32
  }
  EXPECT_NE(Error().find("frames.raw: header says 31x24, 2 bytes per pixel, bit depth 12; the manifest says 32x24"),
            std::string::npos) << Error();
  std::ofstream(fs::path(dir_) / "frames.raw", std::ios::binary | std::ios::trunc) << "PNG junk";
  EXPECT_NE(Error().find("frames.raw: shorter than its 32-byte header"), std::string::npos) << Error();
  std::ofstream(fs::path(dir_) / "frames.raw", std::ios::binary | std::ios::trunc) << std::string(64, 'j');
  EXPECT_NE(Error().find("frames.raw: not a raw frame container (bad magic)"), std::string::npos) << Error();
}

// version 1 datasets (no frame_storage key: always PNG) still read, bit for bit
TEST(DatasetManifest, VersionOnePngDatasetsStillRead) {
  const std::string dir = FreshDir("version1");
  Written written;
  {
    DatasetWriter w(dir, TestManifest());
    written = WriteFrames(w, 5, 2);
  }
  std::string manifest = ReadText(fs::path(dir) / "manifest.yaml");
  manifest.replace(manifest.find("format_version: 2"), 17, "format_version: 1");
  manifest.replace(manifest.find("frame_storage: png\n"), 19, "");
  std::ofstream(fs::path(dir) / "manifest.yaml", std::ios::binary | std::ios::trunc) << manifest;
  auto src = OpenFrameSource(dir);
  EXPECT_EQ(src->info().manifest.format_version, 1);
  EXPECT_EQ(src->info().manifest.frame_storage, FrameStorage::kPng);
  const auto all = ReadAll(*src);
  ASSERT_EQ(all.size(), 5u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(cv::norm(all[i].frame.image, written.frames[i].image, cv::NORM_INF), 0.0);
    ExpectSame(all[i].truth, written.truths[i]);
  }
}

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
  EXPECT_THROW(w.Append(good, &t, {"1", "2", "a\nb"}), InputError);             // a line break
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

// the error reading `text` as x/manifest.yaml gives, or "no error"
std::string ManifestError(const std::string& text) {
  try {
    DatasetManifest::FromYaml(text, "x/manifest.yaml");
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(DatasetManifest, ValidationNamesFileAndKey) {
  const DatasetManifest m = TestManifest();
  const std::string good = m.ToYaml();
  EXPECT_NO_THROW(DatasetManifest::FromYaml(good, "x/manifest.yaml"));
  const auto message = ManifestError;
  EXPECT_NE(message(good + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(message(good + "colour: red\n").find("x/manifest.yaml"), std::string::npos);
  std::string v3 = good;
  v3.replace(v3.find("format_version: 2"), 17, "format_version: 3");
  EXPECT_NE(message(v3).find("format_version 3 is not supported (this build reads 1 to 2)"), std::string::npos);
  std::string v1_raw = good;
  v1_raw.replace(v1_raw.find("format_version: 2"), 17, "format_version: 1");
  EXPECT_NE(message(v1_raw).find("key 'frame_storage' needs format_version 2"), std::string::npos);
  std::string no_storage = good;
  no_storage.replace(no_storage.find("frame_storage: png\n"), 19, "");
  EXPECT_NE(message(no_storage).find("missing key 'frame_storage'"), std::string::npos);
  std::string tape = good;
  tape.replace(tape.find("frame_storage: png"), 18, "frame_storage: tape");
  EXPECT_NE(message(tape).find("x/manifest.yaml: key 'frame_storage' must be png or raw (got 'tape')"), std::string::npos)
      << message(tape);
  std::string nosize = good;
  nosize.replace(nosize.find("width_px: 32\n"), 13, "");
  EXPECT_NE(message(nosize).find("missing key 'width_px'"), std::string::npos);
  EXPECT_NE(message("format: [").find("not valid YAML"), std::string::npos);
  std::string badnum = good;
  badnum.replace(badnum.find("bit_depth: 12"), 13, "bit_depth: lots");
  EXPECT_NE(message(badnum).find("'bit_depth'"), std::string::npos);
  // sizes beyond what any reader allocates (width * height would overflow an int)
  for (const auto& [w, h] : {std::pair<int, int>{2147483647, 24}, {32, 100000}, {16384, 16384}}) {
    std::string huge = good;
    huge.replace(huge.find("width_px: 32\n"), 13, "width_px: " + std::to_string(w) + "\n");
    huge.replace(huge.find("height_px: 24\n"), 14, "height_px: " + std::to_string(h) + "\n");
    EXPECT_NE(message(huge).find("x/manifest.yaml: width_px x height_px is " + std::to_string(w) + "x" +
                                 std::to_string(h) + ", beyond the supported 16384 px a side and 67108864 pixels"),
              std::string::npos) << message(huge);
  }
}

// found by fuzzing: a key that is a map was a yaml-cpp conversion error (an
// internal error), and a provenance key that is not UTF-8 was written back
// unquoted by export, so it did not read back the same
TEST(DatasetManifest, KeysAndStringsMustBeCleanText) {
  const std::string good = TestManifest().ToYaml();
  const auto message = ManifestError;
  EXPECT_NE(message(good + "{a: 1}: 2\n").find("x/manifest.yaml: a key must be a plain text"), std::string::npos)
      << message(good + "{a: 1}: 2\n");
  const std::string with_prov = good.substr(0, good.find("provenance:"));
  const std::string tail = "frame_count: 0\ncomplete: false\n";
  EXPECT_NE(message(with_prov + "provenance: {[a]: b}\n" + tail).find("a provenance key must be a plain text"),
            std::string::npos);
  EXPECT_NE(message(with_prov + "provenance: {a: [b]}\n" + tail).find("a provenance value must be a plain text"),
            std::string::npos);
  EXPECT_NE(message(with_prov + "provenance: {\"\xff\xfe\": b}\n" + tail).find("is not UTF-8"), std::string::npos)
      << message(with_prov + "provenance: {\"\xff\xfe\": b}\n" + tail);
  EXPECT_NE(message(with_prov + "provenance: {a: \"b\\x1fc\"}\n" + tail).find("a control character"),
            std::string::npos);
  EXPECT_EQ(message(with_prov + "provenance: {generator: \"r\xc3\xa9sum\xc3\xa9 \xe2\x82\xac\"}\n" + tail), "no error");
}

TEST(Csv, QuotedCellsPerRfc4180) {
  std::vector<std::string> cells;
  ASSERT_TRUE(SplitCsvLine("a,\"b, c\",\"say \"\"hi\"\"\",,\"\"", cells));
  EXPECT_EQ(cells, (std::vector<std::string>{"a", "b, c", "say \"hi\"", "", ""}));
  ASSERT_TRUE(SplitCsvLine("", cells));
  EXPECT_EQ(cells, std::vector<std::string>{""});
  ASSERT_TRUE(SplitCsvLine("x,", cells));
  EXPECT_EQ(cells, (std::vector<std::string>{"x", ""}));
  EXPECT_FALSE(SplitCsvLine("a,\"open", cells));         // never closed
  EXPECT_FALSE(SplitCsvLine("a,\"closed\"junk,b", cells));  // text after the closing quote
  for (const std::string text : {"plain", "a,b", "\"", "say \"hi\", then", ",", ""}) {
    ASSERT_TRUE(SplitCsvLine(CsvCell(text) + ",z", cells)) << text;
    EXPECT_EQ(cells, (std::vector<std::string>{text, "z"}));
  }
  EXPECT_EQ(CsvCell("plain"), "plain");
  EXPECT_EQ(CsvCell("a,\"b\""), "\"a,\"\"b\"\"\"");
  // bench.csv: a condition id from a dataset's manifest is free text
  BenchResult r;
  r.detector = "cog";
  r.condition.id = "dim, \"far\"";
  const std::string table = BenchTable({r}, false);
  const std::string row = table.substr(table.find('\n') + 1, table.rfind('\n') - table.find('\n') - 1);
  ASSERT_TRUE(SplitCsvLine(row, cells)) << row;
  EXPECT_EQ(cells.size(), 12u) << row;
  EXPECT_EQ(cells[1], r.condition.id);
}

// condition ids and extra values with commas and quotes are quoted in frames.csv and read back
TEST(DatasetWriter, CommasAndQuotesInCellsRoundTrip) {
  const std::string dir = FreshDir("quoted_cells");
  DatasetManifest m = TestManifest();
  m.conditions = {{"spot 1.5, \"bright\"", {{"signal_e", 1000.0}}}};
  DatasetWriter w(dir, m);
  Rng rng(3);
  vision::SpotTruth t;
  w.Append(MakeSpotFrame(32, 24, 5, 5, 1, 100, 0, rng, &t), &t, {"1", "2", "endpoint, \"tuned\""}, m.conditions[0].id);
  ASSERT_EQ(w.Finish(), 1);
  EXPECT_NE(ReadText(fs::path(dir) / "frames.csv").find(",\"spot 1.5, \"\"bright\"\"\","), std::string::npos);
  const auto back = ReadAll(*OpenFrameSource(dir));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].condition, m.conditions[0].id);
  EXPECT_EQ(back[0].extras, (std::vector<std::string>{"1", "2", "endpoint, \"tuned\""}));
  std::string csv = ReadText(fs::path(dir) / "frames.csv");
  csv.erase(csv.rfind('"'), 1);  // the last cell's closing quote
  WriteText(fs::path(dir) / "frames.csv", csv);
  try {
    ReadAll(*OpenFrameSource(dir));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.csv line 2: a quoted cell is not closed"), std::string::npos) << e.what();
  }
}

TEST(Csv, DoublesRoundTrip) {
  for (double v : {0.0, -0.0, 1.0 / 3.0, 1e-300, 123456789.123456789, -2.5e-7, 0.1 + 0.2}) {
    double back = 1.0;
    ASSERT_TRUE(ParseDouble(FormatDouble(v), back));
    EXPECT_EQ(back, v);
  }
  // the text is printf's: the first of %.15g, %.16g, %.17g that reads back exactly
  Rng rng(9);
  for (int i = 0; i < 20000; ++i) {
    const double v = (rng.Uniform() - 0.5) * std::pow(10.0, static_cast<int>(rng.Uniform() * 40.0) - 20);
    char ref[32];
    for (int p = 15; p <= 17; ++p) {
      std::snprintf(ref, sizeof(ref), "%.*g", p, v);
      if (std::strtod(ref, nullptr) == v) break;
    }
    ASSERT_EQ(FormatDouble(v), ref);
  }
  EXPECT_EQ(FormatDouble(100000.0), "100000");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(1e-05), "1e-05");
  EXPECT_EQ(FormatDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
  double x = 0;
  EXPECT_FALSE(ParseDouble("1.5x", x));
  EXPECT_FALSE(ParseDouble("", x));
}

}  // namespace
}  // namespace beamguide::data
