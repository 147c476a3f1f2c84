// apps::Sweep (apps/sweep.h): the synthetic sweeps of `record` and `bench`,
// and of beamguide.bench(synthetic=...) in Python (linked into both).
#include "apps/sweep.h"

#include <sys/mman.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <exception>
#include <mutex>
#include <thread>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/common/threads.h"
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

}  // namespace beamguide::apps
