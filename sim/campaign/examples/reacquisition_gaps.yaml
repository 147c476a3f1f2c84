# Loss and re-acquisition on the circle at 0.15 m/s over the length of one gap and
# the guidance system's announcement level: the gap starts at 0.9 s and lasts
# 0.05-0.4 s (circle_one_gap.yaml), announce
# segment or none, 2 seeds each (8 x 2 x 2 = 32 runs of 3.5 s). The columns
# to read: time_without_tracking_s, max_error_untracked_mm,
# return_to_tracking_s, losses.
#   beamguide campaign reacquisition_gaps.yaml --out reacquisition_gaps
name: reacquisition_gaps
seed: 1
seeds_per_point: 2
variants:
  - {name: segment, scenario: circle_one_gap.yaml}
  - {name: none, scenario: circle_one_gap.yaml, set: [guidance.announce=none]}
grid:
  - key: guidance.program.interruptions.0.end_s
    values: [0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3]
