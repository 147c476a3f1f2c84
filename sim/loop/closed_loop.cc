#include "beamguide/sim/loop/closed_loop.h"

#include <chrono>
#include <cmath>
#include <memory>

#include <algorithm>

#include "beamguide/control/controller.h"
#include "beamguide/guidance/beam_manipulator.h"
#include "beamguide/guidance/path_program.h"
#include "beamguide/sim/arm/arm_plant.h"
#include "beamguide/sim/loop/announcements.h"
#include "beamguide/sim/loop/fault_injector.h"

namespace beamguide::sim {

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

Eigen::Vector2d Vec(const std::array<double, 2>& a) { return {a[0], a[1]}; }
ForceFrame FrameOf(const std::string& f) { return f == "world" ? ForceFrame::kWorld : ForceFrame::kTool; }

// Installs the step and sine disturbances as one time function on the plant.
void InstallForces(const Scenario& s, ArmPlant& plant) {
  std::vector<Disturbance> forces;
  for (const auto& d : s.disturbances) {
    if (d.is_force()) forces.push_back(d);
  }
  if (forces.empty()) return;  // one frame for all of them: Scenario::Validate checks it
  plant.SetTipForceFunction(
      [forces](double t) {
        Eigen::Vector2d f = Eigen::Vector2d::Zero();
        for (const auto& d : forces) {
          if (t < d.time_s || (d.end_s >= 0.0 && t >= d.end_s)) continue;
          if (d.type == "step") f += Vec(d.force_n);
          if (d.type == "sine") f += Vec(d.amplitude_n) * std::sin(2.0 * M_PI * d.frequency_hz * (t - d.time_s));
        }
        return f;
      },
      FrameOf(forces.front().frame));
}

// Impulses and payload changes in time order, each applied in the physics
// step that contains it.
class DisturbanceEvents {
 public:
  explicit DisturbanceEvents(const std::vector<Disturbance>& all) {
    for (const auto& d : all) {
      if (!d.is_force()) events_.push_back(&d);
    }
    std::stable_sort(events_.begin(), events_.end(), [](auto* a, auto* b) { return a->time_s < b->time_s; });
  }
  void ApplyBefore(double t_end_s, ArmPlant& plant) {
    while (next_ < events_.size() && events_[next_]->time_s < t_end_s) {
      const Disturbance& d = *events_[next_++];
      if (d.type == "payload") {
        plant.AddTipMass(d.mass_kg);
      } else {
        plant.ApplyTipImpulse(Vec(d.impulse_n_s), FrameOf(d.frame));
      }
    }
  }

 private:
  std::vector<const Disturbance*> events_;
  std::size_t next_ = 0;
};

// What the sense stage gathers at one tick.
struct Sensed {
  const TimedMeasurement* measurement = nullptr;  // newest finished one (nullptr before the first)
  bool fresh = false;                             // not seen at an earlier tick
  bool valid = false;                             // it found the spot
  Eigen::Vector2d offset_T_m = Eigen::Vector2d::Zero();
  ArmState state;
  guidance::BeamCommand command;                  // the program's sample: the announcements
};

// The blocks of one run and the four stages of its tick.
class ClosedLoop {
 public:
  ClosedLoop(const Scenario& s, const RecordSink& record, std::unique_ptr<vision::SpotDetector> camera_detector)
      : s_(s),
        plant_(s.arm.plant),
        steps_per_tick_(static_cast<int>(std::lround(s.control_period_s / plant_.step_s()))),
        program_(BuildProgram(s, plant_.State())),
        manipulator_(s.guidance.manipulator),
        sensor_(MakeSensorChain(s.sensor, s.detector, Rng(s.seed).Split("sensor"), std::move(camera_detector))),
        detector_geometry_(sensor_->geometry()),
        controller_(s.controller, s.NominalModel(), SensorModelOf(s.sensor)),
        events_(s.disturbances),
        faults_(s.faults) {
    InstallForces(s, plant_);
    manipulator_.Reset(program_.start_W());
    const ArmState initial = plant_.State();
    controller_.Start(initial.encoder1_counts, initial.encoder2_counts, program_.start_W());
    if (record) {
      sensor_->set_frame_sink([this, &record](const vision::ImageFrame& f, const vision::SpotTruth& t) {
        record(f, t, context_);
      });
    }
    recording_ = static_cast<bool>(record);
  }

  RunResult Run(const std::function<void(double)>& progress, const std::atomic<bool>* interrupt) {
    RunResult result;
    for (const auto& d : s_.disturbances) {
      result.events.push_back({d.time_s, "disturbance",
                               d.type == "payload" ? "payload of " + FormatValue(d.mass_kg) + " kg at the tip"
                                                   : d.type + " in the " + d.frame + " frame"});
    }
    for (const FaultSpec& f : s_.faults) {
      if (f.start_s >= s_.duration_s) continue;
      result.events.push_back({f.start_s, "fault", f.kind + " starts"});
      if (f.end_s < s_.duration_s) result.events.push_back({f.end_s, "fault", f.kind + " ends"});
    }
    const std::size_t disturbance_events = result.events.size();
    const std::int64_t ticks = static_cast<std::int64_t>(std::llround(s_.duration_s / s_.control_period_s));
    result.samples.reserve(static_cast<std::size_t>(ticks / s_.log.decimate + 1));
    const std::int64_t progress_every = std::max<std::int64_t>(1, ticks / 20);
    LoopTiming& timing = result.timing;
    bool beam_was_on = true;

    std::int64_t ticks_run = 0;
    for (std::int64_t n = 0; n < ticks; ++n) {
      const double t = static_cast<double>(n) * s_.control_period_s;
      if (interrupt && interrupt->load(std::memory_order_relaxed)) {
        result.interrupted = true;
        result.events.push_back({t, "interrupted", "stopped before the scenario's end at " + FormatValue(s_.duration_s) + " s"});
        break;
      }
      ticks_run = n + 1;
      const auto control_start = Clock::now();
      const Sensed sensed = Sense(t);
      const control::Controller::Input in = ControllerInput(t, sensed);
      controller_.Estimate(in);
      const control::Controller::Output out = controller_.Decide(in);
      mode_ = out.mode;
      // the first tick of each refusal by the controller's gates
      if (controller_.gate_verdict() != last_verdict_) {
        last_verdict_ = controller_.gate_verdict();
        if (last_verdict_ != control::GateVerdict::kNone) {
          result.events.push_back({t, "rejected", control::ToString(last_verdict_)});
        }
      }
      if (sensed.command.beam_on != beam_was_on) {
        result.events.push_back({t, sensed.command.beam_on ? "beam_on" : "beam_off",
                                 sensed.command.interrupted ? "interruption" : "program"});
        beam_was_on = sensed.command.beam_on;
      }
      const auto control_end = Clock::now();
      timing.control_s += Seconds(control_start, control_end);
      if (n % s_.log.decimate == 0) result.samples.push_back(Sample(t, sensed, out));
      timing.logging_s += Seconds(control_end, Clock::now());
      timing.physics_s += Actuate(t, out.qd_ref_rad_s());
      if (progress && n % progress_every == 0) progress(static_cast<double>(n) / ticks);
    }

    for (const auto& e : controller_.events()) {
      result.events.push_back({e.time_s, "mode",
                               std::string(control::ToString(e.from)) + " -> " + control::ToString(e.to) + ": " +
                                   e.reason,
                               e.from, e.to});
    }
    if (result.interrupted) {  // scheduled disturbances the run did not reach did not happen
      const double stop_s = static_cast<double>(ticks_run) * s_.control_period_s;
      result.events.erase(std::remove_if(result.events.begin(), result.events.begin() + disturbance_events,
                                         [stop_s](const LoopEvent& e) { return e.time_s > stop_s; }),
                          result.events.begin() + disturbance_events);
    }
    std::stable_sort(result.events.begin(), result.events.end(),
                     [](const LoopEvent& a, const LoopEvent& b) { return a.time_s < b.time_s; });
    timing.render_s = sensor_->timing().render_s;
    timing.detect_s = sensor_->timing().detect_s;
    timing.frames = sensor_->timing().frames;
    timing.simulated_s = static_cast<double>(ticks_run) * s_.control_period_s;
    result.measurements_rejected = controller_.measurements_rejected();
    result.encoder2_counts_rejected = controller_.encoder2_counts_rejected();
    if (progress && !result.interrupted) progress(1.0);
    return result;
  }

 private:
  static guidance::PathProgram BuildProgram(const Scenario& s, const ArmState& initial) {
    guidance::PathProgram::Params program = s.guidance.program;
    if (s.guidance.start_at_tip) program.start_m = {initial.X_WT.translation().x(), initial.X_WT.translation().y()};
    return guidance::PathProgram::FromParams(program, s.source + ": guidance.program");
  }

  // sense: the newest finished measurement, the encoders, the announcements
  Sensed Sense(double t) {
    Sensed in;
    in.measurement = faults_.Measurement(t, sensor_->Poll(t));
    in.fresh = in.measurement && in.measurement->index != last_frame_;
    if (in.measurement) last_frame_ = in.measurement->index;
    in.valid = in.measurement && in.measurement->measurement.found();
    if (in.valid) in.offset_T_m = {in.measurement->measurement.x_m, in.measurement->measurement.y_m};
    in.state = plant_.State();
    in.state.encoder2_counts = faults_.Encoder2(t, in.state.encoder2_counts);
    in.command = program_.Sample(t);
    return in;
  }

  control::Controller::Input ControllerInput(double t, const Sensed& sensed) const {
    control::Controller::Input in;
    in.time_s = t;
    in.detection_valid = sensed.valid;
    in.detection_fresh = sensed.fresh;
    in.offset_T_m = sensed.offset_T_m;
    in.encoder1_count = sensed.state.encoder1_counts;
    in.encoder2_count = sensed.state.encoder2_counts;
    // only what the scenario's level announces (sim/loop/announcements.h)
    Announce(s_.guidance, controller_.mode() == control::ControlMode::kJoint, program_, sensed.command, sensed.valid,
             manipulator_.landing_W(), in);
    return in;
  }

  // actuate: the plant integrates its fine steps; the beam and the sensor
  // follow each one. Returns the seconds spent in the physics.
  double Actuate(double t, const Eigen::Vector2d& qd_ref_rad_s) {
    const double h = plant_.step_s();
    plant_.SetJointSpeedReference(qd_ref_rad_s[0], qd_ref_rad_s[1]);
    double physics_s = 0.0;
    for (int k = 0; k < steps_per_tick_; ++k) {
      const double t_step = t + k * h;
      events_.ApplyBefore(t_step + h, plant_);
      if (!faults_.empty()) faults_.ApplyToArm(t_step, plant_);
      const guidance::BeamRay ray = manipulator_.Step(h, program_.Sample(t_step));
      const auto p0 = Clock::now();
      plant_.Step();
      const Eigen::Isometry3d X_WT = plant_.TipPose();
      physics_s += Seconds(p0, Clock::now());
      if (recording_) {
        const ArmState after = plant_.State();
        context_.q1_rad = after.q_rad[0];
        context_.q2_rad = after.q_rad[1];
        context_.beam_x_m = manipulator_.landing_W().x();
        context_.beam_y_m = manipulator_.landing_W().y();
        context_.mode = controller_.mode() == control::ControlMode::kEndpoint ? control::ToString(mode_) : "joint";
      }
      sensor_->OnPhysicsStep(t_step + h, h, IntersectBeam(ray, X_WT, detector_geometry_));
    }
    return physics_s;
  }

  // the logged tick (the true offset computed as if the beam were on)
  LoopSample Sample(double t, const Sensed& in, const control::Controller::Output& out) {
    guidance::BeamRay ray = manipulator_.ray();
    ray.on = true;
    const BeamHit truth = IntersectBeam(ray, in.state.X_WT, detector_geometry_);
    LoopSample row;
    row.time_s = t;
    row.joint_control = controller_.mode() == control::ControlMode::kJoint;
    row.mode = out.mode;
    row.true_x_m = truth.x_D_m;
    row.true_y_m = truth.y_D_m;
    row.beam_on = in.command.beam_on;
    row.meas_found = in.valid;
    row.meas_status = in.measurement ? in.measurement->measurement.status : vision::SpotStatus::kNoSpot;
    row.meas_x_m = in.offset_T_m.x();
    row.meas_y_m = in.offset_T_m.y();
    row.q1_rad = in.state.q_rad[0];
    row.q2_rad = in.state.q_rad[1];
    row.theta1_est_rad = out.theta1_est_rad;
    row.theta2_est_rad = out.theta2_est_rad;
    row.encoder2 = in.state.encoder2_counts;
    row.qd1_motion_rad_s = out.qd_motion_rad_s[0];
    row.qd2_motion_rad_s = out.qd_motion_rad_s[1];
    row.qd1_dither_rad_s = out.dither_rad_s[0];
    row.qd2_dither_rad_s = out.dither_rad_s[1];
    const Eigen::Vector2d landing = manipulator_.landing_W();
    row.beam_x_m = landing.x();
    row.beam_y_m = landing.y();
    row.cmd_x_m = in.command.p_W.x();
    row.cmd_y_m = in.command.p_W.y();
    row.tip_x_m = in.state.X_WT.translation().x();
    row.tip_y_m = in.state.X_WT.translation().y();
    row.target_x_m = in.command.target_W.x();
    row.target_y_m = in.command.target_W.y();
    row.deflection_m = in.state.tip_deflection_m;
    row.ref_x_m = out.recovery_ref_W_m.x();
    row.ref_y_m = out.recovery_ref_W_m.y();
    row.resonance_est_hz = out.resonance_hz;
    row.resonance_fit_hz = out.resonance_fit_hz;
    row.resonance_fit_accepted = out.resonance_fit_accepted;
    row.law_resonance_hz = out.law_resonance_hz;
    return row;
  }

  const Scenario& s_;
  ArmPlant plant_;
  int steps_per_tick_;
  guidance::PathProgram program_;
  guidance::BeamManipulator manipulator_;
  std::unique_ptr<SensorChain> sensor_;
  DetectorGeometry detector_geometry_;
  control::Controller controller_;
  DisturbanceEvents events_;
  FaultInjector faults_;
  control::GateVerdict last_verdict_ = control::GateVerdict::kNone;
  std::int64_t last_frame_ = -1;
  bool recording_ = false;
  control::SupervisorMode mode_ = control::SupervisorMode::kTracking;  // the last decided mode, for the recorder
  FrameContext context_;  // updated after every physics step, read by the recorder
};

}  // namespace

RunResult RunScenario(const Scenario& s, const std::function<void(double)>& progress, const RecordSink& record,
                      std::unique_ptr<vision::SpotDetector> camera_detector, const std::atomic<bool>* interrupt) {
  const auto wall_start = Clock::now();
  s.Validate();  // a scenario changed in code after loading is checked too
  ClosedLoop loop(s, record, std::move(camera_detector));
  RunResult result = loop.Run(progress, interrupt);
  result.timing.wall_s = Seconds(wall_start, Clock::now());  // with the blocks' set-up
  return result;
}

}  // namespace beamguide::sim
