// A scenario: one YAML file that sets every block of the closed loop.
//
//   base: koren1987_camera.yaml     # optional: a file this one builds on (deep-merged)
//   name: impulse-endpoint          # optional label
//   seed: 1                         # every random draw derives from it
//   duration_s: 3.0
//   control_period_s: 0.0008        # the paper's 0.8 ms cycle
//   arm: {preset: koren1987, ...any sim::ArmPlant::Params key, read over the preset...}
//   guidance:
//     start_at_tip: true            # program start_m := the tip's initial position
//     program: {...guidance::PathProgram keys...}
//     manipulator: {...guidance::BeamManipulator::Params keys...}
//     announce: final               # final | segment | none: what the controller is told
//     announce_error_m: [0, 0]      # a fault: the announcements are off by this
//   sensor:
//     type: camera                  # camera | psd | quad-cell
//     camera: {...}  psd: {...}  quad_cell: {...}   (sim/optics renderer params; only
//                                   # the chosen type's block: see LoadScenario on `base:`)
//   detector: {name: cog, params: {...}}            # the name picks a camera detector (a psd or
//                                                   # quad-cell sensor has its own); params reach either
//   controller:
//     mode: endpoint                # endpoint (Eq. 1 + supervisor) | joint (Eq. 2, encoders)
//     joint_task: path              # joint mode: path (follow the program) | hold (servo the start angles)
//     theta2_interpolation: true    # endpoint mode: read the coarse encoder between its edges
//                                   # (control::EncoderInterpolator) for Eq. (2) and the theta1 anchor
//     follower: {...}  joint: {...}  supervisor: {...}   (control::Controller::Params)
//     reacquisition: {prediction_horizon_s, extrapolation_horizon_s, search_wait_s,
//                     predictor: {...}, search: {...}}
//                                   # control/recovery.h: prediction and search while lost
//   disturbances:
//     - {type: impulse, time_s: 0.5, impulse_n_s: [0, 0.05], frame: tool}
//     - {type: step, time_s: 0.5, force_n: [0, 5], frame: tool}
//     - {type: sine, time_s: 0.5, amplitude_n: [0, 1], frequency_hz: 2, frame: world}
//   faults:                       # sim/loop/fault_spec.h, docs/faults.md
//     - {kind: frame_drop, start_s: 1.0, end_s: 1.05}
//     - {kind: stuck_joint, start_s: 1.0, end_s: 1.2, joint: 1}
//   metrics: {event_time_s: 0.5, settle_band_m: 0.00012, steady_window_s: [2.5, 3.0], ...}
//   log: {decimate: 1}
//
// The whole file is one typed tree (Scenario::VisitFields): one loader reads
// it, one writer writes it back with every default (config.yaml of a run,
// which re-runs the same run). Unknown or misplaced keys anywhere, and every
// invalid value, are a ConfigError naming the file and the key at load time,
// before any simulation; `--set a.b.c=value` overrides are applied to the
// YAML before it is read. The controllers' nominal model (link lengths,
// encoders, period) is not a key: it is the arm's nominal model (NominalModel()).
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/control/controller.h"
#include "beamguide/guidance/beam_manipulator.h"
#include "beamguide/guidance/path_program.h"
#include "beamguide/sim/arm/arm_plant.h"
#include "beamguide/sim/loop/fault_spec.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/optics/electrode_renderers.h"

namespace beamguide::sim {

struct Disturbance {
  std::string type = "impulse";  // impulse | step | sine | payload (a mass taken up at the tip at time_s)
  double time_s = 0.0;
  double end_s = -1.0;           // step/sine: when it stops (< 0: never)
  std::array<double, 2> impulse_n_s{0.0, 0.0};
  std::array<double, 2> force_n{0.0, 0.0};
  std::array<double, 2> amplitude_n{0.0, 0.0};
  double frequency_hz = 1.0;
  double mass_kg = 0.0;          // payload: added to the tip (negative: put down)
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
    v("mass_kg", mass_kg);
    v("frame", frame);
  }
  void Validate() const;
  bool is_force() const;  // step or sine: a force over time (impulses and payloads are events)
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

// arm: a preset, then any ArmPlant::Params key read over it.
struct ArmSetup {
  std::string preset = "koren1987";
  ArmPlant::Params plant = ArmPlant::Params::Preset("koren1987");

  template <class V>
  void VisitFields(V& v) {
    v.Preset("preset", preset, [this](const std::string& name) { plant = ArmPlant::Params::Preset(name); });
    plant.VisitFields(v);
  }
};

struct GuidanceSetup {
  bool start_at_tip = true;  // the program's start_m := the tip's initial position
  guidance::PathProgram::Params program;
  guidance::BeamManipulator::Params manipulator;
  // what the guidance system tells the controller (sim/loop/announcements.h):
  // final (the paper: the segment's final location) | segment (its geometry
  // and timing too) | none (nothing: the controller predicts from what it saw)
  std::string announce = "final";
  // a fault: everything announced about the path is off by this (the beam is not)
  std::array<double, 2> announce_error_m{0.0, 0.0};
  // > 0: it also announces where its beam will be this far ahead (the
  // controller shapes its reference with it, control/preview_shaper.h)
  double preview_s = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v("start_at_tip", start_at_tip);
    v.Child("program", program);
    v.Child("manipulator", manipulator);
    v("announce", announce);
    v("announce_error_m", announce_error_m);
    v("preview_s", preview_s);
  }
  void Validate() const;
};

// The end-effector sensor: its type and that type's renderer params.
struct SensorSetup {
  std::string type = "camera";  // camera | psd | quad-cell
  CameraRenderer::Params camera;
  PsdRenderer::Params psd;
  QuadCellRenderer::Params quad_cell;

  template <class V>
  void VisitFields(V& v) {
    v("type", type);
    const std::string why = "sensor.type is '" + type + "'";
    v.Block("camera", camera, type == "camera", why);
    v.Block("psd", psd, type == "psd", why);
    v.Block("quad_cell", quad_cell, type == "quad-cell", why);
  }
  void Validate() const;
};

// The detector: a factory name and its keys. The keys are kept as given, not
// with every default written out: which keys a user gives decides whether the
// factory adapts the detector to the spot's scale (vision/spot_detector.h),
// so writing the defaults would change the detector. They are checked at load.
struct DetectorSetup {
  std::string name = "cog";
  YAML::Node params{YAML::NodeType::Map};

  template <class V>
  void VisitFields(V& v) {
    v("name", name);
    v("params", params);
  }
};

struct LogParams {
  int decimate = 1;  // log every n-th control tick

  template <class V>
  void VisitFields(V& v) {
    v("decimate", decimate);
  }
};

struct Scenario {
  std::string source = "<memory>";  // file it was read from (not a key)
  std::string name = "scenario";
  std::uint64_t seed = 1;
  double duration_s = 3.0;
  double control_period_s = 0.0008;
  ArmSetup arm;
  GuidanceSetup guidance;
  SensorSetup sensor;
  DetectorSetup detector;
  control::Controller::Params controller;
  std::vector<Disturbance> disturbances;
  std::vector<FaultSpec> faults;
  MetricsParams metrics;
  LogParams log;

  template <class V>
  void VisitFields(V& v) {
    v("name", name);
    v("seed", seed);
    v("duration_s", duration_s);
    v("control_period_s", control_period_s);
    v.Child("arm", arm);
    v.Child("guidance", guidance);
    v.Child("sensor", sensor);
    v.Child("detector", detector);
    v.Child("controller", controller);
    v.List("disturbances", disturbances);
    v.List("faults", faults);
    v.Child("metrics", metrics);
    v.Child("log", log);
  }
  // Every block, and what only the whole scenario can check (the program
  // against its limits, the detector's keys, the period against the arm's
  // step). Throws ConfigError naming the key.
  void Validate() const;

  // What the controllers know of the arm: its nominal geometry and encoders, at control_period_s.
  control::NominalModel NominalModel() const;
  // The detector name in effect: a PSD or quad-cell sensor has its own.
  std::string detector_name() const { return sensor.type == "camera" ? detector.name : sensor.type; }

  // The whole scenario, every default written out (config.yaml of a run).
  YAML::Node Resolved() const;
};

// Reads a scenario file, applying `overrides` ("a.b=value") first.
//
// `base:` names a file this one builds on (relative to its folder); maps merge
// key by key. A sensor block of a type that is not chosen is an error, unless
// it came from a base file or from before a `sensor.type` override: when a
// file or an override sets sensor.type, the other types' blocks it inherits
// are dropped (a PSD scenario built on a camera scenario keeps no camera block).
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// Same from a YAML tree; `where` names its origin in errors.
Scenario ScenarioFromYaml(YAML::Node root, const std::string& where);

}  // namespace beamguide::sim
