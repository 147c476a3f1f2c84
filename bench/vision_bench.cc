// Spot detectors: microseconds per 128x128 frame for every detector in the
// factory (standard spot: sigma 1.5 px, 1000 e-, 10 e-/px, 2 e- read noise,
// 16-bit, offset 100 ADU, drifting along a closed path of 100 frames), and
// gauss-mle fits per second per core on an 11 x 11 (2*3 sigma + 1) window.
// Corner/cog: the closed loop's steady state, the spot on a pixel corner
// (63.5, 63.5) at 57k e- (cog's window re-centring takes two passes there).
// Read the CPU column: with other jobs on the machine, wall time inflates.
#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "beamguide/common/rng.h"
#include "tests/vision/synthetic_spot.h"
#include "beamguide/vision/acquisition.h"
#include "beamguide/vision/gauss_mle.h"
#include "beamguide/vision/spot_detector.h"

namespace bv = beamguide::vision;

namespace {

std::vector<bv::ImageFrame> Frames(int n) {
  beamguide::Rng rng(7);
  std::vector<bv::ImageFrame> frames;
  for (int i = 0; i < n; ++i) {
    // the spot drifts smoothly (< 0.5 px per frame), as in the closed loop
    bv::testing::SpotSpec s;
    s.u_px = 64.0 + 6.0 * std::sin(2.0 * M_PI * i / n);
    s.v_px = 64.0 + 4.0 * std::cos(2.0 * M_PI * i / n);
    frames.push_back(bv::testing::RenderFrame(bv::testing::FrameSpec{}, {s}, rng));
  }
  return frames;
}

// 100 noisy frames of a still spot on a pixel corner, closed-loop signal.
std::vector<bv::ImageFrame> CornerFrames(int n) {
  beamguide::Rng rng(8);
  std::vector<bv::ImageFrame> frames;
  bv::testing::SpotSpec s;
  s.u_px = s.v_px = 63.5;
  s.signal_e = 57000.0;
  for (int i = 0; i < n; ++i) frames.push_back(bv::testing::RenderFrame(bv::testing::FrameSpec{}, {s}, rng));
  return frames;
}

void BM_Detector(benchmark::State& state, const std::string& name, bool corner) {
  static const std::vector<bv::ImageFrame> drifting = Frames(100);
  static const std::vector<bv::ImageFrame> still = CornerFrames(100);
  const std::vector<bv::ImageFrame>& frames = corner ? still : drifting;
  YAML::Node cfg;
  cfg["offset_adu"] = 100.0;
  const bv::CameraModel camera{bv::CameraModel::Params{}};
  auto det = bv::MakeSpotDetector(name, cfg, camera);
  size_t i = 0;
  int found = 0;
  for (auto _ : state) {
    const bv::SpotMeasurement m = det->Detect(frames[i++ % frames.size()]);
    found += m.found();
    benchmark::DoNotOptimize(m);
  }
  state.counters["found_fraction"] = benchmark::Counter(double(found) / double(state.iterations()));
}

void BM_GaussMleFit(benchmark::State& state) {
  // windows in electrons with the spot near the centre, fit from a perturbed start
  beamguide::Rng rng(11);
  const int h = 5, n = 2 * h + 1;
  struct Win {
    std::vector<double> e;
    double u, v;
  };
  std::vector<Win> wins;
  bv::testing::FrameSpec fs;
  fs.width = fs.height = n;
  fs.offset_adu = 0.0;
  for (int i = 0; i < 64; ++i) {
    bv::testing::SpotSpec s;
    s.u_px = h + rng.Uniform(-0.5, 0.5);
    s.v_px = h + rng.Uniform(-0.5, 0.5);
    fs.read_noise_e = 2.0;
    fs.offset_adu = 50.0;
    const bv::ImageFrame f = bv::testing::RenderFrame(fs, {s}, rng);
    Win w;
    w.u = s.u_px;
    w.v = s.v_px;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) w.e.push_back(f.image.at<std::uint16_t>(y, x) - 50.0);
    }
    wins.push_back(std::move(w));
  }
  size_t i = 0;
  int converged = 0;
  for (auto _ : state) {
    const Win& w = wins[i++ % wins.size()];
    bv::GaussFitProblem p;
    p.data_e = w.e.data();
    p.width = p.height = n;
    p.u_px = w.u + 0.1;
    p.v_px = w.v - 0.1;
    p.signal_e = 900.0;
    p.background_e = 12.0;
    p.sigma_px = 1.5;
    const bv::GaussFitResult r = bv::FitPixelGaussian(p);
    converged += r.converged;
    benchmark::DoNotOptimize(r);
  }
  state.counters["fits_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["converged_fraction"] = benchmark::Counter(double(converged) / double(state.iterations()));
}

// The acquisition pass on a whole frame: a 1280x960 16-bit frame with a
// sigma 1.5 px spot (where the scale-space search must not miss a small spot),
// and with a sigma 40 px beam.
void BM_Acquire(benchmark::State& state, double sigma) {
  beamguide::Rng rng(12);
  bv::testing::FrameSpec fs;
  fs.width = 1280;
  fs.height = 960;
  bv::testing::SpotSpec s;
  s.u_px = 700.3;
  s.v_px = 420.8;
  s.sigma_px = sigma;
  s.signal_e = 2e3 * sigma * sigma;
  const bv::ImageFrame f = bv::testing::RenderFrame(fs, {s}, rng);
  int found = 0;
  for (auto _ : state) {
    const bv::SpotAcquisition a = bv::AcquireSpot(f);
    found += a.found;
    benchmark::DoNotOptimize(a);
  }
  state.counters["found_fraction"] = benchmark::Counter(double(found) / double(state.iterations()));
}

const int kRegistered = [] {
  for (const std::string& name : bv::SpotDetectorNames()) {
    benchmark::RegisterBenchmark(("Detect/" + name).c_str(), BM_Detector, name, false)->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("Corner/cog", BM_Detector, std::string("cog"), true)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("GaussMleFit/11x11", BM_GaussMleFit)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Acquire/1280x960/sigma1.5", BM_Acquire, 1.5)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Acquire/1280x960/sigma40", BM_Acquire, 40.0)->Unit(benchmark::kMicrosecond);
  return 0;
}();

}  // namespace

