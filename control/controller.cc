#include "beamguide/control/controller.h"

#include "beamguide/common/errors.h"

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
}

Controller::Controller(const Params& params, const NominalModel& model)
    : params_((params.Validate(), params)),
      model_(model),
      mode_(params.control_mode()),
      follower_(params.follower, model),
      joint_(params.joint, model),
      supervisor_(params.supervisor),
      theta1_(model.geometry),
      encoder1_(model.encoder1),
      encoder2_(model.encoder2),
      theta2_reader_(encoder2_),
      previous_law_(supervisor_.law()) {}

void Controller::Start(std::int64_t encoder1_count, std::int64_t encoder2_count, const Eigen::Vector2d& start_W) {
  q_hold_ = {encoder1_.Angle(encoder1_count), encoder2_.Angle(encoder2_count)};
  theta1_.Anchor(start_W, Eigen::Vector2d::Zero(), encoder2_.Angle(encoder2_count));
  theta2_reader_.Reset(encoder2_count);
  sensor_started_ = false;
}

void Controller::Estimate(const Input& in) {
  if (mode_ == ControlMode::kJoint) {
    q_est_ = {encoder1_.Angle(in.encoder1_count), encoder2_.Angle(in.encoder2_count)};
    return;
  }
  // theta2 read between the coarse count's edges with the speed sent last tick
  q_est_[1] = params_.theta2_interpolation
                  ? theta2_reader_.Update(in.encoder2_count, last_sent_[1], model_.period_s)
                  : encoder2_.Angle(in.encoder2_count);
  // theta1 from the sighting (no joint-1 encoder)
  if (in.detection_valid && in.detection_fresh) theta1_.Anchor(in.beam_W_m, in.offset_T_m, q_est_[1]);
  q_est_[0] = theta1_.theta1_rad();
}

Controller::Output Controller::Decide(const Input& in) {
  return mode_ == ControlMode::kEndpoint ? DecideEndpoint(in) : DecideJoint(in);
}

Controller::Output Controller::DecideEndpoint(const Input& in) {
  Output out;
  const double theta2 = q_est_[1];
  // Until the sensor's first measurement arrives (its exposure and readout
  // latency after the start) nothing has been missed: the supervisor waits.
  if (in.detection_fresh) sensor_started_ = true;
  if (sensor_started_) supervisor_.Update(in.time_s, in.detection_valid);
  // the active law; a new law continues from the motion that was sent
  const ActiveLaw law = supervisor_.law();
  if (law != previous_law_) {
    follower_.Reset();
    follower_.SetPreviousOutput(last_motion_);
    joint_.SetPreviousOutput(last_motion_);
    previous_law_ = law;
  }
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();  // kStop: ramp to rest through the blend
  if (law == ActiveLaw::kEndpoint) {
    EndpointFollower::Input f;
    f.offset_T_m = in.offset_T_m;
    f.offset_valid = in.detection_valid;
    f.encoder2_count = in.encoder2_count;
    f.beam_velocity_T_m_s = WorldToTool(theta1_.theta1_rad() + theta2, in.path_v_W_m_s);
    const EndpointFollower::Output step = follower_.Step(f);
    qd = step.qd_motion_rad_s;
    out.dither_rad_s = step.dither_rad_s;
  } else if (law == ActiveLaw::kFallback) {
    qd = joint_.MoveTo(in.target_W_m, {theta1_.theta1_rad(), theta2}).qd_ref_rad_s;  // Eq. (2)
  }
  out.qd_motion_rad_s = supervisor_.Blend(in.time_s, qd);
  out.mode = supervisor_.mode();
  // theta1 follows the joint-1 speed sent (it matters while the beam is lost)
  theta1_.Propagate(out.qd_motion_rad_s[0], model_.period_s);
  out.theta1_est_rad = theta1_.theta1_rad();
  out.theta2_est_rad = theta2;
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
