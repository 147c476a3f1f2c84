# The envelope the flexible-axis controller is judged by: endpoint vs joint
# control after the paper's impulse, over link 2's first mode 4-8 Hz and the
# elbow angle 30-150 deg (5 x 5 points, the full 3 s runs).
#   beamguide campaign envelope_impulse.yaml --out envelope_impulse
name: envelope_impulse
seed: 1
seeds_per_point: 1
variants:
  - {name: endpoint, scenario: impulse_endpoint.yaml}
  - {name: joint, scenario: impulse_joint.yaml}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 60, 90, 120, 150]}
