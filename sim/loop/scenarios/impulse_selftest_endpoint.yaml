# The paper's impulse once, met by a law already adapted: the controller's
# start-up self-test (controller.self_test, control/self_test.h) reads the
# arm's resonance from a 0.5 mm tool-speed doublet across link 2 at 0.2-0.3 s,
# open loop on that axis, and applies the law at 0.64 x it (as an on-line
# estimate would, controller.resonance_estimate) at 0.8 s; the work (here the
# impulse) starts at 1.2 s. docs/flexible_axis.md, section 6.
base: impulse_endpoint.yaml
name: impulse-selftest-endpoint
duration_s: 3.7
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.7}
disturbances:
  - {type: impulse, time_s: 1.2, impulse_n_s: [0.0, 0.08], frame: tool}
controller:
  self_test: {enabled: true}
metrics: {event_time_s: 1.2}
