// Detectors with their defaults on spots of any size (sigma 1 to 50 px), with
// and without a background up to half of full scale (uniform or a gradient),
// hot pixels, a weaker reflection and a saturated core; the acquisition's
// false detections on spot-free frames; the ISO 11146 diameters.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "beamguide/common/rng.h"
#include "beamguide/vision/acquisition.h"
#include "beamguide/vision/spot_detector.h"
#include "tests/vision/synthetic_spot.h"

namespace beamguide::vision {
namespace {

using testing::FrameSpec;
using testing::SpotSpec;

// A frame of the given size, one spot (and optionally a second at 40% of its
// signal), a background in electrons that may rise linearly across the frame.
ImageFrame Frame(int size, double sigma, double signal_e, double background_e, double gradient_e_per_px,
                 std::uint64_t seed, int bit_depth = 16, bool reflection = false) {
  FrameSpec f;
  f.width = f.height = size;
  f.background_e = background_e;
  f.bit_depth = bit_depth;
  f.offset_adu = bit_depth <= 8 ? 2.0 : 100.0;
  f.read_noise_e = 3.0;
  f.gain_e_per_adu = bit_depth <= 8 ? 8.0 : 1.0;
  std::vector<SpotSpec> spots{{0.43 * size + 0.37, 0.52 * size + 0.21, sigma, signal_e}};
  if (reflection) spots.push_back({0.75 * size, 0.25 * size, 1.5 * sigma, 0.4 * signal_e});
  cv::Mat mu = testing::ExpectedElectrons(f, spots);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) mu.at<double>(y, x) += gradient_e_per_px * (x + 0.5 * y);
  }
  Rng rng(seed);
  ImageFrame frame;
  frame.bit_depth = bit_depth;
  const double full = std::ldexp(1.0, bit_depth) - 1.0;
  frame.image.create(size, size, bit_depth <= 8 ? CV_8U : CV_16U);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double e = static_cast<double>(rng.Poisson(mu.at<double>(y, x))) + rng.Normal(0.0, f.read_noise_e);
      const double adu = std::clamp(std::round(e / f.gain_e_per_adu + f.offset_adu), 0.0, full);
      if (bit_depth <= 8) frame.image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(adu);
      else frame.image.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(adu);
    }
  }
  return frame;
}

struct Case {
  double sigma;
  double background_e;  // per pixel
  double gradient;      // e- per pixel per pixel
};

const std::vector<std::string> kCameraDetectors = {"cog", "gauss-mle", "blob", "vpdot2", "iso11146",
                                                   "iwcog", "cog-threshold", "correlation", "moments-binary"};

// Location bound as a fraction of sigma: 3%; 10% for the thresholding
// detectors, whose binary region centroid counts each pixel as 0 or 1 (at the
// design point they are 2.3x the CRLB, detectors_test.cc).
double BoundFraction(const std::string& name) {
  return name == "vpdot2" || name == "moments-binary" ? 0.10 : 0.03;
}

// Every camera detector with default parameters finds the spot and places it
// within max(0.3 px, 3% of sigma) of the truth (10% for the thresholding ones) (the spot carries 4e4 e- per
// sigma^2, so shot noise alone is far below that), for sigma 1, 5, 20, 50 px,
// with no background, a uniform one at half of the 16-bit full scale, and a
// gradient across the frame.
TEST(AdaptiveDetectors, FindSpotsOfAnySizeWithDefaults) {
  const CameraModel camera{CameraModel::Params{}};
  const std::vector<Case> cases = {{1.0, 0, 0},      {5.0, 0, 0},      {20.0, 0, 0},     {50.0, 0, 0},
                                   {1.0, 3e4, 0},    {5.0, 3e4, 0},    {20.0, 3e4, 0},   {50.0, 3e4, 0},
                                   {5.0, 1e3, 20.0}, {20.0, 1e3, 20.0}, {50.0, 1e3, 8.0}};
  for (const Case& c : cases) {
    const int size = c.sigma < 10 ? 128 : static_cast<int>(14 * c.sigma);
    const double signal = 4e4 * std::max(1.0, c.sigma * c.sigma) * (c.background_e > 0 ? 4.0 : 1.0);
    const ImageFrame frame = Frame(size, c.sigma, signal, c.background_e, c.gradient, 7);
    const double u = 0.43 * size + 0.37, v = 0.52 * size + 0.21;
    for (const std::string& name : kCameraDetectors) {
      auto det = MakeSpotDetector(name, camera);
      const SpotMeasurement m = det->Detect(frame);
      const std::string what = name + " sigma " + std::to_string(c.sigma) + " background " +
                               std::to_string(c.background_e) + " gradient " + std::to_string(c.gradient);
      ASSERT_TRUE(m.found()) << what << ": " << ToString(m.status);
      const double bound = std::max(0.3, BoundFraction(name) * c.sigma);
      EXPECT_NEAR(m.u_px, u, bound) << what;
      EXPECT_NEAR(m.v_px, v, bound) << what;
      EXPECT_GT(m.scale_px, 0.0) << what;
      EXPECT_NEAR(m.scale_px, c.sigma, 0.15 * c.sigma + 0.3) << what;
    }
  }
}

// At the closed loop's spot (sigma 1.5 px) the adapter changes nothing: the
// same numbers as the fixed detector, bit for bit, frame after frame.
TEST(AdaptiveDetectors, DesignSpotGivesTheFixedDetectorsNumbers) {
  const CameraModel camera{CameraModel::Params{}};
  YAML::Node fixed;
  fixed["adapt_scale"] = false;
  for (const std::string name : {"cog", "gauss-mle", "blob", "vpdot2", "iwcog", "correlation"}) {
    auto a = MakeSpotDetector(name, camera);
    auto f = MakeSpotDetector(name, fixed, camera);
    Rng rng(3);
    for (int k = 0; k < 30; ++k) {
      SpotSpec s;
      s.u_px = 60.0 + 0.3 * k;
      s.v_px = 66.0 - 0.2 * k;
      s.signal_e = k == 10 ? 0.0 : 5000.0;  // one frame without the beam: a loss and a re-acquisition
      const ImageFrame frame = testing::RenderFrame(FrameSpec{}, {s}, rng);
      const SpotMeasurement ma = a->Detect(frame), mf = f->Detect(frame);
      ASSERT_EQ(ma.status, mf.status) << name << " frame " << k;
      EXPECT_EQ(ma.u_px, mf.u_px) << name << " frame " << k;
      EXPECT_EQ(ma.v_px, mf.v_px) << name << " frame " << k;
      EXPECT_EQ(ma.cov_uu_px2, mf.cov_uu_px2) << name << " frame " << k;
      EXPECT_EQ(ma.binning, 1);
    }
  }
}

// Spot-free frames (read and shot noise, hot pixels, a gradient): the
// acquisition's detection statistic stays below its threshold.
TEST(Acquisition, NoFalseDetectionsOnSpotFreeFrames) {
  int false_detections = 0;
  const int n = 300;
  double max_snr = 0.0;
  for (int k = 0; k < n; ++k) {
    const int size = k % 3 == 0 ? 64 : (k % 3 == 1 ? 128 : 320);
    ImageFrame f = Frame(size, 1.5, 0.0, k % 2 ? 2e3 : 20.0, k % 4 == 0 ? 5.0 : 0.0, 100 + k);
    // a few hot pixels (single pixels far above the background)
    Rng rng(900 + k);
    for (int h = 0; h < 5; ++h) f.image.at<std::uint16_t>(int(rng.Uniform() * size), int(rng.Uniform() * size)) = 60000;
    const SpotAcquisition a = AcquireSpot(f);
    max_snr = std::max(max_snr, a.snr);
    false_detections += a.found;
  }
  EXPECT_EQ(false_detections, 0) << "max SNR " << max_snr;
  EXPECT_LT(max_snr, AcquisitionParams{}.detect_sigmas);
}

// A reflection at 40% of the signal: the detectors keep the main spot.
TEST(AdaptiveDetectors, KeepTheMainSpotBesideAReflection) {
  const CameraModel camera{CameraModel::Params{}};
  for (double sigma : {1.5, 6.0, 20.0}) {
    const int size = sigma < 10 ? 160 : 320;
    const ImageFrame frame = Frame(size, sigma, 4e4 * sigma * sigma, 50.0, 0.0, 11, 16, true);
    // not iso11146: an ISO centroid takes whatever lies in its area of three
    // beam diameters, a reflection included (it moves toward it, by far more
    // at sigma 20, where the reflection overlaps that area, than at sigma 6)
    for (const std::string name : {"cog", "gauss-mle", "blob"}) {
      auto det = MakeSpotDetector(name, camera);
      const SpotMeasurement m = det->Detect(frame);
      if (!m.found()) continue;  // ambiguous is an honest answer for a 40% second spot
      EXPECT_NEAR(m.u_px, 0.43 * size + 0.37, std::max(0.3, 0.03 * sigma)) << name << " sigma " << sigma;
    }
  }
}

// A core clipped at full scale is reported as saturated, at any size.
TEST(AdaptiveDetectors, SaturatedCoreIsReported) {
  const CameraModel camera{CameraModel::Params{}};
  for (double sigma : {1.5, 8.0, 30.0}) {
    // a clipped core looks wider than the beam (here about twice): frames
    // with room for the apparent spot
    const int size = sigma < 5 ? 128 : static_cast<int>(28 * sigma);
    const ImageFrame frame = Frame(size, sigma, 3e5 * sigma * sigma, 20.0, 0.0, 5, 12);
    for (const std::string name : {"cog", "gauss-mle", "blob", "iso11146"}) {
      auto det = MakeSpotDetector(name, camera);
      EXPECT_EQ(det->Detect(frame).status, SpotStatus::kSaturated) << name << " sigma " << sigma;
    }
  }
}

// gauss-mle leaves saturated pixels out of its likelihood: the signal of a
// clipped spot is still estimated from its wings (a clipped-Gaussian fit
// would lose the part above full scale) and the centre stays on the truth.
TEST(AdaptiveDetectors, MleCensorsSaturatedPixels) {
  const CameraModel camera{CameraModel::Params{}};
  // peak ~7000 e- against a 12-bit full scale of ~4000 ADU: the 3x3 core is
  // clipped while the half-maximum region stays below 1.5 design sizes, so the
  // detector runs unbinned on the frame's own (censorable) pixels
  const double signal = 1e5;
  const ImageFrame frame = Frame(128, 1.5, signal, 20.0, 0.0, 9, 12);
  auto det = MakeSpotDetector("gauss-mle", camera);
  const SpotMeasurement m = det->Detect(frame);
  ASSERT_EQ(m.status, SpotStatus::kSaturated);
  EXPECT_NEAR(m.signal, signal, 0.1 * signal);
  EXPECT_NEAR(m.u_px, 0.43 * 128 + 0.37, 0.1);
  EXPECT_NEAR(m.v_px, 0.52 * 128 + 0.21, 0.1);
}

// 8-bit frames (a camera's usual output) at several sizes.
TEST(AdaptiveDetectors, EightBitFrames) {
  const CameraModel camera{CameraModel::Params{}};
  for (double sigma : {2.0, 12.0, 40.0}) {
    const int size = sigma < 10 ? 128 : static_cast<int>(14 * sigma);
    const ImageFrame frame = Frame(size, sigma, 8.0 * 180.0 * 2.0 * M_PI * sigma * sigma, 80.0, 0.0, 21, 8);
    for (const std::string& name : kCameraDetectors) {
      auto det = MakeSpotDetector(name, camera);
      const SpotMeasurement m = det->Detect(frame);
      ASSERT_TRUE(m.found()) << name << " sigma " << sigma << ": " << ToString(m.status);
      EXPECT_NEAR(m.u_px, 0.43 * size + 0.37, std::max(0.3, BoundFraction(name) * sigma)) << name << " sigma " << sigma;
    }
  }
}

// ISO 11146 widths: D4sigma = 4 sigma for a Gaussian; an elliptical, rotated
// beam gives its ellipticity and orientation.
TEST(Iso11146, DiametersEllipticityAndOrientation) {
  const CameraModel camera{CameraModel::Params{}};
  {
    const ImageFrame frame = Frame(300, 20.0, 4e7, 100.0, 0.0, 4);
    auto det = MakeSpotDetector("iso11146", camera);
    const SpotMeasurement m = det->Detect(frame);
    ASSERT_TRUE(m.found());
    // within 3%: the default (ISO 11146-3 approximation method, pixels above 3
    // noise sigmas) trades a small width bias for stability on real frames
    EXPECT_NEAR(m.d_major_px, 80.0, 2.4);
    EXPECT_NEAR(m.d_minor_px, 80.0, 2.4);
    // the statistical method (negative values kept) is unbiased on a flat background
    YAML::Node statistical;
    statistical["noise_threshold_sigmas"] = 0.0;
    const SpotMeasurement s = MakeSpotDetector("iso11146", statistical, camera)->Detect(frame);
    ASSERT_TRUE(s.found());
    EXPECT_NEAR(s.d_major_px, 80.0, 0.8);
    EXPECT_NEAR(s.d_minor_px, 80.0, 0.8);
  }
  // sigma 24 px along an axis 30 deg from +u toward +v, 12 px across it
  const int size = 360;
  const double su = 24.0, sv = 12.0, th = 30.0 * M_PI / 180.0, u0 = 170.3, v0 = 190.6;
  cv::Mat mu(size, size, CV_64F);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double dx = x - u0, dy = y - v0;
      const double a = dx * std::cos(th) + dy * std::sin(th), b = -dx * std::sin(th) + dy * std::cos(th);
      mu.at<double>(y, x) = 50.0 + 2e4 * std::exp(-0.5 * (a * a / (su * su) + b * b / (sv * sv)));
    }
  }
  Rng rng(8);
  ImageFrame frame;
  frame.image.create(size, size, CV_16U);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      frame.image.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(rng.Poisson(mu.at<double>(y, x)));
    }
  }
  auto det = MakeSpotDetector("iso11146", camera);
  const SpotMeasurement m = det->Detect(frame);
  ASSERT_TRUE(m.found());
  EXPECT_NEAR(m.u_px, u0, 0.1);
  EXPECT_NEAR(m.v_px, v0, 0.1);
  EXPECT_NEAR(m.d_major_px, 4.0 * su, 0.02 * 4.0 * su);
  EXPECT_NEAR(m.d_minor_px, 4.0 * sv, 0.02 * 4.0 * sv);
  EXPECT_NEAR(m.orientation_rad, th, 1.0 * M_PI / 180.0);
}

}  // namespace
}  // namespace beamguide::vision
