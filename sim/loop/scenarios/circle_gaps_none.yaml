# circle_gaps.yaml with nothing announced: while the beam is lost the arm
# follows the beam's motion as it saw it (velocity and curvature fitted to the
# last 40 ms of sightings, control/beam_predictor.h), and the follower's
# feed-forward is the velocity it sees. Over the 0.6 s gap the prediction
# keeps the arc's speed while the program decelerates to its end. The
# extrapolation is trusted for 1 s here (default 0.15 s,
# controller.reacquisition.extrapolation_horizon_s): a program known to run
# smooth arcs can trust it longer; with the default the arm stops 0.15 s into
# the 0.6 s gap and the beam, back 70 mm further on, is not found.
base: circle_gaps.yaml
name: circle-gaps-none
guidance:
  announce: none
controller:
  reacquisition: {extrapolation_horizon_s: 1.0}
