# The two impulses of impulse_adapted_endpoint.yaml with the joint servos
# holding: joint control's settling after the second, in the same cell.
base: impulse_joint.yaml
name: impulse-adapted-joint
duration_s: 4.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 4.0}
disturbances:
  - {type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.08], frame: tool}
  - {type: impulse, time_s: 2.0, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 2.0}
