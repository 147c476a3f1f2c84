// One full control step of the endpoint follower: measured offset and encoder
// count in, joint speed references out (Eq. 1 with limits). The paper's cycle
// was 0.8 ms on an LSI-11.
#include <benchmark/benchmark.h>

#include "beamguide/control/controller.h"
#include "beamguide/control/endpoint_follower.h"
#include "beamguide/control/joint_feedback.h"

namespace {

using beamguide::control::EndpointFollower;

void RunFollower(benchmark::State& state, bool use_lookup_table) {
  EndpointFollower::Params p;
  p.use_lookup_table = use_lookup_table;
  p.ki_x_per_s2 = 100.0;
  p.ki_y_per_s2 = 100.0;
  p.feedforward_gain = 1.0;
  EndpointFollower follower(p, beamguide::control::NominalModel{});
  EndpointFollower::Input in;
  in.encoder2_count = 128;
  std::int64_t k = 0;
  for (auto _ : state) {
    // vary the inputs so nothing is hoisted out of the loop
    in.offset_T_m = {1e-4 * static_cast<double>(k & 7), -1e-4 * static_cast<double>(k & 3)};
    in.encoder2_count = 120 + (k & 15);
    const auto out = follower.Step(in);
    benchmark::DoNotOptimize(out.qd_motion_rad_s);
    ++k;
  }
}

void BM_FollowerStepLookupTable(benchmark::State& state) { RunFollower(state, true); }
void BM_FollowerStepStdSinCos(benchmark::State& state) { RunFollower(state, false); }
BENCHMARK(BM_FollowerStepLookupTable);
BENCHMARK(BM_FollowerStepStdSinCos);

void BM_JointFeedbackMoveTo(benchmark::State& state) {
  beamguide::control::JointFeedbackController ctl({}, beamguide::control::NominalModel{});
  Eigen::Vector2d q(0.3, 1.5);
  for (auto _ : state) {
    const auto out = ctl.MoveTo({0.5, 0.5}, q);
    benchmark::DoNotOptimize(out.qd_ref_rad_s);
    q[1] += 1e-6;
  }
}
BENCHMARK(BM_JointFeedbackMoveTo);

// The whole endpoint controller's tick while it tracks: theta2 read between
// the coarse encoder's edges, theta1 anchored at the sighting, supervisor,
// recovery planner, follower, dither.
// `announced`: the guidance system announces the beam's velocity (true) or
// nothing (false: the follower's feed-forward is the velocity the beam
// predictor fits to the last sightings).
void RunControllerTracking(benchmark::State& state, bool announced) {
  using beamguide::control::Controller;
  Controller::Params p;
  p.follower.ki_y_per_s2 = 100.0;
  p.follower.feedforward_gain = 1.0;
  p.follower.dither2_rad_s = 0.3;
  Controller controller(p, beamguide::control::NominalModel{});
  controller.Start(0, 128, {0.3, 0.75});
  Controller::Input in;
  in.detection_valid = in.detection_fresh = true;
  in.beam_W_m = {0.3, 0.75};
  in.target_W_m = {0.3, 0.75};
  if (!announced) in.path_v_W_m_s = in.target_W_m = beamguide::control::NotAnnounced();
  std::int64_t k = 0;
  for (auto _ : state) {
    in.time_s = 0.0008 * static_cast<double>(k);
    in.offset_T_m = {1e-4 * static_cast<double>(k & 7), -1e-4 * static_cast<double>(k & 3)};
    in.encoder2_count = 120 + (k & 15);
    const auto out = controller.Step(in);
    benchmark::DoNotOptimize(out.qd_motion_rad_s);
    ++k;
  }
}
void BM_ControllerStepTracking(benchmark::State& state) { RunControllerTracking(state, true); }
void BM_ControllerStepTrackingNothingAnnounced(benchmark::State& state) { RunControllerTracking(state, false); }
BENCHMARK(BM_ControllerStepTracking);
BENCHMARK(BM_ControllerStepTrackingNothingAnnounced);

}  // namespace
