#include "beamguide/sim/loop/announcements.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::sim {
namespace {

// The controller's copy of a segment puts the beam where the program does,
// for every segment type, at every instant of it.
TEST(Announcements, TheSegmentCopyMatchesTheProgram) {
  guidance::PathProgram program({0.4, 0.5}, 0.5, 2.0);
  program.Dwell(0.2)
      .Line({0.45, 0.52}, 0.1, 0.5)
      .Arc({0.42, 0.52}, M_PI, 0.08, 0.6)
      .MoveTo({0.40, 0.48}, 0.05, 0.4, 0.1)
      .VelocityStep(0.3, 0.1, 0.0, 0.5)
      .MoveTo({0.41, 0.47});  // a jump
  double worst_m = 0.0;
  for (double t = 0.0; t < program.duration_s(); t += 0.0037) {
    const guidance::BeamCommand c = program.Sample(t);
    const control::SegmentAnnouncement a =
        SegmentAnnouncementOf(program.segments()[static_cast<std::size_t>(c.segment)], Eigen::Vector2d::Zero());
    const control::BeamState b = a.At(t);  // lag_s = 0: the program itself
    worst_m = std::max({worst_m, (b.p_W - c.p_W).norm(), 0.01 * (b.v_W - c.v_W).norm()});
  }
  EXPECT_LT(worst_m, 1e-12);
}

// A level announces only its fields: the rest is NaN, the segment absent.
TEST(Announcements, EachLevelFillsOnlyWhatItAnnounces) {
  guidance::PathProgram program({0.4, 0.5});
  program.Line({0.45, 0.5}, 0.1, 0.5);
  const guidance::BeamCommand c = program.Sample(0.3);
  GuidanceSetup g;
  control::Controller::Input in;
  auto announce = [&](const char* level, bool sighted) {
    g.announce = level;
    Announce(g, false, program, c, sighted, {0.43, 0.5}, in);
  };
  announce("none", true);
  EXPECT_TRUE(in.beam_W_m.allFinite());  // a sighting: where the beam lands
  EXPECT_FALSE(in.target_W_m.allFinite());
  EXPECT_FALSE(in.path_v_W_m_s.allFinite());
  EXPECT_FALSE(in.path_p_W_m.allFinite());
  EXPECT_FALSE(in.segment.announced);
  announce("none", false);
  EXPECT_FALSE(in.beam_W_m.allFinite());  // not seen: not told
  announce("final", false);
  EXPECT_TRUE(in.target_W_m.isApprox(Eigen::Vector2d(0.45, 0.5)));
  EXPECT_TRUE(in.path_v_W_m_s.allFinite());
  EXPECT_FALSE(in.path_p_W_m.allFinite());
  EXPECT_FALSE(in.segment.announced);
  announce("segment", false);
  EXPECT_TRUE(in.segment.announced);
  EXPECT_TRUE(in.path_p_W_m.allFinite());
  EXPECT_DOUBLE_EQ(in.segment.lag_s, g.manipulator.tau_s);
  // the fault shifts what is announced, never the beam
  g.announce_error_m = {0.0, 0.02};
  announce("segment", true);
  EXPECT_NEAR(in.target_W_m.y(), 0.52, 1e-12);
  EXPECT_NEAR(in.segment.end_W.y(), 0.52, 1e-12);
  EXPECT_NEAR(in.beam_W_m.y(), 0.5, 1e-12);
}

// With guidance.preview_s the guidance also tells where its beam will land
// that far ahead: the program then, less its mirror's lag; not by default,
// and a guidance that announces nothing cannot preview.
TEST(Announcements, APreviewIsTheProgramAheadLessTheMirrorsLag) {
  guidance::PathProgram program({0.4, 0.5});
  program.Dwell(0.2).VelocityStep(0.0, 0.1, 0.0, 1.0);
  GuidanceSetup g;
  control::Controller::Input in;
  in.time_s = 0.3;
  Announce(g, false, program, program.Sample(in.time_s), true, {0.41, 0.5}, in);
  EXPECT_FALSE(in.preview_W_m.allFinite());
  g.preview_s = 0.2;
  Announce(g, false, program, program.Sample(in.time_s), true, {0.41, 0.5}, in);
  const double ahead_s = 0.3 + 0.2 - g.manipulator.tau_s;
  EXPECT_NEAR(in.preview_W_m.x(), program.Sample(ahead_s).p_W.x(), 1e-12);
  EXPECT_NEAR(in.preview_W_m.x(), 0.4 + 0.1 * (ahead_s - 0.2), 1e-12);
  EXPECT_DOUBLE_EQ(in.preview_s, 0.2);
  g.announce = "none";
  try {
    g.Validate();
    FAIL() << "a preview without announcements was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("guidance.preview_s"), std::string::npos) << e.what();
  }
}

// The search's bound from the paper's camera: W = 12.8 mm, frames of 0.8 ms read 0.3 ms later.
TEST(Announcements, TheSensorModelOfThePaperCamera) {
  const Scenario s = LoadScenario(std::string(BEAMGUIDE_SCENARIOS) + "/reacquisition.yaml");
  const control::SensorModel m = SensorModelOf(s.sensor);
  EXPECT_NEAR(m.fov_m, 12.8e-3, 1e-9);
  EXPECT_DOUBLE_EQ(m.frame_period_s, 0.8e-3);
  EXPECT_DOUBLE_EQ(m.latency_s, 0.3e-3);
}

}  // namespace
}  // namespace beamguide::sim
