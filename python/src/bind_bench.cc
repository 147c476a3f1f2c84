// beamguide.bench's C++ half: Python detectors called back on every frame of a
// dataset or of a synthetic sweep rendered in memory (each call timed here,
// with the conversions it needs) and scored with bench's statistics
// (data::ScoreAnswers), beside built-in detectors run on the same frames
// (data::RunBench): the same table, and with `out` the same folder, as
// `beamguide bench`.
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apps/bench_outputs.h"
#include "apps/sweep.h"
#include "apps/threads_option.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/vision/spot_detector.h"
#include "bindings.h"
#include "convert.h"
#include "python_detector.h"

namespace beamguide::python {
namespace {

using Clock = std::chrono::steady_clock;

struct Frames {
  data::DatasetManifest manifest;
  std::vector<data::FrameRecord> records;
  std::string source;  // as bench.md and bench.json name it
};

Frames ReadDataset(const std::string& dataset, bool skip_bad_frames) {
  Frames f;
  data::ReadOptions read;
  read.skip_bad_frames = skip_bad_frames;
  auto src = data::OpenFrameSource(dataset, read);
  f.manifest = src->info().manifest;
  f.records = data::ReadAll(*src);
  f.source = src->info().kind + " " + src->info().path;
  return f;
}

// The sweep as `beamguide bench --synthetic` renders it: the same frames for the same sweep and seed.
Frames RenderSweep(const YAML::Node& scenario, const std::string& where, std::int64_t seed, int frames, int threads) {
  Frames f;
  const apps::Sweep sweep(scenario, where, seed, frames);
  f.manifest = sweep.manifest();
  f.records.reserve(static_cast<std::size_t>(sweep.frames()));
  sweep.Render(threads, [&](data::FrameRecord& r) { f.records.push_back(std::move(r)); });
  f.source = "synthetic " + where + " (seed " + f.manifest.provenance["seed"] + ")";
  return f;
}

// synthetic: a sweep file's path, a dict of its keys, or True for the standard sweep
std::pair<YAML::Node, std::string> SweepScenario(const py::object& synthetic) {
  if (py::isinstance<py::bool_>(synthetic)) return {apps::StandardSweep(), "standard sweep"};
  if (py::isinstance<py::dict>(synthetic)) return {ToYaml(synthetic, "synthetic"), "synthetic sweep"};
  const std::string path = py::str(synthetic);
  return {LoadYamlFile(path), path};
}

// bench --detector-config: detector name -> map of its keys
YAML::Node DetectorConfig(const py::object& config) {
  if (config.is_none()) return {};
  const YAML::Node node = ToYaml(config, "detector_config");
  if (!node.IsMap()) throw ConfigError("bench: detector_config: expected a dict of detector name -> dict of its keys");
  const std::vector<std::string> names = vision::SpotDetectorNames();
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw ConfigError("bench: detector_config: '" + name + "' is not a detector name");
    }
    if (!kv.second.IsMap()) throw ConfigError("bench: detector_config: " + name + ": expected a dict of its keys");
  }
  return node;
}

// {"markdown", "csv", "frames"}: the bench table, Python detectors first (in
// the given order), then the built-ins; with `out`, bench's folder
py::dict Bench(const std::optional<std::string>& dataset, const py::object& synthetic,
               const std::vector<std::pair<std::string, py::object>>& python,
               const std::vector<std::string>& builtins, int threads_requested, bool exact_crlb, std::int64_t seed,
               int frames_per_condition, const py::object& detector_config, bool skip_bad_frames,
               const std::optional<std::string>& out) {
  const int threads = apps::ThreadsOption(threads_requested, "bench");
  data::BenchOptions options;
  options.detectors = builtins;
  options.threads = threads;
  options.exact_crlb = exact_crlb;
  options.detector_config = DetectorConfig(detector_config);
  if (out) apps::CreateOutputFolder(*out);  // before the work, not after
  Frames frames;
  const auto t0 = Clock::now();
  if (dataset) {
    py::gil_scoped_release release;
    frames = ReadDataset(*dataset, skip_bad_frames);
  } else {
    const auto [scenario, where] = SweepScenario(synthetic);
    py::gil_scoped_release release;
    frames = RenderSweep(scenario, where, seed, frames_per_condition, threads);
  }
  if (frames.records.empty()) throw InputError("bench: the source gave no frame");
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();

  const auto t1 = Clock::now();
  std::vector<data::BenchResult> results;
  for (const auto& [name, fn] : python) {
    std::vector<vision::SpotMeasurement> answers;
    std::vector<double> us;
    answers.reserve(frames.records.size());
    us.reserve(frames.records.size());
    for (const auto& f : frames.records) {
      // the time of one call back into Python: the array view, the call, reading its answer
      const auto a = Clock::now();
      answers.push_back(CallDetector(fn, f.frame.image, "detector '" + name + "' on frame " + std::to_string(f.frame.index)));
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
    }
    py::gil_scoped_release release;
    auto rows = data::ScoreAnswers(name, frames.manifest, frames.records, answers, options, us);
    results.insert(results.end(), rows.begin(), rows.end());
  }
  if (!builtins.empty()) {
    py::gil_scoped_release release;
    auto rows = data::RunBench(frames.manifest, frames.records, options);
    results.insert(results.end(), rows.begin(), rows.end());
  }
  const double run_s = std::chrono::duration<double>(Clock::now() - t1).count();
  const std::string markdown = data::BenchTable(results, true);
  if (out) {
    std::vector<std::string> names;
    for (const auto& p : python) names.push_back(p.first);
    names.insert(names.end(), builtins.begin(), builtins.end());
    const nlohmann::json meta = {{"source", frames.source},
                                 {"detectors", names},
                                 {"threads", threads},
                                 {"frames", frames.records.size()},
                                 {"wall_s", run_s},
                                 {"frames_ready_s", load_s},
                                 {"beamguide_version", BEAMGUIDE_VERSION}};
    py::gil_scoped_release release;
    apps::WriteBenchFolder(*out, results, "beamguide.bench: " + frames.source, markdown,
                           apps::BenchJson(results, meta));
  }
  py::dict d;
  d["markdown"] = markdown;
  d["csv"] = data::BenchTable(results, false);
  d["frames"] = frames.records.size();
  return d;
}

}  // namespace

void BindBench(py::module_& m) {
  m.def("_bench", &Bench, py::arg("dataset"), py::arg("synthetic"), py::arg("python"), py::arg("builtins"),
        py::arg("threads"), py::arg("exact_crlb"), py::arg("seed"), py::arg("frames"), py::arg("detector_config"),
        py::arg("skip_bad_frames"), py::arg("out"));
}

}  // namespace beamguide::python
