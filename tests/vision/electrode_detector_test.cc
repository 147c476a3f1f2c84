// PSD and quad-cell position from electrode currents.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "beamguide/common/errors.h"
#include "beamguide/vision/electrode_detector.h"

namespace beamguide::vision {
namespace {

// Quadrant currents of a Gaussian spot at (x, y) on a cell with a dead cross of width g.
ElectrodeSample QuadSample(double x, double y, double sigma, double gap, double total_a) {
  const double k = 1.0 / (std::sqrt(2.0) * sigma);
  auto side = [&](double c, bool plus) { return 0.5 * std::erfc((0.5 * gap + (plus ? -c : c)) * k); };
  const double px = side(x, true), mx = side(x, false), py = side(y, true), my = side(y, false);
  ElectrodeSample s;
  s.kind = ElectrodeKind::kQuadCell;
  s.current_a = {total_a * px * py, total_a * mx * py, total_a * mx * my, total_a * px * my};
  return s;
}

TEST(PsdDetector, PositionAndLoss) {
  auto det = MakeElectrodeDetector("psd", YAML::Node());
  EXPECT_EQ(det->name(), "psd");
  ElectrodeSample s;
  s.kind = ElectrodeKind::kPsd;
  // x = +2 mm on L = 10 mm: X2/X1 = (5 + 2)/(5 - 2)
  s.current_a = {3e-6, 7e-6, 5e-6, 5e-6};
  SpotMeasurement m = det->Detect(s);
  EXPECT_TRUE(m.found());
  EXPECT_NEAR(m.x_m, 2e-3, 1e-12);
  EXPECT_NEAR(m.y_m, 0.0, 1e-12);
  EXPECT_GT(m.cov_xx_m2, 0.0);
  s.current_a = {1e-9, 1e-9, 1e-9, 1e-9};  // beam off: dark current only
  EXPECT_EQ(det->Detect(s).status, SpotStatus::kNoSpot);
  s.current_a = {0.0, 10e-6, 5e-6, 5e-6};  // at the electrode: the edge of the active area
  EXPECT_EQ(det->Detect(s).status, SpotStatus::kOnBorder);
  s.kind = ElectrodeKind::kQuadCell;
  EXPECT_THROW(det->Detect(s), InputError);
  s.kind = ElectrodeKind::kPsd;
  s.current_a[0] = std::nan("");
  EXPECT_THROW(det->Detect(s), InputError);
}

TEST(QuadCellDetector, ErfInverseCorrection) {
  YAML::Node cfg;
  cfg["spot_sigma_m"] = 0.4e-3;
  cfg["gap_m"] = 0.05e-3;
  auto det = MakeElectrodeDetector("quad-cell", cfg);
  for (double x : {-0.5e-3, -0.1e-3, 0.0, 0.03e-3, 0.3e-3, 0.6e-3}) {
    for (double y : {-0.2e-3, 0.0, 0.45e-3}) {
      const SpotMeasurement m = det->Detect(QuadSample(x, y, 0.4e-3, 0.05e-3, 20e-6));
      ASSERT_TRUE(m.found()) << x << " " << y << " " << ToString(m.status);
      EXPECT_NEAR(m.x_m, x, 1e-9) << x;
      EXPECT_NEAR(m.y_m, y, 1e-9) << y;
    }
  }
  // the uncorrected ratio (x ~ ratio * sigma * sqrt(pi/2)) is 10% off at 0.6 mm
  const auto s = QuadSample(0.6e-3, 0.0, 0.4e-3, 0.0, 20e-6);
  const double rx = (s.current_a[0] + s.current_a[3] - s.current_a[1] - s.current_a[2]) / 20e-6;
  EXPECT_GT(std::fabs(rx * 0.4e-3 * std::sqrt(M_PI / 2) - 0.6e-3), 0.05e-3);
  // beyond the usable range and beam off
  EXPECT_EQ(det->Detect(QuadSample(1.2e-3, 0.0, 0.4e-3, 0.05e-3, 20e-6)).status, SpotStatus::kOnBorder);
  EXPECT_EQ(det->Detect(QuadSample(0.0, 0.0, 0.4e-3, 0.05e-3, 1e-9)).status, SpotStatus::kNoSpot);
}

TEST(ElectrodeDetectorFactory, Errors) {
  EXPECT_EQ(ElectrodeDetectorNames().size(), 2u);
  EXPECT_THROW(MakeElectrodeDetector("cog", YAML::Node()), ConfigError);
  EXPECT_THROW(MakeElectrodeDetector("psd", YAML::Load("{active_length: 1}")), ConfigError);
  EXPECT_THROW(MakeElectrodeDetector("quad-cell", YAML::Load("{gap_m: 0.01}")), ConfigError);  // gap > cell
  EXPECT_THROW(MakeElectrodeDetector("quad-cell", YAML::Load("{spot_sigma_m: .nan}")), ConfigError);
}

}  // namespace
}  // namespace beamguide::vision
