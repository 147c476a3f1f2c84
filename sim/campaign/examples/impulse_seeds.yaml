# The paper's impulse under both controllers, 10 random link-2 damping ratios
# (log-uniform 1-5 %) x 2 seeds each: distributions (CDFs), not one number.
#   beamguide campaign impulse_seeds.yaml --out impulse_seeds
name: impulse_seeds
seed: 1
seeds_per_point: 2
set: [duration_s=1.5]
variants:
  - {name: endpoint, scenario: impulse_endpoint.yaml}
  - {name: joint, scenario: impulse_joint.yaml}
samples:
  count: 10
  seed: 7
  keys:
    - {key: arm.link2.damping_ratio, distribution: log-uniform, low: 0.01, high: 0.05}
