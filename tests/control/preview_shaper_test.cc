#include "beamguide/control/preview_shaper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "beamguide/common/errors.h"

namespace beamguide::control {
namespace {

constexpr double kTick = 0.0008;

// a beam at rest at (0.3, 0.5) that steps to 0.1 m/s at t0 = 1 s, along
// (0.6, 0.8)
Eigen::Vector2d Path(double t) { return Eigen::Vector2d(0.3, 0.5) + 0.1 * std::max(0.0, t - 1.0) * Eigen::Vector2d(0.6, 0.8); }

// The shaped path is the path averaged over [t - tau, t + tau]: a velocity
// step becomes a ramp of 2 tau (the shaped velocity rises linearly), the
// shaped position runs v tau / 4 ahead of the path at the step, and away from
// the step (at rest, at constant speed) it is the path itself.
TEST(PreviewShaper, TurnsAVelocityStepIntoARampOfTwiceThePreview) {
  const double tau = 0.2;
  PreviewShaper shaper;
  double worst_ramp_error = 0.0, lead_at_step = 0.0, worst_far = 0.0;
  for (int k = 0; k * kTick < 2.0; ++k) {
    const double t = k * kTick;
    shaper.Push(Path(t + tau), tau, kTick);
    ASSERT_TRUE(shaper.ready());
    EXPECT_LT((shaper.path_now_W_m() - Path(t)).norm(), 1e-12) << t;
    const double ramp = 0.1 * std::clamp((t - (1.0 - tau)) / (2.0 * tau), 0.0, 1.0);
    worst_ramp_error =
        std::max(worst_ramp_error, (shaper.shaped_v_W_m_s() - ramp * Eigen::Vector2d(0.6, 0.8)).norm());
    if (std::fabs(t - 1.0) < 0.5 * kTick) lead_at_step = (shaper.shaped_W_m() - Path(t)).norm();
    if (t < 1.0 - tau - kTick || t > 1.0 + tau + kTick) {
      worst_far = std::max(worst_far, (shaper.shaped_W_m() - Path(t)).norm());
    }
  }
  EXPECT_LT(worst_ramp_error, 0.1 * kTick / (2.0 * tau) + 1e-9);  // one tick of the ramp
  EXPECT_NEAR(lead_at_step, 0.1 * tau / 4.0, 1e-5);
  EXPECT_LT(worst_far, 1e-9);
  // Reset starts over, at rest at the next sample
  shaper.Reset();
  EXPECT_FALSE(shaper.ready());
  shaper.Push(Path(3.0), tau, kTick);
  EXPECT_LT((shaper.shaped_W_m() - Path(3.0)).norm(), 1e-12);
  EXPECT_EQ(shaper.shaped_v_W_m_s(), Eigen::Vector2d::Zero());
}

// A preview shorter than one control period has no window to average over.
TEST(PreviewShaper, RefusesAPreviewShorterThanOnePeriod) {
  PreviewShaper shaper;
  EXPECT_THROW(shaper.Push(Path(0.0), 0.3 * kTick, kTick), ConfigError);
  EXPECT_THROW(shaper.Push(Path(0.0), std::nan(""), kTick), ConfigError);
  EXPECT_FALSE(shaper.ready());
}

}  // namespace
}  // namespace beamguide::control
