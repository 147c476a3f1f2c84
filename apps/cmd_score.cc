// `beamguide score DATASET DETECTIONS.csv [--out DIR] [--compare cog,gauss-mle]`:
// scores detections made by any tool (one row per frame, data/FORMAT.md
// "Detections made elsewhere") against the dataset's truth with bench's
// statistics (data::ScoreAnswers: per condition bias, RMSE, RMSE / CRLB,
// detection rate, false detections), as one more row beside the built-in
// detectors named with --compare, which run on the same frames. Writes the
// same folder as bench (apps/bench_outputs.h) and its plots. A dataset frame
// without a row counts as not found; how many there were is stated on stdout,
// in bench.md and in bench.json ("missing_frames").
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "apps/bench_outputs.h"
#include "apps/command.h"
#include "apps/detector_names.h"
#include "apps/plots.h"
#include "apps/threads_option.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/shell_quote.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/detections_file.h"
#include "beamguide/data/frame_source.h"

namespace beamguide::apps {
namespace {

namespace fs = std::filesystem;

struct ScoreArgs {
  std::string dataset;
  std::string detections;
  std::string name = "external";
  std::string compare;
  std::string out = "results/score";
  int threads = 0;
  bool json = false;
  bool no_plots = false;
  bool quiet = false;
  bool exact_crlb = false;
};

std::vector<std::string> CompareList(const ScoreArgs& args) {
  std::vector<std::string> names;
  std::stringstream ss(args.compare);
  for (std::string d; std::getline(ss, d, ',');) {
    if (d.empty()) continue;
    if (std::find(names.begin(), names.end(), d) != names.end()) {
      throw ConfigError("score: --compare lists '" + d + "' twice");
    }
    if (d == args.name) throw ConfigError("score: --name '" + d + "' is also in --compare; choose another --name");
    names.push_back(d);
  }
  return names;
}

// "3 of 800 frames ... (frames 5, 9, 12, ...)" or that every frame has a row
std::string MissingText(const data::Detections& d, std::size_t frames, const std::string& file) {
  if (d.missing.empty()) return "every one of the " + std::to_string(frames) + " frames has a row in " + file;
  std::string list;
  for (std::size_t i = 0; i < d.missing.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(d.missing[i]);
  if (d.missing.size() > 10) list += ", ...";
  return std::to_string(d.missing.size()) + " of the " + std::to_string(frames) + " frames have no row in " + file +
         " and count as not found (frames " + list + ")";
}

int RunScore(const ScoreArgs& args) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  if (args.name.empty()) throw ConfigError("score: --name is empty");
  const std::vector<std::string> compare = CompareList(args);
  const int threads = ThreadsOption(args.threads, "score");

  // the dataset, then the detections matched to its frames
  auto src = data::OpenFrameSource(args.dataset);
  const data::DatasetManifest manifest = src->info().manifest;
  const std::string source = src->info().kind + " " + src->info().path;
  if (!args.quiet) std::cerr << "score: reading " << src->info().path << "\n";
  const std::vector<data::FrameRecord> frames = data::ReadAll(*src);
  if (frames.empty()) throw InputError("score: " + args.dataset + " gave no frame");
  const data::Detections detections = data::ReadDetections(args.detections, frames);
  const std::string missing = MissingText(detections, frames.size(), args.detections);

  // the external row first, then the built-ins on the same frames
  data::BenchOptions opt;
  opt.detectors = compare;
  opt.threads = threads;
  opt.exact_crlb = args.exact_crlb;
  std::vector<data::BenchResult> results = data::ScoreAnswers(args.name, manifest, frames, detections.answers, opt);
  if (!compare.empty()) {
    auto builtin = data::RunBench(manifest, frames, opt);
    results.insert(results.end(), std::make_move_iterator(builtin.begin()), std::make_move_iterator(builtin.end()));
  }

  const bool truth = std::any_of(frames.begin(), frames.end(), [](const data::FrameRecord& f) { return f.has_truth; });
  std::string notes = "Rows of " + args.detections + " matched by " + detections.key + "; " + missing + ".\n";
  if (!truth) notes += "The dataset has no truth: the bench rows give detection rates; the agreement table below "
                       "compares every centre with the iso11146 detector's.\n";
  notes += "us_per_frame is empty for " + args.name + ": its detections were not timed here.\n";
  std::string markdown = notes + "\n" + data::BenchTable(results, true);
  nlohmann::json without_truth;
  if (!truth) {  // agreement with the ISO 11146 centre on the same frames, the external detector first
    data::AgreementOptions agree;
    agree.detectors = compare;
    agree.external = {{args.name, detections.answers}};
    agree.threads = threads;
    const auto rows = data::RunAgreement(manifest, frames, agree);
    std::string table;
    CreateOutputFolder(args.out);
    without_truth = WriteAgreementFiles(args.out, rows, frames, agree.reference, "score " + source, table);
    markdown += "\nWithout truth: distance to the " + agree.reference + " centre (px, and / its D4sigma); "
                "repeatability (each frame twice, fresh detectors; '-': not run here)\n\n" + table;
  }
  nlohmann::json meta = {{"source", source},
                         {"detections_file", args.detections},
                         {"external_detector", args.name},
                         {"detectors", compare},
                         {"matched_by", detections.key},
                         {"rows", detections.rows},
                         {"missing_frames", detections.missing.size()},
                         {"missing_frame_rule", "a dataset frame without a row counts as not found"},
                         {"threads", threads},
                         {"frames", frames.size()},
                         {"beamguide_version", BEAMGUIDE_VERSION}};
  meta["detectors"].insert(meta["detectors"].begin(), args.name);
  nlohmann::json j = BenchJson(results, meta);
  if (!truth) j["without_truth"] = without_truth;
  const fs::path out(args.out);
  WriteBenchFolder(out, results, "beamguide score: " + args.detections + " on " + source, markdown, j);
  if (!args.no_plots) RunShareScript("plot_bench.py", ShellQuote(out.string()) + " 1>&2");
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "score: " << missing << "\n" << markdown.substr(notes.size() + 1) << "\nscore: results in "
              << out.string() << "\n";
  }
  return 0;
}

const CommandRegistrar kScore(
    "score", "Score detections made by any tool against a dataset's truth, beside built-in detectors",
    [](CLI::App& sub) {
      auto args = std::make_shared<ScoreArgs>();
      sub.add_option("dataset", args->dataset, "dataset folder with truth (e.g. record --preset benchmark-v1)")
          ->required();
      sub.add_option("detections", args->detections,
                     "CSV, one row per frame: frame or file, found, u_px, v_px[, sigma_u_px, sigma_v_px, signal] "
                     "(data/FORMAT.md)")
          ->required();
      sub.add_option("--name", args->name, "the external detector's name in the tables")->capture_default_str();
      sub.add_option("--compare", args->compare, "built-in detectors to run beside it (" + DetectorNamesText() + ")");
      sub.add_option("--out", args->out, "output folder")->capture_default_str();
      sub.add_option("--threads", args->threads, "worker threads (default: all cores)");
      sub.add_flag("--json", args->json, "print bench.json to stdout instead of the Markdown table");
      sub.add_flag("--no-plots", args->no_plots, "do not run scripts/plot_bench.py");
      sub.add_flag("--quiet", args->quiet, "no progress on stderr");
      sub.add_flag("--exact-crlb", args->exact_crlb, "exact Poisson x Gaussian CRLB per frame (slow)");
      return [args]() { return RunScore(*args); };
    });

}  // namespace
}  // namespace beamguide::apps
