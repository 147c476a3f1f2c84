# Paper section 4.3 (Fig. 10): the beam starts from rest and accelerates to
# 0.1 m/s (the mirror motors' 0.01 s lag shapes the start), here along link 2
# (world +y at theta1 = 0, theta2 = 90 deg: the stiff direction). The 1987
# law: proportional only, no integral, no feed-forward. At constant speed the
# error is v_x / kp_x along link 2 plus v_y / kp_y across it: the beam's
# direction turns in the tool frame (by ~4 deg here) as the links rotate, so
# v_y is ~7 mm/s. kp_x = 200 gives the paper's 0.5 mm along link 2 (its loop
# rings: phase margin 25 deg at 33 Hz, `beamguide identify --axis x`); the
# flexible axis runs the compensator of endpoint_control.yaml at the top of
# its robust range (kp_y 18, peak sensitivity 1.8 instead of 1.6): 0.4 mm.
base: endpoint_control.yaml
name: tracking-paper-along
duration_s: 2.5
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 0.3}
      - {type: velocity_step, direction_deg: 90, speed_m_per_s: 0.1, accel_m_per_s2: 0, duration_s: 2.2}
controller:
  # The joint acceleration limit of 10 rad/s^2 stands for the 1987 drives: it
  # is what makes the error grow while the beam accelerates (1.1-1.2 mm; the
  # paper: ~2 mm); with 60 rad/s^2 the peak is 0.79 mm.
  follower:
    kp_x_per_s: 200
    kp_y_per_s: 18
    damping_gain_y_per_s: 12.6
    # the paper's tracking runs are made on its arm as identified (resonance
    # 4.37 Hz): the flexible axis' law is applied unscaled
    schedule_resonance_hz: 4.37
    limits: {max_accel1_rad_s2: 10, max_accel2_rad_s2: 10}
  # (and not rescheduled on line)
  resonance_estimate: {schedule_ratio: 0}
metrics: {event_time_s: 0.3, accel_window_s: [0.3, 0.5], constant_window_s: [1.5, 2.5]}
