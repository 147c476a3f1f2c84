#include "beamguide/sim/optics/beam_hit.h"

#include <algorithm>
#include <cmath>

namespace beamguide::sim {

BeamHit IntersectBeam(const guidance::BeamRay& ray, const Eigen::Isometry3d& X_WT,
                      const DetectorGeometry& geometry) {
  BeamHit h;
  h.beam_on = ray.on;
  const Eigen::Isometry3d X_WD = X_WT * geometry.X_TD;
  const Eigen::Vector3d n_W = X_WD.linear().col(2);
  const Eigen::Vector3d d_W = ray.direction_W.normalized();
  h.direction_D = X_WD.linear().transpose() * d_W;
  const double cos_in = -d_W.dot(n_W);  // > 0: arrives on the front face
  h.incidence_rad = std::acos(std::clamp(std::fabs(cos_in), 0.0, 1.0));
  if (!(cos_in > 1e-9)) return h;
  const double t = (X_WD.translation() - ray.origin_W).dot(n_W) / d_W.dot(n_W);
  if (!(t > 0.0)) return h;
  h.p_W = ray.origin_W + t * d_W;
  h.path_length_m = t;
  const Eigen::Vector3d p_D = X_WD.inverse() * h.p_W;
  h.x_D_m = p_D.x();
  h.y_D_m = p_D.y();
  h.hit = ray.on;
  h.on_active_area = h.hit && geometry.Contains(h.x_D_m, h.y_D_m);
  return h;
}

Eigen::Matrix2d FootprintCovariance(const BeamHit& hit, double sigma_m) {
  const Eigen::Vector2d d_xy = hit.direction_D.head<2>();
  const double cz = std::fabs(hit.direction_D.z());
  Eigen::Matrix2d cov = sigma_m * sigma_m * Eigen::Matrix2d::Identity();
  const double s2 = d_xy.squaredNorm();
  if (s2 > 0.0 && cz > 1e-9) {
    // tan^2(theta) e e^T with e = d_xy / |d_xy|: d_xy d_xy^T / cos^2
    cov += sigma_m * sigma_m * (d_xy * d_xy.transpose()) / (cz * cz);
  }
  return cov;
}

}  // namespace beamguide::sim
