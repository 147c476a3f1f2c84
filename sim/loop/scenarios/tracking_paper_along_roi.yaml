# tracking_paper_along (the paper's tracking test, Figs. 8-9) with the ROI
# spot camera of impulse_endpoint_roi.yaml: 0.2 ms frames and control period
# while the spot is tracked; the supervisor's tick counts scaled by 4 to keep
# its 2.4 ms / 4 ms spans.
base: tracking_paper_along.yaml
name: tracking-paper-along-roi
control_period_s: 0.0002
sensor:
  camera:
    readout: roi
    exposure_s: 0.00014140625
controller:
  supervisor: {lose_after_misses: 12, reacquire_after_hits: 20}
