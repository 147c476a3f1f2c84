# Synthetic sweep for `beamguide bench --synthetic`: spot sizes from the closed
# loop's 1.5 px to a 50 px beam, on no background and on half of the 16-bit
# full scale. 640 x 640 frames (a sigma-50 spot needs +-6 sigma), 16-bit,
# 16 e-/ADU, full well 2e6 e- (half scale is 5.2e5 e-).
#   beamguide bench --synthetic bench/sweeps/large_spots.yaml --detectors all \
#       --detector-config '{gauss-mle: {adapt_scale: true}}' --out /tmp/large
# (bench hands gauss-mle the true sigma, a size key; adapt_scale keeps the adapter.)
seed: 11
frames_per_condition: 20
range_px: 20
renderer:
  camera: {width_px: 640, height_px: 640, field_of_view_x_m: 0.064}
  bit_depth: 16
  gain_e_per_adu: 16.0
  full_well_e: 2.0e6
  read_noise_e: 5.0
  hot_pixel_fraction: 1.0e-5
sweep:
  spot_sigma_px: [1.5, 5, 20, 50]
  signal_e: [3.0e5, 3.0e6]
  background_e_per_px: [10, 5.0e5]
  read_noise_e: [5]
  blur_px: [0]
