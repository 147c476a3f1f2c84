# A 60 mm square traced at 0.05 m/s (trapezoidal, 0.5 m/s^2) with a short
# dwell at each corner, under endpoint control with the tracking gains.
base: tracking_improved_along.yaml
name: square-path
duration_s: 6.5
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 0.3}
      - {type: line, to_m: [0.36, 0.75], speed_m_per_s: 0.05, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 0.2}
      - {type: line, to_m: [0.36, 0.69], speed_m_per_s: 0.05, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 0.2}
      - {type: line, to_m: [0.30, 0.69], speed_m_per_s: 0.05, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 0.2}
      - {type: line, to_m: [0.30, 0.75], speed_m_per_s: 0.05, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 0.8}
metrics: {event_time_s: 0.3, steady_window_s: [6.0, 6.5]}
