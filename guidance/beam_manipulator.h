// The guidance system's beam manipulator: a two-axis steering mirror at a
// fixed point above the work plane, each axis driven by a motor with a
// first-order lag (time constant 0.01 s in Koren & Shoham 1987, section 4.3),
// an angle limit and a rate limit.
//
// Axis angles are the beam's optical deflections from the downward vertical,
// projected on the world x-z and y-z planes (the mirror's mechanical angles are
// half of these):
//   direction_W ∝ (tan phi_x, tan phi_y, -1)
// so a spot p on the work plane at height h below the mirror m is commanded by
//   phi_x = atan((p_x - m_x) / h),  phi_y = atan((p_y - m_y) / h)   (exact, no pincushion).
// Each axis:  dphi/dt = (phi_cmd - phi) / tau_s, |dphi/dt| <= max_rate, |phi_cmd| <= max_angle,
// stepped with the exact discretisation phi += (phi_cmd - phi)(1 - exp(-dt / tau)).
//
// Mode `ideal-vertical` is the reference: the beam always points straight
// down from the mirror's height, and its foot follows the command through the
// same first-order lag (in metres; no angle or rate limit).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::guidance {

struct BeamCommand;

// A beam in the world frame: from `origin_W` along the unit vector `direction_W`.
struct BeamRay {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = -Eigen::Vector3d::UnitZ();
  bool on = true;  // false: the beam is switched off (interruption)
};

// Where `ray` crosses the horizontal plane z = z_m. Returns false (and leaves
// `p_W` alone) when the ray is parallel to it or points away from it.
bool LandOnPlane(const BeamRay& ray, double z_m, Eigen::Vector2d& p_W);

class BeamManipulator {
 public:
  struct Params {
    std::string mode = "mirror";                       // "mirror" or "ideal-vertical"
    std::array<double, 3> mirror_position_m{0.55, 0.0, 1.5};  // pivot of the steering mirror, W
    double work_plane_z_m = 0.0;                       // height of the plane the program is in
    double tau_s = 0.01;                               // motor time constant (0: no lag)
    double max_angle_rad = 40.0 * 3.14159265358979323846 / 180.0;   // per axis, optical
    double max_rate_rad_per_s = 5000.0 * 3.14159265358979323846 / 180.0;  // per axis; 0: none

    template <class V>
    void VisitFields(V& v) {
      v("mode", mode);
      v("mirror_position_m", mirror_position_m);
      v("work_plane_z_m", work_plane_z_m);
      v("tau_s", tau_s);
      v.Angle("max_angle_deg", max_angle_rad);
      v.Angle("max_rate_deg_per_s", max_rate_rad_per_s);
    }
    void Validate() const;  // throws ConfigError naming beam_manipulator.<key>
  };

  explicit BeamManipulator(const Params& params);

  // Puts the axes (or the ideal beam's foot) exactly on `p_W`, at rest.
  void Reset(const Eigen::Vector2d& p_W);
  // Advances the motors by dt towards the angles that put the spot on
  // `commanded_p_W` and returns the beam from the axes' actual angles.
  BeamRay Step(double dt_s, const Eigen::Vector2d& commanded_p_W);
  // Same, taking position and beam on/off from a program sample.
  BeamRay Step(double dt_s, const BeamCommand& command);

  // The beam now (no time advance).
  BeamRay ray() const;
  // Where the beam now lands on the work plane.
  Eigen::Vector2d landing_W() const;
  // Axis angles that put the spot on p_W (clamped to the angle limit).
  Eigen::Vector2d CommandAngles(const Eigen::Vector2d& p_W) const;
  const Eigen::Vector2d& angles_rad() const { return angles_; }
  const Eigen::Vector2d& commanded_angles_rad() const { return commanded_; }
  const Params& params() const { return params_; }
  bool ideal() const { return ideal_; }

 private:
  Params params_;
  bool ideal_ = false;
  Eigen::Vector3d mirror_W_;
  double height_m_ = 0.0;
  Eigen::Vector2d angles_ = Eigen::Vector2d::Zero();     // mirror mode: actual axis angles
  Eigen::Vector2d commanded_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d foot_W_ = Eigen::Vector2d::Zero();     // ideal mode: actual beam foot
  bool on_ = true;
};

}  // namespace beamguide::guidance
