# The endpoint controller of every endpoint scenario: Eq. (1) in the tool
# frame with the coarse 512-count theta2.
#
# Along link 2 (x, stiff): proportional. The arm follows a tool-speed command
# along x like an ideal integrator up to ~15 Hz (`beamguide identify --axis x`).
#
# Across it (y, the flexible axis): a compensator designed on the measured
# frequency response (`beamguide identify tracking_improved_across.yaml`,
# docs/flexible_axis.md). With the joints sliding, tool speed command -> tip
# speed is a resonance at 4.1 Hz, |H| = 2.3 (the soft drive speed loop and
# the 6 Hz link together), with the phase falling to -180 deg above it. The
# law kp - g BP(s) (BP: unity-gain band-pass at mode_hz) equals
#   kp (s^2 + (w/Q)(1 - g/kp) s + w^2) / (s^2 + (w/Q) s + w^2),
# a notch at the resonance: with g/kp = 0.7 and Q = 0.5 its zeros (damping
# 0.3, close to the arm's 0.22) cancel the resonance and its poles put back
# a damped pair (damping 1). Chosen on the measured plant for the largest kp
# with peak sensitivity <= 1.6, gain margin >= 6 dB, phase margin >= 45 deg:
# crossover 1.9 Hz, phase margin 47 deg, gain margin 10 dB, peak |S| 1.60.
# (The previous, swept gains, kp 10 and g 10-15 at 6 Hz, had peak |S| 3.9-6.5
# at 3.3 Hz: the 3 Hz ringing of the tracking runs.) The 1.9 Hz crossover is
# the plant's limit, not a choice: above the resonance the phase is gone.
#
# At rest the drive's Coulomb friction sticks and the design's linear plant
# does not exist (the measured response at 1 mm/s is zero): a 125 Hz dither on
# joint 2's speed reference keeps the motor sliding. Its motor excursion,
# amplitude / (2 pi 125), is best about the joint-2 backlash: smaller breaks
# stiction but leaves the link free in the dead band (a limit cycle). The
# link does not follow 125 Hz. Joint 1 (no backlash, 2 N m of friction) gets
# 0.04 rad/s: without it the arm, back at rest after a move, hunts at 1.7 Hz
# by +-0.2 mm (square path). The measurements behind both choices are in
# docs/flexible_axis.md (sections 4 and 5).
base: koren1987_base.yaml
controller:
  mode: endpoint
  follower:
    kp_x_per_s: 30
    kp_y_per_s: 15
    ki_y_per_s2: 0
    damping_gain_y_per_s: 10.5
    mode_hz: 3.5
    bandpass_q: 0.5
    # The gains above were designed on the paper's arm (its resonance, the
    # 2nd-order fit of `identify`: 4.37 Hz). Applied frequency-scaled to the
    # lowest resonance of the envelope the controller must hold (link-2 first
    # mode 4 Hz, 2.4x the tip mass: 2.72 Hz), see docs/flexible_axis.md: every
    # arm of the envelope then has at least 9 dB gain margin, 49 deg phase
    # margin and peak |S| 1.72 (camera latency up to 2 ms). An arm known to be
    # lighter may set schedule_resonance_hz to its own resonance.
    schedule_design_resonance_hz: 4.37
    schedule_resonance_hz: 2.72
    dither1_rad_s: 0.04
    # The dither's motor excursion 0.3 / (2 pi 125) = 3.8e-4 rad covers the
    # largest joint-2 backlash of the envelope (0.02 deg = 3.5e-4 rad).
    dither2_rad_s: 0.3
    dither_hz: 125
    # a sine switched on at full amplitude has a mean over its first half
    # period: the motor steps by 2 A / w (2e-4 rad) and the tip dips 0.13 mm.
    # Ramped in over 0.1 s (and again after every law change) it does not.
    dither_ramp_s: 0.1
  # The law adapts on line: after each ringing of the flexible axis (an impulse,
  # a knock, a pick-up) whose resonance the controller can read with confidence,
  # the law above is applied at 0.64 x that resonance (0.62 is what 2.72 Hz is
  # to the paper's arm); a ringing that grows sends it back to 2.72 Hz
  # (docs/flexible_axis.md, section 6).
  resonance_estimate: {schedule_ratio: 0.64}
