// sin(w T k) at ticks k = 0, 1, 2, ... by rotating (sin, cos) through the
// fixed angle w T each tick: four multiplications a tick instead of a
// trigonometric call. Each rotation rounds by about one unit in the last
// place, so after n ticks the sine is off by at most about n * 2e-16 of its
// amplitude (1e-9 after a simulated hour at 1.25 kHz): far below anything a
// dither's drive can resolve.
#pragma once

#include <cmath>

namespace beamguide::control {

class SineOscillator {
 public:
  SineOscillator() = default;
  // starts at k = 0
  explicit SineOscillator(double radians_per_tick)
      : step_sin_(std::sin(radians_per_tick)), step_cos_(std::cos(radians_per_tick)) {}

  // sin(w T k) for this tick, then on to the next
  double Next() {
    const double s = sin_;
    sin_ = s * step_cos_ + cos_ * step_sin_;
    cos_ = cos_ * step_cos_ - s * step_sin_;
    return s;
  }

 private:
  double step_sin_ = 0.0, step_cos_ = 1.0;
  double sin_ = 0.0, cos_ = 1.0;
};

}  // namespace beamguide::control
