# Section 2 of the paper: manufacturing tolerances. The true links are 1 mm
# longer than the nominal model and joint 2's zero is off by 0.5 deg. Joint
# control (fine encoders, nominal model) moves to a programmed point and
# misses it by what the geometry predicts.
base: joint_control.yaml
name: tolerance-joint
duration_s: 3.0
arm:
  geometry: {link1_length_error_m: 0.001, link2_length_error_m: 0.001, joint2_zero_offset_deg: 0.5}
guidance:
  start_at_tip: false
  program:
    start_m: [0.3, 0.75]
    segments:
      - {type: dwell, duration_s: 0.2}
      - {type: line, to_m: [0.42, 0.66], speed_m_per_s: 0.1, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 1.0}
controller:
  joint_task: path
metrics: {event_time_s: 0.2, steady_window_s: [2.5, 3.0]}
