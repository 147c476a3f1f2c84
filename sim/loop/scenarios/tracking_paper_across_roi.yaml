# tracking_paper_across with the ROI spot camera of impulse_endpoint_roi.yaml:
# 0.2 ms frames and control period while the spot is tracked.
base: tracking_paper_across.yaml
name: tracking-paper-across-roi
control_period_s: 0.0002
sensor:
  camera:
    readout: roi
    exposure_s: 0.00014140625
