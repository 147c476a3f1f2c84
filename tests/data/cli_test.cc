// Command-level tests of `beamguide record / replay / bench`: exit codes, error
// messages, nothing already written lost, record -> replay bit for bit, and
// the benchmark table reproducible with the same seed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "beamguide/data/bench_runner.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "tests/data/cli_run.h"
#include "tests/data/test_frames.h"
#include "beamguide/vision/accuracy_stats.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::data {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;


using testing::Cli;
using testing::Result;

const char* kSmallSweep =
    "seed: 4\n"
    "frames_per_condition: 12\n"
    "range_px: 6\n"
    "renderer: {camera: {width_px: 48, height_px: 40}, hot_pixel_fraction: 0.002}\n"
    "sweep: {spot_sigma_px: [1.2, 2.0], signal_e: [800, 5000], background_e_per_px: [10], read_noise_e: [4]}\n";

// renders frames in process (the "loop"), computes the cog statistics there,
// records them with DatasetWriter, and replays the dataset with the CLI
TEST(Cli, RecordThenReplayBitForBitWithTheLoopsStatistics) {
  const std::string dir = FreshDir("cli_record");
  const std::string ds = dir + "/run.dataset";
  sim::CameraRenderer::Params rp;
  rp.camera.width_px = 64;
  rp.camera.height_px = 48;
  const sim::CameraRenderer renderer(rp);
  const vision::CameraModel camera(rp.camera);
  auto cog = vision::MakeSpotDetector("cog", camera);
  DatasetManifest m;
  m.width_px = 64;
  m.height_px = 48;
  m.bit_depth = rp.bit_depth;
  m.camera = rp.camera;
  m.gain_e_per_adu = rp.gain_e_per_adu;
  m.black_level_adu = rp.black_level_adu;
  m.read_noise_e = rp.read_noise_e;
  m.has_truth = true;
  m.extra_columns = {"theta1_rad", "mode"};
  vision::AccuracyStats loop_stats;
  std::vector<sim::CameraRender> rendered;
  {
    DatasetWriter w(ds, m);
    Rng rng(21);
    YAML::Node config;
    config["gain_e_per_adu"] = rp.gain_e_per_adu;
    config["offset_adu"] = rp.black_level_adu;
    config["read_noise_e"] = rp.read_noise_e;
    auto det = vision::MakeSpotDetector("cog", config, camera);
    for (int i = 0; i < 30; ++i) {
      sim::BeamHit a, b;
      a.beam_on = a.hit = a.on_active_area = i % 10 != 9;  // some frames without the beam
      a.x_D_m = 1e-4 * (i - 15);
      a.y_D_m = -0.7e-4 * (i - 15);
      b = a;
      b.x_D_m += 2e-5;
      sim::CameraRender r = renderer.Render(a, b, i, 0.0008 * i, rng);
      loop_stats.Add(det->Detect(r.frame), r.truth);
      w.Append(r.frame, &r.truth, {FormatDouble(0.01 * i), i % 2 ? "endpoint" : "joint"});
      rendered.push_back(std::move(r));
    }
  }
  // pixels and truth back bit for bit
  auto src = OpenFrameSource(ds);
  const auto back = ReadAll(*src);
  ASSERT_EQ(back.size(), rendered.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(cv::norm(back[i].frame.image, rendered[i].frame.image, cv::NORM_INF), 0.0);
    EXPECT_EQ(back[i].truth.u_px, rendered[i].truth.u_px);
    EXPECT_EQ(back[i].truth.v_px, rendered[i].truth.v_px);
    EXPECT_EQ(back[i].truth.x_m, rendered[i].truth.x_m);
    EXPECT_EQ(back[i].truth.signal_e, rendered[i].truth.signal_e);
    EXPECT_EQ(back[i].truth.beam_on, rendered[i].truth.beam_on);
    EXPECT_EQ(back[i].frame.time_s, rendered[i].frame.time_s);
  }
  // the replay's statistics are the loop's
  const Result r = Cli("replay '" + ds + "' --detector cog --out '" + dir + "/replay' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(dir + "/replay/stats.json"));
  const auto s = loop_stats.summary();
  EXPECT_EQ(j["frames"].get<std::int64_t>(), 30);
  EXPECT_EQ(j["with_spot"].get<std::int64_t>(), s.with_spot);
  EXPECT_EQ(j["detected"].get<std::int64_t>(), s.detected);
  EXPECT_EQ(j["false_detections"].get<std::int64_t>(), s.false_detections);
  EXPECT_EQ(j["rmse_px"].get<double>(), s.rmse_px);
  EXPECT_EQ(j["bias_u_px"].get<double>(), s.bias_u_px);
  const std::string det = ReadText(dir + "/replay/detections.csv");
  EXPECT_EQ(det.substr(0, det.find('\n')),
            "frame,file,found,u_px,v_px,sigma_u_px,sigma_v_px,signal,status,scale_px,binning,d_major_px,d_minor_px,"
            "orientation_rad");
  EXPECT_EQ(std::count(det.begin(), det.end(), '\n'), 31);
  // the endpoint follower fed with the replayed detections
  const Result f = Cli("replay '" + ds + "' --out '" + dir + "/follow' --quiet --follower --theta2-deg 80");
  ASSERT_EQ(f.code, 0) << f.err;
  const std::string log = ReadText(dir + "/follow/follower.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 31);
  EXPECT_EQ(log.substr(0, 24), "frame,time_s,offset_vali");
  EXPECT_NE(f.out.find("time base: file timestamps"), std::string::npos) << f.out;
  EXPECT_EQ(Cli("replay '" + ds + "' --follower --quiet").code, 2);  // needs --out
}

TEST(Cli, RecordWritesADatasetAndRefusesToOverwriteIt) {
  const std::string dir = FreshDir("cli_rec");
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  Result r = Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto src = OpenFrameSource(dir + "/ds");
  EXPECT_EQ(src->info().manifest.conditions.size(), 4u);
  EXPECT_EQ(ReadAll(*src).size(), 48u);
  const std::string before = ReadText(dir + "/ds/frames.csv");
  r = Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds' --seed 9");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("already holds a dataset"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(dir + "/ds/frames.csv"), before);  // nothing lost
  // the same seed renders the same bytes
  r = Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds2'");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(ReadText(dir + "/ds2/frames.csv"), before);
  EXPECT_EQ(ReadText(dir + "/ds2/frames/000017.png"), ReadText(dir + "/ds/frames/000017.png"));
  // a bad scenario key is a configuration error
  WriteText(dir + "/bad.yaml", std::string(kSmallSweep) + "colour: red\n");
  r = Cli("record --scenario '" + dir + "/bad.yaml' --out '" + dir + "/ds3'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
}

// every column but the timings is the same for the same seed, whatever the thread count
std::string WithoutTimings(const std::string& csv) {
  std::stringstream in(csv), out;
  for (std::string line; std::getline(in, line);) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out << line << "\n";
  }
  return out.str();
}

// every frame of two datasets equal: pixels bit for bit, truth, condition, extras, index, time
void ExpectSameFrames(const std::string& a, const std::string& b, std::size_t every = 1) {
  const auto fa = ReadAll(*OpenFrameSource(a));
  const auto fb = ReadAll(*OpenFrameSource(b));
  ASSERT_EQ(fb.size(), (fa.size() + every - 1) / every) << a << " vs " << b;
  for (std::size_t j = 0; j < fb.size(); ++j) {
    const FrameRecord& x = fa[j * every];
    const FrameRecord& y = fb[j];
    ASSERT_EQ(x.frame.image.type(), y.frame.image.type());
    EXPECT_EQ(cv::norm(x.frame.image, y.frame.image, cv::NORM_INF), 0.0) << "frame " << j;
    EXPECT_EQ(x.frame.index, y.frame.index);
    EXPECT_EQ(x.frame.time_s, y.frame.time_s);
    EXPECT_EQ(x.truth.u_px, y.truth.u_px);
    EXPECT_EQ(x.truth.v_px, y.truth.v_px);
    EXPECT_EQ(x.truth.signal_e, y.truth.signal_e);
    EXPECT_EQ(x.truth.beam_on, y.truth.beam_on);
    EXPECT_EQ(x.condition, y.condition);
    EXPECT_EQ(x.extras, y.extras);
  }
}

// the sweep's conditions render in parallel: the same bytes for 1 and 2 threads,
// the same frames in raw and PNG storage, and bench --synthetic sees what record wrote
TEST(Cli, RecordRendersTheSameBytesOnAnyThreadCountAndStorage) {
  const std::string dir = FreshDir("cli_rec_threads_" + std::to_string(::getpid()));
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  const std::string base = "record --scenario '" + dir + "/sweep.yaml' --out '" + dir;
  ASSERT_EQ(Cli(base + "/raw1' --format raw --threads 1").code, 0);
  const Result r2 = Cli(base + "/raw2' --format raw --threads 2");
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_NE(r2.out.find("record: 48 frames in"), std::string::npos) << r2.out;
  ASSERT_EQ(Cli(base + "/png1' --format png --threads 1").code, 0);
  EXPECT_EQ(ReadText(dir + "/raw1/frames.raw"), ReadText(dir + "/raw2/frames.raw"));
  EXPECT_EQ(ReadText(dir + "/raw1/frames.csv"), ReadText(dir + "/raw2/frames.csv"));
  EXPECT_EQ(fs::file_size(dir + "/raw1/frames.raw"), 32u + 48u * (48u * 40u * 2u + 4u));  // each frame and its CRC-32
  const auto m = OpenFrameSource(dir + "/raw1")->info().manifest;
  EXPECT_EQ(m.frame_storage, FrameStorage::kRaw);
  EXPECT_EQ(m.format_version, 2);
  ExpectSameFrames(dir + "/raw1", dir + "/png1");
  // raw -> PNG for other tools: the same frames, and the same frames.csv as a PNG recording
  const Result e = Cli("export '" + dir + "/raw2' --out '" + dir + "/exported'");
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("export: 48 frames from dataset"), std::string::npos) << e.out;
  EXPECT_EQ(ReadText(dir + "/exported/frames.csv"), ReadText(dir + "/png1/frames.csv"));
  EXPECT_FALSE(cv::imread(dir + "/exported/frames/000047.png", cv::IMREAD_UNCHANGED).empty());
  ExpectSameFrames(dir + "/raw2", dir + "/exported");
  // and back to raw: byte for byte the recorded container
  ASSERT_EQ(Cli("export '" + dir + "/exported' --format raw --out '" + dir + "/back'").code, 0);
  EXPECT_EQ(ReadText(dir + "/back/frames.raw"), ReadText(dir + "/raw1/frames.raw"));
  // an interrupted recording (its writer never closed: complete: false) is
  // copied with what it holds, and the copy says it is not complete
  {
    std::string manifest = ReadText(dir + "/raw1/manifest.yaml");
    const auto at = manifest.find("complete: true");
    ASSERT_NE(at, std::string::npos);
    manifest.replace(at, 14, "complete: false");
    WriteText(dir + "/raw1/manifest.yaml", manifest);
    const Result cut = Cli("export '" + dir + "/raw1' --out '" + dir + "/cut_copy'");
    ASSERT_EQ(cut.code, 0) << cut.err;
    EXPECT_NE(cut.err.find("was not finished by its writer"), std::string::npos) << cut.err;
    const std::string copied = ReadText(dir + "/cut_copy/manifest.yaml");
    EXPECT_NE(copied.find("complete: false"), std::string::npos) << copied;
    EXPECT_NE(copied.find("source_incomplete"), std::string::npos) << copied;
    EXPECT_NE(copied.find("stopped after 48 readable frames"), std::string::npos) << copied;
    manifest.replace(at, 15, "complete: true");
    WriteText(dir + "/raw1/manifest.yaml", manifest);
  }
  Result self = Cli("export '" + dir + "/raw2' --out '" + dir + "/raw2' --overwrite");
  EXPECT_EQ(self.code, 2);
  EXPECT_NE(self.err.find("is the source folder"), std::string::npos) << self.err;
  EXPECT_EQ(Cli("export '" + dir + "/raw2' --out '" + dir + "/png1'").code, 3);  // holds a dataset
  EXPECT_EQ(Cli("export '" + dir + "/raw2' --out '" + dir + "/x' --format jpeg").code, 2);
  EXPECT_EQ(Cli(base + "/y' --format tiff").code, 2);
  // bench renders the same sweep in memory: its table is the recorded dataset's
  const std::string opts = " --detectors cog,gauss-mle --no-plots --quiet --threads 2 --out '" + dir;
  ASSERT_EQ(Cli("bench --synthetic '" + dir + "/sweep.yaml'" + opts + "/bs'").code, 0);
  ASSERT_EQ(Cli("bench --dataset '" + dir + "/raw1'" + opts + "/bd'").code, 0);
  EXPECT_EQ(WithoutTimings(ReadText(dir + "/bs/bench.csv")), WithoutTimings(ReadText(dir + "/bd/bench.csv")));
}

// run --record: raw frames by default, PNG on request, every N-th frame; the
// same seed records the same frames whatever the storage
TEST(Cli, RunRecordsRawByDefaultPngOnRequestAndEveryNthFrame) {
  const std::string dir = FreshDir("cli_run_record_" + std::to_string(::getpid()));
  const std::string run = std::string("run '") + BEAMGUIDE_SOURCE_DIR +
                          "/sim/loop/scenarios/impulse_endpoint.yaml' --set duration_s=0.2 --no-plots --quiet --out '" +
                          dir + "/run' ";
  Result r = Cli(run + "--record '" + dir + "/raw'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto raw = OpenFrameSource(dir + "/raw");
  EXPECT_EQ(raw->info().manifest.frame_storage, FrameStorage::kRaw);
  EXPECT_EQ(raw->info().manifest.extra_columns,
            (std::vector<std::string>{"theta1_rad", "theta2_rad", "beam_x_m", "beam_y_m", "mode"}));
  EXPECT_EQ(raw->info().frames, 250);  // 0.2 s of 0.8 ms frames
  r = Cli(run + "--record '" + dir + "/png3' --record-format png --record-every 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("recorded 84 frames"), std::string::npos) << r.err;
  EXPECT_EQ(OpenFrameSource(dir + "/png3")->info().manifest.frame_storage, FrameStorage::kPng);
  ExpectSameFrames(dir + "/raw", dir + "/png3", 3);
  // the replay of either storage gives the same detections
  ASSERT_EQ(Cli("replay '" + dir + "/raw' --out '" + dir + "/rep_raw' --quiet").code, 0);
  ASSERT_EQ(Cli("export '" + dir + "/raw' --out '" + dir + "/png'").code, 0);
  ASSERT_EQ(Cli("replay '" + dir + "/png' --out '" + dir + "/rep_png' --quiet").code, 0);
  const std::string det_raw = ReadText(dir + "/rep_raw/detections.csv");
  std::string det_png = ReadText(dir + "/rep_png/detections.csv");
  for (std::size_t at; (at = det_png.find("frames/")) != std::string::npos;) {  // only the file cells differ
    const std::size_t end = det_png.find(',', at);
    det_png.replace(at, end - at, "frames.raw#" + std::to_string(std::stoll(det_png.substr(at + 7, 6))));
  }
  EXPECT_EQ(det_raw, det_png);
  // bad options are configuration errors
  r = Cli(run + "--record '" + dir + "/bad' --record-format jpeg");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--record-format must be png or raw (got 'jpeg')"), std::string::npos) << r.err;
  r = Cli(run + "--record '" + dir + "/bad' --record-every 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--record-every must be >= 1"), std::string::npos) << r.err;
}

// a raw dataset whose frames.raw lost its end: replay and bench fail naming
// the file, line and frame, keep what was written, or skip with --skip-bad-frames
TEST(Cli, TruncatedRawContainerFailsClearlyOrIsSkipped) {
  const std::string dir = FreshDir("cli_raw_cut_" + std::to_string(::getpid()));
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  ASSERT_EQ(Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds' --frames 3 --format raw").code, 0);
  const std::string out = dir + "/out";
  ASSERT_EQ(Cli("replay '" + dir + "/ds' --out '" + out + "' --quiet").code, 0);
  const std::string good = ReadText(out + "/detections.csv");
  fs::resize_file(dir + "/ds/frames.raw", 32 + 9 * (48 * 40 * 2 + 4) + 100);  // frames 0..8 whole, 9 torn, 10 and 11 gone
  Result r = Cli("replay '" + dir + "/ds' --out '" + out + "' --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("ds/frames.raw (" + dir + "/ds/frames.csv line 11): frame 9 is cut short (a torn write): "
                       "the file holds 9 whole frames"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the 9 detections before it are in"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(out + "/detections.csv"), good);
  r = Cli("replay '" + dir + "/ds' --out '" + dir + "/skip' --quiet --skip-bad-frames");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("9 frames from dataset"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 bad frames skipped"), std::string::npos) << r.out;
  r = Cli("bench --dataset '" + dir + "/ds' --detectors cog --out '" + dir + "/bench' --no-plots --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("frame 9 is cut short"), std::string::npos) << r.err;
  r = Cli("export '" + dir + "/ds' --out '" + dir + "/partial'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("the 9 frames before it are in"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(*OpenFrameSource(dir + "/partial")).size(), 9u);  // a valid dataset of what was read
}

// a slot so large that slot * frame bytes wraps around 64 bits is past the end (exit 3), never frame 0
TEST(Cli, HugeRawSlotIsAnInputErrorNamingTheLine) {
  const std::string dir = FreshDir("cli_raw_slot_" + std::to_string(::getpid()));
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  ASSERT_EQ(Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds' --frames 3 --format raw").code, 0);
  std::string csv = ReadText(dir + "/ds/frames.csv");
  csv.replace(csv.find("frames.raw#5,"), 13, "frames.raw#2305843009213693952,");
  WriteText(dir + "/ds/frames.csv", csv);
  Result r = Cli("replay '" + dir + "/ds' --out '" + dir + "/out' --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("ds/frames.raw (" + dir + "/ds/frames.csv line 7): frame 2305843009213693952 is past the end: "
                       "the file holds 12 whole frames"),
            std::string::npos) << r.err;
  r = Cli("replay '" + dir + "/ds' --out '" + dir + "/skip' --quiet --skip-bad-frames");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1 bad frames skipped"), std::string::npos) << r.out;
}

// A 2x2 PNG whose header (with a valid CRC) claims w x h pixels.
std::string PngClaiming(std::uint32_t w, std::uint32_t h) {
  std::vector<uchar> bytes;
  cv::imencode(".png", cv::Mat(2, 2, CV_16UC1, cv::Scalar(7)), bytes);
  std::string png(bytes.begin(), bytes.end());
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) png[at + i] = static_cast<char>(v >> (24 - 8 * i));
  };
  put32(16, w);
  put32(20, h);
  std::uint32_t crc = 0xffffffffu;  // CRC-32 of the chunk type and data (bytes 12..28)
  for (std::size_t i = 12; i < 29; ++i) {
    crc ^= static_cast<unsigned char>(png[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  put32(29, ~crc);
  return png;
}

// sizes no reader can hold are input errors naming the file, never an
// overflow, a huge allocation or an internal error
TEST(Cli, HugeFrameSizesAreInputErrorsNamingTheFile) {
  const std::string dir = FreshDir("cli_huge_" + std::to_string(::getpid()));
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  ASSERT_EQ(Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds' --frames 3").code, 0);
  ASSERT_EQ(Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/raw' --frames 3 --format raw").code, 0);
  // a PNG frame whose header claims 100000 x 100000 pixels: in a dataset, and alone
  WriteText(dir + "/ds/frames/000005.png", PngClaiming(100000, 100000));
  const std::string claim = "the PNG header claims 100000x100000 pixels, beyond the supported 16384 px a side";
  Result r = Cli("replay '" + dir + "/ds' --out '" + dir + "/out' --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("ds/frames/000005.png (" + dir + "/ds/frames.csv line 7): " + claim), std::string::npos) << r.err;
  r = Cli("replay '" + dir + "/ds/frames/000005.png' --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("ds/frames/000005.png: " + claim), std::string::npos) << r.err;
  // a raw dataset whose manifest and container header say 2^31 - 1 pixels wide
  std::string manifest = ReadText(dir + "/raw/manifest.yaml");
  for (std::size_t at; (at = manifest.find("width_px: 48\n")) != std::string::npos;) {  // the camera's too
    manifest.replace(at, 13, "width_px: 2147483647\n");
  }
  WriteText(dir + "/raw/manifest.yaml", manifest);
  {
    std::fstream f(dir + "/raw/frames.raw", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8);
    f.write("\xff\xff\xff\x7f", 4);
  }
  r = Cli("replay '" + dir + "/raw' --out '" + dir + "/out2' --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("raw/manifest.yaml: width_px x height_px is 2147483647x40, beyond the supported"),
            std::string::npos) << r.err;
}

// one small dataset, then each bad input: its error, exit code 3, and the skip
TEST(Cli, EveryBadInputFailsClearlyOrIsSkipped) {
  const std::string dir = FreshDir("cli_bad");
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  ASSERT_EQ(Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds' --frames 3").code, 0);
  const fs::path ds = fs::path(dir) / "ds";
  const std::string csv = ReadText(ds / "frames.csv");
  const std::string png5 = ReadText(ds / "frames/000005.png");
  const std::string out = dir + "/out";
  // a good replay first: its detections.csv must survive the failures below
  ASSERT_EQ(Cli("replay '" + ds.string() + "' --out '" + out + "' --quiet").code, 0);
  const std::string good = ReadText(out + "/detections.csv");

  struct Case {
    std::string name;
    std::function<void()> damage;
    std::string message;
  };
  auto restore = [&] {
    WriteText(ds / "frames.csv", csv);
    WriteText(ds / "frames/000005.png", png5);
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = csv;
    t.replace(t.find(from), from.size(), to);
    WriteText(ds / "frames.csv", t);
  };
  const std::vector<Case> cases = {
      {"missing frame", [&] { fs::remove(ds / "frames/000005.png"); }, "frames.csv line 7: frame file"},
      {"corrupt frame", [&] { WriteText(ds / "frames/000005.png", png5.substr(0, 100)); }, "cannot decode"},
      {"wrong size", [&] { cv::imwrite((ds / "frames/000005.png").string(), cv::Mat(10, 10, CV_16UC1)); },
       "image is 10x10, the manifest says 48x40"},
      {"bad row", [&] { replace("\n5,", "\nfive,"); }, "frames.csv line 7: column 'index' cannot be read"},
      {"nan time", [&] { replace("\n5,0.004,", "\n5,nan,"); }, "frames.csv line 7: column 'time_s' is not a finite number ('nan')"},
      {"nan truth",
       [&] {  // u_px of frame 5, the cell after beam_on and on_active_area
         std::string t = csv;
         const std::size_t at = t.find(",1,1,", t.find("frames/000005.png,")) + 5;
         t.replace(at, t.find(',', at) - at, "nan");
         WriteText(ds / "frames.csv", t);
       },
       "frames.csv line 7: column 'u_px' is not a finite number ('nan')"},
      {"escaping path", [&] { replace("frames/000005.png", "../../etc/passwd"); },
       "frames.csv line 7: file '../../etc/passwd' points outside the dataset folder"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    restore();
    c.damage();
    Result r = Cli("replay '" + ds.string() + "' --out '" + out + "' --quiet");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the 5 detections before it are in"), std::string::npos) << r.err;
    EXPECT_EQ(ReadText(out + "/detections.csv"), good);  // the earlier result is intact
    // one clear last line (libpng may print its own "libpng error" line before it)
    EXPECT_EQ(r.err.rfind("beamguide: input error: ", r.err.size() - 2), r.err.rfind('\n', r.err.size() - 2) + 1) << r.err;
    r = Cli("replay '" + ds.string() + "' --out '" + dir + "/skip' --quiet --skip-bad-frames");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("(skipped)"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("1 bad frames skipped"), std::string::npos) << r.out;
    // bench reads the same way
    r = Cli("bench --dataset '" + ds.string() + "' --detectors cog --out '" + dir + "/bench' --no-plots --quiet");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  restore();
  // no such source, unknown detector, contradicting options
  EXPECT_EQ(Cli("replay '" + dir + "/nothing'").code, 3);
  Result r = Cli("replay '" + ds.string() + "' --detector nope");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown spot detector 'nope'"), std::string::npos) << r.err;
  EXPECT_EQ(Cli("bench --dataset '" + ds.string() + "' --synthetic '" + dir + "/sweep.yaml'").code, 2);
  EXPECT_EQ(Cli("bench --dataset '" + ds.string() + "' --detectors cog,nope --no-plots --out '" + dir + "/b2'").code, 2);
}

// a source path with a comma and a quote: detections.csv quotes the file cell (RFC 4180)
TEST(Cli, DetectionsCsvQuotesAFilePathWithCommaAndQuote) {
  const std::string dir = FreshDir("cli_quoted_" + std::to_string(::getpid())) + "/shots, \"best\"";
  fs::create_directories(dir);
  cv::imwrite(dir + "/frame_1.png", cv::Mat(20, 24, CV_16UC1, cv::Scalar(100)));
  cv::imwrite(dir + "/frame_2.png", cv::Mat(20, 24, CV_16UC1, cv::Scalar(100)));
  const Result r = Cli("replay '" + dir + "' --detector cog --out '" + dir + "/out' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  std::stringstream csv(ReadText(dir + "/out/detections.csv"));
  std::string line;
  std::vector<std::string> cells;
  ASSERT_TRUE(std::getline(csv, line));
  ASSERT_TRUE(SplitCsvLine(line, cells));
  const std::size_t columns = cells.size();
  EXPECT_EQ(columns, 14u);
  for (int i = 1; i <= 2; ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    EXPECT_NE(line.find(",\"" + fs::path(dir).parent_path().string() + "/shots, \"\"best\"\"/frame_" +
                        std::to_string(i) + ".png\","),
              std::string::npos) << line;
    ASSERT_TRUE(SplitCsvLine(line, cells)) << line;
    EXPECT_EQ(cells.size(), columns) << line;
    EXPECT_EQ(cells[1], dir + "/frame_" + std::to_string(i) + ".png");
  }
}

TEST(Cli, ReplaysTheRealFramesAsShipped) {
  const std::string cmd = std::string("cd '") + BEAMGUIDE_SOURCE_DIR + "' && '" + BEAMGUIDE_CLI +
                          "' replay data/samples/realdata/fokuspokus-real1 --quiet > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const Result r = Cli(std::string("replay '") + BEAMGUIDE_SAMPLES_DIR + "/realdata/laserbeamsize-hene' --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 7);  // header + 6 frames
}

// the column `name` of a CSV text, as numbers
std::vector<double> CsvColumn(const std::string& text, const std::string& name) {
  std::stringstream in(text);
  std::string line;
  std::vector<std::string> cells;
  std::getline(in, line);
  SplitCsvLine(line, cells);
  const auto at = std::find(cells.begin(), cells.end(), name);
  if (at == cells.end()) return {};
  const std::size_t column = static_cast<std::size_t>(at - cells.begin());
  std::vector<double> values;
  while (std::getline(in, line)) {
    if (!SplitCsvLine(line, cells) || cells.size() <= column) return {};
    double v = 0.0;
    values.push_back(ParseDouble(cells[column], v) ? v : std::nan(""));
  }
  return values;
}

// an image folder has no times: --fps or --frame-period-s gives frame k the time k / fps,
// and the summary says which time base was used
TEST(Cli, ReplayTimeBaseOfAnImageFolder) {
  const std::string dir = FreshDir("cli_time_base_" + std::to_string(::getpid()));
  const std::string hene = std::string("'") + BEAMGUIDE_SAMPLES_DIR + "/realdata/laserbeamsize-hene'";
  Result r = Cli("replay " + hene + " --out '" + dir + "/none' --follower --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("time base: none (time_s = 0)"), std::string::npos) << r.out;
  EXPECT_EQ(CsvColumn(ReadText(dir + "/none/follower.csv"), "time_s"), std::vector<double>(6, 0.0));

  r = Cli("replay " + hene + " --out '" + dir + "/fps' --follower --quiet --fps 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("time base: --fps 100"), std::string::npos) << r.out;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir + "/fps/stats.json"))["time_base"], "--fps 100");
  const std::vector<double> t = CsvColumn(ReadText(dir + "/fps/follower.csv"), "time_s");
  ASSERT_EQ(t.size(), 6u);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], 0.01 * static_cast<double>(k), 1e-12) << k;

  r = Cli("replay " + hene + " --out '" + dir + "/period' --follower --quiet --frame-period-s 0.02");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("time base: --frame-period-s 0.02"), std::string::npos) << r.out;
  EXPECT_NEAR(CsvColumn(ReadText(dir + "/period/follower.csv"), "time_s").at(5), 0.1, 1e-12);

  for (const std::string bad : {"--fps 0", "--fps -5", "--fps nan", "--fps inf", "--frame-period-s 0",
                                 "--frame-period-s -0.1", "--frame-period-s inf"}) {
    r = Cli("replay " + hene + " --out '" + dir + "/bad' --quiet " + bad);
    EXPECT_EQ(r.code, 2) << bad;
    const std::string option = bad.substr(0, bad.find(' '));
    EXPECT_NE(r.err.find("replay: " + option + " must be a finite number > 0"), std::string::npos) << r.err;
  }
  r = Cli("replay " + hene + " --out '" + dir + "/bad' --quiet --fps 10 --frame-period-s 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}

// --detector-config takes a file or an inline YAML map; a malformed one names the option
TEST(Cli, DetectorConfigIsAFileOrAnInlineMap) {
  const std::string dir = FreshDir("cli_detector_config_" + std::to_string(::getpid()));
  const std::string hene = std::string("'") + BEAMGUIDE_SAMPLES_DIR + "/realdata/laserbeamsize-hene'";
  WriteText(dir + "/cog.yaml", "window_half_px: 4\n");
  const std::string replay = "replay " + hene + " --detector cog --quiet --detector-config ";
  Result file = Cli(replay + "'" + dir + "/cog.yaml'");
  ASSERT_EQ(file.code, 0) << file.err;
  Result inline_map = Cli(replay + "'{window_half_px: 4}'");
  ASSERT_EQ(inline_map.code, 0) << inline_map.err;
  EXPECT_EQ(inline_map.out, file.out);
  // the inline keys reach the detector: an unknown one is an error naming it
  Result r = Cli(replay + "'{window_half_pxx: 4}'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("window_half_pxx"), std::string::npos) << r.err;
  r = Cli(replay + "'{window_half_px: 4'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("configuration error: replay: --detector-config '{window_half_px: 4': malformed inline YAML map"),
            std::string::npos) << r.err;
  r = Cli(replay + "'[a: 1]'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("replay: --detector-config '[a: 1]': expected a YAML map"), std::string::npos) << r.err;
  WriteText(dir + "/broken.yaml", "window_half_px: [4\n");
  r = Cli(replay + "'" + dir + "/broken.yaml'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("replay: --detector-config " + dir + "/broken.yaml:"), std::string::npos) << r.err;
  r = Cli(replay + "'" + dir + "/missing.yaml'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("replay: --detector-config '" + dir + "/missing.yaml': no such file"), std::string::npos) << r.err;

  // bench: detector name -> its keys
  WriteText(dir + "/bench.yaml", "cog: {window_half_px: 4}\n");
  const std::string bench = "bench --dataset " + hene + " --detectors cog --no-plots --quiet --detector-config ";
  file = Cli(bench + "'" + dir + "/bench.yaml' --out '" + dir + "/bf'");
  ASSERT_EQ(file.code, 0) << file.err;
  inline_map = Cli(bench + "'{cog: {window_half_px: 4}}' --out '" + dir + "/bi'");
  ASSERT_EQ(inline_map.code, 0) << inline_map.err;
  EXPECT_EQ(ReadText(dir + "/bf/errors.csv"), ReadText(dir + "/bi/errors.csv"));
  r = Cli(bench + "'{cog: {window_half_pxx: 4}}' --out '" + dir + "/b2'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("window_half_pxx"), std::string::npos) << r.err;
  r = Cli(bench + "'{cogg: {window_half_px: 4}}' --out '" + dir + "/b2'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bench: --detector-config '{cogg: {window_half_px: 4}}': 'cogg' is not a detector name"),
            std::string::npos) << r.err;
  r = Cli(bench + "'{cog: 4}' --out '" + dir + "/b2'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bench: --detector-config '{cog: 4}': cog: expected a map of its keys"), std::string::npos)
      << r.err;
  r = Cli(bench + "'{cog: {window_half_px: 4}' --out '" + dir + "/b2'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bench: --detector-config '{cog: {window_half_px: 4}': malformed inline YAML map"),
            std::string::npos) << r.err;
}

// an electrode detector asked to read camera frames: the message says what is wrong, not which function to call
TEST(Cli, ElectrodeDetectorsOnCameraFramesAreUsageErrors) {
  const std::string dir = FreshDir("cli_electrode_" + std::to_string(::getpid()));
  const std::string hene = std::string("'") + BEAMGUIDE_SAMPLES_DIR + "/realdata/laserbeamsize-hene'";
  std::string camera_detectors;
  for (const auto& n : vision::SpotDetectorNames()) camera_detectors += (camera_detectors.empty() ? "" : ", ") + n;
  for (const auto& [name, kind] : std::vector<std::pair<std::string, std::string>>{{"psd", "PSD"}, {"quad-cell", "quad-cell"}}) {
    const std::string message = "configuration error: detector '" + name + "' reads " + kind +
                                " electrode currents, not camera frames; camera detectors: " + camera_detectors;
    Result r = Cli("replay " + hene + " --quiet --detector " + name);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("MakeElectrodeDetector"), std::string::npos) << r.err;
    r = Cli("bench --dataset " + hene + " --no-plots --quiet --out '" + dir + "/b' --detectors cog," + name);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  // both commands' help lists the camera detectors
  for (const std::string command : {"replay", "bench"}) {
    const Result help = Cli(command + " --help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find(camera_detectors), std::string::npos) << command << "\n" << help.out;
  }
}

// detections.csv carries the scale, binning and (iso11146) D4sigma of each frame; detector.yaml what ran
TEST(Cli, ReplayWritesScaleDiametersAndTheResolvedDetector) {
  const std::string dir = FreshDir("cli_resolved_" + std::to_string(::getpid()));
  const std::string real2 = std::string(BEAMGUIDE_SAMPLES_DIR) + "/realdata/fokuspokus-real2";
  Result r = Cli("replay '" + real2 + "' --detector iso11146 --out '" + dir + "/iso' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = ReadText(dir + "/iso/detections.csv");
  const std::vector<double> found = CsvColumn(csv, "found"), scale = CsvColumn(csv, "scale_px"),
                            binning = CsvColumn(csv, "binning"), d_major = CsvColumn(csv, "d_major_px"),
                            d_minor = CsvColumn(csv, "d_minor_px"), angle = CsvColumn(csv, "orientation_rad");
  ASSERT_EQ(found.size(), 27u);
  ASSERT_EQ(angle.size(), found.size());
  int checked = 0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (found[i] != 1.0) continue;
    ++checked;
    EXPECT_GT(scale[i], 0.0) << i;
    EXPECT_GE(binning[i], 1.0) << i;
    EXPECT_GE(d_major[i], d_minor[i]) << i;
    EXPECT_GT(d_minor[i], 0.0) << i;
    EXPECT_LE(std::abs(angle[i]), 3.14159266) << i;
  }
  EXPECT_GT(checked, 20);
  // the scale the detector resolved on the first found frame, and the keys as given
  r = Cli("replay '" + real2 + "' --detector cog --detector-config '{min_snr: 6}' --out '" + dir + "/cog' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const YAML::Node resolved = YAML::LoadFile(dir + "/cog/detector.yaml");
  EXPECT_EQ(resolved["detector"].as<std::string>(), "cog");
  EXPECT_EQ(resolved["keys"]["min_snr"].as<double>(), 6.0);
  EXPECT_EQ(resolved["keys"].size(), 1u);
  EXPECT_EQ(resolved["keys_from_manifest"].size(), 0u);  // an image folder has no manifest
  const std::string cog = ReadText(dir + "/cog/detections.csv");
  const std::vector<double> cog_found = CsvColumn(cog, "found");
  const auto first = static_cast<std::size_t>(std::find(cog_found.begin(), cog_found.end(), 1.0) - cog_found.begin());
  ASSERT_LT(first, cog_found.size());
  EXPECT_EQ(resolved["first_found"]["frame"].as<std::size_t>(), first);
  EXPECT_EQ(resolved["first_found"]["scale_px"].as<double>(), CsvColumn(cog, "scale_px")[first]);
  EXPECT_EQ(resolved["first_found"]["binning"].as<int>(), static_cast<int>(CsvColumn(cog, "binning")[first]));
  EXPECT_GT(resolved["first_found"]["scale_px"].as<double>(), 2.25);  // these spots are binned
  EXPECT_GT(resolved["first_found"]["binning"].as<int>(), 1);
  // a size key given fixes the detector: no scale, no binning
  r = Cli("replay '" + real2 + "' --detector cog --detector-config '{window_half_px: 4}' --out '" + dir +
          "/fixed' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const YAML::Node fixed = YAML::LoadFile(dir + "/fixed/detector.yaml");
  EXPECT_EQ(fixed["keys"]["window_half_px"].as<int>(), 4);
  EXPECT_EQ(fixed["first_found"]["scale_px"].as<double>(), 0.0);
  EXPECT_EQ(fixed["first_found"]["binning"].as<int>(), 1);
  // no spot anywhere: first_found is null
  const std::string flat = dir + "/flat";
  fs::create_directories(flat);
  cv::imwrite(flat + "/a.png", cv::Mat(20, 24, CV_16UC1, cv::Scalar(100)));
  ASSERT_EQ(Cli("replay '" + flat + "' --out '" + dir + "/flat_out' --quiet").code, 0);
  EXPECT_TRUE(YAML::LoadFile(dir + "/flat_out/detector.yaml")["first_found"].IsNull());
}

// frames without truth: per detector the detection rate, the distance to the iso11146 centre, repeatability, speed
TEST(Cli, BenchWithoutTruthComparesWithIso11146) {
  const std::string dir = FreshDir("cli_agreement_" + std::to_string(::getpid()));
  const Result r = Cli(std::string("bench --dataset '") + BEAMGUIDE_SAMPLES_DIR +
                       "/realdata/fokuspokus-real2' --detectors all --no-plots --quiet --out '" + dir + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> names = vision::SpotDetectorNames();
  // the printed table and agreement.md: one row per detector
  const std::string md = ReadText(dir + "/agreement.md");
  ASSERT_NE(md.find("| detector | frames | detection_rate | compared | median_distance_px |"), std::string::npos) << md;
  for (const auto& n : names) {
    EXPECT_NE(r.out.find("| " + n + " | 27 | "), std::string::npos) << n << "\n" << r.out;
    EXPECT_NE(md.find("| " + n + " | 27 | "), std::string::npos) << n;
  }
  // agreement.csv: the numbers
  const std::string csv = ReadText(dir + "/agreement.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(1 + names.size()));
  std::stringstream lines(csv);
  std::string line;
  std::vector<std::string> header, cells;
  std::getline(lines, line);
  SplitCsvLine(line, header);
  auto cell = [&](const std::string& column) {
    const auto at = std::find(header.begin(), header.end(), column);
    EXPECT_NE(at, header.end()) << column;
    return at == header.end() ? std::string() : cells[static_cast<std::size_t>(at - header.begin())];
  };
  std::map<std::string, double> median_d4sigma;
  while (std::getline(lines, line)) {
    ASSERT_TRUE(SplitCsvLine(line, cells)) << line;
    ASSERT_EQ(cells.size(), header.size()) << line;
    const std::string name = cells[0];
    EXPECT_EQ(cell("repeatable"), "yes") << name;  // the same frame twice, fresh detectors: identical
    EXPECT_EQ(std::stod(cell("repeat_max_diff_px")), 0.0) << name;
    EXPECT_GT(std::stod(cell("detection_rate")), 0.9) << name;
    EXPECT_GT(std::stod(cell("us_per_frame")), 0.0) << name;
    median_d4sigma[name] = std::stod(cell("median_distance_d4sigma"));
    if (name == "iso11146") {
      EXPECT_EQ(std::stod(cell("median_distance_px")), 0.0);
      EXPECT_EQ(std::stod(cell("max_distance_px")), 0.0);
      EXPECT_EQ(std::stod(cell("max_distance_d4sigma")), 0.0);
      EXPECT_EQ(cell("compared"), "27");
    }
  }
  EXPECT_EQ(median_d4sigma.size(), names.size());
  EXPECT_EQ(median_d4sigma.at("iso11146"), 0.0);
  EXPECT_LT(median_d4sigma.at("cog"), 0.05);
  EXPECT_GT(median_d4sigma.at("cog"), 0.0);
  // bench.json entries, and the per-frame distances for the plot
  const auto j = nlohmann::json::parse(ReadText(dir + "/bench.json"));
  ASSERT_EQ(j["without_truth"]["results"].size(), names.size());
  EXPECT_EQ(j["without_truth"]["reference"], "iso11146");
  for (const auto& row : j["without_truth"]["results"]) {
    if (row["detector"] == "cog") {
      EXPECT_EQ(row["median_distance_d4sigma"].get<double>(), median_d4sigma.at("cog"));
    }
  }
  const std::string frames = ReadText(dir + "/agreement_frames.csv");
  EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), static_cast<long>(1 + 27 * names.size()));
  // with truth there is no such table
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  ASSERT_EQ(Cli("bench --synthetic '" + dir + "/sweep.yaml' --detectors cog --frames 2 --no-plots --quiet --out '" +
                dir + "/synthetic'").code, 0);
  EXPECT_FALSE(fs::exists(dir + "/synthetic/agreement.csv"));
}

// far more threads than the system can start: capped with a note, same results; negative counts are usage errors
TEST(Cli, ThreadCountsAreCappedOrRejected) {
  const std::string dir = FreshDir("cli_threads_" + std::to_string(::getpid()));
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  const std::string bench = "bench --synthetic '" + dir + "/sweep.yaml' --detectors cog --no-plots --quiet --frames 2 --out '" + dir;
  Result r = Cli(bench + "/many' --threads 100000");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("beamguide: bench: --threads 100000 capped to "), std::string::npos) << r.err;
  ASSERT_EQ(Cli(bench + "/one' --threads 1").code, 0);
  EXPECT_EQ(WithoutTimings(ReadText(dir + "/many/bench.csv")), WithoutTimings(ReadText(dir + "/one/bench.csv")));
  r = Cli("record --scenario '" + dir + "/sweep.yaml' --frames 2 --out '" + dir + "/ds' --threads 100000");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("beamguide: record: --threads 100000 capped to "), std::string::npos) << r.err;
  for (const std::string& cmd : {bench + "/neg'", "record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/neg'",
                                "paper --no-plots --out '" + dir + "/paper'"}) {
    r = Cli(cmd + " --threads -1");
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_NE(r.err.find("--threads must be >= 0 (0: one per core), got -1"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/paper"));
}

// option values that would be silently ignored or nonsensical: exit 2 naming the option
TEST(Cli, BadOptionValuesExitTwoNamingTheOption) {
  const std::string dir = FreshDir("cli_options_" + std::to_string(::getpid()));
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  ASSERT_EQ(Cli("record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/ds' --frames 1").code, 0);
  const std::string scenarios = std::string(BEAMGUIDE_SOURCE_DIR) + "/sim/loop/scenarios/";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/r0' --frames 0",
       "record: --frames must be >= 1 (got 0)"},
      {"record --scenario '" + dir + "/sweep.yaml' --out '" + dir + "/r1' --frames -1",
       "record: --frames must be >= 1 (got -1)"},
      {"bench --synthetic '" + dir + "/sweep.yaml' --out '" + dir + "/b0' --no-plots --frames 0",
       "bench: --frames must be >= 1 (got 0)"},
      {"render --scenario '" + std::string(BEAMGUIDE_SOURCE_DIR) + "/sim/optics/examples/render_camera.yaml' --out '" + dir +
           "/render' --frames -1",
       "render: --frames must be >= 1 (got -1)"},
      {"bench --dataset '" + dir + "/ds' --out '" + dir + "/b1' --no-plots --detectors cog,blob,cog",
       "bench: --detectors lists 'cog' twice"},
      {"identify '" + scenarios + "tracking_improved_across.yaml' --no-plots --out '" + dir + "/id' --delay-s -1",
       "identify: --delay-s must be a finite number >= 0 (got -1)"},
      {"identify '" + scenarios + "tracking_improved_across.yaml' --no-plots --out '" + dir + "/id' --delay-s nan",
       "identify: --delay-s must be a finite number >= 0 (got nan)"},
      {"replay '" + dir + "/ds' --out '" + dir + "/f' --quiet --follower --theta2-deg nan",
       "replay: --theta2-deg must be a finite number (got nan)"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = Cli(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find("beamguide: configuration error: " + message), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/r0"));
  EXPECT_FALSE(fs::exists(dir + "/id"));
}

TEST(Cli, BenchTableIsReproducibleWithTheSameSeed) {
  const std::string dir = FreshDir("cli_bench");
  WriteText(dir + "/sweep.yaml", kSmallSweep);
  const std::string base = "bench --synthetic '" + dir + "/sweep.yaml' --detectors cog,gauss-mle,blob --no-plots --quiet";
  Result a = Cli(base + " --threads 2 --out '" + dir + "/a'");
  ASSERT_EQ(a.code, 0) << a.err;
  Result b = Cli(base + " --threads 1 --out '" + dir + "/b'");
  ASSERT_EQ(b.code, 0) << b.err;
  Result c = Cli(base + " --threads 2 --seed 5 --out '" + dir + "/c'");
  ASSERT_EQ(c.code, 0) << c.err;
  const std::string ta = ReadText(dir + "/a/bench.csv");
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 1 + 3 * 4);
  EXPECT_EQ(WithoutTimings(ta), WithoutTimings(ReadText(dir + "/b/bench.csv")));
  // the frames themselves: rendered on 2 threads or 1, every per-frame error is the same
  const std::string errors = ReadText(dir + "/a/errors.csv");
  EXPECT_GT(std::count(errors.begin(), errors.end(), '\n'), 100);
  EXPECT_EQ(errors, ReadText(dir + "/b/errors.csv"));
  EXPECT_NE(errors, ReadText(dir + "/c/errors.csv"));
  EXPECT_NE(WithoutTimings(ta), WithoutTimings(ReadText(dir + "/c/bench.csv")));
  // bench.json has the documented shape
  const auto j = nlohmann::json::parse(ReadText(dir + "/a/bench.json"));
  ASSERT_EQ(j["results"].size(), 12u);
  const auto& r0 = j["results"][0];
  for (const char* key : {"detector", "condition", "frames", "bias_u_px", "bias_v_px", "rmse_px", "crlb_px",
                          "detection_rate", "false_detections", "us_per_frame"}) {
    EXPECT_TRUE(r0.contains(key)) << key;
  }
  for (const char* key : {"spot_sigma_px", "signal_e", "background_e_per_px", "read_noise_e"}) {
    EXPECT_TRUE(r0["condition"].contains(key)) << key;
  }
  EXPECT_TRUE(r0["crlb_px"].is_number());
  EXPECT_NE(a.out.find("| detector | condition |"), std::string::npos);
  // real frames have no truth: rmse and crlb are null
  Result real = Cli(std::string("bench --dataset '") + BEAMGUIDE_SAMPLES_DIR +
                    "/realdata/fokuspokus-real2' --detectors cog,blob --no-plots --quiet --json --out '" + dir + "/real'");
  ASSERT_EQ(real.code, 0) << real.err;
  const auto jr = nlohmann::json::parse(real.out);
  EXPECT_TRUE(jr["results"][0]["rmse_px"].is_null());
  EXPECT_TRUE(jr["results"][0]["crlb_px"].is_null());
  EXPECT_EQ(jr["results"][0]["frames"].get<int>(), 27);
}

}  // namespace
}  // namespace beamguide::data
