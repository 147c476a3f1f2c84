# Arm preset koren1987-rigid: the original arm of Koren & Shoham (1987), link 2
# at 20 Hz with the masses of koren1987, so its stiffness scales with (20/6)^2.
# Keys as in a scenario's `arm:` block (ArmPlant::Params, sim/arm/arm_plant.h);
# a key left out keeps its default there. Installed as
# <prefix>/share/beamguide/arm_presets/koren1987-rigid.yaml.
step_s: 0.0002            # 4 steps per 0.8 ms control period
initial_q1_deg: 0
initial_q2_deg: 90        # links at 90 degrees, as in the paper's tests
geometry:
  link1_length_m: 0.3
  link2_length_m: 0.75
  link1_length_error_m: 0
  link2_length_error_m: 0
  joint1_zero_offset_deg: 0
  joint2_zero_offset_deg: 0
  link_angle_error_deg: 0
  tip_height_m: 0
link1:
  mass_kg: 4.0
  elbow_mass_kg: 3.0
  elbow_inertia_kg_m2: 0.01
link2:
  segments: 2              # its stiffer hinges would need a smaller step with 4
  link_mass_kg: 2.0
  hub_mass_kg: 1.0
  hub_inertia_kg_m2: 0.005
  tip_inertia_kg_m2: 0.005
  first_mode_hz: 20.0
  tip_stiffness_n_per_mm: 92.59259259259261  # 5 / 0.6 * (20 / 6) * (20 / 6), evaluated left to right
  # a lightly damped aluminium link: joint control's impulse vibration then
  # takes about the paper's 1.2 s to fall inside 0.12 mm
  damping_ratio: 0.02
  higher_modes_damping_ratio: 0.02
# joint 1: stiff, no backlash, no encoder in endpoint mode (paper)
joint1:
  locked: false
  motor_inertia_kg_m2: 0.3
  torque_limit_n_m: 150.0
  velocity_gain_n_m_s_per_rad: 400.0
  velocity_integral_gain_n_m_per_rad: 8000.0
  gear_stiffness_n_m_per_rad: 200000.0
  gear_damping_ratio: 0.2
  backlash_deg: 0
  motor_friction_n_m: 2.0
  link_friction_n_m: 1.0
  link_friction_smoothing_rad_s: 0.01
  encoder_enabled: false
  encoder:
    counts_per_rev: 512
    zero_offset_deg: 0
# joint 2: 512-count encoder on the motor side, backlash in the transmission
joint2:
  locked: false
  motor_inertia_kg_m2: 0.08
  torque_limit_n_m: 60.0
  velocity_gain_n_m_s_per_rad: 150.0
  velocity_integral_gain_n_m_per_rad: 3000.0
  gear_stiffness_n_m_per_rad: 100000.0
  gear_damping_ratio: 0.2
  # a 0.08 mm dead band at the tip: a visible steady error under joint control,
  # small enough that 5 N under joint control stays at the paper's ~0.6 mm
  # (0.60 link + 0.04 half dead band + 0.03 gear)
  backlash_deg: 0.006
  motor_friction_n_m: 1.0
  link_friction_n_m: 0.5
  link_friction_smoothing_rad_s: 0.05
  encoder_enabled: true
  encoder:
    counts_per_rev: 512
    zero_offset_deg: 0
