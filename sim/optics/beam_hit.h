// Where the beam meets the end-effector detector (DESIGN.md section 4).
//
// The detector plane D has its origin at the tool point and T's axes
// (x_D = x_T along link 2, y_D = y_T the flexible axis, normal +z_D facing the
// beam coming from above), optionally offset by a fixed mounting X_TD. The
// plant gives the true tip pose X_WT, bending included, so a bent link tilts
// the detector and changes both the hit point and the incidence angle.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "beamguide/guidance/beam_manipulator.h"

namespace beamguide::sim {

// The active area of a detector: a rectangle on D, metres.
struct DetectorGeometry {
  double x_min_m = -5e-3;
  double x_max_m = 5e-3;
  double y_min_m = -5e-3;
  double y_max_m = 5e-3;
  Eigen::Isometry3d X_TD = Eigen::Isometry3d::Identity();  // detector mounting on the tool

  bool Contains(double x_m, double y_m) const {
    return x_m >= x_min_m && x_m <= x_max_m && y_m >= y_min_m && y_m <= y_max_m;
  }
};

struct BeamHit {
  bool beam_on = false;         // the beam was switched on
  bool hit = false;             // beam on, and it crosses D's plane from the front (+z side)
  bool on_active_area = false;  // hit, and the hit point lies in the active area
  double x_D_m = 0.0;           // hit point on D: the offset the follower must null
  double y_D_m = 0.0;
  double incidence_rad = 0.0;   // angle between the beam and -z_D
  Eigen::Vector3d direction_D = -Eigen::Vector3d::UnitZ();  // beam direction in D
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();            // hit point in W
  double path_length_m = 0.0;   // ray origin to the hit point
};

// Intersects the ray with the detector plane at tip pose X_WT. A ray that is
// off, parallel to the plane, pointing away from it, or arriving from behind
// gives hit = false (a status, not an error).
BeamHit IntersectBeam(const guidance::BeamRay& ray, const Eigen::Isometry3d& X_WT,
                      const DetectorGeometry& geometry);

// Covariance (m^2, in D) of the spot that a round Gaussian beam of transverse
// sigma `sigma_m` leaves on D: stretched by 1/cos(incidence) along the plane of
// incidence, Sigma = sigma^2 (I + tan^2(theta) e e^T), e the in-plane beam direction.
Eigen::Matrix2d FootprintCovariance(const BeamHit& hit, double sigma_m);

}  // namespace beamguide::sim
