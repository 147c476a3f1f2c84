# The square path (square_path.yaml) with the beam cut for 0.3 s over its
# first corner (1.5-1.8 s: the end of the deceleration, the 0.2 s dwell
# and the start of the next side), the guidance system announcing its
# current segment: the announcement changes at each segment boundary.
base: square_path.yaml
name: square-corner-loss
guidance:
  announce: segment
  program:
    interruptions:
      - {start_s: 1.5, end_s: 1.85}
