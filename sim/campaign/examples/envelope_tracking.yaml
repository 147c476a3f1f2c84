# Tracking the paper's 0.1 m/s beam along and across link 2 at the
# envelope's corners (link-2 first mode 4 and 8 Hz, elbow 30 and 150 deg;
# 6 Hz and 90 deg for reference), with the envelope's one configuration:
# the flexible axis' law applied at the lowest resonance of the envelope
# (endpoint_control.yaml), not at the identified arm's as the paper's
# tracking runs do. The beam's direction turns with the elbow so that it
# stays along (theta1 + theta2; inward at 30 deg, where outward is out of
# reach within 2 cm) or across (+ 90 deg) link 2.
#   beamguide campaign envelope_tracking.yaml --out envelope_tracking
name: envelope_tracking
seed: 1
seeds_per_point: 1
variants:
  - {name: along_q30, scenario: tracking_improved_along.yaml, set: [arm.initial_q2_deg=30, guidance.program.segments.1.direction_deg=210, controller.follower.schedule_resonance_hz=2.72]}
  - {name: along_q90, scenario: tracking_improved_along.yaml, set: [arm.initial_q2_deg=90, guidance.program.segments.1.direction_deg=90, controller.follower.schedule_resonance_hz=2.72]}
  - {name: along_q150, scenario: tracking_improved_along.yaml, set: [arm.initial_q2_deg=150, guidance.program.segments.1.direction_deg=150, controller.follower.schedule_resonance_hz=2.72]}
  - {name: across_q30, scenario: tracking_improved_across.yaml, set: [arm.initial_q2_deg=30, guidance.program.segments.1.direction_deg=120, controller.follower.schedule_resonance_hz=2.72]}
  - {name: across_q90, scenario: tracking_improved_across.yaml, set: [arm.initial_q2_deg=90, guidance.program.segments.1.direction_deg=180, controller.follower.schedule_resonance_hz=2.72]}
  - {name: across_q150, scenario: tracking_improved_across.yaml, set: [arm.initial_q2_deg=150, guidance.program.segments.1.direction_deg=240, controller.follower.schedule_resonance_hz=2.72]}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 6, 8]}
