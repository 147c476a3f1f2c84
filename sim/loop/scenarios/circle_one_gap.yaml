# circle_gaps.yaml with its first gap only (0.9-1.0 s): the scenario the
# reacquisition_gaps campaign stretches, so that each run measures one gap.
base: circle_gaps.yaml
name: circle-one-gap
guidance:
  program:
    interruptions:
      - {start_s: 0.9, end_s: 1.0}
