// Real-time factor of the image-in-loop closed loop: 128 x 128 camera at the
// 0.8 ms control rate, flexible koren1987 arm, cog detector (the target:
// at least 10x faster than real time on one core). Counters give the split.
#include <benchmark/benchmark.h>

#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/scenario.h"

namespace {

void BM_ClosedLoopImpulseEndpoint(benchmark::State& state) {
  const auto scenario = beamguide::sim::LoadScenario(
      std::string(BEAMGUIDE_SOURCE_DIR) + "/sim/loop/scenarios/impulse_endpoint.yaml", {"duration_s=1.0"});
  beamguide::sim::LoopTiming total;
  for (auto _ : state) {
    const auto r = beamguide::sim::RunScenario(scenario);
    total.physics_s += r.timing.physics_s;
    total.render_s += r.timing.render_s;
    total.detect_s += r.timing.detect_s;
    total.control_s += r.timing.control_s;
    total.logging_s += r.timing.logging_s;
    total.wall_s += r.timing.wall_s;
    total.simulated_s += r.timing.simulated_s;
  }
  state.counters["realtime_factor"] = total.simulated_s / total.wall_s;
  state.counters["physics_frac"] = total.physics_s / total.wall_s;
  state.counters["render_frac"] = total.render_s / total.wall_s;
  state.counters["detect_frac"] = total.detect_s / total.wall_s;
  state.counters["control_frac"] = total.control_s / total.wall_s;
  state.counters["logging_frac"] = total.logging_s / total.wall_s;
}
BENCHMARK(BM_ClosedLoopImpulseEndpoint)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
