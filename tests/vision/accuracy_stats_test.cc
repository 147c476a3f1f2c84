#include <gtest/gtest.h>

#include <cmath>

#include "beamguide/vision/accuracy_stats.h"

namespace beamguide::vision {
namespace {

TEST(AccuracyStats, CountsAndMoments) {
  AccuracyStats stats(2.0);
  SpotTruth t;
  t.beam_on = true;
  t.on_active_area = true;
  t.u_px = 10.0;
  t.v_px = 20.0;
  SpotMeasurement m;
  m.status = SpotStatus::kFound;
  m.u_px = 10.1;
  m.v_px = 19.8;
  stats.Add(m, t, 2.0, 0.05, 0.05);
  m.u_px = 9.9;
  m.v_px = 20.2;
  stats.Add(m, t, 4.0, 0.05, 0.05);
  m.u_px = 15.0;  // wrong spot
  stats.Add(m, t, 1.0);
  SpotMeasurement lost;  // no spot on a spot frame: missed
  stats.Add(lost, t, 1.0);
  SpotTruth off;  // beam off and found: false detection
  m.u_px = 50;
  stats.Add(m, off, 1.0);
  stats.Add(lost, off, 1.0);
  const auto s = stats.summary();
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(s.with_spot, 4);
  EXPECT_EQ(s.detected, 2);
  EXPECT_EQ(s.false_detections, 2);
  EXPECT_EQ(s.wrong_spot, 1);
  EXPECT_DOUBLE_EQ(s.detection_rate, 0.5);
  EXPECT_NEAR(s.bias_u_px, 0.0, 1e-12);
  EXPECT_NEAR(s.rmse_u_px, 0.1, 1e-12);
  EXPECT_NEAR(s.rmse_v_px, 0.2, 1e-12);
  EXPECT_NEAR(s.rmse_px, std::sqrt(0.025), 1e-12);
  EXPECT_NEAR(s.rmse_over_crlb, std::sqrt(0.025) / 0.05, 1e-9);
  EXPECT_NEAR(s.mean_us, 10.0 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.max_us, 4.0);
  EXPECT_FALSE(s.ToString().empty());
}

}  // namespace
}  // namespace beamguide::vision
