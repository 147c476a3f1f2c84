# A full circle of 40 mm radius at 0.05 m/s about a point below the start,
# under endpoint control with the tracking gains.
base: tracking_improved_along.yaml
name: circle
duration_s: 6.5
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 0.3}
      - {type: arc, center_m: [0.30, 0.71], sweep_deg: 360, speed_m_per_s: 0.05, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 1.0}
# Smooth path (accelerations of 0.5 m/s^2): the flexible axis' feed-forward
# goes through the inverse of the identified 4.1 Hz resonance
# (docs/flexible_axis.md, section 5).
controller:
  follower: {feedforward_inverse_mode_hz: 4.1, feedforward_inverse_damping: 0.22, feedforward_inverse_rolloff_hz: 10}
metrics: {event_time_s: 0.3, steady_window_s: [6.0, 6.5]}
