# The experimental system of Koren & Shoham (1987), section 3, as every paper
# scenario shares it: the flexible HIRATA-type arm with the links at 90 deg,
# a steering mirror 1.5 m above the work plane, and a 128 x 128 camera behind a
# 12.8 mm screen on the tip (0.1 mm per pixel) at one frame per 0.8 ms control
# cycle, with a 0.6 mm (1/e^2) HeNe beam: sigma = 1.5 px.
seed: 1
control_period_s: 0.0008
arm:
  # the paper's arm exactly as `beamguide arm inspect --preset koren1987`
  # measures it: link damping 0.02 (joint control's impulse rings ~1.2 s),
  # joint-2 backlash 0.006 deg (a 0.08 mm dead band at the tip: 5 N under
  # joint control gives 0.68 mm), the coarse 512-count joint-2 encoder
  preset: koren1987
  initial_q1_deg: 0
  initial_q2_deg: 90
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
  # while it tracks, the detector reads the 25 x 25 px around the spot and the
  # camera renders only those (vision/adaptive_detector.h); a detector that
  # reads whole frames ignores it
  params: {tracking_window_half_px: 12}
controller:
  mode: endpoint
  supervisor: {lose_after_misses: 3, reacquire_after_hits: 5, lost_timeout_s: 10.0, blend_time_s: 0.05}
