# The experimental system of Koren & Shoham (1987), section 3, as every paper
# scenario shares it: the flexible HIRATA-type arm with the links at 90 deg,
# a steering mirror 1.5 m above the work plane, and a 128 x 128 camera behind a
# 12.8 mm screen on the tip (0.1 mm per pixel) at one frame per 0.8 ms control
# cycle, with a 0.6 mm (1/e^2) HeNe beam: sigma = 1.5 px.
seed: 1
control_period_s: 0.0008
arm:
  preset: koren1987
  initial_q1_deg: 0
  initial_q2_deg: 90
  link2:
    # a lightly damped aluminium link: with it, joint control's impulse
    # vibration takes about the paper's 1.2 s to fall inside 0.12 mm
    damping_ratio: 0.02
    higher_modes_damping_ratio: 0.02
  joint2:
    # backlash: a 0.08 mm dead band at the tip. Enough for a visible steady
    # error under joint control, small enough that 5 N under joint control
    # stays at the paper's ~0.6 mm (0.60 link + 0.04 half dead band + 0.03 gear)
    backlash_deg: 0.006
    # endpoint control reads only the paper's coarse 512-count encoder
    encoder: {counts_per_rev: 512}
guidance:
  start_at_tip: true
  manipulator: {mode: mirror, mirror_position_m: [0.3, 0.75, 1.5], tau_s: 0.01}
sensor:
  type: camera
  camera:
    beam_diameter_m: 0.0006
    beam_power_w: 0.0003
    frame_period_s: 0.0008
    exposure_s: 0.0005
    readout_latency_s: 0.0003
detector:
  name: cog
controller:
  mode: endpoint
  supervisor: {lose_after_misses: 3, reacquire_after_hits: 5, lost_timeout_s: 10.0, blend_time_s: 0.05}
