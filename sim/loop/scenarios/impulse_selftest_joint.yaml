# The impulse of impulse_selftest_endpoint.yaml, at the same time, with the
# joint servos holding: joint control's settling in the same cell.
base: impulse_joint.yaml
name: impulse-selftest-joint
duration_s: 3.7
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.7}
disturbances:
  - {type: impulse, time_s: 1.2, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 1.2}
