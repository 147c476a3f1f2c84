# Paper section 4.4 (Fig. 11): the beam is cut while the arm follows a move;
# the arm goes on autonomously toward the announced final location through
# Eq. (2) with the coarse 512-count theta2 and theta1 estimated from the last
# sighting, finds the beam there, and endpoint control takes over.
base: endpoint_control.yaml
name: reacquisition
duration_s: 4.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 0.3}
      - {type: line, to_m: [0.42, 0.66], speed_m_per_s: 0.1, accel_m_per_s2: 0.5}
      - {type: dwell, duration_s: 2.0}
    interruptions:
      - {start_s: 0.8, end_s: 2.6}
controller:
  follower: {feedforward_gain: 1.0}
  # The 512-count theta2 moves the computed tip by 4.6 mm a count. Read at
  # the count centre, Eq. (2) chatters closer than ~3 mm (500 speed
  # reversals at a 0.5 mm tolerance); read between the edges
  # (controller.theta2_interpolation, on by default) it stops within 0.3 mm.
  joint: {max_tool_speed_m_s: 0.1, max_tool_accel_m_s2: 0.5, arrive_tolerance_m: 0.0002}
metrics: {event_time_s: 2.6, steady_window_s: [3.5, 4.0]}
