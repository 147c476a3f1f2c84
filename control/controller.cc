#include "beamguide/control/controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/control/sincos_table.h"

namespace beamguide::control {

void Controller::Params::Validate() const {
  if (mode != "endpoint" && mode != "joint") {
    throw ConfigError("controller.mode must be endpoint or joint (got '" + mode + "')");
  }
  if (joint_task != "path" && joint_task != "hold") {
    throw ConfigError("controller.joint_task must be path or hold (got '" + joint_task + "')");
  }
  follower.Validate();
  joint.Validate();
  supervisor.Validate();
  reacquisition.Validate();
  gate.Validate();
  resonance_estimate.Validate();
  self_test.Validate();
  if (self_test.enabled && mode == "joint") throw ConfigError("controller.self_test is for endpoint mode");
  if (resonance_estimate.feedforward_ratio > 0.0 && !(follower.feedforward_gain > 0.0)) {
    throw ConfigError("controller.resonance_estimate.feedforward_ratio > 0 places the feed-forward's model, but "
                      "follower.feedforward_gain is 0 (no feed-forward)");
  }
  if (resonance_estimate.schedule_ratio > 0.0 && !(follower.schedule_design_resonance_hz > 0.0)) {
    throw ConfigError("controller.resonance_estimate.schedule_ratio > 0 needs the follower's frequency scaling "
                      "(follower.schedule_design_resonance_hz > 0)");
  }
}

namespace {

// a constant, not std::nan(""), which parses its string at every call (every tick here)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// three frames of the sensor, but never less than two control ticks
double StaleAfter(const SensorGateParams& g, const SensorModel& sensor, const NominalModel& model) {
  if (g.stale_after_s > 0.0) return g.stale_after_s;
  return std::max(3.0 * sensor.frame_period_s + sensor.latency_s, 2.0 * model.period_s);
}

// the most the joint-2 count can change in one tick at the speed limit, plus the slack
std::int64_t MaxEncoder2Step(const Controller::Params& p, const NominalModel& model) {
  const Encoder e(model.encoder2);
  const double per_tick_rad = p.follower.limits.max_speed2_rad_s * model.period_s;
  return static_cast<std::int64_t>(std::ceil(per_tick_rad / e.rad_per_count())) + p.gate.encoder2_slack_counts;
}

}  // namespace

Controller::Controller(const Params& params, const NominalModel& model, const SensorModel& sensor)
    : params_((params.Validate(), params)),
      model_(model),
      mode_(params.control_mode()),
      follower_(params.follower, model),
      joint_(params.joint, model),
      supervisor_(params.supervisor),
      recovery_(params.reacquisition, sensor),
      theta1_(model.geometry),
      resonance_(params.resonance_estimate, model.period_s),
      self_test_(params.self_test, model.period_s),
      law_resonance_hz_(params.follower.schedule_resonance_hz),
      encoder1_(model.encoder1),
      encoder2_(model.encoder2),
      theta2_reader_(encoder2_),
      gate_(params.gate, StaleAfter(params.gate, sensor, model)),
      encoder2_gate_(MaxEncoder2Step(params, model), params.gate.encoder2_max_held_ticks),
      previous_law_(supervisor_.law()) {
  // what the estimate may make the follower run must be something the control
  // cycle can run: said now, not mid-run
  const ResonanceEstimator::Params& r = params_.resonance_estimate;
  auto require_runnable = [&](const EndpointFollower::Params& reached, const std::string& what) {
    try {
      reached.ValidateFor(model.period_s);
    } catch (const ConfigError& e) {
      throw ConfigError("controller.resonance_estimate: " + what + " cannot run: " + e.what());
    }
  };
  if (mode_ == ControlMode::kEndpoint && r.feedforward_ratio > 0.0) {
    EndpointFollower::Params reached = params_.follower;
    reached.feedforward_inverse_mode_hz = r.feedforward_ratio * std::max(r.max_hz, params_.self_test.max_hz);
    require_runnable(reached, "the model inverse feedforward_ratio may place");
  }
  if (mode_ == ControlMode::kEndpoint && r.schedule_ratio > 0.0) {
    for (const double hz : {r.law_min_hz, r.law_max_hz}) {
      EndpointFollower::Params reached = params_.follower;
      reached.schedule_resonance_hz = hz;
      require_runnable(reached, "the law at " + FormatValue(hz) + " Hz (law_min_hz / law_max_hz)");
    }
  }
}

void Controller::Start(std::int64_t encoder1_count, std::int64_t encoder2_count, const Eigen::Vector2d& start_W) {
  q_hold_ = {encoder1_.Angle(encoder1_count), encoder2_.Angle(encoder2_count)};
  theta1_.Anchor(start_W, Eigen::Vector2d::Zero(), encoder2_.Angle(encoder2_count));
  theta2_reader_.Reset(encoder2_count);
  encoder2_gate_.Start(encoder2_count);
  encoder2_used_ = encoder2_count;
  sensor_started_ = false;
}

void Controller::Estimate(const Input& in) {
  if (mode_ == ControlMode::kJoint) {
    q_est_ = {encoder1_.Angle(in.encoder1_count), encoder2_.Angle(in.encoder2_count)};
    return;
  }
  // only believable readings go on (control/measurement_gate.h)
  encoder2_used_ = encoder2_gate_.Check(in.encoder2_count);
  gated_ = gate_.Check(in.time_s, in.detection_valid, in.detection_fresh, in.offset_T_m);
  // theta2 read between the coarse count's edges with the speed sent last tick
  q_est_[1] = params_.theta2_interpolation
                  ? theta2_reader_.Update(encoder2_used_, last_sent_[1], model_.period_s)
                  : encoder2_.Angle(encoder2_used_);
  // theta1 from the sighting (no joint-1 encoder)
  if (gated_.valid && gated_.fresh) {
    last_offset_T_m_ = gated_.offset_T_m;
    theta1_.Anchor(in.beam_W_m, gated_.offset_T_m, q_est_[1]);
    if (supervisor_.mode() == SupervisorMode::kTracking) {
      recovery_.ObserveTracking(in.time_s, in.beam_W_m);  // where it is seen is never needed then
    } else {
      const Eigen::Vector2d q(theta1_.theta1_rad(), q_est_[1]);
      const Eigen::Vector2d seen_W = ForwardKinematics(model_.geometry, q) + ToolToWorld(q.sum(), gated_.offset_T_m);
      recovery_.Observe(in.time_s, in.beam_W_m, seen_W);
    }
  }
  q_est_[0] = theta1_.theta1_rad();
  // the free ringing is read while the follower tracks (not the recovery's own
  // motion); the self-test reads its own, open loop
  const bool tracking = supervisor_.mode() == SupervisorMode::kTracking;
  if (self_test_.Tick(in.time_s, gated_.valid && tracking, gated_.offset_T_m, q_est_[1])) {
    resonance_.Record(self_test_.fit());
  }
  resonance_.Tick(in.time_s, gated_.valid && tracking && !self_test_.Active(), gated_.offset_T_m,
                  q_est_[1]);
  if (params_.resonance_estimate.schedule_ratio > 0.0 || params_.resonance_estimate.feedforward_ratio > 0.0) {
    ScheduleOnTheEstimate();
  }
  previewed_ = IsAnnounced(in.preview_W_m);
  if (previewed_) preview_.Push(in.preview_W_m, in.preview_s, model_.period_s);
}

void Controller::ScheduleOnTheEstimate() {
  // at most one fit ends in a tick: act on each new one once
  const int fits = resonance_.accepted() + resonance_.rejected();
  if (fits == fits_seen_) return;
  fits_seen_ = fits;
  const ResonanceEstimator::Params& p = params_.resonance_estimate;
  const ResonanceEstimator::Fit& fit = resonance_.last_fit();
  if (fit.accepted && p.feedforward_ratio > 0.0) follower_.PlaceFeedforwardInverse(p.feedforward_ratio * fit.resonance_hz);
  if (p.schedule_ratio <= 0.0) return;
  if (fit.accepted) {
    law_resonance_hz_ = std::clamp(p.schedule_ratio * fit.resonance_hz, p.law_min_hz, p.law_max_hz);
  } else if (fit.damping < 0.0 && fit.check_damping < 0.0) {
    // a ringing that grows over both windows (one that a second knock met
    // inside the window only looks so in one): back to the robust law
    law_resonance_hz_ = params_.follower.schedule_resonance_hz;
  } else {
    return;  // not believable: the law stays as it is
  }
  follower_.Reschedule(law_resonance_hz_);
}

void Controller::SteerOntoThePreview(const SinCos& theta12, EndpointFollower::Input& f) const {
  if (!previewed_ || !preview_.ready()) return;
  // onto the path shaped with the preview (control/preview_shaper.h): the
  // offset from the shaped path, and its velocity as the feed-forward
  f.offset_T_m -= WorldToTool(theta12, preview_.path_now_W_m() - preview_.shaped_W_m());
  f.beam_velocity_T_m_s = WorldToTool(theta12, preview_.shaped_v_W_m_s());
}

Controller::Output Controller::Decide(const Input& in) {
  return mode_ == ControlMode::kEndpoint ? DecideEndpoint(in) : DecideJoint(in);
}

Recovery::Announced Controller::AnnouncedOf(const Input& in) {
  Recovery::Announced a;
  a.target_W = in.target_W_m;
  a.segment = in.segment.announced ? &in.segment : nullptr;
  return a;
}

Controller::Output Controller::DecideEndpoint(const Input& in) {
  Output out;
  const double theta2 = q_est_[1];
  const Eigen::Vector2d q(theta1_.theta1_rad(), theta2);
  const Recovery::Announced announced = AnnouncedOf(in);
  // Until the sensor's first measurement arrives (its exposure and readout
  // latency after the start) nothing has been missed: the supervisor waits.
  if (in.detection_fresh) sensor_started_ = true;
  if (sensor_started_) supervisor_.Update(in.time_s, gated_.valid, gated_.valid && recovery_.ReadyToTrack(gated_.offset_T_m));
  // the tip in W only where the plan reads it (not while tracking: no trigonometry then)
  const Eigen::Vector2d tip_W =
      Recovering(supervisor_.mode()) ? ForwardKinematics(model_.geometry, q) : Eigen::Vector2d::Constant(kNaN);
  recovery_.Plan(in.time_s, announced, tip_W, supervisor_);
  // the active law; a new law continues from the motion that was sent
  const ActiveLaw law = supervisor_.law();
  // warm: the follower kept running beside the prediction (below) and the
  // beam kept moving as it expected; its integral and its feed-forward
  // filter then continue instead of starting from zero with the beam at
  // speed (a reset feed-forward steps through the inverse of the resonance)
  const SupervisorMode mode = supervisor_.mode();
  if (mode == SupervisorMode::kTracking) {
    warm_follower_ = true;
  } else if (mode == SupervisorMode::kHeadingToTarget || mode == SupervisorMode::kSearching ||
             mode == SupervisorMode::kSafeStop) {
    warm_follower_ = false;
  }
  if (law != previous_law_) {
    const bool into_prediction = law == ActiveLaw::kPredict && previous_law_ == ActiveLaw::kEndpoint;
    // a coast only for a beam lost near the tool point (a measurement that failed); one
    // that ran off the sensor needs the joint law's position feedback to be found again
    coasting_ = into_prediction && warm_follower_ && params_.reacquisition.coast_s > 0.0 &&
                recovery_.ReadyToTrackNear(last_offset_T_m_);
    gap_start_s_ = in.time_s;
    // the follower goes on through a coast and is not reset when the beam comes back
    // after a prediction; otherwise (a beam that ran off, its integral likely wound up)
    // it starts over
    const bool back_warm = law == ActiveLaw::kEndpoint && previous_law_ == ActiveLaw::kPredict && warm_follower_;
    if (!coasting_ && !back_warm) follower_.Reset();
    follower_.SetPreviousOutput(last_motion_);
    joint_.SetPreviousOutput(last_motion_);
    previous_law_ = law;
  }
  // the coast ends with its time, when the beam is expected to turn or change speed, or
  // when the last sighting (one after a failed re-acquisition) is no longer near the tool point
  if (coasting_ && mode == SupervisorMode::kPredicting &&
      (!recovery_.MayCoast(in.time_s, gap_start_s_, announced) || !recovery_.ReadyToTrackNear(last_offset_T_m_))) {
    coasting_ = false;
    joint_.SetPreviousOutput(last_motion_);
    supervisor_.RestartBlend();
  }
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();  // kStop: ramp to rest through the blend
  if (law == ActiveLaw::kEndpoint) {
    EndpointFollower::Input f;
    f.offset_T_m = gated_.offset_T_m;
    f.offset_valid = gated_.valid;
    f.encoder2_count = encoder2_used_;
    const SinCos t12 = TableSinCos(theta1_.theta1_rad() + theta2);
    // the announced beam velocity, or with none announced the one seen
    const Eigen::Vector2d v_beam_W =
        IsAnnounced(in.path_v_W_m_s) ? in.path_v_W_m_s : recovery_.BeamVelocity(in.time_s, announced);
    f.beam_velocity_T_m_s = WorldToTool(t12, v_beam_W);
    SteerOntoThePreview(t12, f);
    f.y_feedback = !self_test_.Active();
    f.test_speed_y_m_s = self_test_.SpeedAt(in.time_s);
    const EndpointFollower::Output step = follower_.Step(f);
    qd = step.qd_motion_rad_s;
    out.dither_rad_s = step.dither_rad_s;
  } else if (law == ActiveLaw::kFallback) {
    out.recovery_ref_W_m = recovery_.HeadingTarget(announced);
    qd = joint_.MoveTo(out.recovery_ref_W_m, q).qd_ref_rad_s;  // Eq. (2)
  } else if (law == ActiveLaw::kPredict || law == ActiveLaw::kSearch) {
    const BeamState ref = recovery_.Reference(in.time_s, announced, law, supervisor_.mode());
    out.recovery_ref_W_m = ref.p_W;
    if (law == ActiveLaw::kPredict && coasting_) {
      // Eq. (1) on the predicted velocity and the last offset seen (its share of
      // the motion, which on a curve is a few mm/s, kept), on the measurement
      // again once the beam is back
      EndpointFollower::Input f;
      f.offset_T_m = gated_.valid ? gated_.offset_T_m : last_offset_T_m_;
      f.offset_valid = true;
      f.integrate = gated_.valid;  // the held offset steers, it is not integrated
      f.encoder2_count = encoder2_used_;
      const SinCos t12 = TableSinCos(theta1_.theta1_rad() + theta2);
      f.beam_velocity_T_m_s = WorldToTool(t12, ref.v_W);
      SteerOntoThePreview(t12, f);
      const EndpointFollower::Output step = follower_.Step(f);
      qd = step.qd_motion_rad_s;
      out.dither_rad_s = step.dither_rad_s;
    } else {
      qd = joint_.Track(ref.p_W, ref.v_W, q).qd_ref_rad_s;  // Eq. (2) with the reference's velocity
    }
    if (law == ActiveLaw::kPredict && warm_follower_ && !coasting_) {
      // the follower runs beside it without a measurement (its integral
      // held) on the predicted beam velocity; its output is not used
      EndpointFollower::Input f;
      f.offset_valid = false;
      f.encoder2_count = encoder2_used_;
      const SinCos t12 = TableSinCos(theta1_.theta1_rad() + theta2);
      f.beam_velocity_T_m_s = WorldToTool(t12, ref.v_W);
      SteerOntoThePreview(t12, f);
      follower_.Step(f);
    }
  }
  out.qd_motion_rad_s = supervisor_.Blend(in.time_s, qd);
  out.mode = supervisor_.mode();
  // theta1 follows the joint-1 speed sent (it matters while the beam is lost)
  theta1_.Propagate(out.qd_motion_rad_s[0], model_.period_s);
  out.theta1_est_rad = theta1_.theta1_rad();
  out.theta2_est_rad = theta2;
  out.resonance_hz = resonance_.resonance_hz();
  out.resonance_fit_hz = resonance_.last_fit().resonance_hz;
  out.resonance_fit_accepted = resonance_.last_fit().accepted;
  out.law_resonance_hz = law_resonance_hz_;
  last_motion_ = out.qd_motion_rad_s;
  last_sent_ = out.qd_ref_rad_s();
  return out;
}

Controller::Output Controller::DecideJoint(const Input& in) {
  Output out;
  out.qd_motion_rad_s = params_.task() == JointTask::kHold
                            ? joint_.Hold(q_hold_, q_est_).qd_ref_rad_s
                            : joint_.Track(in.path_p_W_m, in.path_v_W_m_s, q_est_).qd_ref_rad_s;
  out.theta1_est_rad = q_est_[0];
  out.theta2_est_rad = q_est_[1];
  last_motion_ = last_sent_ = out.qd_motion_rad_s;
  return out;
}

}  // namespace beamguide::control
