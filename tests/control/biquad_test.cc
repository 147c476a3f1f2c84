#include "beamguide/control/biquad.h"

#include <gtest/gtest.h>

#include <cmath>

namespace beamguide::control {
namespace {

constexpr double kDt = 0.0008;

// Steady-state gain and phase of a filter at f_hz, from its response to a sine.
void Response(Biquad f, double f_hz, double* gain, double* phase_rad) {
  const double w = 2 * M_PI * f_hz;
  const int settle = static_cast<int>(20.0 / f_hz / kDt), n = static_cast<int>(10.0 / f_hz / kDt);
  for (int k = 0; k < settle; ++k) f.Step(std::sin(w * k * kDt));
  double s = 0, c = 0;
  for (int k = settle; k < settle + n; ++k) {
    const double y = f.Step(std::sin(w * k * kDt));
    s += y * std::sin(w * k * kDt);
    c += y * std::cos(w * k * kDt);
  }
  *gain = 2.0 * std::hypot(s, c) / n;
  *phase_rad = std::atan2(c, s);
}

// The flexible-axis estimator's band-pass: unity gain and zero phase at the
// 6 Hz mode (pre-warped bilinear), +-45 deg at the -3 dB edges for Q = 1.
TEST(Biquad, BandPassHasUnityGainAndZeroPhaseAtItsCentre) {
  const Biquad bp = Biquad::BandPass(6.0, 1.0, kDt);
  double g, ph;
  Response(bp, 6.0, &g, &ph);
  EXPECT_NEAR(g, 1.0, 2e-3);
  EXPECT_NEAR(ph, 0.0, 2e-3);
  const double f_low = 6.0 * (std::sqrt(1.25) - 0.5);  // lower -3 dB edge for Q = 1
  Response(bp, f_low, &g, &ph);
  EXPECT_NEAR(g, M_SQRT1_2, 5e-3);
  EXPECT_NEAR(ph, M_PI / 4, 5e-3);  // lead below the centre
  Response(bp, 0.2, &g, &ph);
  EXPECT_LT(g, 0.04);  // the low frequencies where backlash and friction live are left alone
}

}  // namespace
}  // namespace beamguide::control
