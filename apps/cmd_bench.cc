// `beamguide bench [--dataset DIR | --synthetic FILE] --detectors LIST|all`:
// every chosen detector on the same frames, per condition, in parallel
// (data/bench_runner.h). Writes into --out: bench.md and bench.csv (detector x
// condition -> bias, RMSE px, RMSE / CRLB, detection rate, false detections,
// us per frame), bench.json, errors.csv and timings.csv (per frame), and the
// plots of scripts/plot_bench.py. Frames without truth also get agreement.md /
// .csv / _frames.csv and bench.json's "without_truth" (data/bench_agreement.h:
// distance to the iso11146 centre, repeatability, speed). Without --dataset or --synthetic it renders
// the standard sweep (apps/sweep.h), its conditions in parallel on --threads. Progress goes to stderr; stdout gets the
// Markdown table, or bench.json with --json.
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "apps/bench_outputs.h"
#include "apps/command.h"
#include "apps/plots.h"
#include "apps/detector_names.h"
#include "apps/option_checks.h"
#include "apps/plugin_option.h"
#include "apps/yaml_option.h"
#include "apps/threads_option.h"
#include "apps/sweep.h"
#include "beamguide/common/atomic_file.h"
#include "beamguide/common/shell_quote.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/data/bench_agreement.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::apps {

namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::string dataset;
  std::string synthetic;
  std::string detectors = "all";
  std::string detector_config;
  std::string out = "results/bench";
  int threads = 0;
  std::int64_t seed = -1;
  int frames = 0;
  bool json = false;
  bool no_plots = false;
  bool skip_bad_frames = false;
  bool quiet = false;
  bool exact_crlb = false;
  std::vector<std::string> detector_plugins;
};

// --detector-config: a map from detector names to maps of their keys.
YAML::Node DetectorConfigOption(const std::string& value) {
  const YAML::Node config = YamlMapOption(value, "--detector-config", "bench");
  const std::vector<std::string> names = vision::SpotDetectorNames();
  for (const auto& kv : config) {
    const std::string name = kv.first.as<std::string>();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw ConfigError("bench: --detector-config '" + value + "': '" + name + "' is not a detector name");
    }
    if (!kv.second.IsMap()) {
      throw ConfigError("bench: --detector-config '" + value + "': " + name + ": expected a map of its keys");
    }
  }
  return config;
}

bool AnyTruth(const std::vector<data::FrameRecord>& frames) {
  return std::any_of(frames.begin(), frames.end(), [](const data::FrameRecord& f) { return f.has_truth; });
}

int RunBenchCommand(const BenchArgs& args) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  if (!args.dataset.empty() && !args.synthetic.empty()) {
    throw ConfigError("bench: give --dataset or --synthetic, not both");
  }
  nlohmann::json plugins = nlohmann::json::array();
  for (const auto& p : LoadDetectorPlugins(args.detector_plugins)) {
    plugins.push_back({{"path", p.path}, {"detectors", p.detectors}});
  }
  // detectors
  std::vector<std::string> detectors;
  if (args.detectors == "all") {
    detectors = vision::SpotDetectorNames();
  } else {
    std::stringstream ss(args.detectors);
    for (std::string d; std::getline(ss, d, ',');) {
      if (d.empty()) continue;
      if (std::find(detectors.begin(), detectors.end(), d) != detectors.end()) {
        throw ConfigError("bench: --detectors lists '" + d + "' twice");
      }
      detectors.push_back(d);
    }
    if (detectors.empty()) throw ConfigError("bench: --detectors lists no detector");
  }
  const int threads = ThreadsOption(args.threads, "bench");

  // frames: a dataset / folder / video, or a rendered sweep in memory
  const auto t0 = std::chrono::steady_clock::now();
  data::DatasetManifest manifest;
  std::vector<data::FrameRecord> frames;
  std::string source;
  if (!args.dataset.empty()) {
    data::ReadOptions read;
    read.skip_bad_frames = args.skip_bad_frames;
    auto src = data::OpenFrameSource(args.dataset, read);
    manifest = src->info().manifest;
    if (!args.quiet) std::cerr << "bench: reading " << src->info().path << "\n";
    frames = data::ReadAll(*src);
    source = src->info().kind + " " + src->info().path;
  } else {
    const YAML::Node scenario = args.synthetic.empty() ? StandardSweep() : LoadYamlFile(args.synthetic);
    const std::string where = args.synthetic.empty() ? "standard sweep" : args.synthetic;
    if (!args.quiet) std::cerr << "bench: rendering the " << where << " on " << threads << " threads\n";
    // conditions render in parallel, each from its own streams: the same frames on any thread count
    const Sweep sweep(scenario, where, args.seed, args.frames);
    manifest = sweep.manifest();
    frames.reserve(static_cast<std::size_t>(sweep.frames()));
    sweep.Render(threads, [&](data::FrameRecord& f) { frames.push_back(std::move(f)); });
    source = "synthetic " + where + " (seed " + manifest.provenance["seed"] + ")";
  }
  if (frames.empty()) throw InputError("bench: the source gave no frame");
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // run
  data::BenchOptions opt;
  opt.detectors = detectors;
  opt.threads = threads;
  opt.exact_crlb = args.exact_crlb;
  if (!args.detector_config.empty()) opt.detector_config = DetectorConfigOption(args.detector_config);
  if (!args.quiet) {
    opt.progress = [](int done, int total, const std::string& d, const std::string& c) {
      std::cerr << "bench: " << done << "/" << total << " (" << d << ", " << c << ")" << std::string(10, ' ')
                << "\r" << std::flush;
    };
  }
  const auto t1 = std::chrono::steady_clock::now();
  const auto results = data::RunBench(manifest, frames, opt);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  if (!args.quiet) {
    std::cerr << std::string(60, ' ') << "\r" << "bench: " << results.size() << " detector x condition cells, "
              << frames.size() << " frames, " << threads << " threads: " << run_s << " s (frames ready in "
              << load_s << " s)\n";
  }

  // outputs
  const fs::path out(args.out);
  CreateOutputFolder(out);
  nlohmann::json meta = {{"source", source},
                         {"detectors", detectors},
                         {"threads", threads},
                         {"frames", frames.size()},
                         {"wall_s", run_s},
                         {"frames_ready_s", load_s},
                         {"beamguide_version", BEAMGUIDE_VERSION}};
  if (!plugins.empty()) meta["detector_plugins"] = plugins;
  nlohmann::json j = BenchJson(results, meta);
  std::string markdown = data::BenchTable(results, true);
  // frames without truth: agreement with the iso11146 centre, repeatability
  if (!AnyTruth(frames)) {
    data::AgreementOptions agree;
    agree.detectors = detectors;
    agree.threads = threads;
    agree.detector_config = opt.detector_config;
    const auto rows = data::RunAgreement(manifest, frames, agree);
    std::string table;
    j["without_truth"] = WriteAgreementFiles(out, rows, frames, agree.reference, "bench " + source, table);
    markdown += "\nWithout truth: distance to the " + agree.reference + " centre (px, and / its D4sigma), " +
                "repeatability (each frame twice, fresh detectors)\n\n" + table;
  }
  WriteBenchFolder(out, results, "beamguide bench: " + source, markdown, j);

  // plots (a missing matplotlib is a warning, not a failure)
  if (!args.no_plots) {
    RunShareScript("plot_bench.py", ShellQuote(out.string()) + " 1>&2");
  }
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << markdown << "\nbench: results in " << out.string() << "\n";
  }
  return 0;
}

const CommandRegistrar kBench(
    "bench", "Benchmark spot detectors over a dataset or a synthetic sweep", [](CLI::App& sub) {
      auto args = std::make_shared<BenchArgs>();
      auto* dataset = sub.add_option("--dataset", args->dataset, "dataset folder, image folder/glob or video");
      sub.add_option("--synthetic", args->synthetic, "sweep scenario YAML rendered in memory (see record)")
          ->excludes(dataset);
      sub.add_option("--detectors", args->detectors, "comma-separated detector names (" + DetectorNamesText() + ", those of --detector-plugin), or all")->capture_default_str();
      sub.add_option("--detector-config", args->detector_config, "detector name -> its keys: a YAML file or an inline map ('{cog: {window_half_px: 4}}')");
      AddDetectorPluginOption(sub, args->detector_plugins);
      sub.add_option("--out", args->out, "output folder")->capture_default_str();
      sub.add_option("--threads", args->threads, "worker threads (default: all cores)");
      sub.add_option("--seed", args->seed, "seed of the synthetic sweep (default: the scenario's)");
      const auto* frames = sub.add_option("--frames", args->frames, "frames per condition of the synthetic sweep");
      sub.add_flag("--json", args->json, "print bench.json to stdout instead of the Markdown table");
      sub.add_flag("--no-plots", args->no_plots, "do not run scripts/plot_bench.py");
      sub.add_flag("--skip-bad-frames", args->skip_bad_frames, "warn about and skip bad frames of --dataset");
      sub.add_flag("--quiet", args->quiet, "no progress on stderr");
      sub.add_flag("--exact-crlb", args->exact_crlb,
                   "exact Poisson x Gaussian CRLB per frame (slow: a numerical integral per pixel) instead of the shifted-Poisson one");
      return [args, frames]() {
        RequireAtLeast(frames, args->frames, 1, "bench");
        return RunBenchCommand(*args);
      };
    });

}  // namespace
}  // namespace beamguide::apps
