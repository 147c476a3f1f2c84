# Paper section 4.1 (Figs. 5-6): an impulse on the tip along the flexible
# axis, links at 90 degrees, endpoint control with the camera in the loop.
base: koren1987_base.yaml
name: impulse-endpoint
duration_s: 3.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.0}
controller:
  mode: endpoint
  # flexible axis: deflection feedback through a band-pass at the 6 Hz mode
  # (control/endpoint_follower.h), plus a small integral to push through stiction
  follower: {kp_x_per_s: 30, kp_y_per_s: 10, ki_y_per_s2: 5, damping_gain_y_per_s: 40,
             deflection_estimator: bandpass, mode_hz: 6.0, bandpass_q: 1.0}
disturbances:
  - {type: impulse, time_s: 0.5, impulse_n_s: [0.0, 0.05], frame: tool}
metrics: {event_time_s: 0.5}
