// beamguide.render (the camera renderer) and beamguide._run_scenario (the
// closed loop; beamguide.run in __init__.py turns its output into numpy).
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/run_folder.h"
#include "beamguide/sim/loop/run_metrics.h"
#include "beamguide/sim/loop/scenario.h"
#include "beamguide/sim/loop/timeseries.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "bindings.h"
#include "convert.h"
#include "python_detector.h"

namespace beamguide::python {
namespace {

sim::BeamHit HitAt(const sim::CameraRenderer& renderer, double u_px, double v_px) {
  sim::BeamHit hit;
  hit.beam_on = true;
  hit.hit = true;
  renderer.model().PixelToDetector(u_px, v_px, hit.x_D_m, hit.y_D_m);
  hit.on_active_area = renderer.geometry().Contains(hit.x_D_m, hit.y_D_m);
  return hit;
}

py::tuple Render(double u_px, double v_px, const py::object& params, std::uint64_t seed, std::int64_t index,
                 std::optional<double> end_u_px, std::optional<double> end_v_px, std::uint64_t fixed_pattern_seed) {
  sim::CameraRenderer::Params p;
  LoadParams(ToYaml(params, "camera_renderer"), "camera_renderer", p);
  const sim::CameraRenderer renderer(p, Rng(fixed_pattern_seed));
  const sim::BeamHit start = HitAt(renderer, u_px, v_px);
  const sim::BeamHit end = HitAt(renderer, end_u_px.value_or(u_px), end_v_px.value_or(v_px));
  // one frame's noise from (seed, index): the same call gives the same bytes
  Rng rng = Rng(seed).Split("frame" + std::to_string(index));
  const sim::CameraRender r = renderer.Render(start, end, index, renderer.Timing(index).mid_s, rng);
  py::dict truth = TruthDict(r.truth);
  truth["saturated_pixels"] = r.saturated_pixels;
  truth["background_e"] = renderer.background_e();
  truth["read_noise_e"] = p.read_noise_e;
  truth["gain_e_per_adu"] = p.gain_e_per_adu;
  truth["black_level_adu"] = p.black_level_adu;
  truth["bit_depth"] = p.bit_depth;
  return py::make_tuple(ArrayFromMat(r.frame.image), truth);
}

// With `detector` (a Python function), the loop's camera detector calls it on
// each frame instead of the one the scenario names; the outputs name it
// "python:<name>". With `out` the folder is checked before the run and
// written after it: a run that fails leaves what was there untouched.
py::dict RunScenario(const std::string& path, const std::vector<std::string>& overrides,
                     const std::optional<std::string>& out, const py::object& detector, const std::string& name) {
  sim::Scenario scenario = sim::LoadScenario(path, overrides);
  std::unique_ptr<vision::SpotDetector> camera_detector;
  if (!detector.is_none()) {
    if (scenario.sensor.type != "camera") {
      throw ConfigError(scenario.source + ": a Python detector needs sensor.type camera, not " + scenario.sensor.type);
    }
    camera_detector = std::make_unique<PythonSpotDetector>(detector, name, vision::CameraModel(scenario.sensor.camera.camera));
  }
  if (out) PrepareOutputFolder(*out, "run folder");
  sim::RunResult result;
  sim::RunMetrics metrics;
  std::string metrics_json, timeseries, events;
  {
    py::gil_scoped_release release;
    result = sim::RunScenario(scenario, {}, {}, std::move(camera_detector));
    if (!detector.is_none()) {  // what ran, for metrics.json and config.yaml
      scenario.detector.name = "python:" + name;
      scenario.detector.params = YAML::Node(YAML::NodeType::Map);
    }
    metrics = sim::ComputeMetrics(scenario, result);
    metrics_json = sim::MetricsJson(scenario, result, metrics);
    timeseries = sim::TimeSeriesCsv(result);  // columns: sim/loop/timeseries.h
    events = sim::EventsCsv(result);
    if (out) sim::WriteRunFolder(*out, scenario, result, metrics);
  }
  py::dict d;
  d["metrics_json"] = metrics_json;
  d["timeseries_csv"] = timeseries;
  d["events_csv"] = events;
  return d;
}

}  // namespace

void BindSim(py::module_& m) {
  m.def("render", &Render, py::arg("u_px"), py::arg("v_px"), py::arg("params") = py::none(), py::arg("seed") = 1,
        py::arg("index") = 0, py::arg("end_u_px") = py::none(), py::arg("end_v_px") = py::none(),
        py::arg("fixed_pattern_seed") = 1,
        "Renders one camera frame with the spot centred at (u_px, v_px) (moving to (end_u_px, end_v_px) over\n"
        "the exposure, if given). params: the camera renderer's keys (sim/optics/camera_renderer.h) as a dict.\n"
        "Returns (image as uint16 array, truth dict). Same seed and index, same bytes.");
  m.def("_run_scenario", &RunScenario, py::arg("path"), py::arg("overrides"), py::arg("out") = py::none(),
        py::arg("detector") = py::none(), py::arg("name") = "");
  m.def("_timeseries_columns", [] {
    std::vector<std::tuple<std::string, std::string, std::string, bool>> out;
    for (const auto& c : sim::TimeSeriesColumns()) out.emplace_back(c.name, c.unit, c.description, c.numeric);
    return out;
  });
}

}  // namespace beamguide::python
