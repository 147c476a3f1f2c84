# tracking_preview_along.yaml across link 2 (world -x at theta2 = 90 deg: the
# flexible axis).
base: tracking_preview_along.yaml
name: tracking-preview-across
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 1.2}
      - {type: velocity_step, direction_deg: 180, speed_m_per_s: 0.1, accel_m_per_s2: 0, duration_s: 2.6}
