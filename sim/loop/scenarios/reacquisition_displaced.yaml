# The paper's re-acquisition (reacquisition.yaml) with the announced final
# location 20 mm off where the beam comes back (guidance.announce_error_m, a
# fault of the guidance system): the beam returns at 1.6 s and waits at the
# true end; the arm arrives at the announced place, does not see it there for
# controller.reacquisition.search_wait_s, runs the square spiral
# (control/search_pattern.h), finds it and tracks it.
base: reacquisition.yaml
name: reacquisition-displaced
duration_s: 6.0
guidance:
  announce_error_m: [0.0, 0.02]
  program:
    interruptions:
      - {start_s: 0.8, end_s: 1.6}
metrics: {event_time_s: 1.6, steady_window_s: [5.5, 6.0]}
