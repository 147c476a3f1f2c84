# The same light path onto a duo-lateral PSD: a velocity step of the beam
# (from rest to 0.1 m/s at 2 m/s^2) over a still tip; 200 samples at 0.8 ms.
seed: 7
detector: psd
frames: 200
tip: {position_m: [0.6, 0.3, 0.0], yaw_deg: 0}
program:
  start_m: [0.6, 0.3]
  segments:
    - {type: dwell, duration_s: 0.01}
    - {type: velocity_step, direction_deg: 90, speed_m_per_s: 0.1, accel_m_per_s2: 2.0, duration_s: 1.0}
psd:
  active_length_m: 10.0e-3
  beam_power_w: 1.0e-4
