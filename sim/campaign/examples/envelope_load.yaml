# The paper's 5 N constant load at the tip over the envelope: link 2's first
# mode 4-8 Hz x elbow 30-150 deg at the four corners of link damping and
# joint-2 backlash, endpoint control with the envelope's one configuration
# (load_endpoint.yaml), and the same with the start-up self-test, the load
# then at 1.2 s and the steady window as long after it: 200 runs. The
# deviation left (steady_error_mm) is the bound that matters; settling and
# the vibration left in the window are reported too.
#   beamguide campaign envelope_load.yaml --out envelope_load
name: envelope_load
seed: 1
seeds_per_point: 1
variants:
  - {name: endpoint, scenario: load_endpoint.yaml}
  - {name: selftest, scenario: load_endpoint.yaml, set: [controller.self_test.enabled=true, duration_s=3.7, guidance.program.segments.0.duration_s=3.7, disturbances.0.time_s=1.2, metrics.event_time_s=1.2, "metrics.steady_window_s=[3.2, 3.7]"]}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 60, 90, 120, 150]}
  - {key: arm.link2.damping_ratio, values: [0.01, 0.05]}
  - {key: arm.joint2.backlash_deg, values: [0, 0.02]}
heatmaps:
  - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz, over_others: worst}
