// Image spot detectors on synthetic frames with sub-pixel truth (DESIGN.md
// section 8): accuracy against the Cramér-Rao bound, loss detection, the
// reflection, the border, saturation, and bad input.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "tests/vision/synthetic_spot.h"
#include "vision/accuracy_stats.h"
#include "vision/crlb.h"
#include "vision/detectors.h"
#include "vision/spot_detector.h"

namespace beamguide::vision {
namespace {

using testing::FrameSpec;
using testing::RenderFrame;
using testing::SpotSpec;

CameraModel Camera() { return CameraModel(CameraModel::Params{}); }

// The sensor of the standard case: offset 100 ADU, gain 1 e-/ADU, 2 e- read noise.
YAML::Node SensorConfig() {
  YAML::Node n;
  n["offset_adu"] = 100.0;
  n["gain_e_per_adu"] = 1.0;
  n["read_noise_e"] = 2.0;
  return n;
}

std::unique_ptr<SpotDetector> Make(const std::string& name, YAML::Node extra = YAML::Node()) {
  YAML::Node cfg = SensorConfig();
  if (extra && extra.IsMap()) {
    for (auto it = extra.begin(); it != extra.end(); ++it) cfg[it->first.as<std::string>()] = it->second;
  }
  return MakeSpotDetector(name, cfg, Camera());
}

SpotTruth TruthOf(const SpotSpec& s) {
  SpotTruth t;
  t.beam_on = s.signal_e > 0.0;
  t.on_active_area = true;
  t.u_px = s.u_px;
  t.v_px = s.v_px;
  t.signal_e = s.signal_e;
  t.sigma_u_px = t.sigma_v_px = s.sigma_px;
  return t;
}

// Standard case: sigma 1.5 px, 1000 e-, 10 e-/px, 2 e- read noise; the
// sub-pixel phase runs over a 20 x 20 grid of the pixel, the integer position
// wanders around the frame centre.
AccuracyStats::Summary RunStandard(const std::string& name, int frames, std::uint64_t seed) {
  YAML::Node extra;
  if (const char* w = std::getenv("BEAMGUIDE_VISION_WINDOW")) extra["window_half_px"] = std::atoi(w);
  auto det = Make(name, extra);
  Rng rng(seed);
  Rng noise = rng.Split("noise");
  FrameSpec fs;
  // the exact bound, averaged over a 4 x 4 grid of phases (it varies by ~2% with phase)
  double crlb_var = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      CrlbSpot cs;
      cs.u_px = 64.0 + (i + 0.5) / 4.0 - 0.5;
      cs.v_px = 64.0 + (j + 0.5) / 4.0 - 0.5;
      const CrlbResult r = PixelGaussianCrlb(cs);
      crlb_var += r.sd_u_px * r.sd_u_px / 16.0;
    }
  }
  const double crlb = std::sqrt(crlb_var);
  AccuracyStats stats;
  for (int k = 0; k < frames; ++k) {
    SpotSpec s;
    const int cell = k % 400;
    s.u_px = 60.0 + rng.Uniform(0.0, 8.0);
    s.u_px = std::floor(s.u_px) - 0.5 + ((cell % 20) + 0.5) / 20.0;
    s.v_px = 60.0 + rng.Uniform(0.0, 8.0);
    s.v_px = std::floor(s.v_px) - 0.5 + ((cell / 20) + 0.5) / 20.0;
    const ImageFrame f = RenderFrame(fs, {s}, noise);
    det->Reset();
    const auto t0 = std::chrono::steady_clock::now();
    const SpotMeasurement m = det->Detect(f);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    stats.Add(m, TruthOf(s), us, crlb, crlb);
  }
  return stats.summary();
}

TEST(SpotDetectorFactory, NamesAndErrors) {
  const auto names = SpotDetectorNames();
  EXPECT_EQ(names.size(), 8u);
  for (const auto& n : names) {
    auto d = MakeSpotDetector(n, Camera());
    ASSERT_TRUE(d);
    EXPECT_EQ(d->name(), n);
  }
  try {
    MakeSpotDetector("sobel", Camera());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gauss-mle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeSpotDetector("psd", Camera()), ConfigError);
  YAML::Node bad;
  bad["window_half"] = 3;  // no unit suffix: not a key
  EXPECT_THROW(MakeSpotDetector("cog", bad, Camera()), ConfigError);
  YAML::Node nan = YAML::Load("{read_noise_e: .nan}");
  try {
    MakeSpotDetector("gauss-mle", nan, Camera());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("read_noise_e"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeSpotDetector("iwcog", YAML::Load("{weight_sigma_px: -1}"), Camera()), ConfigError);
}

TEST(SpotDetectors, AccuracyAgainstCrlb) {
  // Bounds on RMSE / CRLB (exact bound 0.0724 px for sigma 1.5 px, 1000 e-,
  // 10 e-/px, 2 e- read noise, 11 x 11 window). gauss-mle: the 10%.
  // The others: measured ratio at 1000 frames on this seed (gauss-mle 2000), plus ~10%:
  //  - cog 1.21 (7x7 window: background noise weighted by x^2 of the window),
  //  - cog-threshold 1.11 and iwcog 1.10 (both suppress the background pixels),
  //  - correlation 1.08 (the NCC peak is close to a matched filter; the
  //    log-parabola interpolation costs a little),
  //  - blob 1.21 (it measures like cog, around its chosen component),
  //  - moments-binary 2.36 and vpdot2 2.32 (binary area centroids: each pixel
  //    counts 0 or 1, so the information in the grey levels is thrown away).
  const std::map<std::string, double> bound = {
      {"gauss-mle", 1.10},     {"cog", 1.35},          {"cog-threshold", 1.25}, {"iwcog", 1.25},
      {"moments-binary", 2.65}, {"correlation", 1.20}, {"blob", 1.35},          {"vpdot2", 2.6}};
  const char* only = std::getenv("BEAMGUIDE_VISION_ONLY");  // exploration: one detector
  for (const auto& name : SpotDetectorNames()) {
    if (only && name != only) continue;
    const auto s = RunStandard(name, name == "gauss-mle" ? 2000 : 1000, 42);
    std::printf("%-15s %s\n", name.c_str(), s.ToString().c_str());
    EXPECT_EQ(s.false_detections, 0) << name;
    EXPECT_GE(s.detection_rate, 0.995) << name;
    EXPECT_LE(s.rmse_over_crlb, bound.at(name)) << name;
  }
}

}  // namespace
}  // namespace beamguide::vision
