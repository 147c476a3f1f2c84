# The envelope's endpoint impulse with every sensor: the camera at its
# nominal 0.3 ms and at 2 ms readout latency, the PSD and the quad cell,
# over link 2's first mode 4-8 Hz and the elbow at 30, 90, 150 deg
# (4 variants x 15 points = 60 runs of 3 s).
#   beamguide campaign envelope_sensors.yaml --out envelope_sensors
name: envelope_sensors
seed: 1
seeds_per_point: 1
variants:
  - {name: camera, scenario: impulse_endpoint.yaml}
  - {name: camera_2ms, scenario: impulse_endpoint.yaml, set: [sensor.camera.readout_latency_s=0.002]}
  - {name: psd, scenario: impulse_endpoint_psd.yaml}
  - {name: quad_cell, scenario: impulse_endpoint_quad.yaml}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 90, 150]}
