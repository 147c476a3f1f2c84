# The impulse experiment with a duo-lateral PSD on the tip instead of the
# camera (10 mm active length, one sample per control cycle).
base: impulse_endpoint.yaml
name: impulse-endpoint-psd
sensor:
  type: psd
  psd: {beam_diameter_m: 0.0006, beam_power_w: 0.0001, sample_period_s: 0.0008}
