# The 1987 law across link 2 (the flexible axis) with deflection feedback
# only, no feed-forward or integral: the lag is v / kp_y.
base: tracking_improved_across.yaml
name: tracking-paper-across
controller:
  follower: {kp_x_per_s: 200, ki_x_per_s2: 0, feedforward_gain: 0.0}
