#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>
#include <fstream>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_folder.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {
namespace {

const std::string kDir = BEAMGUIDE_SCENARIOS;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// Largest distance between a found measurement and the true offset one tick
// earlier (the measurement is up to 1.1 ms old: exposure + readout).
double WorstMeasurementError(const RunResult& r, int* found = nullptr) {
  double worst = 0.0;
  int n = 0;
  for (size_t i = 10; i < r.samples.size(); ++i) {
    const auto& row = r.samples[i];
    if (!row.meas_found) continue;
    ++n;
    const auto& then = r.samples[i - 1];
    worst = std::fmax(worst, std::hypot(row.meas_x_m - then.true_x_m, row.meas_y_m - then.true_y_m));
  }
  if (found) *found = n;
  return worst;
}

void ExpectConfigError(const std::string& path, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& needles) {
  try {
    LoadScenario(path, overrides);
    ADD_FAILURE() << "no error for " << path;
  } catch (const ConfigError& e) {
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

TEST(Scenario, UnknownKeysAreErrorsNamingKeyAndFile) {
  const std::string base = "base: " + kDir + "/impulse_endpoint.yaml\n";
  ExpectConfigError(WriteTemp("a.yaml", base + "colour: red\n"), {}, {"a.yaml", "colour"});
  ExpectConfigError(WriteTemp("b.yaml", base + "arm: {link2: {stifness: 3}}\n"), {}, {"b.yaml", "stifness"});
  ExpectConfigError(WriteTemp("c.yaml", base + "controller: {follower: {kp_z_per_s: 3}}\n"), {},
                    {"c.yaml", "kp_z_per_s"});
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"controller.follower.gain=3"}, {"gain"});
}

TEST(Scenario, BadValuesAndFilesAreClearErrors) {
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"duration_s=-1"}, {"duration_s"});
  // a run whose time series cannot be held is refused before it starts (it was a bad_alloc)
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"duration_s=1e9"}, {"duration_s", "log.decimate"});
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"controller.follower.kp_y_per_s=.nan"},
                    {"kp_y_per_s", "impulse_endpoint.yaml"});
  // what the arm and the control period fix are not keys of the controller
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"controller.follower.encoder2.counts_per_rev=4096"},
                    {"controller.follower", "unknown key 'encoder2'"});
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"controller.joint.period_s=0.001"},
                    {"controller.joint", "unknown key 'period_s'"});
  // a frequency the control cycle cannot represent names the period, not only the frequency
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"control_period_s=10", "arm.step_s=0.0002"},
                    {"control_period_s 10 s", "impulse_endpoint.yaml"});
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"arm.preset=koren2000"}, {"koren2000"});
  ExpectConfigError(kDir + "/impulse_endpoint.yaml", {"controller.mode=magic"}, {"controller.mode"});
  ExpectConfigError(WriteTemp("d.yaml", "name: [unclosed\n"), {}, {"d.yaml", "malformed"});
  EXPECT_THROW(LoadScenario(kDir + "/does_not_exist.yaml"), InputError);
  // every block is checked at load, before any run, naming the file and the key
  const std::pair<std::string, std::string> bad_blocks[] = {
      {"detector.params.bogus=1", "bogus"},
      {"sensor.camera.exposure_s=-1", "exposure_s"},
      {"guidance.manipulator.tau_s=-1", "tau_s"},
      {"guidance.program.segments.0.type=spiral", "unknown segment type 'spiral'"},
      {"guidance.program.segments.0.centre_m=[0, 0]", "centre_m"},
      {"control_period_s=0.0009", "whole number of arm.step_s"},
  };
  for (const auto& [bad, key] : bad_blocks) ExpectConfigError(kDir + "/impulse_endpoint.yaml", {bad}, {"impulse_endpoint.yaml", key});
}

// A sensor block of a type that is not chosen is an error, unless it was
// inherited (from a base file, or from before a sensor.type override).
TEST(Scenario, OnlyTheChosenSensorBlockIsKept) {
  ExpectConfigError(kDir + "/impulse_endpoint_psd.yaml", {"sensor.camera.width_px=64"},
                    {"sensor.camera", "given but sensor.type is 'psd'"});
  const std::string own = WriteTemp("own_blocks.yaml", "base: " + kDir + "/impulse_endpoint.yaml\n"
                                    "sensor: {type: psd, camera: {width_px: 64}}\n");
  ExpectConfigError(own, {}, {"own_blocks.yaml", "sensor.camera"});
  // inherited: the PSD scenario builds on the camera one; an override switches the type
  EXPECT_EQ(LoadScenario(kDir + "/impulse_endpoint_psd.yaml").sensor.type, "psd");
  const Scenario quad = LoadScenario(kDir + "/impulse_endpoint.yaml", {"sensor.type=quad-cell"});
  EXPECT_EQ(quad.sensor.type, "quad-cell");
  EXPECT_EQ(quad.detector_name(), "quad-cell");
  const YAML::Node resolved = quad.Resolved();
  EXPECT_FALSE(resolved["sensor"]["camera"]);
  EXPECT_TRUE(resolved["sensor"]["quad_cell"]);
}

// One loader, one writer: config.yaml has every default of every block, and
// reading it back and writing it again gives the same bytes.
TEST(Scenario, ResolvedConfigHasEveryDefaultAndRoundTrips) {
  for (const char* file : {"impulse_endpoint.yaml", "impulse_endpoint_psd.yaml", "circle.yaml", "load_joint.yaml"}) {
    const Scenario s = LoadScenario(kDir + "/" + file);
    YAML::Emitter first;
    first << s.Resolved();
    const std::string path = WriteTemp(std::string("resolved_") + file, std::string(first.c_str()) + "\n");
    YAML::Emitter second;
    second << LoadScenario(path).Resolved();
    EXPECT_EQ(std::string(first.c_str()), std::string(second.c_str())) << file;
    // defaults the file never states are written out
    const YAML::Node r = s.Resolved();
    EXPECT_TRUE(r["guidance"]["manipulator"]["max_angle_deg"]) << file;
    EXPECT_TRUE(r["arm"]["link2"]) << file;
    EXPECT_TRUE(r["controller"]["follower"]["kp_y_per_s"]) << file;
    EXPECT_TRUE(r["guidance"]["program"]["segments"][0]["beam_on"]) << file;
    const std::string sensor_block = s.sensor.type == "quad-cell" ? "quad_cell" : s.sensor.type;
    EXPECT_TRUE(r["sensor"][sensor_block]) << file;
  }
}

// Same scenario, same seed: the same bytes in the time series.
TEST(Scenario, SameSeedGivesIdenticalOutput) {
  const Scenario s = LoadScenario(kDir + "/impulse_endpoint.yaml", {"duration_s=1.0"});
  const std::string a = ::testing::TempDir() + "run_a", b = ::testing::TempDir() + "run_b";
  const RunResult r1 = RunScenario(s), r2 = RunScenario(s);
  WriteRunFolder(a, s, r1, ComputeMetrics(s, r1));
  WriteRunFolder(b, s, r2, ComputeMetrics(s, r2));
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(a + "/timeseries.csv"), slurp(b + "/timeseries.csv"));
  EXPECT_EQ(slurp(a + "/events.csv"), slurp(b + "/events.csv"));
  // the resolved config.yaml is itself a scenario that reproduces the run
  const Scenario again = LoadScenario(a + "/config.yaml");
  const std::string c = ::testing::TempDir() + "run_c";
  const RunResult r4 = RunScenario(again);
  WriteRunFolder(c, again, r4, ComputeMetrics(again, r4));
  EXPECT_EQ(slurp(a + "/timeseries.csv"), slurp(c + "/timeseries.csv"));
  // a different seed changes the camera noise, hence the measurements
  const Scenario s2 = LoadScenario(kDir + "/impulse_endpoint.yaml", {"duration_s=1.0", "seed=2"});
  const RunResult r3 = RunScenario(s2);
  EXPECT_NE(r3.samples[100].meas_x_m, r1.samples[100].meas_x_m);
}

// The controller sees the camera's measurement, which tracks the truth: the
// detector error on the still beam is a few micrometres (cog, 0.1 mm pixels).
TEST(Scenario, MeasuredOffsetFollowsTheTrueOffset) {
  const Scenario s = LoadScenario(kDir + "/impulse_endpoint.yaml", {"duration_s=1.5"});
  const RunResult r = RunScenario(s);
  int found = 0;
  EXPECT_LT(WorstMeasurementError(r, &found), 0.03e-3);
  EXPECT_GT(found, static_cast<int>(r.samples.size()) - 20);
}


// The same loop closes on a PSD and on a quad cell: the measured offset
// follows the truth, and the impulse settles within 1 s, faster than joint
// control's 1-1.4 s (PaperExperiments.ImpulseEndpointSettlesFasterThanJointControl);
// each prints its settle time.
TEST(Scenario, PsdAndQuadCellCloseTheLoop) {
  for (const char* name : {"impulse_endpoint_psd", "impulse_endpoint_quad"}) {
    const Scenario s = LoadScenario(kDir + "/" + name + ".yaml");
    const RunResult r = RunScenario(s);
    const RunMetrics m = ComputeMetrics(s, r);
    std::printf("%s: settles in %.2f s\n", name, m.settle_time_s);
    EXPECT_LT(m.settle_time_s, 1.0) << name;
    EXPECT_EQ(m.losses, 0) << name;
    EXPECT_LT(WorstMeasurementError(r), 0.03e-3) << name;
  }
}


// An output folder that cannot exist (under a plain file) is an output error
// (exit 4) naming it, before anything is simulated or measured.
TEST(RunCommand, UnusableOutputFolderFailsFirst) {
  const std::string file = WriteTemp("not_a_folder.txt", "x\n");
  for (const std::string& cmd : {std::string(" run ") + kDir + "/impulse_endpoint.yaml --no-plots --out ",
                                std::string(" identify ") + kDir + "/tracking_improved_across.yaml --no-plots --out "}) {
    const std::string log = ::testing::TempDir() + "unusable_out.log";
    const int status = std::system((std::string(BEAMGUIDE_CLI) + cmd + file + "/out > " + log + " 2>&1").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 4) << cmd;
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("beamguide: output error: "), std::string::npos) << text;
    EXPECT_NE(text.find("not_a_folder.txt/out"), std::string::npos) << text;
    EXPECT_EQ(text.find("stepped sines"), std::string::npos) << text;  // nothing was measured
  }
}

// Camera sizes whose pixel count overflows an int or would need gigabytes are
// configuration errors naming the key (exit 2), before anything is allocated.
TEST(RunCommand, HugeCameraSizesExitTwoNamingTheKey) {
  const std::string log = ::testing::TempDir() + "cli_huge_camera.log";
  const std::string out = ::testing::TempDir() + "cli_huge_camera_out";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set sensor.camera.camera.width_px=2147483647", "camera.width_px must be in 2..16384 (got 2147483647)"},
      {"--set sensor.camera.camera.width_px=100000 --set sensor.camera.camera.height_px=100000",
       "camera.width_px must be in 2..16384 (got 100000)"},
      {"--set sensor.camera.camera.height_px=0", "camera.height_px must be in 2..16384 (got 0)"},
      {"--set sensor.camera.camera.width_px=16384 --set sensor.camera.camera.height_px=16384",
       "camera.width_px x camera.height_px must be at most 67108864 pixels (got 16384x16384)"},
  };
  for (const auto& [set, message] : cases) {
    const std::string cmd = std::string(BEAMGUIDE_CLI) + " run " + kDir + "/impulse_endpoint.yaml --no-plots --out " +
                            out + " " + set + " > " + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << set;
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("impulse_endpoint.yaml: sensor.camera: " + message), std::string::npos) << text;
  }
}

// events.csv: the free-text detail is quoted with its quotes doubled (RFC 4180)
TEST(RunFolder, EventDetailsAreQuotedCsvCells) {
  RunResult r;
  LoopEvent e;
  e.time_s = 0.5;
  e.kind = "disturbance";
  e.detail = "push \"5 N\", tool frame";
  r.events.push_back(e);
  EXPECT_EQ(EventsCsv(r), "time_s,kind,detail\n0.5,disturbance,\"push \"\"5 N\"\", tool frame\"\n");
}

// The command line: a bad key is exit 2 with one line naming key and file,
// and no run folder is left behind.
TEST(RunCommand, BadScenarioExitsTwoNamingTheKey) {
  const std::string bad = WriteTemp("bad_cli.yaml", "base: " + kDir + "/impulse_endpoint.yaml\ncolour: red\n");
  const std::string out = ::testing::TempDir() + "cli_run_out";
  const std::string log = ::testing::TempDir() + "cli_run.log";
  const std::string cmd = std::string(BEAMGUIDE_CLI) + " run " + bad + " --out " + out + " --no-plots > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("colour"), std::string::npos) << text;
  EXPECT_NE(text.find("bad_cli.yaml"), std::string::npos) << text;
  std::ifstream metrics(out + "/metrics.json");
  EXPECT_FALSE(metrics.good());
}

}  // namespace
}  // namespace beamguide::sim
