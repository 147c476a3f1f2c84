// Renderer speed: one 128x128 camera frame with all noise on (target < 50 us),
// one PSD and one quad-cell sample, and the beam/detector intersection.
#include <benchmark/benchmark.h>

#include <cmath>

#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/optics/electrode_renderers.h"

namespace {

using namespace beamguide;
using namespace beamguide::sim;

BeamHit Hit(double x, double y, double theta, double phi) {
  BeamHit h;
  h.beam_on = h.hit = h.on_active_area = true;
  h.x_D_m = x;
  h.y_D_m = y;
  h.incidence_rad = theta;
  h.direction_D = Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
  return h;
}

// all noise on: shot, dark, ambient, read, hot pixels, reflection; a tilted
// ellipse (20 deg incidence at 35 deg azimuth) moving 0.2 px during the exposure
void BM_CameraFrame128AllNoise(benchmark::State& state) {
  CameraRenderer::Params p;
  p.hot_pixel_fraction = 5e-4;
  p.reflection_relative_intensity = state.range(0) ? 0.03 : 0.0;
  const CameraRenderer cam(p);
  Rng rng(1);
  CameraRender out;
  const BeamHit a = Hit(0.31e-3, -0.22e-3, 0.35, 0.6), b = Hit(0.33e-3, -0.22e-3, 0.35, 0.6);
  std::int64_t i = 0;
  for (auto _ : state) {
    cam.RenderInto(a, b, i++, 0.0, rng, out);
    benchmark::DoNotOptimize(out.frame.image.data);
  }
  state.counters["substeps"] = out.substeps;
}
BENCHMARK(BM_CameraFrame128AllNoise)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Building a camera: its hot pixels and its exact background tables (paid once a run)
void BM_CameraRendererConstruct(benchmark::State& state) {
  CameraRenderer::Params p;
  p.hot_pixel_fraction = 5e-4;
  for (auto _ : state) {
    const CameraRenderer cam(p);
    benchmark::DoNotOptimize(cam.background_table().data());
  }
}
BENCHMARK(BM_CameraRendererConstruct)->Unit(benchmark::kMillisecond);

// a fast-moving spot (5 px per exposure): motion blur with many sub-exposures
void BM_CameraFrame128FastMotion(benchmark::State& state) {
  const CameraRenderer cam(CameraRenderer::Params{});
  Rng rng(2);
  CameraRender out;
  const BeamHit a = Hit(-0.25e-3, 0.0, 0.35, 0.6), b = Hit(0.25e-3, 0.0, 0.35, 0.6);
  for (auto _ : state) {
    cam.RenderInto(a, b, 0, 0.0, rng, out);
    benchmark::DoNotOptimize(out.frame.image.data);
  }
  state.counters["substeps"] = out.substeps;
}
BENCHMARK(BM_CameraFrame128FastMotion)->Unit(benchmark::kMicrosecond);

void BM_CameraFrameVga(benchmark::State& state) {
  CameraRenderer::Params p;
  p.camera.width_px = 640;
  p.camera.height_px = 480;
  p.camera.field_of_view_x_m = 64e-3;
  const CameraRenderer cam(p);
  Rng rng(3);
  CameraRender out;
  const BeamHit a = Hit(0.31e-3, -0.22e-3, 0.35, 0.6);
  for (auto _ : state) {
    cam.RenderInto(a, a, 0, 0.0, rng, out);
    benchmark::DoNotOptimize(out.frame.image.data);
  }
}
BENCHMARK(BM_CameraFrameVga)->Unit(benchmark::kMicrosecond);

void BM_PsdSample(benchmark::State& state) {
  const PsdRenderer psd(PsdRenderer::Params{});
  Rng rng(4);
  const BeamHit h = Hit(1.2e-3, -0.7e-3, 0.2, 0.3);
  std::int64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(psd.Sample(h, i++, 0.0, rng));
}
BENCHMARK(BM_PsdSample)->Unit(benchmark::kNanosecond);

void BM_QuadCellSample(benchmark::State& state) {
  const QuadCellRenderer quad(QuadCellRenderer::Params{});
  Rng rng(5);
  const BeamHit h = Hit(0.1e-3, -0.07e-3, 0.2, 0.3);
  std::int64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(quad.Sample(h, i++, 0.0, rng));
}
BENCHMARK(BM_QuadCellSample)->Unit(benchmark::kNanosecond);

void BM_IntersectBeam(benchmark::State& state) {
  guidance::BeamRay ray;
  ray.origin_W = Eigen::Vector3d(0.55, 0.0, 1.5);
  ray.direction_W = Eigen::Vector3d(0.05, 0.3, -1.5).normalized();
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() = Eigen::Vector3d(0.6, 0.3, 0.0);
  X_WT.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const DetectorGeometry g;
  for (auto _ : state) benchmark::DoNotOptimize(IntersectBeam(ray, X_WT, g));
}
BENCHMARK(BM_IntersectBeam)->Unit(benchmark::kNanosecond);

}  // namespace

namespace {
// the background alone (beam off): the floor of the frame cost
void BM_CameraFrame128BeamOff(benchmark::State& state) {
  const CameraRenderer cam(CameraRenderer::Params{});
  Rng rng(6);
  CameraRender out;
  const BeamHit off;
  for (auto _ : state) {
    cam.RenderInto(off, off, 0, 0.0, rng, out);
    benchmark::DoNotOptimize(out.frame.image.data);
  }
}
BENCHMARK(BM_CameraFrame128BeamOff)->Unit(benchmark::kMicrosecond);
}  // namespace

namespace {
// The closed loop's frame (koren1987_base.yaml: 0.6 mm beam, 0.3 mW, sigma 1.5 px,
// default noise and hot pixels), whole (arg 0) or only the 25 x 25 px tracking
// window the detector reads (arg 1), with either generator (arg 2: 1 sequential;
// whole frames only).
void BM_CameraFrame128Loop(benchmark::State& state) {
  CameraRenderer::Params p;
  p.beam_diameter_m = 0.6e-3;
  p.beam_power_w = 0.3e-3;
  if (state.range(1)) p.noise_generator = "sequential";
  const CameraRenderer cam(p);
  Rng rng(7);
  CameraRender out;
  const BeamHit a = Hit(0.031e-3, -0.022e-3, 0.0, 0.0), b = Hit(0.033e-3, -0.022e-3, 0.0, 0.0);
  const cv::Rect window = state.range(0) ? cv::Rect(52, 52, 25, 25) : cv::Rect();
  std::int64_t i = 0;
  for (auto _ : state) {
    cam.RenderInto(a, b, i++, 0.0, rng, out, window);
    benchmark::DoNotOptimize(out.frame.image.data);
  }
}
BENCHMARK(BM_CameraFrame128Loop)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Unit(benchmark::kMicrosecond);
}  // namespace
