# The endpoint controller used for the paper's comparisons (our best law for
# the still beam): Eq. (1) in the tool frame with the coarse 512-count theta2.
# Along link 2 (stiff): proportional. Across it (the flexible axis, 6 Hz
# mode): deflection feedback through a band-pass at the mode, which makes the
# joint move WITH the tip error near 6 Hz and against it below
# (control/endpoint_follower.h). Tuned on this plant by sweeps: with the
# joint-2 backlash and the motor's Coulomb friction, an outer integral or a
# larger deflection gain makes the loop hunt (stick-slip limit cycles of
# 0.05-0.3 mm); this setting does not, and the drive's own speed-loop
# integral removes the static error.
base: koren1987_base.yaml
controller:
  mode: endpoint
  follower:
    kp_x_per_s: 30
    kp_y_per_s: 10
    ki_y_per_s2: 0
    damping_gain_y_per_s: 15
    mode_hz: 6.0
    bandpass_q: 1.0
