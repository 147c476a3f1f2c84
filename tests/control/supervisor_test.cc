#include "beamguide/control/supervisor.h"

#include <gtest/gtest.h>

namespace beamguide::control {
namespace {

constexpr double kDt = 0.0008;

Supervisor::Params TestParams() {
  Supervisor::Params p;
  p.lose_after_misses = 3;
  p.reacquire_after_hits = 4;
  p.lost_timeout_s = 1.0;
  p.blend_time_s = 0.008;  // ten ticks
  return p;
}

TEST(Supervisor, WalksEveryTransitionWithHysteresis) {
  Supervisor s(TestParams());
  double t = 0.0;
  auto tick = [&](bool valid) { return s.Update(t += kDt, valid); };
  EXPECT_EQ(tick(true), SupervisorMode::kTracking);
  // two misses are tolerated, the third loses the beam
  EXPECT_EQ(tick(false), SupervisorMode::kTracking);
  EXPECT_EQ(tick(false), SupervisorMode::kTracking);
  EXPECT_EQ(tick(true), SupervisorMode::kTracking);  // a hit resets the count
  EXPECT_EQ(tick(false), SupervisorMode::kTracking);
  EXPECT_EQ(tick(false), SupervisorMode::kTracking);
  EXPECT_EQ(tick(false), SupervisorMode::kLost);
  EXPECT_EQ(s.law(), ActiveLaw::kFallback);
  // one good frame starts reacquiring, a miss falls back to lost
  EXPECT_EQ(tick(true), SupervisorMode::kReacquiring);
  EXPECT_EQ(s.law(), ActiveLaw::kFallback);
  EXPECT_EQ(tick(false), SupervisorMode::kLost);
  // four consecutive good frames resume endpoint control
  EXPECT_EQ(tick(true), SupervisorMode::kReacquiring);
  EXPECT_EQ(tick(true), SupervisorMode::kReacquiring);
  EXPECT_EQ(tick(true), SupervisorMode::kReacquiring);
  EXPECT_EQ(tick(true), SupervisorMode::kTracking);
  EXPECT_EQ(s.law(), ActiveLaw::kEndpoint);

  const auto& ev = s.events();
  ASSERT_EQ(ev.size(), 5u);
  EXPECT_EQ(ev[0].to, SupervisorMode::kLost);
  EXPECT_NEAR(ev[0].time_s, 7 * kDt, 1e-12);
  EXPECT_EQ(ev[1].to, SupervisorMode::kReacquiring);
  EXPECT_EQ(ev[2].to, SupervisorMode::kLost);
  EXPECT_EQ(ev[3].to, SupervisorMode::kReacquiring);
  EXPECT_EQ(ev[4].from, SupervisorMode::kReacquiring);
  EXPECT_EQ(ev[4].to, SupervisorMode::kTracking);
  for (const auto& e : ev) EXPECT_FALSE(e.reason.empty());
}

TEST(Supervisor, TimesOutToASafeStopAndRecoversWhenTheBeamReturns) {
  Supervisor s(TestParams());
  double t = 0.0;
  for (int k = 0; k < 3; ++k) s.Update(t += kDt, false);
  ASSERT_EQ(s.mode(), SupervisorMode::kLost);
  const double lost_at = t;
  while (s.mode() == SupervisorMode::kLost) s.Update(t += kDt, false);
  EXPECT_EQ(s.mode(), SupervisorMode::kSafeStop);
  EXPECT_NEAR(t - lost_at, 1.0, kDt + 1e-9);
  EXPECT_EQ(s.law(), ActiveLaw::kStop);
  EXPECT_EQ(s.Update(t += kDt, true), SupervisorMode::kReacquiring);
}

// A switch of law must not jump the speed reference: the new law's output is
// reached linearly over blend_time_s.
TEST(Supervisor, SwitchesAreBumpless) {
  Supervisor s(TestParams());
  double t = 0.0;
  const Eigen::Vector2d endpoint_out(0.4, -0.2), fallback_out(-0.1, 0.3);
  s.Update(t += kDt, true);
  Eigen::Vector2d last = s.Blend(t, endpoint_out);
  EXPECT_EQ(last, endpoint_out);
  for (int k = 0; k < 3; ++k) s.Update(t += kDt, false);
  ASSERT_EQ(s.law(), ActiveLaw::kFallback);
  // at the switch tick the output is still the old law's
  Eigen::Vector2d out = s.Blend(t, fallback_out);
  EXPECT_LT((out - endpoint_out).norm(), 1e-12);
  const double max_step = (fallback_out - endpoint_out).norm() / 10.0 + 1e-12;
  last = out;
  for (int k = 0; k < 10; ++k) {
    s.Update(t += kDt, false);
    out = s.Blend(t, fallback_out);
    EXPECT_LE((out - last).norm(), max_step);
    last = out;
  }
  EXPECT_LT((out - fallback_out).norm(), 1e-12);
}

TEST(Supervisor, BadParametersNameTheField) {
  Supervisor::Params p;
  p.reacquire_after_hits = 0;
  try {
    Supervisor s(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reacquire_after_hits"), std::string::npos);
  }
  p = {};
  p.lost_timeout_s = std::nan("");
  EXPECT_THROW(Supervisor s(p), ConfigError);
}

// The recovery phases: entered by the plan, left by a sighting; a beam found
// while predicting or searching keeps the prediction's law while reacquiring,
// one found heading to the target the paper's.
TEST(Supervisor, RecoveryPhasesAndTheLawTheyKeep) {
  Supervisor s(TestParams());
  double t = 0.0;
  for (int i = 0; i < 3; ++i) s.Update(t += kDt, false);
  ASSERT_EQ(s.mode(), SupervisorMode::kLost);
  s.Enter(t, SupervisorMode::kPredicting, "test");
  EXPECT_EQ(s.law(), ActiveLaw::kPredict);
  s.Enter(t, SupervisorMode::kTracking, "not a recovery phase");  // refused
  EXPECT_EQ(s.mode(), SupervisorMode::kPredicting);
  s.Update(t += kDt, true);
  EXPECT_EQ(s.mode(), SupervisorMode::kReacquiring);
  EXPECT_EQ(s.law(), ActiveLaw::kPredict);
  s.Update(t += kDt, false);  // lost again
  s.Enter(t, SupervisorMode::kHeadingToTarget, "test");
  EXPECT_EQ(s.law(), ActiveLaw::kFallback);
  s.Enter(t, SupervisorMode::kSearching, "test");
  EXPECT_EQ(s.law(), ActiveLaw::kSearch);
  s.Update(t += kDt, true);
  EXPECT_EQ(s.events().back().reason, "beam found by the search");
  EXPECT_EQ(s.law(), ActiveLaw::kPredict);
  // held in reacquiring until the plan is ready, then tracking
  for (int i = 0; i < 6; ++i) s.Update(t += kDt, true, false);
  EXPECT_EQ(s.mode(), SupervisorMode::kReacquiring);
  s.Update(t += kDt, true, true);
  EXPECT_EQ(s.mode(), SupervisorMode::kTracking);
  // a search that ends stops safely
  for (int i = 0; i < 3; ++i) s.Update(t += kDt, false);
  s.Enter(t, SupervisorMode::kSearching, "test");
  s.Enter(t, SupervisorMode::kSafeStop, "search over");
  EXPECT_EQ(s.law(), ActiveLaw::kStop);
  EXPECT_STREQ(ToString(SupervisorMode::kHeadingToTarget), "heading_to_target");
}

}  // namespace
}  // namespace beamguide::control
