#include "beamguide/control/beam_predictor.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <deque>
#include <random>
#include <utility>

namespace beamguide::control {
namespace {

constexpr double kDt = 0.0008;

// A beam on a circle at constant speed: the fit finds the curvature, and the
// prediction stays on the circle over a long gap.
TEST(BeamPredictor, KeepsAnArcOnItsCircle) {
  const double r = 0.04, v = 0.15, w = v / r;
  const Eigen::Vector2d c(0.3, 0.71);
  auto at = [&](double t) { return Eigen::Vector2d(c + r * Eigen::Vector2d(std::cos(w * t), std::sin(w * t))); };
  BeamPredictor p({});
  for (int n = 0; n <= 100; ++n) p.Observe(n * kDt, at(n * kDt));
  const double t_last = 100 * kDt;
  EXPECT_NEAR(p.fit().speed_m_s, v, 1e-6);
  EXPECT_NEAR(p.fit().curvature_per_m, 1.0 / r, 0.005 / r);  // the cubic's residual: 0.25%
  EXPECT_NEAR(p.fit().tangential_accel_m_s2, 0.0, 1e-4);
  for (auto [gap, tolerance_m] : {std::pair{0.1, 10e-6}, std::pair{0.6, 0.5e-3}}) {
    const BeamState b = p.Predict(t_last + gap);
    EXPECT_LT((b.p_W - at(t_last + gap)).norm(), tolerance_m) << gap;
    EXPECT_NEAR(b.v_W.norm(), v, 1e-6);
  }
  // constant velocity alone would be 0.6 * 0.15 = 90 mm off the circle's chord
}

// A line decelerating into a corner: the prediction stops where the beam stops.
TEST(BeamPredictor, StopsWhereADecelerationEnds) {
  const double v0 = 0.05, a = -0.5;  // stops after 0.1 s, 2.5 mm on
  auto s = [&](double t) { return v0 * t + 0.5 * a * t * t; };
  BeamPredictor p({});
  for (int n = -50; n <= 0; ++n) p.Observe(n * kDt, Eigen::Vector2d(s(n * kDt), 0.0));
  const BeamState b = p.Predict(0.3);
  EXPECT_NEAR(b.p_W.x(), v0 * v0 / (2 * -a), 1e-6);
  EXPECT_NEAR(b.v_W.norm(), 0.0, 1e-9);
  // a speed-up is not extrapolated: the speed is held
  BeamPredictor up({});
  for (int n = -50; n <= 0; ++n) up.Observe(n * kDt, Eigen::Vector2d(0.0, v0 * n * kDt + 0.25 * n * n * kDt * kDt));
  EXPECT_NEAR(up.Predict(0.1).v_W.y(), v0, 1e-6);
}

// The running sums give the fit a least-squares solve from scratch (QR on the
// window's sightings, centred on the last) gives, over 20 s of a noisy,
// accelerating, turning beam: hundreds of rebuilds and thousands of removals.
TEST(BeamPredictor, RunningSumsGiveTheFitOfASolveFromScratch) {
  const BeamPredictor::Params params;
  BeamPredictor p(params);
  std::deque<std::pair<double, Eigen::Vector2d>> window;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise_m(0.0, 2e-6);
  double worst_speed = 0.0, worst_accel = 0.0, worst_curvature = 0.0;
  for (int n = 0; n < 25000; ++n) {
    const double t = n * kDt;
    const double s = 0.05 * t + 0.01 * t * t;  // speeding up along a circle of 0.3 m
    const Eigen::Vector2d at = Eigen::Vector2d(0.4, 0.6) + 0.3 * Eigen::Vector2d(std::cos(s / 0.3), std::sin(s / 0.3)) +
                               Eigen::Vector2d(noise_m(rng), noise_m(rng));
    p.Observe(t, at);
    window.emplace_back(t, at);
    while (window.size() > 2 && t - window.front().first > params.fit_window_s) window.pop_front();
    if (n % 97 != 0 || window.size() < 4) continue;
    Eigen::MatrixXd A(window.size(), 4), b(window.size(), 2);
    for (std::size_t i = 0; i < window.size(); ++i) {
      const double tau = window[i].first - t;
      for (int k = 0; k < 4; ++k) A(i, k) = std::pow(tau, k);
      b.row(i) = window[i].second.transpose();
    }
    const Eigen::MatrixXd c = A.colPivHouseholderQr().solve(b);
    const Eigen::Vector2d v0 = c.row(1).transpose(), a0 = 2.0 * c.row(2).transpose();
    const double speed = v0.norm();
    worst_speed = std::max(worst_speed, std::fabs(p.fit().speed_m_s - speed));
    worst_accel = std::max(worst_accel, std::fabs(p.fit().tangential_accel_m_s2 - a0.dot(v0) / speed));
    const double k = (v0.x() * a0.y() - v0.y() * a0.x()) / std::pow(speed, 3);
    worst_curvature = std::max(worst_curvature, std::fabs(p.fit().curvature_per_m - std::clamp(k, -200.0, 200.0)));
  }
  // rounding only: the two solves differ by ~1e-11 m/s, 1e-9 m/s^2 and 1e-8 /m
  EXPECT_LT(worst_speed, 1e-10);
  EXPECT_LT(worst_accel, 1e-8);
  EXPECT_LT(worst_curvature, 1e-6);
}

// One sighting: the beam stays where it was seen; a new gap restarts the fit.
TEST(BeamPredictor, FewSightings) {
  BeamPredictor p({});
  EXPECT_FALSE(p.valid());
  p.Observe(0.0, {0.1, 0.2});
  EXPECT_TRUE(p.valid());
  EXPECT_EQ(p.Predict(1.0).p_W, Eigen::Vector2d(0.1, 0.2));
  p.Observe(kDt, {0.1 + 0.1 * kDt, 0.2});
  EXPECT_NEAR(p.Predict(kDt + 0.1).p_W.x(), 0.1 + 0.1 * (kDt + 0.1), 1e-9);
  p.Observe(1.0, {0.5, 0.5}, /*after_gap=*/true);
  EXPECT_EQ(p.Predict(2.0).p_W, Eigen::Vector2d(0.5, 0.5));
}

TEST(BeamPredictor, RejectsABadWindow) {
  BeamPredictor::Params bad;
  bad.fit_window_s = 0.0;
  try {
    BeamPredictor p(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fit_window_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace beamguide::control
