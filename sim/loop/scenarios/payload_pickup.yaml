# A payload taken up mid-run: 4.56 kg more at the tip at 1.0 s (the tip goes
# from 5.38 to 9.94 kg: link 2's first mode from 6 to 4.5 Hz, as
# `beamguide arm inspect --preset koren1987 --set link2.first_mode_hz=4.5`
# gives), with the knock of the pick-up (the paper's impulse), the beam still.
# One configuration for any payload: the endpoint law of endpoint_control.yaml.
base: endpoint_control.yaml
name: payload-pickup
duration_s: 3.0
guidance:
  program:
    segments:
      - {type: dwell, duration_s: 3.0}
disturbances:
  - {type: payload, time_s: 1.0, mass_kg: 4.5608}
  - {type: impulse, time_s: 1.0, impulse_n_s: [0.0, 0.08], frame: tool}
metrics: {event_time_s: 1.0}
