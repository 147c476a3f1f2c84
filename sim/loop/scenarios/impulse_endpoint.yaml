# Paper section 4.1 (Figs. 5-6): an impulse on the tip along the flexible
# axis, links at 90 degrees, endpoint control with the camera in the loop.
base: endpoint_control.yaml
name: impulse-endpoint
duration_s: 3.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.0}
disturbances:
  - {type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 0.5}
