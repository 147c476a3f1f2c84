# The envelope the flexible-axis controller is judged by: endpoint vs joint
# control after the paper's impulse, over link 2's first mode 4-8 Hz (tip
# mass 2.4x to 0.5x the paper's) and the elbow angle 30-150 deg, each at the
# four corners of link damping (0.01, 0.05) and joint-2 backlash (0, 0.02
# deg): 5 x 5 x 2 x 2 points, 200 runs of 3 s. The heatmaps show each cell's
# worst corner: mode x elbow, then mode x damping (is damping the corner that
# decides?).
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
  - {key: arm.link2.damping_ratio, values: [0.01, 0.05]}
  - {key: arm.joint2.backlash_deg, values: [0, 0.02]}
heatmaps:
  - {x: arm.initial_q2_deg, y: arm.link2.first_mode_hz, over_others: worst}
  - {x: arm.link2.damping_ratio, y: arm.link2.first_mode_hz, over_others: worst}
