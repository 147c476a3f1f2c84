// Computation per simulated millisecond of the Bullet arm plant.
// Target: under 50 us per simulated ms for koren1987 (20x faster than real time).
#include <benchmark/benchmark.h>

#include <string>

#include "beamguide/sim/arm/arm_plant.h"

namespace {

using beamguide::sim::ArmPlant;
using beamguide::sim::ForceFrame;

// One simulated millisecond per iteration of the free plant (speed loops
// holding, link vibrating after an impulse), stepped as sim/loop will: one
// 0.8 ms control period at a time is not a whole ms, so steps are counted.
void BM_ArmPlantSimMs(benchmark::State& state, const std::string& preset) {
  ArmPlant plant(ArmPlant::Params::Preset(preset));
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 0.1), ForceFrame::kTool);
  const auto steps_per_ms = static_cast<int>(0.001 / plant.step_s() + 0.5);
  for (auto _ : state) {
    for (int i = 0; i < steps_per_ms; ++i) plant.Step();
    benchmark::DoNotOptimize(plant.State().X_WT);
  }
  state.counters["steps_per_sim_ms"] = steps_per_ms;
  state.SetLabel("time per iteration = computation per simulated ms");
}
BENCHMARK_CAPTURE(BM_ArmPlantSimMs, koren1987, std::string("koren1987"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ArmPlantSimMs, koren1987_rigid, std::string("koren1987-rigid"))->Unit(benchmark::kMicrosecond);

void BM_ArmPlantConstruct(benchmark::State& state) {
  for (auto _ : state) {
    ArmPlant plant(ArmPlant::Params::Preset("koren1987"));
    benchmark::DoNotOptimize(plant.step_s());
  }
}
BENCHMARK(BM_ArmPlantConstruct)->Unit(benchmark::kMillisecond);

}  // namespace
