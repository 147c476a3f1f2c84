// One joint's drive of the arm, in joint units (torques at the joint, inertias
// reflected through the gear; DESIGN.md s. 5-6):
//   motor side:  J_m thdd_m = u - tau_g - f_m,  u = sat(Kp (w_ref - thd_m) + Ki integral, torque_limit)
//   transmission: tau_g = k_g e + c_g (thd_m - qd) while in contact, e the twist beyond the
//                 backlash dead band (+-backlash/2); zero in the gap (never pulls)
//   link side:   tau_g - f_l(qd), f_l = link_friction * clamp(qd / smoothing, -1, 1)
//                (Coulomb, regularised to viscous below the smoothing speed so that the
//                explicit step of the link stays stable)
// The motor side is integrated here with exact Coulomb stick-slip (semi-implicit
// Euler, one fixed step); the link side belongs to whoever integrates the link
// (the plant's Bullet multibody), which passes its angle and speed in and takes
// the link torque out. No Bullet here.
#pragma once

namespace beamguide::sim {

class Drive {
 public:
  struct Params {
    double step_s = 0.0002;
    double motor_inertia_kg_m2 = 0.08;  // rotor + gear input, reflected to the joint
    double torque_limit_n_m = 60.0;
    double velocity_gain_n_m_s_per_rad = 150.0;          // Kp of the speed loop
    double velocity_integral_gain_n_m_per_rad = 3000.0;  // Ki of the speed loop
    double gear_stiffness_n_m_per_rad = 1.0e5;
    double gear_damping_n_m_s_per_rad = 0.0;  // of the contact (the plant derives it from a damping ratio)
    double backlash_rad = 0.0;                // full dead band between motor and link side
    double motor_friction_n_m = 1.0;          // Coulomb, motor side
    double link_friction_n_m = 0.5;           // Coulomb, output bearing, regularised
    double link_friction_smoothing_rad_s = 0.05;
    double zero_offset_rad = 0.0;  // link angle minus motor angle with the transmission centred

    void Validate() const;
  };

  struct Input {
    double speed_reference_rad_s = 0.0;
    double link_angle_rad = 0.0;  // at the step start
    double link_speed_rad_s = 0.0;
  };

  struct Output {
    double motor_torque_n_m = 0.0;  // speed-loop command after the limit
    double gear_torque_n_m = 0.0;   // on the link side, from the state at the step start
    double link_torque_n_m = 0.0;   // gear torque minus bearing friction: what the link receives
  };

  struct State {
    double motor_angle_rad = 0.0;  // joint units, what an encoder on the motor sees
    double motor_speed_rad_s = 0.0;
    double speed_error_integral_rad = 0.0;
  };

  // The motor side starts at rest, centred in the backlash on link_angle_rad.
  Drive(const Params& p, double link_angle_rad);

  Output Step(const Input& in);

  // Twist of the transmission beyond the dead band (0 in the gap); positive
  // when the motor side leads the link.
  double Penetration(double link_angle_rad) const;
  double MotorKineticEnergy() const;
  double GearEnergy(double link_angle_rad) const;

  const State& state() const { return s_; }
  const Params& params() const { return p_; }

  // Faults: the amplifier gives only this fraction (0..1) of its torque limit
  // (a hot or failing amplifier), or the motor side is seized (a jammed gear
  // or a brake that engaged: held at rest, its speed loop still running and
  // saturating, its integral held by the conditional integration).
  void set_torque_limit_fraction(double fraction) { torque_fraction_ = fraction; }
  void set_seized(bool seized) { seized_ = seized; }

 private:
  Params p_;
  State s_;
  double torque_fraction_ = 1.0;
  bool seized_ = false;
};

}  // namespace beamguide::sim
