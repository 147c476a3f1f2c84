// Guidance speed: a path program sample and a beam manipulator step, both run
// once per control cycle (0.8 ms) in the loop.
#include <benchmark/benchmark.h>

#include "beamguide/guidance/beam_manipulator.h"
#include "beamguide/guidance/path_program.h"

namespace {

using namespace beamguide::guidance;

void BM_PathProgramSample(benchmark::State& state) {
  PathProgram prog({0.6, 0.3}, 0.5, 2.0);
  for (int i = 0; i < 20; ++i) prog.Line({0.6 + 0.01 * (i % 2), 0.3 + 0.01 * (i + 1)}, 0.1).Arc({0.6, 0.3}, 0.2, 0.05).Dwell(0.1);
  prog.Interrupt(1.0, 1.2);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(prog.Sample(t));
    t += 0.8e-3;
    if (t > prog.duration_s()) t = 0.0;
  }
}
BENCHMARK(BM_PathProgramSample)->Unit(benchmark::kNanosecond);

void BM_BeamManipulatorStep(benchmark::State& state) {
  BeamManipulator m(BeamManipulator::Params{});
  m.Reset({0.6, 0.3});
  Eigen::Vector2d p(0.6, 0.3);
  for (auto _ : state) {
    p.x() += 1e-5;
    benchmark::DoNotOptimize(m.Step(0.8e-3, p));
  }
}
BENCHMARK(BM_BeamManipulatorStep)->Unit(benchmark::kNanosecond);

}  // namespace
