// A scenario: one YAML file that sets every block of the closed loop.
//
//   base: koren1987_camera.yaml     # optional: a file this one builds on (deep-merged)
//   name: impulse-endpoint          # optional label
//   seed: 1                         # every random draw derives from it
//   duration_s: 3.0
//   control_period_s: 0.0008        # the paper's 0.8 ms cycle
//   arm: {preset: koren1987, ...any sim::ArmPlant::Params key...}
//   guidance:
//     start_at_tip: true            # program start_m := the tip's initial position
//     program: {...guidance::PathProgram keys...}
//     manipulator: {...guidance::BeamManipulator::Params keys...}
//   sensor:
//     type: camera                  # camera | psd | quad-cell
//     camera: {...}  psd: {...}  quad_cell: {...}   (sim/optics renderer params)
//   detector: {name: cog, params: {...}}            # vision detector (camera only)
//   controller:
//     mode: endpoint                # endpoint (Eq. 1 + supervisor) | joint (Eq. 2, encoders)
//     joint_task: path              # joint mode: path (follow the program) | hold (servo the start angles)
//     theta2_interpolation: true    # endpoint mode: read the coarse encoder between its edges
//                                   # (control::EncoderInterpolator) for Eq. (2) and the theta1 anchor
//     follower: {...}  joint: {...}  supervisor: {...}   (control/ Params)
//   disturbances:
//     - {type: impulse, time_s: 0.5, impulse_n_s: [0, 0.05], frame: tool}
//     - {type: step, time_s: 0.5, force_n: [0, 5], frame: tool}
//     - {type: sine, time_s: 0.5, amplitude_n: [0, 1], frequency_hz: 2, frame: world}
//   metrics: {event_time_s: 0.5, settle_band_m: 0.00012, steady_window_s: [2.5, 3.0], ...}
//   log: {decimate: 1}
//
// Unknown keys anywhere are a ConfigError naming the key and the file;
// `--set a.b.c=value` overrides are applied to the YAML before it is read.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/control/endpoint_follower.h"
#include "beamguide/control/joint_feedback.h"
#include "beamguide/control/supervisor.h"
#include "beamguide/sim/arm/arm_plant.h"

namespace beamguide::sim {

struct Disturbance {
  std::string type = "impulse";  // impulse | step | sine
  double time_s = 0.0;
  double end_s = -1.0;           // step/sine: when it stops (< 0: never)
  std::array<double, 2> impulse_n_s{0.0, 0.0};
  std::array<double, 2> force_n{0.0, 0.0};
  std::array<double, 2> amplitude_n{0.0, 0.0};
  double frequency_hz = 1.0;
  std::string frame = "tool";    // tool | world

  template <class V>
  void VisitFields(V& v) {
    v("type", type);
    v("time_s", time_s);
    v("end_s", end_s);
    v("impulse_n_s", impulse_n_s);
    v("force_n", force_n);
    v("amplitude_n", amplitude_n);
    v("frequency_hz", frequency_hz);
    v("frame", frame);
  }
  void Validate() const;
};

struct MetricsParams {
  double event_time_s = 0.0;       // impulse / load / beam start: settling counts from here
  double settle_band_m = 0.12e-3;  // the paper's 0.12 mm (0.005 in)
  std::array<double, 2> steady_window_s{-1.0, -1.0};    // < 0: the last 0.5 s
  std::array<double, 2> accel_window_s{-1.0, -1.0};     // tracking: while the beam accelerates
  std::array<double, 2> constant_window_s{-1.0, -1.0};  // tracking: at constant speed

  template <class V>
  void VisitFields(V& v) {
    v("event_time_s", event_time_s);
    v("settle_band_m", settle_band_m);
    v("steady_window_s", steady_window_s);
    v("accel_window_s", accel_window_s);
    v("constant_window_s", constant_window_s);
  }
  void Validate() const {
    RequireNonNegative(event_time_s, "metrics.event_time_s");
    RequirePositive(settle_band_m, "metrics.settle_band_m");
  }
};

struct Scenario {
  std::string source = "<memory>";  // file it was read from
  std::string name = "scenario";
  std::uint64_t seed = 1;
  double duration_s = 3.0;
  double control_period_s = 0.0008;
  int log_decimate = 1;

  std::string arm_preset = "koren1987";
  ArmPlant::Params arm;

  bool start_at_tip = true;
  YAML::Node program;      // guidance::PathProgram (parsed by guidance)
  YAML::Node manipulator;  // guidance::BeamManipulator::Params

  std::string sensor_type = "camera";
  YAML::Node sensor_params;  // the block of the chosen sensor type
  std::string detector_name = "cog";
  YAML::Node detector_params;

  std::string controller_mode = "endpoint";
  std::string joint_task = "path";
  bool theta2_interpolation = true;
  control::EndpointFollower::Params follower;
  control::JointFeedbackController::Params joint;
  control::Supervisor::Params supervisor;

  std::vector<Disturbance> disturbances;
  MetricsParams metrics;

  // The whole scenario, every default written out (for the run folder).
  YAML::Node Resolved() const;
};

// Reads a scenario file, applying `overrides` ("a.b=value") first.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// Same from a YAML tree; `where` names its origin in errors.
Scenario ScenarioFromYaml(YAML::Node root, const std::string& where);

}  // namespace beamguide::sim
