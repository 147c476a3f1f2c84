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

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "tests/vision/synthetic_spot.h"
#include "beamguide/vision/accuracy_stats.h"
#include "beamguide/vision/crlb.h"
#include "beamguide/vision/detectors.h"
#include "beamguide/vision/spot_detector.h"

#include <opencv2/core.hpp>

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
  EXPECT_EQ(names.size(), 9u);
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
  // 10 e-/px, 2 e- read noise, 11 x 11 window). gauss-mle: within 10% (an
  // efficient estimator). The others: the ratio at 1000 frames on this seed,
  // plus 10-20% (this test prints each ratio: vision_test --gtest_filter=SpotDetectors.AccuracyAgainstCrlb):
  //  - cog 1.067 (7x7 window re-centred on the estimate: background noise
  //    weighted by x^2 of the window; more with the window on the peak pixel,
  //    whose truncation bias grows with the sub-pixel phase, cog_window_test.cc),
  //  - cog-threshold 1.077 and iwcog 1.076 (both suppress the background pixels),
  //  - correlation 1.054 (the NCC peak is close to a matched filter; the
  //    log-parabola interpolation costs a little),
  //  - blob 1.067 (it measures like cog, around its chosen component),
  //  - moments-binary 2.338 and vpdot2 2.259 (binary area centroids: each pixel
  //    counts 0 or 1, so the information in the grey levels is thrown away).
  const std::map<std::string, double> bound = {
      {"gauss-mle", 1.10},     {"cog", 1.20},          {"cog-threshold", 1.25}, {"iwcog", 1.25},
      {"moments-binary", 2.65}, {"correlation", 1.20}, {"blob", 1.20},          {"vpdot2", 2.6},
      // the ISO 11146 centroid over +-6 sigma, with pixels counted above 3 noise sigmas
      {"iso11146", 1.20}};
  const char* only = std::getenv("BEAMGUIDE_VISION_ONLY");  // exploration: one detector
  for (const auto& name : SpotDetectorNames()) {
    if (only && name != only) continue;
    const auto s = RunStandard(name, name == "gauss-mle" ? 2000 : 1000, 42);
    std::printf("%-15s %s\n", name.c_str(), s.ToString().c_str());
    EXPECT_EQ(s.false_detections, 0) << name;
    EXPECT_GE(s.detection_rate, 0.995) << name;
    EXPECT_LE(s.rmse_over_crlb, bound.at(name)) << name;
    if (name == "gauss-mle") {
      // unbiased: each axis' mean error within 3 standard errors of zero
      const double se = s.rmse_px / std::sqrt(double(s.detected));
      EXPECT_LT(std::fabs(s.bias_u_px), 3.0 * se);
      EXPECT_LT(std::fabs(s.bias_v_px), 3.0 * se);
    }
  }
}


// Frames with no beam: background only, background with hot pixels (single and
// a pair), the beam off while hot pixels stay; 8- and 16-bit. Every detector,
// with its tracking state kept across the sequence, must never say found.
TEST(SpotDetectors, NoFalseDetections) {
  Rng rng(7);
  Rng noise = rng.Split("noise");
  std::vector<ImageFrame> frames;
  for (int bits : {16, 8}) {
    FrameSpec fs;
    fs.bit_depth = bits;
    fs.offset_adu = bits == 8 ? 20.0 : 100.0;
    for (int k = 0; k < 60; ++k) {
      ImageFrame f = RenderFrame(fs, {}, noise);  // background only / beam off
      const int kind = k % 3;
      if (kind >= 1) {
        // hot pixels, up to full scale
        const double full = bits == 8 ? 255.0 : 4095.0;
        for (int h = 0; h < 6; ++h) {
          const int x = 3 + int(rng.Uniform(0, 120)), y = 3 + int(rng.Uniform(0, 120));
          const double val = rng.Uniform(0.3, 1.0) * full;
          if (bits == 8) f.image.at<std::uint8_t>(y, x) = std::uint8_t(val);
          else f.image.at<std::uint16_t>(y, x) = std::uint16_t(val);
        }
      }
      if (kind == 2) {
        // a hot pair (fails the 3-pixel search score) and a 2x2 hot cluster
        // (passes it, fails the size test)
        const int x = 40 + k, y = 30;
        const int v = bits == 8 ? 250 : 3000;
        auto set = [&](int yy, int xx) {
          if (bits == 8) f.image.at<std::uint8_t>(yy, xx) = std::uint8_t(v);
          else f.image.at<std::uint16_t>(yy, xx) = std::uint16_t(v);
        };
        set(y, x);
        set(y, x + 1);
        set(y + 60, x);
        set(y + 61, x);
        set(y + 60, x + 1);
        set(y + 61, x + 1);
      }
      f.index = k;
      frames.push_back(f);
    }
  }
  for (const auto& name : SpotDetectorNames()) {
    auto d16 = Make(name);
    YAML::Node c8;
    c8["offset_adu"] = 20.0;
    auto d8 = MakeSpotDetector(name, c8, Camera());
    int found = 0;
    for (const ImageFrame& f : frames) {
      const SpotMeasurement m = (f.image.depth() == CV_8U ? d8 : d16)->Detect(f);
      if (m.found()) {
        ++found;
        ADD_FAILURE() << name << " frame " << f.index << " depth " << f.image.depth() << " at " << m.u_px << ","
                      << m.v_px << " sigma " << m.sigma_px << " snr " << m.snr << " signal " << m.signal;
      }
    }
    EXPECT_EQ(found, 0) << name;
  }
}

// A real spot among hot pixels is still found where it is.
TEST(SpotDetectors, SpotAmongHotPixels) {
  Rng rng(9);
  FrameSpec fs;
  for (const auto& name : SpotDetectorNames()) {
    auto det = Make(name);
    int ok = 0;
    for (int k = 0; k < 40; ++k) {
      SpotSpec s;
      s.u_px = 50.0 + rng.Uniform(0, 20);
      s.v_px = 50.0 + rng.Uniform(0, 20);
      ImageFrame f = RenderFrame(fs, {s}, rng);
      // hot pixels everywhere but on the spot (inside its window they would bias any centroid)
      for (int h = 0; h < 8; ++h) {
        const int x = 10 + 15 * h, y = 120 - 14 * h;
        if (std::hypot(x - s.u_px, y - s.v_px) > 10.0) f.image.at<std::uint16_t>(y, x) = 4000;
      }
      const SpotMeasurement m = det->Detect(f);
      // 0.6 px is > 5 rms for the grey-level estimators; the binary ones
      // (0.17 px rms per axis) get 0.8 px
      const double tol = (name == "vpdot2" || name == "moments-binary") ? 0.8 : 0.6;
      if (m.found() && std::hypot(m.u_px - s.u_px, m.v_px - s.v_px) < tol) ++ok;
      else ADD_FAILURE() << name << " " << ToString(m.status) << " " << m.u_px - s.u_px << " " << m.v_px - s.v_px;
    }
    EXPECT_EQ(ok, 40) << name;
  }
}

// blob picks the real spot over a reflection half as bright (and the others,
// whose ambiguity test fires only above 0.7, measure the real spot as well);
// two equal spots are ambiguous, never found.
TEST(SpotDetectors, ReflectionHalfAsBright) {
  Rng rng(13);
  FrameSpec fs;
  for (const auto& name : SpotDetectorNames()) {
    auto det = Make(name);
    int right = 0, ambiguous_equal = 0;
    for (int k = 0; k < 30; ++k) {
      SpotSpec real, refl;
      real.u_px = 40.0 + rng.Uniform(0, 50);
      real.v_px = 40.0 + rng.Uniform(0, 50);
      refl.u_px = real.u_px + (k % 2 ? 25.0 : -22.0);
      refl.v_px = real.v_px + (k % 3 ? 12.0 : -9.0);
      refl.signal_e = 0.5 * real.signal_e;
      refl.sigma_px = 1.8;  // a reflection is a little wider and dimmer
      det->Reset();
      const SpotMeasurement m = det->Detect(RenderFrame(fs, {real, refl}, rng));
      if (m.found() && std::hypot(m.u_px - real.u_px, m.v_px - real.v_px) < 0.6) ++right;
      // iso11146 compares candidates on its coarse levels too, where the wider
      // reflection scores relatively better: ambiguous is its honest answer there
      else if (name == "iso11146" && m.status == SpotStatus::kAmbiguous) ++right;
      SpotSpec twin = refl;
      twin.signal_e = real.signal_e;
      twin.sigma_px = real.sigma_px;
      det->Reset();
      const SpotMeasurement e = det->Detect(RenderFrame(fs, {real, twin}, rng));
      if (e.status == SpotStatus::kAmbiguous) ++ambiguous_equal;
      EXPECT_FALSE(e.found()) << name << " took one of two equal spots";
    }
    EXPECT_EQ(right, 30) << name;
    EXPECT_EQ(ambiguous_equal, 30) << name;
  }
}

// A spot cut by the image border is on_border; a clipped peak is saturated.
TEST(SpotDetectors, BorderAndSaturation) {
  Rng rng(17);
  FrameSpec fs;
  for (const auto& name : SpotDetectorNames()) {
    auto det = Make(name);
    for (double u : {0.3, 1.5, 126.6}) {
      SpotSpec s;
      s.u_px = u;
      s.v_px = 60.2;
      det->Reset();
      const SpotMeasurement m = det->Detect(RenderFrame(fs, {s}, rng));
      EXPECT_EQ(m.status, SpotStatus::kOnBorder) << name << " u " << u << " got " << ToString(m.status) << " at "
                                                 << m.u_px << "," << m.v_px << " snr " << m.snr << " sigma "
                                                 << m.sigma_px << " signal " << m.signal;
    }
    FrameSpec sat = fs;
    sat.bit_depth = 12;
    SpotSpec bright;
    bright.signal_e = 200000.0;  // peak ~14000 e- > 4095 ADU
    det->Reset();
    const SpotMeasurement m = det->Detect(RenderFrame(sat, {bright}, rng));
    EXPECT_EQ(m.status, SpotStatus::kSaturated) << name << " got " << ToString(m.status);
  }
}

// 8-bit frames work like 16-bit ones.
TEST(SpotDetectors, EightBitFrames) {
  Rng rng(19);
  FrameSpec fs;
  fs.bit_depth = 8;
  fs.offset_adu = 20.0;
  YAML::Node cfg;
  cfg["offset_adu"] = 20.0;
  for (const auto& name : SpotDetectorNames()) {
    auto det = MakeSpotDetector(name, cfg, Camera());
    SpotSpec s;
    s.signal_e = 2000.0;
    const SpotMeasurement m = det->Detect(RenderFrame(fs, {s}, rng));
    EXPECT_TRUE(m.found()) << name << " " << ToString(m.status);
    EXPECT_NEAR(m.u_px, s.u_px, 0.5) << name;
    EXPECT_NEAR(m.v_px, s.v_px, 0.5) << name;
    double x = 0, y = 0;
    Camera().PixelToDetector(m.u_px, m.v_px, x, y);
    EXPECT_DOUBLE_EQ(m.x_m, x) << name;
    EXPECT_DOUBLE_EQ(m.y_m, y) << name;
  }
}

// Bad input: an empty image, a colour image, a float image: InputError naming the problem.
TEST(SpotDetectors, BadInput) {
  for (const auto& name : SpotDetectorNames()) {
    auto det = MakeSpotDetector(name, Camera());
    ImageFrame empty;
    EXPECT_THROW(det->Detect(empty), InputError) << name;
    ImageFrame colour;
    colour.image = cv::Mat(64, 64, CV_8UC3, cv::Scalar(10, 10, 10));
    try {
      det->Detect(colour);
      ADD_FAILURE() << name << ": no error for a 3-channel image";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("3 channels"), std::string::npos) << e.what();
    }
    ImageFrame flt;
    flt.image = cv::Mat(64, 64, CV_32F, cv::Scalar(1.0));
    EXPECT_THROW(det->Detect(flt), InputError) << name;
    ImageFrame line;
    line.image = cv::Mat(1, 64, CV_8U, cv::Scalar(9));
    EXPECT_THROW(det->Detect(line), InputError) << name;
    // tiny, thin, saturated-flat and strided (ROI) frames: a status, never a crash
    for (const cv::Mat& img : {cv::Mat(3, 3, CV_16U, cv::Scalar(500)), cv::Mat(5, 200, CV_8U, cv::Scalar(3)),
                               cv::Mat(64, 64, CV_16U, cv::Scalar(65535)), cv::Mat(64, 64, CV_8U, cv::Scalar(0))}) {
      ImageFrame f;
      f.image = img.clone();
      if (img.cols == 3) f.image.at<std::uint16_t>(1, 1) = 4000;
      EXPECT_NO_THROW(det->Detect(f)) << name << " " << img.cols << "x" << img.rows;
      EXPECT_FALSE(det->Detect(f).found()) << name << " " << img.cols << "x" << img.rows;
    }
    Rng rng(31);
    const ImageFrame big = RenderFrame(FrameSpec{}, {SpotSpec{}}, rng);
    ImageFrame roi;
    roi.image = big.image(cv::Rect(30, 30, 70, 70));  // not continuous
    const SpotMeasurement m = MakeSpotDetector(name, SensorConfig(), Camera())->Detect(roi);
    EXPECT_TRUE(m.found()) << name << " on a strided view: " << ToString(m.status);
    EXPECT_NEAR(m.u_px, SpotSpec{}.u_px - 30.0, 0.6) << name;
  }
}

// Tracking accuracy (no Reset between frames): the closed loop's use. The
// spot drifts along a closed path at up to 0.5 px per frame; every detector,
// with its state kept, stays within its stated bound (as in AccuracyAgainstCrlb).
TEST(SpotDetectors, TrackingAccuracy) {
  const std::map<std::string, double> bound = {
      {"gauss-mle", 1.10},     {"cog", 1.20},          {"cog-threshold", 1.25}, {"iwcog", 1.25},
      {"moments-binary", 2.65}, {"correlation", 1.20}, {"blob", 1.20},          {"vpdot2", 2.6},
      {"iso11146", 1.20}};
  const double crlb = 0.0724;  // exact bound of the standard case, phase-averaged
  Rng rng(29);
  FrameSpec fs;
  for (const auto& name : SpotDetectorNames()) {
    auto det = Make(name);
    AccuracyStats stats;
    for (int k = 0; k < 400; ++k) {
      SpotSpec s;
      s.u_px = 64.0 + 20.0 * std::sin(2.0 * M_PI * k / 400.0);
      s.v_px = 64.0 + 12.0 * std::cos(2.0 * M_PI * k / 400.0);
      stats.Add(det->Detect(RenderFrame(fs, {s}, rng)), TruthOf(s), 0.0, crlb, crlb);
    }
    const auto sum = stats.summary();
    std::printf("tracking %-15s %s\n", name.c_str(), sum.ToString().c_str());
    EXPECT_EQ(sum.false_detections, 0) << name;
    EXPECT_GE(sum.detection_rate, 0.995) << name;
    EXPECT_LE(sum.rmse_over_crlb, bound.at(name)) << name;
  }
}

// vpdot2 as a tracker: it follows a moving spot, reports the beam off as no
// spot (dropping its tracker), and re-seeds when the spot comes back elsewhere.
TEST(VpDot2Detector, LossAndReacquisition) {
  Rng rng(23);
  FrameSpec fs;
  YAML::Node fixed;
  fixed["adapt_scale"] = false;  // the tracker itself, not the scale adapter around it
  auto det = Make("vpdot2", fixed);
  auto* vp = dynamic_cast<VpDot2Detector*>(det.get());
  ASSERT_NE(vp, nullptr);
  SpotSpec s;
  s.u_px = 40.2;
  s.v_px = 50.7;
  for (int k = 0; k < 20; ++k) {
    s.u_px += 0.8;  // moving at 0.8 px per frame
    const SpotMeasurement m = det->Detect(RenderFrame(fs, {s}, rng));
    ASSERT_TRUE(m.found()) << k;
    EXPECT_NEAR(m.u_px, s.u_px, 0.6);
    EXPECT_TRUE(vp->tracking());
  }
  SpotSpec off = s;
  off.signal_e = 0.0;
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(det->Detect(RenderFrame(fs, {off}, rng)).status, SpotStatus::kNoSpot);
    EXPECT_FALSE(vp->tracking());
  }
  s.u_px = 90.4;  // back, 30 px away: beyond what vpDot2 can follow
  s.v_px = 80.1;
  const SpotMeasurement m = det->Detect(RenderFrame(fs, {s}, rng));
  EXPECT_TRUE(m.found());
  EXPECT_NEAR(m.u_px, s.u_px, 0.6);
  EXPECT_NEAR(m.v_px, s.v_px, 0.6);
  EXPECT_TRUE(vp->tracking());
}

}  // namespace
}  // namespace beamguide::vision
