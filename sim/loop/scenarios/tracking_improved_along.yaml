# Tracking along link 2 with our best law: the announced beam velocity as
# feed-forward plus integral action along link 2; the flexible axis keeps the
# designed compensator of endpoint_control.yaml (the same one as the still
# beam: the design was made for the sliding drive of a moving arm).
base: tracking_paper_along.yaml
name: tracking-improved-along
controller:
  # kp_y and g: back to endpoint_control.yaml's design point (its margins)
  follower: {kp_x_per_s: 60, ki_x_per_s2: 600, feedforward_gain: 1.0, kp_y_per_s: 15, damping_gain_y_per_s: 10.5}
