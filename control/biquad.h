// A discrete second-order section (biquad), designed by the bilinear
// transform with the centre frequency pre-warped, so the digital filter has
// exactly the analogue one's gain and phase at that frequency.
#pragma once

#include <cmath>
#include <complex>

namespace beamguide::control {

class Biquad {
 public:
  Biquad() = default;

  // Band-pass H(s) = (w/Q) s / (s^2 + (w/Q) s + w^2): unity gain and zero
  // phase at w, +90 deg lead below, -90 deg lag above.
  static Biquad BandPass(double centre_hz, double q, double period_s) {
    const double w = 2.0 * M_PI * centre_hz;
    return Bilinear(0.0, w / q, 0.0, 1.0, w / q, w * w, centre_hz, period_s);
  }

  // Any H(s) = (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0) by the bilinear
  // transform, pre-warped at prewarp_hz.
  static Biquad Bilinear(double n2, double n1, double n0, double d2, double d1, double d0, double prewarp_hz,
                         double period_s) {
    const double w = 2.0 * M_PI * prewarp_hz;
    const double k = w / std::tan(w * period_s / 2.0);
    const double k2 = k * k;
    const double d = d2 * k2 + d1 * k + d0;
    Biquad f;
    f.b0_ = (n2 * k2 + n1 * k + n0) / d;
    f.b1_ = 2.0 * (n0 - n2 * k2) / d;
    f.b2_ = (n2 * k2 - n1 * k + n0) / d;
    f.a1_ = 2.0 * (d0 - d2 * k2) / d;
    f.a2_ = (d2 * k2 - d1 * k + d0) / d;
    return f;
  }

  // Direct form II transposed.
  double Step(double x) {
    const double y = b0_ * x + s1_;
    s1_ = b1_ * x - a1_ * y + s2_;
    s2_ = b2_ * x - a2_ * y;
    return y;
  }
  void Reset() { s1_ = s2_ = 0.0; }
  // the state of a filter that has long had the input x (its output then x
  // times the DC gain): a design changed in flight, or switched on, continues
  // without a jump
  void SettleAt(double x) {
    const double y = x * (b0_ + b1_ + b2_) / (1.0 + a1_ + a2_);
    s1_ = y - b0_ * x;
    s2_ = b2_ * x - a2_ * y;
  }
  // another design's coefficients, this filter's state (a retuning in flight)
  void TakeCoefficients(const Biquad& design) {
    b0_ = design.b0_;
    b1_ = design.b1_;
    b2_ = design.b2_;
    a1_ = design.a1_;
    a2_ = design.a2_;
  }

  // Frequency response of the digital filter at f (z = exp(j 2 pi f T)).
  std::complex<double> Response(double frequency_hz, double period_s) const {
    const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * frequency_hz * period_s);  // z^-1
    return (b0_ + z1 * (b1_ + z1 * b2_)) / (1.0 + z1 * (a1_ + z1 * a2_));
  }

 private:
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double s1_ = 0.0, s2_ = 0.0;
};

}  // namespace beamguide::control
