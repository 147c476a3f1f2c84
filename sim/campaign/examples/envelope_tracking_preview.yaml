# envelope_tracking.yaml's corners with the path previewed and the arm's
# resonance read at start-up (tracking_preview_along.yaml): the paper's
# 0.1 m/s velocity step along and across link 2 at link-2 first mode 4, 6
# and 8 Hz and elbow 30, 90 and 150 deg.
#   beamguide campaign envelope_tracking_preview.yaml --out envelope_tracking_preview
name: envelope_tracking_preview
seed: 1
seeds_per_point: 1
variants:
  - {name: along_q30, scenario: tracking_preview_along.yaml, set: [arm.initial_q2_deg=30, guidance.program.segments.1.direction_deg=210]}
  - {name: along_q90, scenario: tracking_preview_along.yaml, set: [arm.initial_q2_deg=90, guidance.program.segments.1.direction_deg=90]}
  - {name: along_q150, scenario: tracking_preview_along.yaml, set: [arm.initial_q2_deg=150, guidance.program.segments.1.direction_deg=150]}
  - {name: across_q30, scenario: tracking_preview_across.yaml, set: [arm.initial_q2_deg=30, guidance.program.segments.1.direction_deg=120]}
  - {name: across_q90, scenario: tracking_preview_across.yaml, set: [arm.initial_q2_deg=90, guidance.program.segments.1.direction_deg=180]}
  - {name: across_q150, scenario: tracking_preview_across.yaml, set: [arm.initial_q2_deg=150, guidance.program.segments.1.direction_deg=240]}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 6, 8]}
