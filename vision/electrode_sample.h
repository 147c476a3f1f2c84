// One sample of a non-imaging position detector: a duo-lateral PSD or a quad cell.
//
// Axes are those of the detector plane D (x_D along link 2, y_D the flexible axis).
//  - PSD (duo-lateral): current_a = {X1, X2, Y1, Y2}; X1 at x = -L/2, X2 at x = +L/2,
//    Y1 at y = -L/2, Y2 at y = +L/2. Ideal position x = (L/2) (X2 - X1) / (X2 + X1).
//  - Quad cell: current_a = {A, B, C, D} for the quadrants (+x,+y), (-x,+y), (-x,-y), (+x,-y).
#pragma once

#include <array>
#include <cstdint>

namespace beamguide::vision {

enum class ElectrodeKind { kPsd, kQuadCell };

struct ElectrodeSample {
  ElectrodeKind kind = ElectrodeKind::kPsd;
  std::array<double, 4> current_a{};  // electrode currents, amperes, after noise
  std::int64_t index = 0;
  double time_s = 0.0;
};

}  // namespace beamguide::vision
