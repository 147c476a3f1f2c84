// `beamguide record --scenario FILE --out DATASET`: a synthetic dataset from the
// camera renderer alone (sim/optics), a full-factorial sweep of spot size,
// signal, background, read noise and motion blur, with full ground truth.
// The same sweep feeds `beamguide bench --synthetic FILE` (in memory). The
// conditions render in parallel (--threads), each from its own random streams,
// and are written in order: the dataset's bytes do not depend on the thread count.
// --format png (default: one PNG per frame, for any tool) or raw (frames.raw).
// --preset benchmark-v1 records a frozen benchmark (apps/benchmark_preset.h)
// and prints its SHA-256 beside the published one.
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
#include <sys/mman.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>

#include "apps/benchmark_preset.h"
#include "apps/command.h"
#include "apps/option_checks.h"
#include "apps/threads_option.h"
#include "apps/sweep.h"
#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/common/sha256.h"
#include "beamguide/common/threads.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/sim/optics/camera_renderer.h"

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

// Asks for transparent huge pages under a large image (Linux, THP in madvise
// mode): one page fault per 2 MB instead of one per 4 kB. Harmless elsewhere.
void AdviseHugePages(const cv::Mat& m) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(m.data);
  const std::uintptr_t end = begin + m.total() * m.elemSize();
  const std::uintptr_t lo = (begin + kHuge - 1) & ~(kHuge - 1), hi = end & ~(kHuge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)m;
#endif
}

}  // namespace

YAML::Node StandardSweep() {
  // 24 conditions x 100 frames of 128x128 12-bit: sigma {1, 2} px, signal
  // 200 .. 30000 e-, background {5, 50} e-/px, 5 e- read noise, no blur
  YAML::Node n(YAML::NodeType::Map);
  n["seed"] = 1;
  return n;
}

struct Sweep::Impl {
  struct Combo {
    double sigma, signal, background, read_noise, blur;
  };
  ScenarioParams p;
  data::DatasetManifest manifest;
  std::vector<Combo> combos;
};

Sweep::Sweep(const YAML::Node& scenario, const std::string& where, std::int64_t seed_override, int frames_override)
    : impl_(std::make_unique<Impl>()) {
  ScenarioParams& p = impl_->p;
  LoadParams(scenario, where, p);
  if (seed_override >= 0) p.seed = seed_override;
  if (frames_override > 0) p.frames_per_condition = frames_override;

  // the manifest: sensor facts and one condition per combination
  data::DatasetManifest& m = impl_->manifest;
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
  auto& combos = impl_->combos;
  for (double s : p.sweep.spot_sigma_px)
    for (double b : p.sweep.background_e_per_px)
      for (double rn : p.sweep.read_noise_e)
        for (double bl : p.sweep.blur_px)
          for (double sig : p.sweep.signal_e) combos.push_back({s, sig, b, rn, bl});
  for (std::size_t i = 0; i < combos.size(); ++i) {
    char id[32];
    std::snprintf(id, sizeof(id), "c%03zu", i);
    const Impl::Combo& c = combos[i];
    m.conditions.push_back({id,
                            {{"spot_sigma_px", c.sigma},
                             {"signal_e", c.signal},
                             {"background_e_per_px", c.background},
                             {"read_noise_e", c.read_noise},
                             {"blur_px", c.blur}}});
  }
}

Sweep::~Sweep() = default;

const data::DatasetManifest& Sweep::manifest() const { return impl_->manifest; }
int Sweep::frames_per_condition() const { return impl_->p.frames_per_condition; }
std::int64_t Sweep::frames() const {
  return static_cast<std::int64_t>(impl_->combos.size()) * impl_->p.frames_per_condition;
}

std::vector<data::FrameRecord> Sweep::RenderCondition(std::size_t i) const {
  const ScenarioParams& p = impl_->p;
  const Impl::Combo& c = impl_->combos.at(i);
  const std::string& id = impl_->manifest.conditions[i].id;
  const vision::CameraModel camera(p.renderer.camera);
  const Rng root(static_cast<std::uint64_t>(p.seed));
  const double mpp = camera.metres_per_px();
  // renderer for this condition (one per call: a renderer is not thread-safe)
  sim::CameraRenderer::Params rp = p.renderer;
  rp.beam_diameter_m = 4.0 * c.sigma * mpp;
  rp.read_noise_e = c.read_noise;
  rp.dark_current_e_per_s = 0.0;
  rp.ambient_e_per_px_per_s = c.background / rp.exposure_s;
  // the signal of 1 mW, from a probe without background or read noise: the
  // signal depends on the optics only, and the noise tables are what makes a
  // renderer slow to build
  sim::CameraRenderer::Params probe = rp;
  probe.beam_power_w = 1e-3;
  probe.ambient_e_per_px_per_s = 0.0;
  probe.read_noise_e = 0.0;
  const double signal_per_mw = sim::CameraRenderer(probe, root.Split("fixed-pattern")).signal_e();
  rp.beam_power_w = 1e-3 * c.signal / signal_per_mw;
  const sim::CameraRenderer renderer(rp, root.Split("fixed-pattern"));
  Rng positions = root.Split("positions/" + id);
  Rng noise = root.Split("noise/" + id);
  std::vector<data::FrameRecord> out(static_cast<std::size_t>(p.frames_per_condition));
  std::int64_t index = static_cast<std::int64_t>(i) * p.frames_per_condition;  // over the whole sweep
  // the condition's frames live in one block, rendered through one scratch
  // frame: a fresh 32 kB image per frame cost 8 page faults, more than the
  // rendering itself on this VM (bench keeps every frame in memory)
  const int w = p.renderer.camera.width_px, h = p.renderer.camera.height_px;
  cv::Mat block(p.frames_per_condition * h, w, CV_16UC1);
  AdviseHugePages(block);
  sim::CameraRender scratch;
  int k = 0;
  for (auto& rec : out) {
    // true centre (mid-exposure) uniform around the image centre; blur along u
    const double u = camera.u0_px() + positions.Uniform(-p.range_px, p.range_px);
    const double v = camera.v0_px() + positions.Uniform(-p.range_px, p.range_px);
    sim::BeamHit start, end;
    start.beam_on = start.hit = start.on_active_area = true;
    end = start;
    camera.PixelToDetector(u - 0.5 * c.blur, v, start.x_D_m, start.y_D_m);
    camera.PixelToDetector(u + 0.5 * c.blur, v, end.x_D_m, end.y_D_m);
    renderer.RenderInto(start, end, index, static_cast<double>(index) * rp.frame_period_s, noise, scratch);
    rec.frame.image = block.rowRange(k * h, (k + 1) * h);
    scratch.frame.image.copyTo(rec.frame.image);
    rec.frame.index = scratch.frame.index;
    rec.frame.time_s = scratch.frame.time_s;
    rec.frame.bit_depth = scratch.frame.bit_depth;
    rec.has_truth = true;
    rec.truth = scratch.truth;
    ++k;
    rec.condition = id;
    rec.file = id + "#" + std::to_string(index);
    ++index;
  }
  return out;
}

void Sweep::Render(int threads, const SweepFrameSink& sink) const {
  const std::size_t n = impl_->combos.size();
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), 1, n);
  const std::size_t window = 2 * workers;  // conditions rendered but not yet delivered, at most
  std::vector<std::vector<data::FrameRecord>> rendered(n);
  std::vector<char> ready(n, 0);
  std::mutex mutex;
  std::condition_variable cv;
  std::size_t next = 0, delivered = 0;
  std::exception_ptr error;
  auto work = [&] {
    for (;;) {
      std::size_t i = 0;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return error || next >= n || next < delivered + window; });
        if (error || next >= n) return;
        i = next++;
      }
      try {
        auto frames = RenderCondition(i);
        std::lock_guard<std::mutex> lock(mutex);
        rendered[i] = std::move(frames);
        ready[i] = 1;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  StartThreads(pool, workers, work, [&] {
    std::lock_guard<std::mutex> lock(mutex);
    next = n;
    cv.notify_all();
  });
  // deliver in condition order on this thread
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<data::FrameRecord> frames;
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return ready[i] || error; });
      if (!ready[i]) break;
      frames = std::move(rendered[i]);
    }
    try {
      for (auto& f : frames) sink(f);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      delivered = i + 1;
      if (error) break;
    }
    cv.notify_all();
  }
  cv.notify_all();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

namespace {

struct RecordArgs {
  std::string scenario;
  std::string out;
  std::int64_t seed = -1;
  int frames = 0;
  int threads = 0;
  bool overwrite = false;
  int png_compression = 1;
  std::string format = "png";
  std::string preset;
};

// The checksum of a recorded preset, and whether it is the published one.
void PrintPresetChecksum(const BenchmarkPreset& preset, const std::string& folder) {
  Sha256 sha;
  std::uintmax_t bytes = 0;
  for (const auto& name : BenchmarkChecksumFiles()) {
    const std::string path = (std::filesystem::path(folder) / name).string();
    sha.UpdateFile(path);
    bytes += std::filesystem::file_size(path);
  }
  const std::string hex = sha.HexDigest();
  std::cout << "record: " << preset.name << " sha256 " << hex << " (" << bytes << " bytes: manifest.yaml, frames.csv, "
            << "frames.raw in that order)\n";
  if (hex == preset.sha256) {
    std::cout << "record: this is the published " << preset.name << " checksum: scores on it are comparable\n";
  } else {
    std::cerr << "record: warning: the published " << preset.name << " checksum is " << preset.sha256
              << ": this machine rendered other bytes, so its scores are not comparable with published ones\n";
  }
}

int RunRecord(const RecordArgs& args) {
  const BenchmarkPreset* preset = args.preset.empty() ? nullptr : &FindBenchmarkPreset(args.preset);
  YAML::Node scenario = args.scenario.empty() ? StandardSweep() : LoadYamlFile(args.scenario);
  std::string where = args.scenario.empty() ? "standard sweep" : args.scenario;
  if (preset) {
    scenario = YAML::Load(preset->scenario_yaml);
    where = "preset " + preset->name;
  }
  const Sweep sweep(scenario, where, args.seed, args.frames);
  data::DatasetManifest m = sweep.manifest();
  m.frame_storage = data::ParseFrameStorage(args.format, "record --format");
  if (preset) {
    // the same bytes on every machine and day: raw frames (PNG bytes depend on
    // the zlib build), and no creation time or tool version in the manifest
    m.frame_storage = data::FrameStorage::kRaw;
    m.provenance.erase("created_utc");
    m.provenance.erase("version");
    m.provenance["preset"] = preset->name;
  }
  data::DatasetWriter::Params wp;
  wp.overwrite = args.overwrite;
  wp.png_compression = args.png_compression;
  // a frozen benchmark keeps the container layout its checksum was published with
  if (preset) wp.raw_container_version = 1;
  data::DatasetWriter writer(args.out, m, wp);
  const int threads = ThreadsOption(args.threads, "record");
  const std::int64_t total = sweep.frames();
  std::int64_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  sweep.Render(threads, [&](data::FrameRecord& f) {
    writer.Append(f.frame, &f.truth, {}, f.condition);
    ++done;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() > 0.5) {
      last = now;
      std::cerr << "record: " << done << "/" << total << " frames\r" << std::flush;
    }
  });
  const std::int64_t n = writer.Finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << std::string(40, ' ') << "\r";
  std::cout << "record: " << n << " frames in " << args.out << " (" << data::ToString(m.frame_storage) << ", " << s
            << " s)\n";
  if (preset) PrintPresetChecksum(*preset, args.out);
  return 0;
}

const CommandRegistrar kRecord(
    "record", "Render a synthetic dataset (a sweep of spot, signal, background, noise, blur)", [](CLI::App& sub) {
      auto args = std::make_shared<RecordArgs>();
      auto* scenario = sub.add_option("--scenario", args->scenario, "sweep scenario YAML (default: the standard sweep)");
      sub.add_option("--out", args->out, "dataset folder to create")->required();
      auto* seed = sub.add_option("--seed", args->seed, "override the scenario's seed");
      auto* frames = sub.add_option("--frames", args->frames, "override frames_per_condition");
      auto* format = sub.add_option("--format", args->format, "frame storage: png (one file per frame) or raw (frames.raw)")
          ->capture_default_str();
      sub.add_option("--preset", args->preset,
                     "a frozen benchmark (benchmark-v1): fixed sweep, raw frames, prints its sha256")
          ->excludes(scenario)
          ->excludes(seed)
          ->excludes(frames)
          ->excludes(format);
      sub.add_option("--threads", args->threads, "render threads (default: all cores); same bytes for any count");
      sub.add_option("--png-compression", args->png_compression, "PNG level 0..9")->capture_default_str();
      sub.add_flag("--overwrite", args->overwrite, "replace an existing dataset in --out");
      return [args, frames]() {
        RequireAtLeast(frames, args->frames, 1, "record");
        return RunRecord(*args);
      };
    });

}  // namespace
}  // namespace beamguide::apps
