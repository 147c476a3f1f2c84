# The circle at three times its speed (0.15 m/s, 1 m/s^2) with the beam cut
# twice, for 0.1 s at 0.9 s and for 0.6 s at 1.5 s, and the guidance system
# announcing its current segment (geometry and timing): while the beam is
# lost the arm follows where the program puts it through Eq. (2) and is on
# it when it comes back (docs/reacquisition.md). With the paper's
# announcement (guidance.announce: final) the first gap sends the arm toward
# the circle's end point and the beam is found again only at 2.10 s.
base: circle.yaml
name: circle-gaps
duration_s: 3.5
guidance:
  announce: segment
  program:
    segments:
      - {type: dwell, duration_s: 0.3}
      - {type: arc, center_m: [0.30, 0.71], sweep_deg: 360, speed_m_per_s: 0.15, accel_m_per_s2: 1.0}
      - {type: dwell, duration_s: 1.0}
    interruptions:
      - {start_s: 0.9, end_s: 1.0}
      - {start_s: 1.5, end_s: 2.1}
metrics: {event_time_s: 0.3, steady_window_s: [3.0, 3.5]}
