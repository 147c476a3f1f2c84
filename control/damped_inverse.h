// Singularity-robust joint rates for the two-link arm.
//
// Eq. (1) and Eq. (2) divide by det J = L1 L2 sin(theta2), which vanishes when
// the arm is stretched or folded (theta2 = 0, pi). Near there we use damped
// least squares (Nakamura & Hanafusa 1986): qd = J^T (J J^T + lambda^2 I)^-1 v,
// with lambda^2 = (1 - (|s2| / s2_threshold)^2) lambda_max^2 inside the
// threshold and 0 outside, so the exact law is used everywhere else and the
// joint rates stay bounded (|qd| <= |v| / (2 lambda)) at the singularity.
#pragma once

#include <Eigen/Core>

#include "beamguide/common/errors.h"

namespace beamguide::control {

struct SingularityParams {
  double s2_threshold = 0.05;     // |sin theta2| below which damping starts (2.9 deg)
  double lambda_max_m = 0.01;     // damping at the singularity, metres (J is in metres per radian)

  template <class V>
  void VisitFields(V& v) {
    v("s2_threshold", s2_threshold);
    v("lambda_max_m", lambda_max_m);
  }
  void Validate() const {
    RequireInRange(s2_threshold, 1e-6, 1.0, "singularity.s2_threshold");
    RequirePositive(lambda_max_m, "singularity.lambda_max_m");
  }
};

// Damping lambda^2 for a given sin(theta2); 0 means the exact inverse is used.
double DampingSquared(const SingularityParams& p, double s2);

// qd = J^T (J J^T + lambda^2 I)^-1 v for a 2x2 J.
Eigen::Vector2d DampedLeastSquares(const Eigen::Matrix2d& j, double lambda_squared, const Eigen::Vector2d& v);

}  // namespace beamguide::control
