# Every camera detector in the loop, at camera readout latencies from 0.3 to
# 2 ms: the paper's impulse and the 0.1 m/s tracking run (improved law, along
# link 2), 9 detectors x 3 latencies x 2 experiments = 54 runs.
#   beamguide campaign detector_latency.yaml --out detector_latency
name: detector_latency
seed: 1
seeds_per_point: 1
variants:
  - {name: impulse, scenario: impulse_endpoint.yaml}
  - {name: tracking, scenario: tracking_improved_along.yaml}
grid:
  - key: detector.name
    values: [cog, cog-threshold, iwcog, gauss-mle, correlation, moments-binary, blob, vpdot2, iso11146]
  - {key: sensor.camera.readout_latency_s, values: [0.0003, 0.001, 0.002]}
