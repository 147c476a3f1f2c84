# The paper's impulse twice, 1.5 s apart: the first meets the robust law of
# endpoint_control.yaml as it starts (applied at 2.72 Hz), the resonance
# estimated from its ringing reschedules the law to 0.64 x the arm's own
# (controller.resonance_estimate), and the second impulse, which the metrics
# judge, meets the adapted law. docs/flexible_axis.md, section 6.
base: impulse_endpoint.yaml
name: impulse-adapted-endpoint
duration_s: 4.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 4.0}
disturbances:
  - {type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.08], frame: tool}
  - {type: impulse, time_s: 2.0, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 2.0}
