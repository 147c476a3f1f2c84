#include "beamguide/sim/arm/drive.h"

#include <algorithm>

#include "beamguide/common/errors.h"

namespace beamguide::sim {

void Drive::Params::Validate() const {
  RequirePositive(step_s, "step_s");
  RequirePositive(motor_inertia_kg_m2, "motor_inertia_kg_m2");
  RequirePositive(torque_limit_n_m, "torque_limit_n_m");
  RequireNonNegative(velocity_gain_n_m_s_per_rad, "velocity_gain_n_m_s_per_rad");
  RequireNonNegative(velocity_integral_gain_n_m_per_rad, "velocity_integral_gain_n_m_per_rad");
  RequirePositive(gear_stiffness_n_m_per_rad, "gear_stiffness_n_m_per_rad");
  RequireNonNegative(gear_damping_n_m_s_per_rad, "gear_damping_n_m_s_per_rad");
  RequireNonNegative(backlash_rad, "backlash_rad");
  RequireNonNegative(motor_friction_n_m, "motor_friction_n_m");
  RequireNonNegative(link_friction_n_m, "link_friction_n_m");
  RequirePositive(link_friction_smoothing_rad_s, "link_friction_smoothing_rad_s");
  RequireFinite(zero_offset_rad, "zero_offset_rad");
}

Drive::Drive(const Params& p, double link_angle_rad) : p_(p) {
  p_.Validate();
  s_.motor_angle_rad = link_angle_rad - p_.zero_offset_rad;
}

double Drive::Penetration(double link_angle_rad) const {
  const double delta = s_.motor_angle_rad + p_.zero_offset_rad - link_angle_rad;
  const double half = 0.5 * p_.backlash_rad;
  if (delta > half) return delta - half;
  if (delta < -half) return delta + half;
  return 0.0;
}

Drive::Output Drive::Step(const Input& in) {
  const double h = p_.step_s;
  const double pen = Penetration(in.link_angle_rad);
  double torque_g = 0.0;
  if (pen != 0.0) {
    torque_g = p_.gear_stiffness_n_m_per_rad * pen + p_.gear_damping_n_m_s_per_rad * (s_.motor_speed_rad_s - in.link_speed_rad_s);
    if (torque_g * pen < 0.0) torque_g = 0.0;  // a contact pushes, never pulls
  }
  // speed loop: PI with the torque limit and conditional integration
  const double ev = in.speed_reference_rad_s - s_.motor_speed_rad_s;
  const double raw = p_.velocity_gain_n_m_s_per_rad * ev + p_.velocity_integral_gain_n_m_per_rad * s_.speed_error_integral_rad;
  const double lim = p_.torque_limit_n_m * torque_fraction_;
  const double cmd = std::clamp(raw, -lim, lim);
  if (cmd == raw || (raw > lim && ev < 0.0) || (raw < -lim && ev > 0.0)) s_.speed_error_integral_rad += ev * h;
  // motor side with exact Coulomb stick-slip: friction can stop the rotor within the step, never reverse it
  const double v_free = s_.motor_speed_rad_s + h * (cmd - torque_g) / p_.motor_inertia_kg_m2;
  const double dv_fric = h * p_.motor_friction_n_m / p_.motor_inertia_kg_m2;
  double v_new = 0.0;
  if (seized_) {
    v_new = 0.0;
  } else if (v_free > dv_fric) {
    v_new = v_free - dv_fric;
  } else if (v_free < -dv_fric) {
    v_new = v_free + dv_fric;
  }
  s_.motor_speed_rad_s = v_new;
  s_.motor_angle_rad += h * v_new;
  // link side: gear torque and bearing friction
  const double fl = p_.link_friction_n_m * std::clamp(in.link_speed_rad_s / p_.link_friction_smoothing_rad_s, -1.0, 1.0);
  Output out;
  out.motor_torque_n_m = cmd;
  out.gear_torque_n_m = torque_g;
  out.link_torque_n_m = torque_g - fl;
  return out;
}

double Drive::MotorKineticEnergy() const {
  return 0.5 * p_.motor_inertia_kg_m2 * s_.motor_speed_rad_s * s_.motor_speed_rad_s;
}

double Drive::GearEnergy(double link_angle_rad) const {
  const double pen = Penetration(link_angle_rad);
  return 0.5 * p_.gear_stiffness_n_m_per_rad * pen * pen;
}

}  // namespace beamguide::sim
