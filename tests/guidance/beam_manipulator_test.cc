#include "beamguide/guidance/beam_manipulator.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "beamguide/common/config_reader.h"
#include "beamguide/guidance/path_program.h"

namespace beamguide::guidance {
namespace {

// time for a step response to reach 1 - 1/e of the step, linearly interpolated
double MeasureTimeConstant(BeamManipulator& m, double dt, int axis, const Eigen::Vector2d& from,
                           const Eigen::Vector2d& to) {
  m.Reset(from);
  const double y0 = m.ideal() ? from[axis] : m.angles_rad()[axis];
  const double y1 = m.ideal() ? to[axis] : m.CommandAngles(to)[axis];
  const double level = y0 + (1.0 - std::exp(-1.0)) * (y1 - y0);
  double prev = y0;
  for (int k = 1; k < 100000; ++k) {
    m.Step(dt, to);
    const double y = m.ideal() ? m.landing_W()[axis] : m.angles_rad()[axis];
    if ((y - level) * (y1 - y0) >= 0.0) {
      return dt * (k - 1 + (level - prev) / (y - prev));
    }
    prev = y;
  }
  return -1.0;
}

TEST(BeamManipulator, MotorStepHasTheConfiguredTimeConstant) {
  BeamManipulator::Params p;
  p.max_rate_rad_per_s = 0.0;
  BeamManipulator m(p);
  // the control period of the paper, and a finer one
  for (double dt : {0.8e-3, 1e-4}) {
    for (int axis : {0, 1}) {
      const double tau = MeasureTimeConstant(m, dt, axis, {0.55, 0.0}, {0.65, 0.05});
      EXPECT_NEAR(tau, 0.01, 0.02 * 0.01) << "dt=" << dt << " axis=" << axis;
      RecordProperty("tau_s_dt" + std::to_string(dt) + "_axis" + std::to_string(axis), std::to_string(tau));
      std::printf("measured tau = %.6f s (dt %.1e s, axis %d)\n", tau, dt, axis);
    }
  }
  p.mode = "ideal-vertical";
  BeamManipulator ideal(p);
  const double tau = MeasureTimeConstant(ideal, 1e-4, 0, {0.55, 0.0}, {0.65, 0.0});
  EXPECT_NEAR(tau, 0.01, 0.02 * 0.01);
}

TEST(BeamManipulator, SettledBeamLandsOnTheCommand) {
  BeamManipulator m(BeamManipulator::Params{});
  m.Reset({0.3, 0.2});
  const Eigen::Vector2d target(0.9, -0.4);
  BeamRay ray;
  for (int k = 0; k < 2000; ++k) ray = m.Step(0.8e-3, target);
  EXPECT_NEAR((m.landing_W() - target).norm(), 0.0, 1e-9);
  Eigen::Vector2d p;
  ASSERT_TRUE(LandOnPlane(ray, 0.0, p));
  EXPECT_NEAR((p - target).norm(), 0.0, 1e-9);
  EXPECT_NEAR(ray.direction_W.norm(), 1.0, 1e-12);
  EXPECT_NEAR((ray.origin_W - Eigen::Vector3d(0.55, 0.0, 1.5)).norm(), 0.0, 1e-15);
}

TEST(BeamManipulator, RateAndAngleLimits) {
  BeamManipulator::Params p;
  p.max_rate_rad_per_s = 1.0;
  p.max_angle_rad = 0.3;
  BeamManipulator m(p);
  m.Reset({0.55, 0.0});
  double prev = m.angles_rad().x();
  for (int k = 0; k < 1000; ++k) {
    m.Step(1e-3, Eigen::Vector2d(5.0, 0.0));  // far beyond the angle limit
    EXPECT_LE(std::fabs(m.angles_rad().x() - prev), 1.0 * 1e-3 + 1e-15);
    prev = m.angles_rad().x();
  }
  EXPECT_NEAR(m.angles_rad().x(), 0.3, 1e-9);
}

TEST(BeamManipulator, ProgramBeamOffPassesThrough) {
  PathProgram prog({0.6, 0.3});
  prog.Dwell(1.0).Interrupt(0.1, 0.2);
  BeamManipulator m(BeamManipulator::Params{});
  m.Reset(prog.start_W());
  EXPECT_TRUE(m.Step(1e-3, prog.Sample(0.05)).on);
  EXPECT_FALSE(m.Step(1e-3, prog.Sample(0.15)).on);
}

TEST(BeamManipulator, BadConfigurationNamesTheKey) {
  auto expect = [](const char* yaml, const char* key) {
    BeamManipulator::Params p;
    try {
      LoadParams(YAML::Load(yaml), "scn.yaml: beam_manipulator", p);
      ADD_FAILURE() << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect("mirror_position_m: [0.5, 0, -0.1]", "mirror_position_m[2]");  // can never reach the plane
  expect("tau_s: -0.01", "tau_s");
  expect("mode: laser", "mode");
  expect("max_angle_deg: 90", "max_angle_deg");
  expect("tau: 0.01", "tau");
}

}  // namespace
}  // namespace beamguide::guidance
