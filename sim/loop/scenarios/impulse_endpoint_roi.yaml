# impulse_endpoint with an ROI spot camera (sim/optics/camera_renderer.h,
# readout: roi): while it tracks, the camera reads only the 25 rows of the
# detector's window (2.3 us a row), so a frame takes the exposure plus
# 59 us instead of 0.8 ms, and the loop runs every 0.2 ms (one physics step).
# The exposure is cut to fit: 0.2 ms - 25 rows x 2.34375 us = 0.1414 ms
# (0.28 of the full-frame signal). A lost spot falls back to whole frames.
base: impulse_endpoint.yaml
name: impulse-endpoint-roi
control_period_s: 0.0002
sensor:
  camera:
    readout: roi
    exposure_s: 0.00014140625
# the supervisor counts ticks: 4x as many keep its 2.4 ms / 4 ms spans
controller:
  supervisor: {lose_after_misses: 12, reacquire_after_hits: 20}
