# The start-up self-test (impulse_selftest_endpoint.yaml: the resonance read
# at start-up, the paper's impulse once at 1.2 s) with each sensor and the
# camera's 2 ms readout latency, over first mode 4-8 Hz x elbow 30-150 deg x
# link damping 0.01 and 0.05: the self-test reads the PSD's and the quad
# cell's signals too. The quad cell measures only within about its beam's
# radius (0.6 mm here), which the default doublet's swing reaches on the light
# arm (a loss, and the test then gives no estimate): its doublet is halved.
# 120 runs.
#   beamguide campaign envelope_selftest_sensors.yaml --out envelope_selftest_sensors
name: envelope_selftest_sensors
seed: 1
seeds_per_point: 1
variants:
  - {name: camera, scenario: impulse_selftest_endpoint.yaml}
  - {name: camera_2ms, scenario: impulse_selftest_endpoint.yaml, set: [sensor.camera.readout_latency_s=0.002]}
  - {name: psd, scenario: impulse_selftest_endpoint.yaml,
     set: [sensor.type=psd, sensor.psd.beam_diameter_m=0.0006, sensor.psd.beam_power_w=0.0001, sensor.psd.sample_period_s=0.0008]}
  - {name: quad_cell, scenario: impulse_selftest_endpoint.yaml,
     set: [sensor.type=quad-cell, sensor.quad_cell.beam_diameter_m=0.0012, sensor.quad_cell.beam_power_w=0.0001,
           sensor.quad_cell.sample_period_s=0.0008, controller.self_test.speed_m_s=0.005]}
grid:
  - {key: arm.link2.first_mode_hz, values: [4, 5, 6, 7, 8]}
  - {key: arm.initial_q2_deg, values: [30, 90, 150]}
  - {key: arm.link2.damping_ratio, values: [0.01, 0.05]}
