# A laser spot on the end-effector camera: the beam manipulator holds the beam
# 0.8 mm ahead of the tool point, the beam arrives slanted (mirror 1.5 m up,
# tip 0.35 m away horizontally: about 13 deg), and the flexible link vibrates
# 0.3 mm at 6 Hz along y_T, so the spot moves and blurs from frame to frame.
seed: 42
detector: camera
frames: 8
tip:
  position_m: [0.6, 0.3, 0.0]
  yaw_deg: 30
  roll_deg: 0.2
  vibration_amplitude_m: 0.3e-3
  vibration_frequency_hz: 6.0
beam_manipulator:
  mirror_position_m: [0.55, 0.0, 1.5]
  tau_s: 0.01
program:
  start_m: [0.6, 0.3]
  segments:
    - {type: dwell, duration_s: 0.002}
    - {type: line, to_m: [0.6008, 0.3], speed_m_per_s: 0.2}
    - {type: dwell, duration_s: 10}
camera_renderer:
  camera: {width_px: 128, height_px: 128, field_of_view_x_m: 12.8e-3}
  exposure_s: 0.5e-3
  frame_period_s: 0.8e-3
  beam_diameter_m: 1.0e-3
  hot_pixel_fraction: 2.0e-4
  reflection_relative_intensity: 0.03
  reflection_offset_m: [1.8e-3, 0.6e-3]
