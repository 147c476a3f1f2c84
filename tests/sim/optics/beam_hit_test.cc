#include "beamguide/sim/optics/beam_hit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "beamguide/sim/optics/fast_gauss.h"

namespace beamguide::sim {
namespace {

Eigen::Isometry3d Pose(double x, double y, double yaw, double roll = 0.0, double pitch = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, 0.0);
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return X;
}

TEST(IntersectBeam, VerticalBeamOnFlatDetectorGivesTheOffsetInToolAxes) {
  guidance::BeamRay ray;
  ray.origin_W = Eigen::Vector3d(0.602, 0.301, 1.5);
  // tool at (0.6, 0.3), x_T pointing along +y_W
  const BeamHit h = IntersectBeam(ray, Pose(0.6, 0.3, M_PI / 2), DetectorGeometry{});
  ASSERT_TRUE(h.hit);
  EXPECT_TRUE(h.on_active_area);
  EXPECT_NEAR(h.x_D_m, 0.001, 1e-12);   // +y_W is x_T
  EXPECT_NEAR(h.y_D_m, -0.002, 1e-12);  // +x_W is -y_T
  EXPECT_NEAR(h.incidence_rad, 0.0, 1e-12);
  EXPECT_NEAR(h.path_length_m, 1.5, 1e-12);
}

TEST(IntersectBeam, TiltedDetectorAndSlantBeam) {
  guidance::BeamRay ray;
  ray.origin_W = Eigen::Vector3d(0.0, 0.0, 1.5);
  ray.direction_W = Eigen::Vector3d(0.5, 0.2, -1.5).normalized();
  const Eigen::Isometry3d X_WT = Pose(0.5, 0.2, 0.3, 0.01, -0.02);  // a bent link tilts the tip
  const BeamHit h = IntersectBeam(ray, X_WT, DetectorGeometry{});
  ASSERT_TRUE(h.hit);
  // the hit point lies on the ray and on the plane
  const Eigen::Vector3d p_T = X_WT.inverse() * h.p_W;
  EXPECT_NEAR(p_T.z(), 0.0, 1e-12);
  EXPECT_NEAR(p_T.x(), h.x_D_m, 1e-12);
  const Eigen::Vector3d along = (h.p_W - ray.origin_W).normalized();
  EXPECT_NEAR((along - ray.direction_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::cos(h.incidence_rad), -ray.direction_W.dot(X_WT.linear().col(2)), 1e-12);
  EXPECT_GT(h.incidence_rad, 0.3);
}

TEST(IntersectBeam, MissesAreStatuses) {
  guidance::BeamRay ray;
  ray.origin_W = Eigen::Vector3d(0.6, 0.3, 1.5);
  ray.on = false;
  EXPECT_FALSE(IntersectBeam(ray, Pose(0.6, 0.3, 0), DetectorGeometry{}).hit);
  ray.on = true;
  ray.direction_W = Eigen::Vector3d::UnitZ();  // pointing up, away
  EXPECT_FALSE(IntersectBeam(ray, Pose(0.6, 0.3, 0), DetectorGeometry{}).hit);
  ray.direction_W = -Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(IntersectBeam(ray, Pose(0.6, 0.3, 0, M_PI), DetectorGeometry{}).hit);  // upside down
  ray.origin_W = Eigen::Vector3d(0.62, 0.3, 1.5);  // 20 mm off a 10 mm area
  const BeamHit h = IntersectBeam(ray, Pose(0.6, 0.3, 0), DetectorGeometry{});
  EXPECT_TRUE(h.hit);
  EXPECT_FALSE(h.on_active_area);
}

TEST(FootprintCovariance, StretchesAlongThePlaneOfIncidence) {
  BeamHit h;
  const double theta = 0.5;
  h.direction_D = Eigen::Vector3d(std::sin(theta), 0.0, -std::cos(theta));
  const Eigen::Matrix2d c = FootprintCovariance(h, 1.0);
  EXPECT_NEAR(std::sqrt(c(0, 0)), 1.0 / std::cos(theta), 1e-12);
  EXPECT_NEAR(c(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-12);
}

TEST(FastGauss, MatchesErfc) {
  double worst_cdf = 0.0, worst_pdf = 0.0;
  for (double z = -10.0; z <= 10.0; z += 0.000731) {
    worst_cdf = std::max(worst_cdf, std::fabs(NormalCdf(z) - 0.5 * std::erfc(-z / std::sqrt(2.0))));
    worst_pdf = std::max(worst_pdf, std::fabs(NormalPdf(z) - std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI)));
  }
  EXPECT_LT(worst_cdf, 1e-9);
  EXPECT_LT(worst_pdf, 1e-9);
}

}  // namespace
}  // namespace beamguide::sim
