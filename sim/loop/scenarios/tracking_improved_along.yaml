# Tracking along link 2 with our best law: the announced beam velocity as
# feed-forward plus integral action along link 2. While the beam moves the
# joints slide (no stiction to break), so the flexible axis uses a lower
# deflection-feedback gain than for the still beam: 30 /s there destabilises
# a 2 Hz servo-compliance mode once friction no longer masks it.
base: tracking_paper_along.yaml
name: tracking-improved-along
controller:
  follower: {kp_x_per_s: 60, ki_x_per_s2: 600, kp_y_per_s: 10, ki_y_per_s2: 0, damping_gain_y_per_s: 10,
             feedforward_gain: 1.0}
