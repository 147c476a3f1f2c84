// Command-level tests of `beamguide record / replay / bench`: exit codes, error
// messages, nothing already written lost, record -> replay bit for bit, and
// the benchmark table reproducible with the same seed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "data/bench_runner.h"
#include "data/csv.h"
#include "data/dataset_writer.h"
#include "data/frame_source.h"
#include "sim/optics/camera_renderer.h"
#include "tests/data/test_frames.h"
#include "vision/accuracy_stats.h"
#include "vision/spot_detector.h"

namespace beamguide::data {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

struct Result {
  int code = -1;
  std::string out, err;
};

// runs `beamguide ARGS` and returns its exit code, stdout and stderr
// ctest runs each test in its own process, two at a time: the capture files
// carry the process id so that concurrent tests never share one.
Result Cli(const std::string& args) {
  static int n = 0;
  const fs::path tmp = fs::temp_directory_path() / ("beamguide_data_cli_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string o = (tmp / ("out" + std::to_string(++n))).string();
  const std::string e = o + ".err";
  const std::string cmd = std::string("'") + BEAMGUIDE_CLI + "' " + args + " >'" + o + "' 2>'" + e + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(o);
  r.err = ReadText(e);
  return r;
}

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
  EXPECT_EQ(det.substr(0, det.find('\n')), "frame,file,found,u_px,v_px,sigma_u_px,sigma_v_px,signal,status");
  EXPECT_EQ(std::count(det.begin(), det.end(), '\n'), 31);
  // the endpoint follower fed with the replayed detections
  const Result f = Cli("replay '" + ds + "' --out '" + dir + "/follow' --quiet --follower --theta2-deg 80");
  ASSERT_EQ(f.code, 0) << f.err;
  const std::string log = ReadText(dir + "/follow/follower.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 31);
  EXPECT_EQ(log.substr(0, 24), "frame,time_s,offset_vali");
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

TEST(Cli, ReplaysTheRealFramesAsShipped) {
  const std::string cmd = std::string("cd '") + BEAMGUIDE_SOURCE_DIR + "' && '" + BEAMGUIDE_CLI +
                          "' replay ../shared/realdata/fokuspokus-real1 --quiet > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const Result r = Cli(std::string("replay '") + BEAMGUIDE_SHARED_DIR + "/realdata/laserbeamsize-hene' --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 7);  // header + 6 frames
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
  Result real = Cli(std::string("bench --dataset '") + BEAMGUIDE_SHARED_DIR +
                    "/realdata/fokuspokus-real2' --detectors cog,blob --no-plots --quiet --json --out '" + dir + "/real'");
  ASSERT_EQ(real.code, 0) << real.err;
  const auto jr = nlohmann::json::parse(real.out);
  EXPECT_TRUE(jr["results"][0]["rmse_px"].is_null());
  EXPECT_TRUE(jr["results"][0]["crlb_px"].is_null());
  EXPECT_EQ(jr["results"][0]["frames"].get<int>(), 27);
}

}  // namespace
}  // namespace beamguide::data
