# The envelope of envelope_impulse.yaml with the controller's start-up
# self-test: the paper's impulse once, at 1.2 s, after the self-test has read
# the arm's resonance and adapted the law (impulse_selftest_endpoint.yaml),
# against joint control with the impulse at the same time, in every cell of
# first mode 4-8 Hz x elbow 30-150 deg at the four corners of damping and
# backlash: 200 runs of 3.7 s.
#   beamguide campaign envelope_selftest.yaml --out envelope_selftest
name: envelope_selftest
seed: 1
seeds_per_point: 1
variants:
  - {name: endpoint, scenario: impulse_selftest_endpoint.yaml}
  - {name: joint, scenario: impulse_selftest_joint.yaml}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 60, 90, 120, 150]}
  - {key: arm.link2.damping_ratio, values: [0.01, 0.05]}
  - {key: arm.joint2.backlash_deg, values: [0, 0.02]}
heatmaps:
  - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz, over_others: worst}
  - {x: arm.link2.damping_ratio, y: arm.link2.first_mode_hz, over_others: worst}
