// `beamguide run SCENARIO.yaml --out DIR`: one closed-loop run, its run folder
// (DESIGN.md section 7), and the key metrics on stdout.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/animation.h"
#include "apps/command.h"
#include "apps/interrupt_signal.h"
#include "apps/plots.h"
#include "apps/plugin_option.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_folder.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::apps {
namespace {

struct RunOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> overrides;
  std::string record;
  std::string record_format = "raw";
  int record_every = 1;
  bool no_plots = false;
  bool animate = false;
  bool quiet = false;
  std::vector<std::string> detector_plugins;
};

// A dataset writer for the run's camera frames, with the loop's state as extra columns.
std::unique_ptr<data::DatasetWriter> MakeRecorder(const sim::Scenario& s, const RunOptions& o) {
  if (s.sensor.type != "camera") {
    throw ConfigError(s.source + ": --record needs sensor.type camera (got " + s.sensor.type + ")");
  }
  const sim::CameraRenderer::Params& cam = s.sensor.camera;
  const sim::CameraRenderer renderer(cam);
  data::DatasetManifest m;
  m.width_px = cam.camera.width_px;
  m.height_px = cam.camera.height_px;
  m.bit_depth = cam.bit_depth;
  m.frame_storage = data::ParseFrameStorage(o.record_format, "--record-format");
  m.camera = cam.camera;
  m.gain_e_per_adu = cam.gain_e_per_adu;
  m.black_level_adu = cam.black_level_adu;
  m.read_noise_e = cam.read_noise_e;
  m.has_truth = true;
  m.extra_columns = {"theta1_rad", "theta2_rad", "beam_x_m", "beam_y_m", "mode"};
  m.conditions.push_back({"run", {{"background_e_per_px", renderer.background_e()}, {"read_noise_e", cam.read_noise_e}}});
  m.provenance = {{"generator", "beamguide run"},
                  {"scenario", s.source},
                  {"seed", std::to_string(s.seed)},
                  {"record_every", std::to_string(o.record_every)}};
  return std::make_unique<data::DatasetWriter>(o.record, m);
}

void PrintMetric(const char* name, double value, const char* unit) {
  if (std::isfinite(value)) std::printf("  %-26s %10.4f %s\n", name, value, unit);
}

int Run(const RunOptions& o) {
  LoadDetectorPlugins(o.detector_plugins);  // before the scenario names its detector
  const sim::Scenario scenario = sim::LoadScenario(o.scenario, o.overrides);
  if (o.animate && !ShareScriptAvailable("animate_run.py")) {
    throw ConfigError("--animate needs a python with matplotlib (BEAMGUIDE_PYTHON) and the share scripts");
  }
  PrepareOutputFolder(o.out, "run folder");  // before the simulation, not after
  // a progress line on a terminal; in a log only the start and the end
  const bool tty = isatty(fileno(stderr));
  auto progress = [&](double f) {
    if (o.quiet) return;
    if (tty) std::fprintf(stderr, "\r%s: %3.0f%%%s", scenario.name.c_str(), 100.0 * f, f >= 1.0 ? "\n" : "");
    else if (f == 0.0 || f >= 1.0) std::fprintf(stderr, "%s: %s\n", scenario.name.c_str(), f >= 1.0 ? "done" : "running");
  };
  std::unique_ptr<data::DatasetWriter> recorder;
  sim::RecordSink record;
  if (o.record_every < 1) throw ConfigError("--record-every must be >= 1");
  if (!o.record.empty()) {
    recorder = MakeRecorder(scenario, o);
    // every record_every-th camera frame, starting with the first
    record = [&recorder, every = o.record_every, n = std::int64_t{0}](
                 const vision::ImageFrame& f, const vision::SpotTruth& t, const sim::FrameContext& c) mutable {
      if (n++ % every != 0) return;
      recorder->Append(f, &t, {data::FormatDouble(c.q1_rad), data::FormatDouble(c.q2_rad),
                               data::FormatDouble(c.beam_x_m), data::FormatDouble(c.beam_y_m), c.mode},
                       "run");
    };
  }
  // Ctrl-C or SIGTERM ends the simulation early; what ran is written below
  const sim::RunResult result = sim::RunScenario(scenario, progress, record, nullptr, &StopOnInterruptSignals());
  const double stopped_s = result.timing.simulated_s;
  if (recorder) {
    // an interrupted run's dataset stays complete: false, and says where it stopped
    const std::int64_t frames = result.interrupted
                                    ? recorder->Finish(false, {{"interrupted_at_s", data::FormatDouble(stopped_s)}})
                                    : recorder->Finish();
    std::fprintf(stderr, "recorded %lld frames into %s%s\n", static_cast<long long>(frames), o.record.c_str(),
                 result.interrupted ? " (interrupted: complete: false)" : "");
  }
  const sim::RunMetrics m = sim::ComputeMetrics(scenario, result);
  sim::WriteRunFolder(o.out, scenario, result, m);
  if (result.interrupted) {
    if (isatty(fileno(stderr)) && !o.quiet) std::fprintf(stderr, "\n");
    std::fprintf(stderr,
                 "%s: interrupted at %.4f s of %.4g s; %s holds what ran (metrics.json says complete: false)\n",
                 scenario.name.c_str(), stopped_s, scenario.duration_s, o.out.c_str());
    return 128 + InterruptSignal();
  }
  if (!o.no_plots) PlotRunFolder(o.out);
  int animate_rc = 0;
  if (o.animate) {
    AnimationOptions a;
    a.dataset = o.record;  // the recorded frames, when there are some, in the detector inset
    animate_rc = Animate(o.out, o.out + "/animation.mp4", a);
  }
  if (!o.no_plots) PlotFolder("html_report.py", o.out);  // report.html: metrics, figures, animation, config
  std::printf("%s (%s control, %s + %s)\n", scenario.name.c_str(), scenario.controller.mode.c_str(),
              scenario.sensor.type.c_str(), scenario.detector_name().c_str());
  PrintMetric("settle time (0.12 mm)", m.settle_time_s, "s");
  PrintMetric("steady error, flexible axis", m.steady_error_mm, "mm");
  PrintMetric("steady vibration (RMS)", m.steady_vibration_mm, "mm");
  PrintMetric("max error", m.max_error_mm, "mm");
  PrintMetric("peak error, acceleration", m.peak_error_accel_mm, "mm");
  PrintMetric("lag at constant speed", m.lag_constant_mm, "mm");
  PrintMetric("RMS error at constant speed", m.rms_error_constant_mm, "mm");
  PrintMetric("final error", m.final_error_mm, "mm");
  if (m.losses > 0) {
    std::printf("  beam lost %d time(s), first at %.3f s; %s\n", m.losses, m.lost_at_s,
                m.reacquired ? ("reacquired at " + std::to_string(m.reacquired_at_s) + " s").c_str() : "not reacquired");
    PrintMetric("time without tracking", m.time_without_tracking_s, "s");
    PrintMetric("worst error while not tracking", m.max_error_untracked_mm, "mm");
    PrintMetric("beam back on to tracking (longest)", m.return_to_tracking_s, "s");
    if (m.search_path_m > 0.0) PrintMetric("search path", m.search_path_m, "m");
    if (m.safe_stop_at_s >= 0.0) std::printf("  safe stop at %.3f s\n", m.safe_stop_at_s);
  }
  PrintMetric("real-time factor", m.realtime_factor, "x");
  std::printf("run folder: %s\n", o.out.c_str());
  return animate_rc;
}

const CommandRegistrar kRun("run", "Run one closed-loop scenario and write its run folder", [](CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  app.add_option("scenario", o->scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "Run folder to write")->required();
  app.add_option("--set", o->overrides, "Override a scenario key: key.path=value (repeatable)");
  AddDetectorPluginOption(app, o->detector_plugins);
  app.add_option("--record", o->record, "Also record every camera frame with its ground truth into this dataset folder");
  app.add_option("--record-format", o->record_format,
                 "Frame storage of --record: raw (frames.raw, fast) or png (one PNG per frame)")
      ->capture_default_str();
  app.add_option("--record-every", o->record_every, "Record only every N-th camera frame (the first, N+1-th, ...)")
      ->capture_default_str();
  app.add_flag("--no-plots", o->no_plots, "Do not make the PNG plots (nor report.html)");
  app.add_flag("--animate", o->animate,
               "Also make animation.mp4 in the run folder (beamguide animate; with --record its frames are shown)");
  app.add_flag("--quiet", o->quiet, "No progress line");
  return [o]() { return Run(*o); };
});

}  // namespace
}  // namespace beamguide::apps
