#include "beamguide/guidance/path_program.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "beamguide/common/errors.h"

namespace beamguide::guidance {
namespace {

constexpr double kPi = 3.14159265358979323846;

// samples the whole program and checks speed / acceleration limits and that
// v and a are the derivatives of p (finite differences)
void CheckLimits(const PathProgram& prog, double vmax, double amax) {
  const double dt = 1e-4;
  double peak_v = 0.0, peak_a = 0.0;
  for (double t = 0.0; t <= prog.duration_s(); t += dt) {
    const BeamCommand c = prog.Sample(t);
    peak_v = std::max(peak_v, c.v_W.norm());
    peak_a = std::max(peak_a, c.a_W.norm());
    EXPECT_LE(c.v_W.norm(), vmax * (1 + 1e-9)) << "t=" << t;
    EXPECT_LE(c.a_W.norm(), amax * (1 + 1e-9)) << "t=" << t;
    // central differences of position match the reported velocity (skip corners)
    const BeamCommand a = prog.Sample(t - 1e-6), b = prog.Sample(t + 1e-6);
    if (a.segment == b.segment && std::fabs(a.a_W.norm() - b.a_W.norm()) < 1e-9) {
      EXPECT_NEAR(((b.p_W - a.p_W) / 2e-6 - c.v_W).norm(), 0.0, 1e-6) << "t=" << t;
    }
  }
  EXPECT_GT(peak_v, 0.5 * vmax);
}

TEST(PathProgram, LineTrapezoidRespectsLimitsAndArrives) {
  PathProgram prog({0.6, 0.3});
  prog.Line({0.8, 0.4}, 0.2, 1.0);
  CheckLimits(prog, 0.2, 1.0);
  const double L = std::hypot(0.2, 0.1);
  EXPECT_NEAR(prog.duration_s(), L / 0.2 + 0.2 / 1.0, 1e-12);
  const BeamCommand end = prog.Sample(prog.duration_s() + 1.0);
  EXPECT_NEAR((end.p_W - Eigen::Vector2d(0.8, 0.4)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(end.finished);
  EXPECT_EQ(end.v_W.norm(), 0.0);
  // mid-segment: cruise speed along the line, the end announced
  const BeamCommand mid = prog.Sample(0.5 * prog.duration_s());
  EXPECT_NEAR(mid.v_W.norm(), 0.2, 1e-12);
  EXPECT_NEAR((mid.target_W - Eigen::Vector2d(0.8, 0.4)).norm(), 0.0, 1e-15);
}

TEST(PathProgram, ShortLineIsATriangle) {
  PathProgram prog({0.0, 0.0});
  prog.Line({0.01, 0.0}, 0.5, 1.0);  // v^2/a = 0.25 m > 0.01 m
  CheckLimits(prog, std::sqrt(0.01), 1.0);
  EXPECT_NEAR(prog.duration_s(), 2.0 * std::sqrt(0.01 / 1.0), 1e-12);
  EXPECT_NEAR(prog.Sample(prog.duration_s() / 2).v_W.norm(), std::sqrt(0.01), 1e-9);
}

TEST(PathProgram, ArcKeepsTotalAccelerationWithinLimit) {
  PathProgram prog({0.7, 0.0}, 0.3, 0.5);
  prog.Arc({0.6, 0.0}, kPi / 2, 0.3);  // r = 0.1: v capped at sqrt(0.5 * 0.1 / sqrt 2)
  CheckLimits(prog, 0.3, 0.5);
  const BeamCommand end = prog.Sample(prog.duration_s());
  EXPECT_NEAR((end.p_W - Eigen::Vector2d(0.6, 0.1)).norm(), 0.0, 1e-12);
  // every sample on the circle
  for (double t = 0; t < prog.duration_s(); t += 0.01) {
    EXPECT_NEAR((prog.Sample(t).p_W - Eigen::Vector2d(0.6, 0.0)).norm(), 0.1, 1e-12);
  }
}

TEST(PathProgram, VelocityStepReachesTenCentimetresPerSecond) {
  PathProgram prog({0.6, 0.3});
  prog.Dwell(0.2).VelocityStep(kPi / 2, 0.1, 0.5, 2.0);
  CheckLimits(prog, 0.1, 0.5);
  EXPECT_NEAR(prog.Sample(0.1).v_W.norm(), 0.0, 1e-15);             // at rest
  EXPECT_NEAR(prog.Sample(0.2 + 0.1).v_W.norm(), 0.05, 1e-12);      // accelerating
  const BeamCommand cruise = prog.Sample(0.2 + 0.2 + 1e-9);         // v / a = 0.2 s
  EXPECT_NEAR(cruise.v_W.y(), 0.1, 1e-9);
  EXPECT_NEAR(cruise.v_W.x(), 0.0, 1e-12);
  EXPECT_NEAR(prog.Sample(2.1).v_W.norm(), 0.1, 1e-12);
  // announced: end point and the speed there
  EXPECT_NEAR(cruise.target_v_W.y(), 0.1, 1e-12);
  EXPECT_NEAR(cruise.target_W.y(), 0.3 + 0.5 * 0.5 * 0.2 * 0.2 + 0.1 * 1.8, 1e-12);
  EXPECT_NEAR(cruise.segment_end_s, 2.2, 1e-12);
}

TEST(PathProgram, InterruptionsSwitchTheBeamOffExactly) {
  PathProgram prog({0.6, 0.3});
  prog.Line({0.7, 0.3}, 0.1).Interrupt(0.25, 0.5);
  EXPECT_TRUE(prog.Sample(std::nextafter(0.25, 0.0)).beam_on);
  EXPECT_FALSE(prog.Sample(0.25).beam_on);
  EXPECT_TRUE(prog.Sample(0.25).interrupted);
  EXPECT_FALSE(prog.Sample(std::nextafter(0.5, 0.0)).beam_on);
  EXPECT_TRUE(prog.Sample(0.5).beam_on);
  // the command keeps moving while the beam is off
  EXPECT_NEAR(prog.Sample(0.3).p_W.x(), 0.63, 1e-12);
}

TEST(PathProgram, JumpMoveAndDwellAndBeamOffSegment) {
  PathProgram prog({0.6, 0.3});
  prog.MoveTo({0.5, 0.2}, 0.0, 0.0, 0.3, false).Dwell(0.2);
  EXPECT_NEAR(prog.duration_s(), 0.5, 1e-15);
  const BeamCommand c = prog.Sample(0.0);
  EXPECT_EQ(c.segment, 0);
  EXPECT_FALSE(c.beam_on);
  EXPECT_NEAR((c.p_W - Eigen::Vector2d(0.5, 0.2)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(prog.Sample(0.35).beam_on);
  EXPECT_EQ(prog.Sample(0.35).segment, 1);
}

TEST(PathProgram, LoadsFromYaml) {
  const YAML::Node node = YAML::Load(R"(
start_m: [0.6, 0.3]
max_speed_m_per_s: 0.5
max_accel_m_per_s2: 2.0
segments:
  - {type: line, to_m: [0.7, 0.3], speed_m_per_s: 0.1, accel_m_per_s2: 1.0}
  - {type: dwell, duration_s: 0.5}
  - {type: arc, center_m: [0.6, 0.3], sweep_deg: 90, speed_m_per_s: 0.05}
  - {type: velocity_step, direction_deg: 90, speed_m_per_s: 0.1, accel_m_per_s2: 0.5, duration_s: 2.0}
  - {type: move_to, to_m: [0.5, 0.2], hold_s: 0.3, beam_on: false}
interruptions:
  - {start_s: 1.0, end_s: 1.25}
)");
  const PathProgram prog = PathProgram::FromYaml(node, "test.yaml");
  ASSERT_EQ(prog.segments().size(), 5u);
  EXPECT_EQ(prog.segments()[2].type, SegmentType::kArc);
  EXPECT_NEAR((prog.segments()[2].end_W - Eigen::Vector2d(0.6, 0.4)).norm(), 0.0, 1e-12);
  EXPECT_EQ(prog.interruptions().size(), 1u);
  EXPECT_NEAR(prog.segments()[4].cruise_m_per_s, 0.5, 1e-12);  // move_to uses the program limits
  CheckLimits(prog, 0.5, 2.0);
}

TEST(PathProgram, LoadsFromYamlWithoutInterruptions) {
  const PathProgram prog = PathProgram::FromYaml(
      YAML::Load("start_m: [0.6, 0.3]\nsegments: [{type: line, to_m: [0.7, 0.3], speed_m_per_s: 0.1}]"), "t.yaml");
  EXPECT_TRUE(prog.interruptions().empty());
  EXPECT_NEAR(prog.duration_s(), 1.0, 1e-12);
  EXPECT_TRUE(prog.Sample(0.5).beam_on);
}

void ExpectConfigError(const std::string& yaml, const std::string& key) {
  try {
    PathProgram::FromYaml(YAML::Load(yaml), "bad.yaml");
    ADD_FAILURE() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(PathProgram, BadConfigurationNamesTheKey) {
  ExpectConfigError("segments: [{type: dwell, duration_s: 1}]", "start_m");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: dwell, duration_s: -1}]", "segments[0].duration_s");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: line, to_m: [1, 0]}]", "segments[0].speed_m_per_s");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: line, to_m: [1, 0], speed: 1}]", "speed");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: spiral}]", "bad.yaml: segments[0]: type: unknown segment type 'spiral'");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: line}]", "segments[0]: to_m is required for type line");
  ExpectConfigError("start_m: [0, 0]\nmax_speed_m_per_s: 0.1\nsegments: [{type: line, to_m: [1, 0], speed_m_per_s: 1}]",
                    "segments[0].speed_m_per_s");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: arc, center_m: [0, 0], sweep_deg: 90, speed_m_per_s: 1}]",
                    "segments[0].center_m");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: dwell, duration_s: 1}]\ninterruptions: [{start_s: 2, end_s: 1}]",
                    "interruptions[0].end_s");
  ExpectConfigError("start_m: [0, 0]\nsegments: []", "segments must be a non-empty list");
  ExpectConfigError("start_m: [0, 0]\nsegments: [{type: dwell, duration_s: 1, to_m: [1, 1]}]", "to_m");
}

}  // namespace
}  // namespace beamguide::guidance
