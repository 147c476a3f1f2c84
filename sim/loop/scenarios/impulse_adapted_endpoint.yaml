# The paper's impulse twice, 1.5 s apart, with the follower's law scheduled on
# line on the flexible axis' resonance (controller.resonance_estimate): the
# first impulse meets the robust law of endpoint_control.yaml (2.72 Hz), the
# estimate made from its ringing reschedules the law to 0.64 x the arm's own
# resonance, and the second impulse, which the metrics judge, meets the
# adapted law. docs/flexible_axis.md, section 6.
base: impulse_endpoint.yaml
name: impulse-adapted-endpoint
duration_s: 4.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 4.0}
controller:
  resonance_estimate: {schedule_ratio: 0.64}
disturbances:
  - {type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.08], frame: tool}
  - {type: impulse, time_s: 2.0, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 2.0}
