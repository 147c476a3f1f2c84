# Paper section 4.2 (Figs. 8-9): the same 5 N load under endpoint control.
base: endpoint_control.yaml
name: load-endpoint
duration_s: 3.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.0}
disturbances:
  - {type: step, time_s: 0.5, force_n: [0.0, 5.0], frame: tool}
metrics: {event_time_s: 0.5, steady_window_s: [2.5, 3.0]}
