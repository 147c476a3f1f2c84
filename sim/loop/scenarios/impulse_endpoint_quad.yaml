# The impulse experiment with a quad cell on the tip (3 mm cell: a small
# capture range, the spot must stay within about +-1 mm).
base: impulse_endpoint.yaml
name: impulse-endpoint-quad
sensor:
  type: quad-cell
  quad_cell: {beam_diameter_m: 0.0012, beam_power_w: 0.0001, sample_period_s: 0.0008}
