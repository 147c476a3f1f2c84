#include "beamguide/control/sincos_table.h"
#include "beamguide/control/sine_oscillator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace beamguide::control {
namespace {

// The table with its Taylor correction is libm to round-off: the bound the
// header states, over several turns both ways and at the dither's phases
// (2 pi 125 Hz t, 1e5 rad after two minutes).
TEST(TableSinCos, AgreesWithLibmToRoundOff) {
  double worst = 0.0;
  for (int i = -400000; i <= 400000; ++i) {
    const double a = i * 5e-5 + 1e-7 * (i % 7);  // -20 .. 20 rad, off any grid
    const SinCos t = TableSinCos(a);
    worst = std::fmax(worst, std::fmax(std::fabs(t.sin - std::sin(a)), std::fabs(t.cos - std::cos(a))));
  }
  EXPECT_LE(worst, 4e-16);
  double worst_large = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double a = 2.0 * M_PI * 125.0 * (0.0008 * i);  // the dither's argument over 160 s
    const SinCos t = TableSinCos(a);
    worst_large = std::fmax(worst_large, std::fmax(std::fabs(t.sin - std::sin(a)), std::fabs(t.cos - std::cos(a))));
  }
  EXPECT_LE(worst_large, 1e-15);
}

TEST(TableSinCos, ExactAtTheEntriesAndTheQuadrants) {
  for (int k = -512; k <= 512; ++k) {
    const double a = 2.0 * M_PI * k / 256;
    EXPECT_NEAR(TableSinCos(a).sin, std::sin(a), 2e-16 * (1.0 + std::fabs(k) / 64.0));
    EXPECT_NEAR(TableSinCos(a).cos, std::cos(a), 2e-16 * (1.0 + std::fabs(k) / 64.0));
  }
  EXPECT_EQ(TableSinCos(0.0).sin, 0.0);
  EXPECT_EQ(TableSinCos(0.0).cos, 1.0);
}

// The rotating oscillator against the sine of the exact phase (long double):
// its rounding grows with the ticks as its header bounds it, n * 2e-16.
TEST(SineOscillator, StaysOnTheSineOverManyTicks) {
  for (const double step : {2.0 * M_PI * 125.0 * 0.0008, 0.3, 1.0 / 3.0}) {
    SineOscillator oscillator(step);
    double worst = 0.0;
    constexpr int kTicks = 300000;
    for (int k = 0; k < kTicks; ++k) {
      const long double exact = std::sin(static_cast<long double>(step) * k);
      worst = std::fmax(worst, std::fabs(static_cast<double>(oscillator.Next() - exact)));
    }
    std::printf("step %.4f rad: worst %.2g after %d ticks\n", step, worst, kTicks);
    EXPECT_LE(worst, kTicks * 2e-16);
    EXPECT_GT(worst, 0.0);  // it is a recursion, not the sine itself
  }
}

}  // namespace
}  // namespace beamguide::control
