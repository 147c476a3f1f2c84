// data/ throughput: reading 128x128 16-bit frames (a PNG folder, or a
// dataset's raw frame container) against replaying them with cog (target:
// detection adds < 20 % to decoding), the detector benchmark on 1 and 2
// threads, and the cost of recording frames with DatasetWriter next to
// rendering them, as PNG or raw (target: < 2x slowdown).
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "beamguide/common/rng.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/data/prefetch_source.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/vision/spot_detector.h"

namespace {

using namespace beamguide;
namespace fs = std::filesystem;

constexpr int kFrames = 200;

sim::CameraRenderer::Params RendererParams() {
  sim::CameraRenderer::Params p;
  p.camera.width_px = 128;
  p.camera.height_px = 128;
  return p;
}

sim::CameraRender RenderOne(const sim::CameraRenderer& r, int i, Rng& rng) {
  sim::BeamHit a;
  a.beam_on = a.hit = a.on_active_area = true;
  a.x_D_m = 1e-5 * (i % 50 - 25);
  a.y_D_m = -0.8e-5 * (i % 40 - 20);
  return r.Render(a, a, i, 0.0008 * i, rng);
}

// a folder of kFrames rendered 128x128 frames (12 bits in 16-bit PNG), made once
std::string Folder() {
  const fs::path d = fs::temp_directory_path() / "beamguide_data_bench_frames";
  static bool made = false;
  if (!made) {
    made = true;
    fs::remove_all(d);
    fs::create_directories(d);
    const sim::CameraRenderer renderer(RendererParams());
    Rng rng(1);
    for (int i = 0; i < kFrames; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "f%04d.png", i);
      const sim::CameraRender r = RenderOne(renderer, i, rng);
      cv::imwrite((d / name).string(), r.frame.image, {cv::IMWRITE_PNG_COMPRESSION, 1});
    }
  }
  return d.string();
}

// the same frames as a dataset with raw storage (frames.raw), made once
std::string RawDataset() {
  const fs::path d = fs::temp_directory_path() / "beamguide_data_bench_raw";
  static bool made = false;
  if (!made) {
    made = true;
    fs::remove_all(d);
    auto src = data::OpenFrameSource(Folder());
    data::DatasetManifest m = src->info().manifest;
    m.frame_storage = data::FrameStorage::kRaw;
    data::DatasetWriter w(d.string(), m);
    data::FrameRecord rec;
    while (src->Next(rec)) w.Append(rec.frame, nullptr);
    w.Finish();
  }
  return d.string();
}

// arg 0: the source, 0 = PNG folder, 1 = raw dataset
std::string Source(const benchmark::State& state) { return state.range(0) ? RawDataset() : Folder(); }

void BM_DecodeOnly(benchmark::State& state) {
  const std::string dir = Source(state);
  for (auto _ : state) {
    auto src = data::OpenFrameSource(dir);
    data::FrameRecord rec;
    while (src->Next(rec)) benchmark::DoNotOptimize(rec.frame.image.data);
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_DecodeOnly)->ArgName("raw")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// replay with cog; arg 0 the source (0 PNG folder, 1 raw dataset), arg 1 = decode on a prefetch thread
void BM_ReplayCog(benchmark::State& state) {
  const std::string dir = Source(state);
  const vision::CameraModel camera(RendererParams().camera);
  auto cog = vision::MakeSpotDetector("cog", camera);
  std::int64_t found = 0;
  for (auto _ : state) {
    auto src = data::OpenFrameSource(dir);
    if (state.range(1)) src = data::Prefetch(std::move(src), 32);
    data::FrameRecord rec;
    while (src->Next(rec)) found += cog->Detect(rec.frame).found() ? 1 : 0;
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
  state.counters["found_fraction"] = static_cast<double>(found) / static_cast<double>(state.iterations() * kFrames);
}
BENCHMARK(BM_ReplayCog)
    ->ArgNames({"raw", "prefetch"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// cog alone on frames already in memory
void BM_CogOnly(benchmark::State& state) {
  auto src = data::OpenFrameSource(Folder());
  const auto frames = data::ReadAll(*src);
  auto cog = vision::MakeSpotDetector("cog", vision::CameraModel(RendererParams().camera));
  for (auto _ : state) {
    for (const auto& f : frames) benchmark::DoNotOptimize(cog->Detect(f.frame));
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_CogOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// the detector benchmark over all detectors, 4 conditions x 50 frames, on 1 or 2 threads
void BM_BenchThreads(benchmark::State& state) {
  auto src = data::OpenFrameSource(Folder());
  data::DatasetManifest m = src->info().manifest;
  auto frames = data::ReadAll(*src);
  m.conditions = {{"a", {}}, {"b", {}}, {"c", {}}, {"d", {}}};
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i].condition = std::string(1, static_cast<char>('a' + i % 4));
  data::BenchOptions opt;
  opt.detectors = vision::SpotDetectorNames();
  opt.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(data::RunBench(m, frames, opt));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(frames.size() * opt.detectors.size()));
}
BENCHMARK(BM_BenchThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// rendering frames, without and with recording them. arg 0: 0 no writer, 1
// writer in the calling thread, 2 writer on its background thread; arg 1: 0 PNG, 1 raw
void BM_RenderAndRecord(benchmark::State& state) {
  const sim::CameraRenderer renderer(RendererParams());
  data::DatasetManifest m;
  m.width_px = m.height_px = 128;
  m.bit_depth = 12;
  m.camera = RendererParams().camera;
  m.has_truth = true;
  m.frame_storage = state.range(1) ? data::FrameStorage::kRaw : data::FrameStorage::kPng;
  m.extra_columns = {"theta1_rad", "theta2_rad", "mode"};
  const fs::path dir = fs::temp_directory_path() / "beamguide_data_bench_record";
  Rng rng(2);
  std::int64_t n = 0;
  for (auto _ : state) {
    std::unique_ptr<data::DatasetWriter> w;
    if (state.range(0)) {
      state.PauseTiming();
      fs::remove_all(dir);
      data::DatasetWriter::Params p;
      p.background = state.range(0) == 2;
      w = std::make_unique<data::DatasetWriter>(dir.string(), m, p);
      state.ResumeTiming();
    }
    for (int i = 0; i < kFrames; ++i) {
      const sim::CameraRender r = RenderOne(renderer, i, rng);
      if (w) w->Append(r.frame, &r.truth, {"0.1", "0.2", "endpoint"});
      benchmark::DoNotOptimize(r.frame.image.data);
    }
    if (w) n += w->Finish();
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
}
BENCHMARK(BM_RenderAndRecord)
    ->ArgNames({"writer", "raw"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
