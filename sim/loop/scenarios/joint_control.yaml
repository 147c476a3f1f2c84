# The conventional controller of the paper's comparisons: joint feedback
# through Eq. (2) with the original arm's fine encoders on both joints
# (2048 lines x 4 edges x 100:1 gear = 819200 counts per joint revolution).
# A scenario builds on it with `base: joint_control.yaml`.
base: koren1987_base.yaml
arm:
  joint1: {encoder_enabled: true, encoder: {counts_per_rev: 819200}}
  joint2: {encoder: {counts_per_rev: 819200}}
controller:
  mode: joint
  joint_task: hold
