# Tracking across link 2 (world -x at theta2 = 90 deg: the flexible axis),
# best law. The 1987 law cannot follow here: a stable proportional gain on
# the flexible axis (< ~3.5 /s without deflection feedback) would lag 30 mm.
base: tracking_improved_along.yaml
name: tracking-improved-across
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 0.3}
      - {type: velocity_step, direction_deg: 180, speed_m_per_s: 0.1, accel_m_per_s2: 0, duration_s: 2.2}
