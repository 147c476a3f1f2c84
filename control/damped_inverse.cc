#include "beamguide/control/damped_inverse.h"

#include <Eigen/LU>
#include <cmath>

namespace beamguide::control {

double DampingSquared(const SingularityParams& p, double s2) {
  const double a = std::fabs(s2);
  if (a >= p.s2_threshold) return 0.0;
  const double r = a / p.s2_threshold;
  return (1.0 - r * r) * p.lambda_max_m * p.lambda_max_m;
}

Eigen::Vector2d DampedLeastSquares(const Eigen::Matrix2d& j, double lambda_squared, const Eigen::Vector2d& v) {
  const Eigen::Matrix2d a = j * j.transpose() + lambda_squared * Eigen::Matrix2d::Identity();
  return j.transpose() * (a.inverse() * v);
}

}  // namespace beamguide::control
