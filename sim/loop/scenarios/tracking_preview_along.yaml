# The paper's 0.1 m/s velocity step along link 2, with what a guidance system
# that knows its program can give and a controller that knows its arm:
#   - guidance.preview_s: the guidance announces where its beam will land
#     0.2 s ahead, and the controller steers onto the beam's path averaged
#     over +-0.2 s (control/preview_shaper.h): the step becomes a 0.4 s ramp,
#     whose box filter has its zero at 1 / 0.4 s = 2.5 Hz, about the coupled
#     mode of the heaviest arm of the envelope. The price: the tool point is
#     planned up to v 0.2 s / 4 = 5 mm off the beam around the step;
#   - the start-up self-test (controller.self_test) reads the arm's resonance,
#     the law is applied at 0.64 x it (endpoint_control.yaml's schedule) and
#     the feed-forward's model inverse placed at 0.9 x it (the measured peak
#     sits below the 2nd-order fit's resonance).
# The step comes at 1.2 s, after the self-test; the constant-speed window
# starts 1.2 s after it, as in tracking_paper_along.yaml. The program runs on
# past the end of the run, so the preview never sees a stop inside the window.
# docs/flexible_axis.md, section 6.
base: tracking_improved_along.yaml
name: tracking-preview-along
duration_s: 3.4
guidance:
  preview_s: 0.2
  program:
    segments:
      - {type: dwell, duration_s: 1.2}
      - {type: velocity_step, direction_deg: 90, speed_m_per_s: 0.1, accel_m_per_s2: 0, duration_s: 2.6}
controller:
  follower: {schedule_resonance_hz: 2.72}
  self_test: {enabled: true}
  resonance_estimate: {schedule_ratio: 0.64, feedforward_ratio: 0.9}
metrics: {event_time_s: 1.2, accel_window_s: [1.2, 1.4], constant_window_s: [2.4, 3.4]}
