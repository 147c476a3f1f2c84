# Endpoint vs joint control after the paper's impulse, over link 2's first
# mode and the elbow angle: a small envelope (2 variants x 3 x 3 points).
#   beamguide campaign envelope_small.yaml --out envelope
name: envelope_small
seed: 1
seeds_per_point: 1
# 1.5 s: the impulse at 0.5 s, settling within it, the last 0.5 s steady
set: [duration_s=1.5]
variants:
  - {name: endpoint, scenario: impulse_endpoint.yaml}
  - {name: joint, scenario: impulse_joint.yaml}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 6, 8]}
  - {key: arm.initial_q2_deg, values: [60, 90, 120]}
