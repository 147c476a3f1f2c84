# The paper's re-acquisition (reacquisition.yaml) with a beam that never comes
# back: the arm goes to the announced final location, waits
# controller.reacquisition.search_wait_s, searches the square spiral of
# controller.reacquisition.search (30 mm half side) and stops safely when it
# is over, with an event (bound: docs/reacquisition.md).
base: reacquisition.yaml
name: reacquisition-never
duration_s: 10.0
guidance:
  program:
    interruptions:
      - {start_s: 0.8, end_s: 20.0}
metrics: {event_time_s: 0.8, steady_window_s: [9.5, 10.0]}
