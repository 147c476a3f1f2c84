// `beamguide record --scenario FILE --out DATASET`: a synthetic dataset from the
// camera renderer alone (sim/optics), a full-factorial sweep of spot size,
// signal, background, read noise and motion blur, with full ground truth.
// The same sweep feeds `beamguide bench --synthetic FILE` (in memory).
//
// Scenario file (every key optional; unknown keys are errors):
//   seed: 1
//   frames_per_condition: 100
//   range_px: 10            # true centres uniform in +-range_px around the image centre
//   renderer: {...}         # sim::CameraRenderer::Params (camera, gain, bit depth, hot pixels, ...)
//   sweep:                  # lists; one condition per combination
//     spot_sigma_px: [1.0, 2.0]
//     signal_e: [200, 500, 1000, 3000, 10000, 30000]
//     background_e_per_px: [5, 50]
//     read_noise_e: [5]
//     blur_px: [0]          # spot travel along u during the exposure
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <iostream>

#include "apps/command.h"
#include "apps/sweep.h"
#include "common/config_reader.h"
#include "common/errors.h"
#include "common/rng.h"
#include "data/dataset_writer.h"
#include "sim/optics/camera_renderer.h"

namespace beamguide::apps {

namespace {

struct SweepParams {
  std::vector<double> spot_sigma_px{1.0, 2.0};
  std::vector<double> signal_e{200, 500, 1000, 3000, 10000, 30000};
  std::vector<double> background_e_per_px{5, 50};
  std::vector<double> read_noise_e{5};
  std::vector<double> blur_px{0};

  template <class V>
  void VisitFields(V& v) {
    v("spot_sigma_px", spot_sigma_px);
    v("signal_e", signal_e);
    v("background_e_per_px", background_e_per_px);
    v("read_noise_e", read_noise_e);
    v("blur_px", blur_px);
  }
  void Validate() const {
    auto check = [](const std::vector<double>& values, const char* key, bool positive) {
      if (values.empty()) throw ConfigError(std::string("sweep.") + key + " must list at least one value");
      for (double x : values) {
        if (positive) {
          RequirePositive(x, std::string("sweep.") + key);
        } else {
          RequireNonNegative(x, std::string("sweep.") + key);
        }
      }
    };
    check(spot_sigma_px, "spot_sigma_px", true);
    check(signal_e, "signal_e", true);
    check(background_e_per_px, "background_e_per_px", false);
    check(read_noise_e, "read_noise_e", false);
    check(blur_px, "blur_px", false);
  }
};

struct ScenarioParams {
  std::int64_t seed = 1;
  int frames_per_condition = 100;
  double range_px = 10.0;
  sim::CameraRenderer::Params renderer;
  SweepParams sweep;

  template <class V>
  void VisitFields(V& v) {
    v("seed", seed);
    v("frames_per_condition", frames_per_condition);
    v("range_px", range_px);
    v.Child("renderer", renderer);
    v.Child("sweep", sweep);
  }
  void Validate() const {
    if (frames_per_condition < 1) throw ConfigError("frames_per_condition must be >= 1");
    RequireNonNegative(range_px, "range_px");
    renderer.Validate();
    sweep.Validate();
    const double half = 0.5 * std::min(renderer.camera.width_px, renderer.camera.height_px);
    if (range_px > half - 4.0) throw ConfigError("range_px must leave the spot 4 px from the border");
  }
};

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

YAML::Node StandardSweep() {
  // 24 conditions x 100 frames of 128x128 12-bit: sigma {1, 2} px, signal
  // 200 .. 30000 e-, background {5, 50} e-/px, 5 e- read noise, no blur
  YAML::Node n(YAML::NodeType::Map);
  n["seed"] = 1;
  return n;
}

data::DatasetManifest RenderSweep(const YAML::Node& scenario, const std::string& where, std::int64_t seed_override,
                                  int frames_override, const std::function<void(const data::DatasetManifest&)>& begin,
                                  const SweepFrameSink& sink) {
  ScenarioParams p;
  LoadParams(scenario, where, p);
  if (seed_override >= 0) p.seed = seed_override;
  if (frames_override > 0) p.frames_per_condition = frames_override;
  const vision::CameraModel camera(p.renderer.camera);

  // the manifest: sensor facts and one condition per combination
  data::DatasetManifest m;
  m.width_px = p.renderer.camera.width_px;
  m.height_px = p.renderer.camera.height_px;
  m.bit_depth = p.renderer.bit_depth;
  m.camera = p.renderer.camera;
  m.gain_e_per_adu = p.renderer.gain_e_per_adu;
  m.black_level_adu = p.renderer.black_level_adu;
  m.read_noise_e = p.renderer.read_noise_e;
  m.has_truth = true;
  m.provenance["generator"] = "beamguide record (sim::CameraRenderer)";
  m.provenance["version"] = BEAMGUIDE_VERSION;
  m.provenance["scenario"] = where;
  m.provenance["seed"] = std::to_string(p.seed);
  m.provenance["frames_per_condition"] = std::to_string(p.frames_per_condition);
  m.provenance["created_utc"] = UtcNow();
  struct Combo {
    double sigma, signal, background, read_noise, blur;
  };
  std::vector<Combo> combos;
  for (double s : p.sweep.spot_sigma_px)
    for (double b : p.sweep.background_e_per_px)
      for (double rn : p.sweep.read_noise_e)
        for (double bl : p.sweep.blur_px)
          for (double sig : p.sweep.signal_e) combos.push_back({s, sig, b, rn, bl});
  for (std::size_t i = 0; i < combos.size(); ++i) {
    char id[32];
    std::snprintf(id, sizeof(id), "c%03zu", i);
    const Combo& c = combos[i];
    m.conditions.push_back({id,
                            {{"spot_sigma_px", c.sigma},
                             {"signal_e", c.signal},
                             {"background_e_per_px", c.background},
                             {"read_noise_e", c.read_noise},
                             {"blur_px", c.blur}}});
  }
  if (begin) begin(m);

  const Rng root(static_cast<std::uint64_t>(p.seed));
  const double mpp = camera.metres_per_px();
  std::int64_t index = 0;  // frame number over the whole sweep
  for (std::size_t i = 0; i < combos.size(); ++i) {
    const Combo& c = combos[i];
    const std::string& id = m.conditions[i].id;
    // renderer for this condition: spot size, signal, background, read noise
    sim::CameraRenderer::Params rp = p.renderer;
    rp.beam_diameter_m = 4.0 * c.sigma * mpp;
    rp.read_noise_e = c.read_noise;
    rp.dark_current_e_per_s = 0.0;
    rp.ambient_e_per_px_per_s = c.background / rp.exposure_s;
    rp.beam_power_w = 1e-3;
    const double signal_per_mw = sim::CameraRenderer(rp, root.Split("fixed-pattern")).signal_e();
    rp.beam_power_w = 1e-3 * c.signal / signal_per_mw;
    const sim::CameraRenderer renderer(rp, root.Split("fixed-pattern"));
    Rng positions = root.Split("positions/" + id);
    Rng noise = root.Split("noise/" + id);
    for (int k = 0; k < p.frames_per_condition; ++k) {
      // true centre (mid-exposure) uniform around the image centre; blur along u
      const double u = camera.u0_px() + positions.Uniform(-p.range_px, p.range_px);
      const double v = camera.v0_px() + positions.Uniform(-p.range_px, p.range_px);
      sim::BeamHit start, end;
      start.beam_on = start.hit = start.on_active_area = true;
      end = start;
      camera.PixelToDetector(u - 0.5 * c.blur, v, start.x_D_m, start.y_D_m);
      camera.PixelToDetector(u + 0.5 * c.blur, v, end.x_D_m, end.y_D_m);
      const sim::CameraRender r = renderer.Render(start, end, index, static_cast<double>(index) * rp.frame_period_s, noise);
      ++index;
      sink(r.frame, r.truth, id);
    }
  }
  return m;
}

namespace {

struct RecordArgs {
  std::string scenario;
  std::string out;
  std::int64_t seed = -1;
  int frames = 0;
  bool overwrite = false;
  int png_compression = 1;
};

int RunRecord(const RecordArgs& args) {
  const YAML::Node scenario = args.scenario.empty() ? StandardSweep() : LoadYamlFile(args.scenario);
  const std::string where = args.scenario.empty() ? "standard sweep" : args.scenario;
  std::unique_ptr<data::DatasetWriter> writer;
  data::DatasetWriter::Params wp;
  wp.overwrite = args.overwrite;
  wp.png_compression = args.png_compression;
  std::int64_t total = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  RenderSweep(
      scenario, where, args.seed, args.frames,
      [&](const data::DatasetManifest& m) {
        writer = std::make_unique<data::DatasetWriter>(args.out, m, wp);
        total = static_cast<std::int64_t>(m.conditions.size()) * std::stoll(m.provenance.at("frames_per_condition"));
      },
      [&](const vision::ImageFrame& frame, const vision::SpotTruth& truth, const std::string& condition) {
        writer->Append(frame, &truth, {}, condition);
        ++done;
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last).count() > 0.5) {
          last = now;
          std::cerr << "record: " << done << "/" << total << " frames\r" << std::flush;
        }
      });
  const std::int64_t n = writer->Finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << std::string(40, ' ') << "\r";
  std::cout << "record: " << n << " frames in " << args.out << " (" << s << " s)\n";
  return 0;
}

const CommandRegistrar kRecord(
    "record", "Render a synthetic dataset (a sweep of spot, signal, background, noise, blur)", [](CLI::App& sub) {
      auto args = std::make_shared<RecordArgs>();
      sub.add_option("--scenario", args->scenario, "sweep scenario YAML (default: the standard sweep)");
      sub.add_option("--out", args->out, "dataset folder to create")->required();
      sub.add_option("--seed", args->seed, "override the scenario's seed");
      sub.add_option("--frames", args->frames, "override frames_per_condition");
      sub.add_option("--png-compression", args->png_compression, "PNG level 0..9")->capture_default_str();
      sub.add_flag("--overwrite", args->overwrite, "replace an existing dataset in --out");
      return [args]() { return RunRecord(*args); };
    });

}  // namespace
}  // namespace beamguide::apps
