// Sine and cosine of any angle from a small table and a short Taylor
// correction between its entries: the paper's look-up tables ("fairly small
// look-up tables", section 3) made exact to round-off, for the trigonometry
// of one control tick that is not indexed by an encoder count (rotations
// between the world and tool frames, the dither's sine).
//
// The angle is reduced to the nearest of 256 entries per turn (the reduction
// in two parts, Cody-Waite, so that it stays exact for large angles) and
//   sin(a + d) = sin a cos d + cos a sin d,   |d| <= pi / 256,
// with cos d and sin d by their Taylor series to d^6 and d^5 (the first terms
// left out are below 1e-17). Measured against libm: within 4e-16 over
// |angle| <= 20 rad and within 1e-15 up to 1e5 rad (tests/control/sincos_table_test.cc).
#pragma once

namespace beamguide::control {

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

SinCos TableSinCos(double angle_rad);

}  // namespace beamguide::control
