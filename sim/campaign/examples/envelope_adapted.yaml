# The envelope of envelope_impulse.yaml after the law has adapted: the paper's
# impulse twice, the second judged, with the follower's law scheduled on line
# on the resonance estimated from the first (adapted), against the robust law
# left as it is (fixed) and joint control, in every cell of first mode 4-8 Hz x
# elbow 30-150 deg at the four corners of damping and backlash: 300 runs of 4 s.
#   beamguide campaign envelope_adapted.yaml --out envelope_adapted
name: envelope_adapted
seed: 1
seeds_per_point: 1
variants:
  - {name: adapted, scenario: impulse_adapted_endpoint.yaml}
  - {name: fixed, scenario: impulse_adapted_endpoint.yaml, set: [controller.resonance_estimate.schedule_ratio=0]}
  - {name: joint, scenario: impulse_adapted_joint.yaml}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 60, 90, 120, 150]}
  - {key: arm.link2.damping_ratio, values: [0.01, 0.05]}
  - {key: arm.joint2.backlash_deg, values: [0, 0.02]}
heatmaps:
  - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz, over_others: worst}
