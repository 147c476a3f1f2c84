# Paper section 4.1 (Fig. 4): the same impulse with the joint servos holding.
base: joint_control.yaml
name: impulse-joint
duration_s: 3.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.0}
disturbances:
  - {type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 0.5}
