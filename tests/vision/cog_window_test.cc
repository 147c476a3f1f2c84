// cog's window follows the spot: with the window centred on the brightest
// pixel, a spot on a pixel corner (x.5, y.5, where the closed loop holds it)
// sees a window 0.5 px off-centre and the truncated Gaussian pulls the
// centroid ~0.06 px toward the peak pixel (RMSE several times the CRLB on a
// closed-loop recording). The window is now re-centred on the sub-pixel estimate with
// fractional edge pixels until it moves < recentre_tolerance_px.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "tests/vision/synthetic_spot.h"
#include "beamguide/vision/crlb.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::vision {
namespace {

using testing::FrameSpec;
using testing::RenderFrame;
using testing::SpotSpec;

struct Result {
  double rmse_px = 0.0;      // per-axis rms error
  double bias_u_px = 0.0;    // mean error
  double bias_v_px = 0.0;
  double crlb_px = 0.0;      // exact bound at this position, per axis (rms of u, v)
  double ratio = 0.0;        // rmse / crlb
  double reported_sd_px = 0.0;  // rms of the detector's own sqrt(cov)
  int found = 0;
};

// `frames` frames of one spot at (u, v), sigma 1.5 px, 50k e-, 10 e-/px, 2 e-
// read noise, 128x128, 16-bit, offset 100 ADU; each frame from its own seed.
Result Measure(const std::string& name, const YAML::Node& extra, double u, double v, int frames,
               std::uint64_t seed) {
  YAML::Node cfg;
  cfg["offset_adu"] = 100.0;
  cfg["gain_e_per_adu"] = 1.0;
  cfg["read_noise_e"] = 2.0;
  for (auto it = extra.begin(); it != extra.end(); ++it) cfg[it->first.as<std::string>()] = it->second;
  auto det = MakeSpotDetector(name, cfg, CameraModel(CameraModel::Params{}));
  FrameSpec fs;
  SpotSpec s;
  s.u_px = u;
  s.v_px = v;
  s.sigma_px = 1.5;
  s.signal_e = 50000.0;
  CrlbSpot cs;
  cs.u_px = u;
  cs.v_px = v;
  cs.sigma_px = s.sigma_px;
  cs.signal_e = s.signal_e;
  const CrlbResult bound = PixelGaussianCrlb(cs);
  Result r;
  r.crlb_px = std::sqrt(0.5 * (bound.sd_u_px * bound.sd_u_px + bound.sd_v_px * bound.sd_v_px));
  double se2 = 0.0, var = 0.0;
  for (int k = 0; k < frames; ++k) {
    Rng rng = Rng(seed).Split("frame " + std::to_string(k));
    const SpotMeasurement m = det->Detect(RenderFrame(fs, {s}, rng));
    if (!m.found()) continue;
    ++r.found;
    const double eu = m.u_px - u, ev = m.v_px - v;
    r.bias_u_px += eu;
    r.bias_v_px += ev;
    se2 += 0.5 * (eu * eu + ev * ev);
    var += 0.5 * (m.cov_uu_px2 + m.cov_vv_px2);
  }
  if (r.found == 0) return r;
  r.bias_u_px /= r.found;
  r.bias_v_px /= r.found;
  r.rmse_px = std::sqrt(se2 / r.found);
  r.reported_sd_px = std::sqrt(var / r.found);
  r.ratio = r.rmse_px / r.crlb_px;
  std::printf("%-14s (%.2f, %.2f): RMSE %.5f px, bias (%+.5f, %+.5f), CRLB %.5f, RMSE/CRLB %.3f, reported sd %.5f\n",
              name.c_str(), u, v, r.rmse_px, r.bias_u_px, r.bias_v_px, r.crlb_px, r.ratio, r.reported_sd_px);
  return r;
}

constexpr int kFrames = 1000;

// RMSE/CRLB (CRLB 0.0071 px) as these tests print it
// (vision_test --gtest_filter='CogWindow.*' --gtest_also_run_disabled_tests):
//                          corner  centre  quarter pixel
//   window on peak pixel    8.42    0.91    3.91   (Explore: 500 frames, phases 0.5, 0, 0.25)
//   re-centred (default)    1.064   1.067   1.069  (CornerAsAccurateAsCentre: 1000 frames)
// (the old window is "right" at a pixel centre only: its truncation shrinks
// the estimate toward the peak pixel, which there is the truth.)
TEST(CogWindow, CornerAsAccurateAsCentre) {
  const YAML::Node none = YAML::Load("{}");
  const Result corner = Measure("cog", none, 63.5, 63.5, kFrames, 101);
  const Result centre = Measure("cog", none, 64.0, 64.0, kFrames, 102);
  const Result quarter = Measure("cog", none, 64.25, 64.25, kFrames, 103);
  ASSERT_EQ(corner.found, kFrames);
  ASSERT_EQ(centre.found, kFrames);
  ASSERT_EQ(quarter.found, kFrames);
  EXPECT_LT(centre.ratio, 1.2);
  EXPECT_NEAR(corner.ratio / centre.ratio, 1.0, 0.1);
  EXPECT_NEAR(quarter.ratio / centre.ratio, 1.0, 0.1);
  // no pull toward either pixel: bias within 3 standard errors
  const double se = corner.rmse_px / std::sqrt(double(kFrames));
  EXPECT_LT(std::fabs(corner.bias_u_px), 3.0 * se);
  EXPECT_LT(std::fabs(corner.bias_v_px), 3.0 * se);
  // the reported covariance matches the scatter (the fixed point's noise included)
  EXPECT_NEAR(corner.reported_sd_px / corner.rmse_px, 1.0, 0.15);
  EXPECT_NEAR(centre.reported_sd_px / centre.rmse_px, 1.0, 0.15);
}

// blob measures like cog around its component and shares the fix.
TEST(CogWindow, BlobAtCorner) {
  const YAML::Node none = YAML::Load("{}");
  const Result corner = Measure("blob", none, 63.5, 63.5, 300, 104);
  ASSERT_EQ(corner.found, 300);
  EXPECT_LT(corner.ratio, 1.25);  // like cog, several times that with the window on the peak pixel
}

// recentre_passes 0 keeps the window on the peak pixel (the old estimate);
// bad values are configuration errors naming the key.
TEST(CogWindow, ParamsAndOldWindow) {
  const Result old = Measure("cog", YAML::Load("{recentre_passes: 0}"), 63.5, 63.5, 200, 105);
  EXPECT_GT(old.ratio, 5.0);
  const CameraModel camera{CameraModel::Params{}};
  for (const char* bad : {"{recentre_passes: -1}", "{recentre_passes: 11}", "{recentre_tolerance_px: 0}",
                          "{recentre_tolerance_px: .nan}"}) {
    try {
      MakeSpotDetector("cog", YAML::Load(bad), camera);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("cog.recentre_"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(MakeSpotDetector("blob", YAML::Load("{recentre_passes: -1}"), camera), ConfigError);
}

// Exploration (prints only; --gtest_also_run_disabled_tests): every detector at
// the corner and the centre, and cog over the sub-pixel phase with the window
// on the peak pixel (recentre_passes 0) and re-centred.
TEST(CogWindow, DISABLED_Explore) {
  const YAML::Node none = YAML::Load("{}");
  for (const std::string& name : SpotDetectorNames()) {
    Measure(name, none, 63.5, 63.5, 300, 101);
    Measure(name, none, 64.0, 64.0, 300, 102);
  }
  for (const char* cfg : {"{recentre_passes: 0}", "{recentre_passes: 1}", "{}"}) {
    std::printf("cog %s\n", cfg);
    for (int k = 0; k <= 4; ++k) Measure("cog", YAML::Load(cfg), 64.0 + 0.125 * k, 64.0 + 0.125 * k, 500, 103 + k);
  }
}

}  // namespace
}  // namespace beamguide::vision
