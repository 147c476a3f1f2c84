#include "beamguide/guidance/beam_manipulator.h"

#include <algorithm>
#include <cmath>

#include "beamguide/guidance/path_program.h"

namespace beamguide::guidance {

bool LandOnPlane(const BeamRay& ray, double z_m, Eigen::Vector2d& p_W) {
  const double dz = ray.direction_W.z();
  if (std::fabs(dz) < 1e-12) return false;
  const double t = (z_m - ray.origin_W.z()) / dz;
  if (t < 0.0) return false;
  p_W = (ray.origin_W + t * ray.direction_W).head<2>();
  return true;
}

void BeamManipulator::Params::Validate() const {
  if (mode != "mirror" && mode != "ideal-vertical") {
    throw ConfigError("beam_manipulator.mode must be 'mirror' or 'ideal-vertical' (got '" + mode + "')");
  }
  for (int i = 0; i < 3; ++i) {
    RequireFinite(mirror_position_m[i], "beam_manipulator.mirror_position_m[" + std::to_string(i) + "]");
  }
  RequireFinite(work_plane_z_m, "beam_manipulator.work_plane_z_m");
  if (!(mirror_position_m[2] > work_plane_z_m)) {
    throw ConfigError("beam_manipulator.mirror_position_m[2] (" + std::to_string(mirror_position_m[2]) +
                      " m) must be above work_plane_z_m (" + std::to_string(work_plane_z_m) +
                      " m): the beam can never reach the work plane");
  }
  RequireNonNegative(tau_s, "beam_manipulator.tau_s");
  RequireFinite(max_angle_rad, "beam_manipulator.max_angle_deg");
  if (!(max_angle_rad > 0.0 && max_angle_rad < 85.0 * 3.14159265358979323846 / 180.0)) {
    throw ConfigError("beam_manipulator.max_angle_deg must be in (0, 85) (got " +
                      std::to_string(max_angle_rad * 180.0 / 3.14159265358979323846) + ")");
  }
  RequireNonNegative(max_rate_rad_per_s, "beam_manipulator.max_rate_deg_per_s");
}

BeamManipulator::BeamManipulator(const Params& params) : params_(params) {
  params_.Validate();
  ideal_ = params_.mode == "ideal-vertical";
  mirror_W_ = Eigen::Vector3d(params_.mirror_position_m[0], params_.mirror_position_m[1],
                              params_.mirror_position_m[2]);
  height_m_ = mirror_W_.z() - params_.work_plane_z_m;
  Reset(mirror_W_.head<2>());
}

Eigen::Vector2d BeamManipulator::CommandAngles(const Eigen::Vector2d& p_W) const {
  const double lim = params_.max_angle_rad;
  return {std::clamp(std::atan((p_W.x() - mirror_W_.x()) / height_m_), -lim, lim),
          std::clamp(std::atan((p_W.y() - mirror_W_.y()) / height_m_), -lim, lim)};
}

void BeamManipulator::Reset(const Eigen::Vector2d& p_W) {
  foot_W_ = p_W;
  angles_ = commanded_ = CommandAngles(p_W);
  on_ = true;
}

BeamRay BeamManipulator::Step(double dt_s, const Eigen::Vector2d& commanded_p_W) {
  const double alpha = params_.tau_s > 0.0 ? -std::expm1(-dt_s / params_.tau_s) : 1.0;
  on_ = true;
  if (ideal_) {
    // the foot of a vertical beam follows the command through the lag
    foot_W_ += alpha * (commanded_p_W - foot_W_);
    return ray();
  }
  // each axis: exact first-order step, then the rate limit
  commanded_ = CommandAngles(commanded_p_W);
  Eigen::Vector2d delta = alpha * (commanded_ - angles_);
  if (params_.max_rate_rad_per_s > 0.0) {
    const double max_step = params_.max_rate_rad_per_s * dt_s;
    delta = delta.cwiseMax(-max_step).cwiseMin(max_step);
  }
  angles_ += delta;
  return ray();
}

BeamRay BeamManipulator::Step(double dt_s, const BeamCommand& command) {
  BeamRay r = Step(dt_s, command.p_W);
  on_ = command.beam_on;
  r.on = on_;
  return r;
}

BeamRay BeamManipulator::ray() const {
  BeamRay r;
  r.on = on_;
  if (ideal_) {
    r.origin_W = Eigen::Vector3d(foot_W_.x(), foot_W_.y(), mirror_W_.z());
    r.direction_W = -Eigen::Vector3d::UnitZ();
    return r;
  }
  r.origin_W = mirror_W_;
  r.direction_W = Eigen::Vector3d(std::tan(angles_.x()), std::tan(angles_.y()), -1.0).normalized();
  return r;
}

Eigen::Vector2d BeamManipulator::landing_W() const {
  if (ideal_) return foot_W_;
  return mirror_W_.head<2>() + height_m_ * Eigen::Vector2d(std::tan(angles_.x()), std::tan(angles_.y()));
}

}  // namespace beamguide::guidance
