# The same arm with the same tolerances under endpoint control: the sensor
# sees the beam, so the geometry errors do not matter.
base: endpoint_control.yaml
name: tolerance-endpoint
duration_s: 3.0
arm:
  geometry: {link1_length_error_m: 0.001, link2_length_error_m: 0.001, joint2_zero_offset_deg: 0.5}
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 0.2}
      - {type: line, to_m: [0.42, 0.66], speed_m_per_s: 0.1, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 1.0}
# Smooth path (accelerations of 0.5 m/s^2): the flexible axis' feed-forward
# goes through the inverse of the identified 4.1 Hz resonance
# (docs/flexible_axis.md, section 5).
controller:
  follower: {feedforward_gain: 1.0, feedforward_inverse_mode_hz: 4.1, feedforward_inverse_damping: 0.22,
             feedforward_inverse_rolloff_hz: 10}
metrics: {event_time_s: 0.2, steady_window_s: [2.5, 3.0]}
