// Least-squares fit of a second-order autoregression with a constant,
//   z_j = a1 z_(j-1) + a2 z_(j-2) + c,
// to a sampled ringing, kept as running sums (ten multiply-adds a sample) so
// that it can be solved at any time of a window. Its complex poles give the
// ringing's frequency and damping (Prony's method for one mode); the constant
// absorbs the offset the ringing decays to.
#pragma once

namespace beamguide::control {

class Ar2Fit {
 public:
  void Reset() { *this = Ar2Fit(); }
  // sample z with the two before it
  void Add(double z, double z1, double z2) {
    s11_ += z1 * z1;
    s12_ += z1 * z2;
    s22_ += z2 * z2;
    s1_ += z1;
    s2_ += z2;
    sn_ += 1.0;
    s01_ += z * z1;
    s02_ += z * z2;
    s0_ += z;
  }
  // The frequency (Hz) and damping ratio of the fitted poles for samples
  // sample_s apart; false when they are not a decaying complex pair.
  bool Solve(double sample_s, double* ring_hz, double* damping) const;

 private:
  double s11_ = 0, s12_ = 0, s22_ = 0, s1_ = 0, s2_ = 0, sn_ = 0, s01_ = 0, s02_ = 0, s0_ = 0;
};

}  // namespace beamguide::control
