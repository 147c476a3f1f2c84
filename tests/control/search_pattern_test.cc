#include "beamguide/control/search_pattern.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace beamguide::control {
namespace {

// The bound: v t_d + v^2 / 2a equals the usable width exactly at the bound.
TEST(SearchPattern, SpeedBoundKeepsACrossingSpotInView) {
  SearchPattern::Params p;
  const SensorModel camera;  // 12.8 mm, 0.8 ms + 0.3 ms
  const double v = SearchPattern::SpeedBound(p, camera);
  const double td = camera.frame_period_s + camera.latency_s;
  EXPECT_NEAR(v * td + v * v / (2 * p.accel_m_s2), (1 - p.overlap_fraction) * camera.fov_m, 1e-12);
  EXPECT_NEAR(v, 0.187, 0.001);
  EXPECT_NEAR(SearchPattern::Speed(p, camera), 0.8 * v, 1e-12);  // the default: 80% of it
  p.speed_m_s = 0.9 * v;
  EXPECT_NO_THROW(p.Validate(camera));
  p.speed_m_s = 0.25;
  EXPECT_THROW(p.Validate(camera), ConfigError);
}

// Every point of the square of half side 2.5 rows (22.4 mm by default; the
// outer legs only partly cover the rest up to max_radius_m) passes within the
// detector's inscribed circle (W / 2, any orientation of the tool), and the
// pattern is bounded in size and time.
TEST(SearchPattern, CoversItsSquareWithOverlappingRows) {
  SearchPattern::Params p;
  const SensorModel camera;
  const Eigen::Vector2d c(0.4, 0.6);
  const SearchPattern s(p, camera, c, 2.0);
  EXPECT_NEAR(s.spacing_m(), 0.7 * camera.fov_m, 1e-12);
  double worst_gap_m = 0.0;
  const double half = 2.5 * s.spacing_m();
  std::vector<Eigen::Vector2d> path;
  for (double t = 2.0; t <= 2.0 + s.duration_s(); t += 0.002) path.push_back(s.At(t).p_W - c);
  for (double x = -half; x <= half; x += 1e-3) {
    for (double y = -half; y <= half; y += 1e-3) {
      double nearest = 1e9;
      for (const auto& p_W : path) nearest = std::min(nearest, (p_W - Eigen::Vector2d(x, y)).norm());
      worst_gap_m = std::max(worst_gap_m, nearest);
    }
  }
  std::printf("  [measured] farthest point of the 2.5-row square from the path: %.2f mm\n", 1e3 * worst_gap_m);
  EXPECT_LT(worst_gap_m, 0.5 * camera.fov_m);
  EXPECT_LE(s.duration_s(), p.max_time_s);
  for (const auto& corner : s.corners()) EXPECT_LE((corner - c).cwiseAbs().maxCoeff(), p.max_radius_m + 1e-12);
  // from rest, to rest, never above the speed
  EXPECT_EQ(s.At(2.0).v_W.norm(), 0.0);
  EXPECT_LT(s.At(2.0 + s.duration_s()).v_W.norm(), 1e-12);
  double top = 0.0;
  for (double t = 2.0; t < 2.0 + s.duration_s(); t += 0.0008) top = std::max(top, s.At(t).v_W.norm());
  EXPECT_NEAR(top, SearchPattern::Speed(p, camera), 1e-9);
  EXPECT_TRUE(s.Done(2.0 + s.duration_s()));
}

}  // namespace
}  // namespace beamguide::control
