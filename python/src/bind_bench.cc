// beamguide.bench's C++ half: Python detectors called back on every frame of a
// dataset (each call timed here, with the conversions it needs) and scored with
// bench's statistics (data::ScoreAnswers), beside built-in detectors run on
// the same frames (data::RunBench): the same table as `beamguide bench`.
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/frame_source.h"
#include "bindings.h"
#include "convert.h"

namespace beamguide::python {
namespace {

// fn's answer: (found, u_px, v_px) or a dict with found, u_px, v_px and
// optionally cov_uu_px2, cov_uv_px2, cov_vv_px2, signal (Detector.detect's dict is one)
vision::SpotMeasurement Answer(const py::handle& result, const std::string& where) {
  vision::SpotMeasurement m;
  bool found = false;
  if (py::isinstance<py::dict>(result)) {
    const auto d = py::reinterpret_borrow<py::dict>(result);
    for (const char* key : {"found", "u_px", "v_px"}) {
      if (!d.contains(key)) throw ConfigError(where + ": the dict has no '" + key + "'");
    }
    found = py::bool_(d["found"]);
    m.u_px = py::float_(d["u_px"]);
    m.v_px = py::float_(d["v_px"]);
    if (d.contains("cov_uu_px2")) m.cov_uu_px2 = py::float_(d["cov_uu_px2"]);
    if (d.contains("cov_uv_px2")) m.cov_uv_px2 = py::float_(d["cov_uv_px2"]);
    if (d.contains("cov_vv_px2")) m.cov_vv_px2 = py::float_(d["cov_vv_px2"]);
    if (d.contains("signal")) m.signal = py::float_(d["signal"]);
  } else if (py::isinstance<py::tuple>(result) || py::isinstance<py::list>(result)) {
    const auto t = py::reinterpret_borrow<py::sequence>(result);
    if (t.size() != 3) throw ConfigError(where + ": expected (found, u_px, v_px), got " + std::to_string(t.size()) + " items");
    found = py::bool_(t[0]);
    m.u_px = py::float_(t[1]);
    m.v_px = py::float_(t[2]);
  } else {
    throw ConfigError(where + ": expected (found, u_px, v_px) or a dict, got " +
                      std::string(py::str(result.get_type().attr("__name__"))));
  }
  if (found && !(std::isfinite(m.u_px) && std::isfinite(m.v_px))) {
    throw ConfigError(where + ": found a spot at a non-finite centre");
  }
  m.status = found ? vision::SpotStatus::kFound : vision::SpotStatus::kNoSpot;
  return m;
}

// {"markdown", "csv"}: the bench table, Python detectors first (in the given order), then the built-ins
py::dict Bench(const std::string& dataset, const std::vector<std::pair<std::string, py::object>>& python,
               const std::vector<std::string>& builtins, int threads, bool exact_crlb) {
  std::unique_ptr<data::FrameSource> source;
  std::vector<data::FrameRecord> frames;
  {
    py::gil_scoped_release release;
    source = data::OpenFrameSource(dataset);
    frames = data::ReadAll(*source);
  }
  if (frames.empty()) throw InputError(dataset + ": no frame");
  const data::DatasetManifest& manifest = source->info().manifest;
  data::BenchOptions options;
  options.detectors = builtins;
  options.threads = threads;
  options.exact_crlb = exact_crlb;
  std::vector<data::BenchResult> results;
  for (const auto& [name, fn] : python) {
    std::vector<vision::SpotMeasurement> answers;
    std::vector<double> us;
    answers.reserve(frames.size());
    us.reserve(frames.size());
    for (const auto& f : frames) {
      // the time of one call back into Python: the array view, the call, reading its answer
      const auto a = std::chrono::steady_clock::now();
      const py::object result = fn(ArrayFromMat(f.frame.image));
      answers.push_back(Answer(result, "detector '" + name + "' on frame " + std::to_string(f.frame.index)));
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
    }
    py::gil_scoped_release release;
    auto rows = data::ScoreAnswers(name, manifest, frames, answers, options, us);
    results.insert(results.end(), rows.begin(), rows.end());
  }
  if (!builtins.empty()) {
    py::gil_scoped_release release;
    auto rows = data::RunBench(manifest, frames, options);
    results.insert(results.end(), rows.begin(), rows.end());
  }
  py::dict out;
  out["markdown"] = data::BenchTable(results, true);
  out["csv"] = data::BenchTable(results, false);
  out["frames"] = frames.size();
  return out;
}

}  // namespace

void BindBench(py::module_& m) {
  m.def("_bench", &Bench, py::arg("dataset"), py::arg("python"), py::arg("builtins"), py::arg("threads"),
        py::arg("exact_crlb"));
}

}  // namespace beamguide::python
