#include "beamguide/sim/loop/closed_loop.h"

#include <chrono>
#include <cmath>
#include <memory>

#include "beamguide/common/config_reader.h"
#include "beamguide/control/encoder.h"
#include "beamguide/control/joint_feedback.h"
#include "beamguide/control/kinematics.h"
#include "beamguide/control/theta1_estimator.h"
#include "beamguide/guidance/beam_manipulator.h"
#include "beamguide/guidance/path_program.h"
#include "beamguide/sim/arm/arm_plant.h"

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
    if (d.type != "impulse") forces.push_back(d);
  }
  if (forces.empty()) return;
  for (const auto& d : forces) {
    if (d.frame != forces.front().frame) {
      throw ConfigError(s.source + ": disturbances: step and sine forces must all use the same frame");
    }
  }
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

// The scenario's blocks that only RunScenario builds (CheckScenarioBlocks
// builds the same ones early). The program starts at `tip_W` when start_at_tip.
guidance::PathProgram BuildProgram(const Scenario& s, const Eigen::Vector2d& tip_W) {
  YAML::Node program_node = YAML::Clone(s.program);
  if (s.start_at_tip) program_node["start_m"] = std::vector<double>{tip_W.x(), tip_W.y()};
  return guidance::PathProgram::FromYaml(program_node, s.source + ": guidance.program");
}

guidance::BeamManipulator::Params ManipulatorParams(const Scenario& s) {
  guidance::BeamManipulator::Params p;
  LoadParams(s.manipulator, s.source + ": guidance.manipulator", p);
  return p;
}

std::unique_ptr<SensorChain> BuildSensor(const Scenario& s, const Rng& rng) {
  try {
    return MakeSensorChain(s.sensor_type, s.sensor_params, s.detector_name, s.detector_params, rng, s.source);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    if (what.find(s.source) != std::string::npos) throw;
    throw ConfigError(s.source + ": " + what);  // the detector's own errors do not know the file
  }
}

}  // namespace

void CheckScenarioBlocks(const Scenario& s) {
  (void)BuildProgram(s, Eigen::Vector2d::Zero());  // the tip is known only at run time
  (void)ManipulatorParams(s);
  (void)BuildSensor(s, Rng(s.seed));
}

RunResult RunScenario(const Scenario& s, const std::function<void(double)>& progress, const RecordSink& record) {
  const auto wall_start = Clock::now();
  RunResult result;
  LoopTiming& timing = result.timing;

  // the plant and its fixed step
  ArmPlant plant(s.arm);
  const double h = plant.step_s();
  const int steps_per_tick = static_cast<int>(std::lround(s.control_period_s / h));
  if (steps_per_tick < 1 || std::fabs(steps_per_tick * h - s.control_period_s) > 1e-9 * s.control_period_s) {
    throw ConfigError(s.source + ": control_period_s (" + std::to_string(s.control_period_s) +
                      ") must be a whole number of arm.step_s (" + std::to_string(h) + ")");
  }
  InstallForces(s, plant);
  const ArmState initial = plant.State();

  // the guidance system: its program starts where the tip is
  const guidance::PathProgram program = BuildProgram(s, initial.X_WT.translation().head<2>());
  guidance::BeamManipulator manipulator(ManipulatorParams(s));
  manipulator.Reset(program.start_W());

  // the sensor, with its own random stream
  const Rng run_rng(s.seed);
  auto sensor = BuildSensor(s, run_rng.Split("sensor"));
  FrameContext context;  // updated after every physics step, read by the recorder
  if (record) {
    sensor->set_frame_sink([&record, &context](const vision::ImageFrame& f, const vision::SpotTruth& t) {
      record(f, t, context);
    });
  }
  const DetectorGeometry detector_geometry = sensor->geometry();

  // the controller: what a real controller has
  const bool endpoint_mode = s.controller_mode == "endpoint";
  control::EndpointFollower follower(s.follower);
  control::JointFeedbackController joint(s.joint);
  control::Supervisor supervisor(s.supervisor);
  control::Theta1Estimator theta1(s.follower.geometry);
  const control::Encoder encoder2(s.arm.joint2.encoder);
  control::EncoderInterpolator theta2_reader(encoder2);
  const control::Encoder encoder1(s.arm.joint1.encoder);
  if (!endpoint_mode && !initial.encoder1_enabled) {
    throw ConfigError(s.source + ": controller.mode joint needs arm.joint1.encoder_enabled: true");
  }
  auto joint_angles = [&](const ArmState& st) {
    return Eigen::Vector2d(encoder1.Angle(st.encoder1_counts), encoder2.Angle(st.encoder2_counts));
  };
  const Eigen::Vector2d q_hold = joint_angles(initial);
  control::ActiveLaw previous_law = supervisor.law();
  std::int64_t last_frame = -1;
  // theta1 starts from the inverse kinematics of the programmed start (the beam is on the sensor)
  theta1.Anchor(program.start_W(), Eigen::Vector2d::Zero(), encoder2.Angle(initial.encoder2_counts));
  theta2_reader.Reset(initial.encoder2_counts);

  std::size_t next_impulse = 0;
  std::vector<const Disturbance*> impulses;
  for (const auto& d : s.disturbances) {
    if (d.type == "impulse") impulses.push_back(&d);
  }
  std::sort(impulses.begin(), impulses.end(), [](auto* a, auto* b) { return a->time_s < b->time_s; });
  for (const auto& d : s.disturbances) {
    result.events.push_back({d.time_s, "disturbance", d.type + " in the " + d.frame + " frame"});
  }

  const std::int64_t ticks = static_cast<std::int64_t>(std::llround(s.duration_s / s.control_period_s));
  bool beam_was_on = true;
  Eigen::Vector2d qd_sent = Eigen::Vector2d::Zero();    // to the drives
  Eigen::Vector2d qd_motion = Eigen::Vector2d::Zero();  // the same without the dither
  result.samples.reserve(static_cast<std::size_t>(ticks / s.log_decimate + 1));
  const std::int64_t progress_every = std::max<std::int64_t>(1, ticks / 20);

  for (std::int64_t n = 0; n < ticks; ++n) {
    const double t = static_cast<double>(n) * s.control_period_s;
    const auto control_start = Clock::now();

    // sense: the newest finished measurement
    const TimedMeasurement* m = sensor->Poll(t);
    const bool fresh = m && m->index != last_frame;
    if (m) last_frame = m->index;
    const bool valid = m && m->measurement.found();
    const Eigen::Vector2d offset_T = valid ? Eigen::Vector2d(m->measurement.x_m, m->measurement.y_m)
                                           : Eigen::Vector2d::Zero();
    const ArmState state = plant.State();
    const guidance::BeamCommand cmd = program.Sample(t);
    // theta2: the coarse count's centre, or read between its edges with the
    // speed sent over the last tick (control::EncoderInterpolator)
    const double theta2_meas = s.theta2_interpolation
                                   ? theta2_reader.Update(state.encoder2_counts, qd_sent[1], s.control_period_s)
                                   : encoder2.Angle(state.encoder2_counts);

    // decide
    Eigen::Vector2d qd = Eigen::Vector2d::Zero();  // the active law's motion command
    Eigen::Vector2d dither = Eigen::Vector2d::Zero();  // the follower's stiction dither, added after the blend
    if (endpoint_mode) {
      supervisor.Update(t, valid);
      if (valid && fresh) theta1.Anchor(manipulator.landing_W(), offset_T, theta2_meas);
      const control::ActiveLaw law = supervisor.law();
      if (law != previous_law) {
        // bumpless: the new law continues from the motion that was sent
        follower.Reset();
        follower.SetPreviousOutput(qd_motion);
        joint.SetPreviousOutput(qd_motion);
        previous_law = law;
      }
      if (law == control::ActiveLaw::kEndpoint) {
        control::EndpointFollower::Input in;
        in.offset_T_m = offset_T;
        in.offset_valid = valid;
        in.encoder2_count = state.encoder2_counts;
        in.beam_velocity_T_m_s = control::WorldToTool(theta1.theta1_rad() + theta2_meas, cmd.v_W);
        const control::EndpointFollower::Output out = follower.Step(in);
        dither = out.dither_rad_s;
        qd = out.qd_ref_rad_s - dither;
      } else if (law == control::ActiveLaw::kFallback) {
        qd = joint.MoveTo(cmd.target_W, {theta1.theta1_rad(), theta2_meas}).qd_ref_rad_s;  // Eq. (2)
      }
      qd_motion = supervisor.Blend(t, qd);
      qd_sent = qd_motion + dither;
      theta1.Propagate(qd_motion[0], s.control_period_s);
    } else {
      const Eigen::Vector2d q_meas = joint_angles(state);
      qd = s.joint_task == "hold" ? joint.Hold(q_hold, q_meas).qd_ref_rad_s
                                  : joint.Track(cmd.p_W, cmd.v_W, q_meas).qd_ref_rad_s;
      qd_sent = qd_motion = qd;
    }
    if (cmd.beam_on != beam_was_on) {
      result.events.push_back({t, cmd.beam_on ? "beam_on" : "beam_off", cmd.interrupted ? "interruption" : "program"});
      beam_was_on = cmd.beam_on;
    }
    const auto control_end = Clock::now();
    timing.control_s += Seconds(control_start, control_end);

    // log the tick (true offset computed as if the beam were on)
    if (n % s.log_decimate == 0) {
      guidance::BeamRay ray = manipulator.ray();
      ray.on = true;
      const BeamHit truth = IntersectBeam(ray, state.X_WT, detector_geometry);
      LoopSample row;
      row.t_s = t;
      row.mode = endpoint_mode ? static_cast<int>(supervisor.mode()) : -1;
      row.true_x_m = truth.x_D_m;
      row.true_y_m = truth.y_D_m;
      row.beam_on = cmd.beam_on;
      row.meas_found = valid;
      row.meas_status = m ? static_cast<int>(m->measurement.status) : static_cast<int>(vision::SpotStatus::kNoSpot);
      row.meas_x_m = offset_T.x();
      row.meas_y_m = offset_T.y();
      row.q1_rad = state.q_rad[0];
      row.q2_rad = state.q_rad[1];
      row.qd1_ref_rad_s = qd_sent[0];
      row.qd2_ref_rad_s = qd_sent[1];
      row.qd1_dither_rad_s = dither[0];
      row.qd2_dither_rad_s = dither[1];
      row.encoder2 = state.encoder2_counts;
      row.theta1_est_rad = theta1.theta1_rad();
      const Eigen::Vector2d landing = manipulator.landing_W();
      row.beam_x_m = landing.x();
      row.beam_y_m = landing.y();
      row.cmd_x_m = cmd.p_W.x();
      row.cmd_y_m = cmd.p_W.y();
      row.tip_x_m = state.X_WT.translation().x();
      row.tip_y_m = state.X_WT.translation().y();
      row.target_x_m = cmd.target_W.x();
      row.target_y_m = cmd.target_W.y();
      row.deflection_m = state.tip_deflection_m;
      result.samples.push_back(row);
    }
    const auto log_end = Clock::now();
    timing.logging_s += Seconds(control_end, log_end);

    // actuate: the plant integrates its fine steps; the beam and the sensor follow each one
    plant.SetJointSpeedReference(qd_sent[0], qd_sent[1]);
    double physics = 0.0;
    for (int k = 0; k < steps_per_tick; ++k) {
      const double t_step = t + k * h;
      while (next_impulse < impulses.size() && impulses[next_impulse]->time_s < t_step + h) {
        const Disturbance& d = *impulses[next_impulse++];
        plant.ApplyTipImpulse(Vec(d.impulse_n_s), FrameOf(d.frame));
      }
      const guidance::BeamRay ray = manipulator.Step(h, program.Sample(t_step));
      const auto p0 = Clock::now();
      plant.Step();
      const ArmState after = plant.State();
      physics += Seconds(p0, Clock::now());
      if (record) {
        context.q1_rad = after.q_rad[0];
        context.q2_rad = after.q_rad[1];
        context.beam_x_m = manipulator.landing_W().x();
        context.beam_y_m = manipulator.landing_W().y();
        context.mode = endpoint_mode ? control::ToString(supervisor.mode()) : "joint";
      }
      sensor->OnPhysicsStep(t_step + h, h, IntersectBeam(ray, after.X_WT, detector_geometry));
    }
    timing.physics_s += physics;
    if (progress && n % progress_every == 0) progress(static_cast<double>(n) / ticks);
  }

  for (const auto& e : supervisor.events()) {
    result.events.push_back({e.time_s, "mode",
                             std::string(control::ToString(e.from)) + " -> " + control::ToString(e.to) + ": " + e.reason,
                             static_cast<int>(e.from), static_cast<int>(e.to)});
  }
  std::stable_sort(result.events.begin(), result.events.end(),
                   [](const LoopEvent& a, const LoopEvent& b) { return a.time_s < b.time_s; });
  timing.render_s = sensor->timing().render_s;
  timing.detect_s = sensor->timing().detect_s;
  timing.frames = sensor->timing().frames;
  timing.simulated_s = ticks * s.control_period_s;
  timing.wall_s = Seconds(wall_start, Clock::now());
  if (progress) progress(1.0);
  return result;
}

}  // namespace beamguide::sim
