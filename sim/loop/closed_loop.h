// The image-in-loop closed loop (DESIGN.md section 1), one readable place.
//
// RunScenario builds the blocks of a scenario (plant, guidance program, beam
// manipulator, sensor chain, controller), then runs one tick per control
// period (0.8 ms by default), always in this order:
//   sense     the sensor chain's newest finished measurement (each frame was
//             rendered and detected when its exposure ended and becomes
//             available after its readout latency), the encoder counts, and
//             the guidance system's announcements;
//   estimate  the controller's joint angles: theta2 from the coarse encoder,
//             theta1 anchored at each fresh sighting (control::Controller);
//   decide    the controller's law: Eq. (1) while tracking, Eq. (2) toward the
//             announced target while the beam is lost, or joint control; it
//             returns the motion command and the drive dither;
//   actuate   motion + dither to the drives; the plant integrates its fine
//             physics steps, and after each one the beam manipulator moves and
//             the beam, intersected with the true detector pose, goes to the
//             sensor chain.
// The controller only ever sees detector output, encoder counts and the
// guidance system's announcements.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "beamguide/control/supervisor.h"
#include "beamguide/sim/loop/scenario.h"
#include "beamguide/sim/loop/sensor_chain.h"
#include "beamguide/vision/spot_detector.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::sim {

// One logged control tick, in SI units. Its columns in timeseries.csv are
// declared once, in sim/loop/timeseries.h.
struct LoopSample {
  double time_s = 0.0;
  bool joint_control = false;  // joint mode: `mode` does not apply
  control::SupervisorMode mode = control::SupervisorMode::kTracking;
  double true_x_m = 0.0;      // true beam offset on D (beam hit minus tool point)
  double true_y_m = 0.0;      //   y: the flexible axis
  bool beam_on = false;
  bool meas_found = false;
  vision::SpotStatus meas_status = vision::SpotStatus::kNoSpot;  // of the newest measurement
  double meas_x_m = 0.0;
  double meas_y_m = 0.0;
  double q1_rad = 0.0, q2_rad = 0.0;                  // true joint angles
  double theta1_est_rad = 0.0, theta2_est_rad = 0.0;  // the controller's estimates
  std::int64_t encoder2 = 0;
  double qd1_motion_rad_s = 0.0, qd2_motion_rad_s = 0.0;  // the law's blended motion command
  double qd1_dither_rad_s = 0.0, qd2_dither_rad_s = 0.0;  // the drive dither added to it
  double beam_x_m = 0.0, beam_y_m = 0.0;  // where the beam lands on the work plane
  double cmd_x_m = 0.0, cmd_y_m = 0.0;    // programmed spot
  double tip_x_m = 0.0, tip_y_m = 0.0;    // true tip
  double target_x_m = 0.0, target_y_m = 0.0;  // announced final location
  double deflection_m = 0.0;              // tip bending along the flexible axis
  double ref_x_m = 0.0, ref_y_m = 0.0;    // the recovery law's reference in W (NaN: none)
  // the controller's on-line resonance estimate: the last accepted, the last fit and its verdict (NaN: none)
  double resonance_est_hz = 0.0, resonance_fit_hz = 0.0;
  bool resonance_fit_accepted = false;
  double law_resonance_hz = 0.0;  // the resonance the follower's law is applied at (0: no scaling)
};

struct LoopEvent {
  double time_s = 0.0;
  std::string kind;    // mode switch, disturbance, ...
  std::string detail;
  // kind "mode": the switch
  control::SupervisorMode from_mode = control::SupervisorMode::kTracking;
  control::SupervisorMode to_mode = control::SupervisorMode::kTracking;
};

struct LoopTiming {
  double physics_s = 0.0, render_s = 0.0, detect_s = 0.0, control_s = 0.0, logging_s = 0.0, wall_s = 0.0;
  double simulated_s = 0.0;
  std::int64_t frames = 0;
};

struct RunResult {
  std::vector<LoopSample> samples;
  std::vector<LoopEvent> events;
  LoopTiming timing;
  // the run was stopped by `interrupt` before its end: samples and events
  // hold the time simulated until then (timing.simulated_s), and the last
  // event is "interrupted"
  bool interrupted = false;
  // what the controller's gates refused (control/measurement_gate.h)
  std::int64_t measurements_rejected = 0;
  std::int64_t encoder2_counts_rejected = 0;
};

// The loop's state when a camera frame finished, for recording it.
struct FrameContext {
  double q1_rad = 0.0, q2_rad = 0.0;      // true joint angles
  double beam_x_m = 0.0, beam_y_m = 0.0;  // where the beam lands on the work plane
  std::string mode;                       // supervisor mode, or "joint"
};
using RecordSink =
    std::function<void(const vision::ImageFrame&, const vision::SpotTruth&, const FrameContext&)>;

// Runs a scenario to its end. `progress(fraction)` is called now and then.
// `record` (optional) receives every rendered camera frame with its truth.
// `camera_detector` (optional, camera sensors only) measures the frames
// instead of the detector the scenario names (MakeSensorChain).
// `interrupt` (optional), read once per control tick, stops the run early
// when it becomes true (a signal handler may set it): what ran is returned.
RunResult RunScenario(const Scenario& scenario, const std::function<void(double)>& progress = {},
                      const RecordSink& record = {}, std::unique_ptr<vision::SpotDetector> camera_detector = nullptr,
                      const std::atomic<bool>* interrupt = nullptr);

}  // namespace beamguide::sim
