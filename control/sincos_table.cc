#include "beamguide/control/sincos_table.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace beamguide::control {

namespace {

constexpr int kEntries = 256;  // a power of two: the index folds with a mask
constexpr double kTwoPiHi = 6.283185307179586;        // 2 pi = hi + lo
constexpr double kTwoPiLo = 2.4492935982947064e-16;

struct Table {
  double step_hi;  // 2 pi / kEntries = step_hi + step_lo, step_hi with 24 bits
  double step_lo;  // (so that k * step_hi is exact for |k| < 2^29)
  double per_step;
  double sin[kEntries];
  double cos[kEntries];

  Table() {
    step_hi = static_cast<double>(static_cast<float>(kTwoPiHi / kEntries));
    step_lo = (kTwoPiHi - kEntries * step_hi) / kEntries + kTwoPiLo / kEntries;
    per_step = kEntries / kTwoPiHi;
    // each entry from an angle of at most pi / 4 (its rounding then errs by
    // 6e-17 at most, where 2 pi k / 256 itself would by up to 4e-16), by symmetry
    constexpr int kQuarter = kEntries / 4, kEighth = kEntries / 8;
    for (int k = 0; k < kEntries; ++k) {
      const int quadrant = k / kQuarter, r = k % kQuarter;
      const double a = 2.0 * M_PI * (r <= kEighth ? r : kQuarter - r) / kEntries;
      double s = r <= kEighth ? std::sin(a) : std::cos(a);  // sin and cos of 2 pi r / 256
      double c = r <= kEighth ? std::cos(a) : std::sin(a);
      for (int turn = 0; turn < quadrant; ++turn) {  // rotate by quadrant quarter turns
        const double s0 = s;
        s = c;
        c = -s0;
      }
      sin[k] = s;
      cos[k] = c;
    }
  }
};

// built when the library is loaded, so that a call has no guard to test
const Table kTable;

}  // namespace

SinCos TableSinCos(double angle_rad) {
  const Table& t = kTable;
  // round to nearest by the 1.5 * 2^52 shift (exact for |angle| < 2^50 rad; no libm call)
  constexpr double kShift = 6755399441055744.0;
  const double k = (angle_rad * t.per_step + kShift) - kShift;
  const double d = (angle_rad - k * t.step_hi) - k * t.step_lo;
  const auto i = static_cast<std::size_t>(static_cast<std::int64_t>(k) & (kEntries - 1));
  const double d2 = d * d;
  const double sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0));
  const double cos_d = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)));
  return {t.sin[i] * cos_d + t.cos[i] * sin_d, t.cos[i] * cos_d - t.sin[i] * sin_d};
}

}  // namespace beamguide::control
