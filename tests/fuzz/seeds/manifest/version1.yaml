format: beamguide-dataset
format_version: 1
sensor: camera
width_px: 16
height_px: 12
bit_depth: 12
pixel_pitch_m: 0
gain_e_per_adu: 1
black_level_adu: 0
read_noise_e: 5
camera: {width_px: 16, height_px: 12, field_of_view_x_m: 0.0016, screen_distance_m: 0.05, u0_px: -1, v0_px: -1}
units: {time: s, pixel_position: px, detector_position: m, signal: photo-electrons, angles: rad}
has_truth: true
extra_columns: [theta1_rad, theta2_rad]
conditions:
  - {id: c0, spot_sigma_px: 1.5, signal_e: 3000}
provenance: {generator: beamguide record, seed: "3"}
frame_count: 3
complete: true
