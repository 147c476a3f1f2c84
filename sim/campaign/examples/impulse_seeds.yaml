# The paper's impulse under both controllers over 100 seeds (camera noise and
# every other random draw): settle-time and steady-error distributions
# (mean, p5, p95) in place of the single numbers of `beamguide paper`.
#   beamguide campaign impulse_seeds.yaml --out impulse_seeds
name: impulse_seeds
seed: 1
seeds_per_point: 100
variants:
  - {name: endpoint, scenario: impulse_endpoint.yaml}
  - {name: joint, scenario: impulse_joint.yaml}
