// Least-squares fit of a second-order autoregression with a constant,
//   z_j = a1 z_(j-1) + a2 z_(j-2) + c,
// to a sampled ringing, kept as running sums (ten multiply-adds a sample) so
// that it can be solved at any time of a window. Its complex poles give the
// ringing's frequency and damping (Prony's method for one mode); the constant
// absorbs the offset the ringing decays to.
#pragma once

#include <Eigen/Core>
#include <string>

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

// The peak-to-peak swing of a window's samples, per axis.
class Swing {
 public:
  void Add(const Eigen::Vector2d& z) {
    if (empty_) {
      min_ = max_ = z;
      empty_ = false;
    } else {
      min_ = min_.cwiseMin(z);
      max_ = max_.cwiseMax(z);
    }
  }
  Eigen::Vector2d PeakToPeak() const { return max_ - min_; }

 private:
  bool empty_ = true;
  Eigen::Vector2d min_ = Eigen::Vector2d::Zero(), max_ = Eigen::Vector2d::Zero();
};

// When a fitted ringing is believed to be the flexible axis' (the confidence
// both resonance readers apply, control/resonance_estimator.h and
// control/self_test.h): across link 2 it swung at least min_swing_m and more
// than along it, it decays but is not overdamped (0 < damping <
// max_damping), the fit and the one that checks it agree within
// max_disagreement, and the resonance is in [min_hz, max_hz].
struct RingingGates {
  double min_swing_m = 0.0;
  double max_damping = 0.4;
  double max_disagreement = 0.06;
  double min_hz = 2.2, max_hz = 7.5;

  // throws ConfigError naming key_prefix + the key
  void Validate(const std::string& key_prefix) const;
  bool Believable(const Eigen::Vector2d& swing_m, double damping, double ring_hz, double check_ring_hz,
                  double resonance_hz) const;
};

}  // namespace beamguide::control
