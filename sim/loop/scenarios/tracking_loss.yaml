# The paper's tracking test with our best law (tracking_improved_along.yaml:
# a beam stepping to 0.1 m/s) with the beam cut for 0.1 s at constant speed,
# the guidance system announcing its current segment.
base: tracking_improved_along.yaml
name: tracking-loss
guidance:
  announce: segment
  program:
    interruptions:
      - {start_s: 1.2, end_s: 1.3}
