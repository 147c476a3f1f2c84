# The adapted law (impulse_adapted_endpoint.yaml: the impulse twice, the
# second judged) with each sensor and the camera's 2 ms readout latency, over
# first mode 4-8 Hz x elbow 30-150 deg: the estimate and the schedule hold
# with the PSD's and the quad cell's signals too. 60 runs of 4 s.
#   beamguide campaign envelope_adapted_sensors.yaml --out envelope_adapted_sensors
name: envelope_adapted_sensors
seed: 1
seeds_per_point: 1
variants:
  - {name: camera, scenario: impulse_adapted_endpoint.yaml}
  - {name: camera_2ms, scenario: impulse_adapted_endpoint.yaml, set: [sensor.camera.readout_latency_s=0.002]}
  - {name: psd, scenario: impulse_adapted_endpoint.yaml,
     set: [sensor.type=psd, sensor.psd.beam_diameter_m=0.0006, sensor.psd.beam_power_w=0.0001, sensor.psd.sample_period_s=0.0008]}
  - {name: quad_cell, scenario: impulse_adapted_endpoint.yaml,
     set: [sensor.type=quad-cell, sensor.quad_cell.beam_diameter_m=0.0012, sensor.quad_cell.beam_power_w=0.0001,
           sensor.quad_cell.sample_period_s=0.0008]}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 90, 150]}
