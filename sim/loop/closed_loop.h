// The image-in-loop closed loop (DESIGN.md section 1), one readable place.
//
// Each control period (0.8 ms by default) runs, in order:
//   sense     the newest finished detector measurement (exposure + latency);
//   estimate  beam offset in the tool frame, theta1 from the last sighting;
//   decide    the supervisor picks the law: Eq. (1) follower while tracking,
//             Eq. (2) toward the announced target while the beam is lost;
//             or, in joint mode, the conventional encoder-feedback controller;
//   actuate   joint speed references into the plant, which then integrates
//             its fine physics steps; after every step the beam manipulator
//             moves, the beam is intersected with the true detector pose and
//             handed to the sensor chain, which renders and detects frames.
// The controller only ever sees detector output, coarse encoder counts and
// the guidance system's announcements.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "beamguide/control/supervisor.h"
#include "beamguide/sim/loop/scenario.h"
#include "beamguide/sim/loop/sensor_chain.h"

namespace beamguide::sim {

// One logged control tick.
struct LoopSample {
  double t_s = 0.0;
  int mode = 0;               // control::SupervisorMode, or -1 in joint mode
  double true_x_m = 0.0;      // true beam offset on D (beam hit minus tool point)
  double true_y_m = 0.0;      //   y: the flexible axis
  bool beam_on = false;
  bool meas_found = false;
  int meas_status = 0;        // vision::SpotStatus of the newest measurement
  double meas_x_m = 0.0;
  double meas_y_m = 0.0;
  double q1_rad = 0.0, q2_rad = 0.0;
  double qd1_ref_rad_s = 0.0, qd2_ref_rad_s = 0.0;
  std::int64_t encoder2 = 0;
  double theta1_est_rad = 0.0;
  double beam_x_m = 0.0, beam_y_m = 0.0;  // where the beam lands on the work plane
  double cmd_x_m = 0.0, cmd_y_m = 0.0;    // programmed spot
  double tip_x_m = 0.0, tip_y_m = 0.0;    // true tip
  double target_x_m = 0.0, target_y_m = 0.0;  // announced final location
  double deflection_m = 0.0;              // tip bending along the flexible axis
  double qd1_dither_rad_s = 0.0;          // the stiction dither inside qd1_ref / qd2_ref (plots take it out)
  double qd2_dither_rad_s = 0.0;
};

struct LoopEvent {
  double time_s = 0.0;
  std::string kind;    // mode switch, disturbance, ...
  std::string detail;
  int from_mode = -1;  // kind "mode": the control::SupervisorMode values of the switch
  int to_mode = -1;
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
};

// The loop's state when a camera frame finished, for recording it.
struct FrameContext {
  double q1_rad = 0.0, q2_rad = 0.0;      // true joint angles
  double beam_x_m = 0.0, beam_y_m = 0.0;  // where the beam lands on the work plane
  std::string mode;                       // supervisor mode, or "joint"
};
using RecordSink =
    std::function<void(const vision::ImageFrame&, const vision::SpotTruth&, const FrameContext&)>;

// Builds the guidance program, the beam manipulator and the sensor chain of a
// scenario without running it, so that their configuration errors surface
// before any work (LoadScenario checks the other blocks). Throws ConfigError.
void CheckScenarioBlocks(const Scenario& scenario);

// Runs a scenario to its end. `progress(fraction)` is called now and then.
// `record` (optional) receives every rendered camera frame with its truth.
RunResult RunScenario(const Scenario& scenario, const std::function<void(double)>& progress = {},
                      const RecordSink& record = {});

}  // namespace beamguide::sim
