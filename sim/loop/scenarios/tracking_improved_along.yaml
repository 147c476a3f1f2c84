# Tracking along link 2 with our best law: the announced beam velocity as
# feed-forward plus integral action along link 2; the flexible axis keeps the
# designed compensator of endpoint_control.yaml (the same one as the still
# beam: the design was made for the sliding drive of a moving arm).
base: tracking_paper_along.yaml
name: tracking-improved-along
controller:
  follower: {kp_x_per_s: 60, ki_x_per_s2: 600, feedforward_gain: 1.0}
