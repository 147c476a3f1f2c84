#include "beamguide/control/joint_feedback.h"

#include <algorithm>
#include <cmath>

namespace beamguide::control {

void JointFeedbackController::Params::Validate() const {
  RequirePositive(kp_world_per_s, "joint_control.kp_world_per_s");
  RequirePositive(max_tool_speed_m_s, "joint_control.max_tool_speed_m_s");
  RequirePositive(max_tool_accel_m_s2, "joint_control.max_tool_accel_m_s2");
  RequirePositive(kq_hold_per_s, "joint_control.kq_hold_per_s");
  RequireNonNegative(arrive_tolerance_m, "joint_control.arrive_tolerance_m");
  limits.Validate();
  singularity.Validate();
}

JointFeedbackController::JointFeedbackController(const Params& params, const NominalModel& model)
    : params_(params), model_(model) {
  params_.Validate();
  model_.Validate();
}

JointFeedbackController::Output JointFeedbackController::Limit(Output out, const Eigen::Vector2d& qd) {
  const LimitResult limited = ApplyJointLimits(params_.limits, qd, previous_qd_, model_.period_s);
  out.qd_ref_rad_s = limited.qd_rad_s;
  out.speed_limited = limited.speed_limited || limited.accel_limited;
  previous_qd_ = out.qd_ref_rad_s;
  return out;
}

JointFeedbackController::Output JointFeedbackController::MoveTo(const Eigen::Vector2d& target_W,
                                                                const Eigen::Vector2d& q_meas) {
  const Params& p = params_;
  Output out;
  const Eigen::Vector2d error = target_W - ForwardKinematics(model_.geometry, q_meas);
  out.distance_m = error.norm();
  // speed: proportional near the target, capped by the cruise speed and by
  // the speed from which the arm can still stop in the remaining distance
  const double speed = out.distance_m <= p.arrive_tolerance_m
                           ? 0.0
                           : std::min({p.kp_world_per_s * out.distance_m, p.max_tool_speed_m_s,
                                       std::sqrt(2.0 * p.max_tool_accel_m_s2 * out.distance_m)});
  out.v_W_m_s = out.distance_m > 0.0 ? Eigen::Vector2d(error * (speed / out.distance_m)) : Eigen::Vector2d::Zero();
  return Resolve(out, q_meas);
}

JointFeedbackController::Output JointFeedbackController::Track(const Eigen::Vector2d& p_ref_W,
                                                               const Eigen::Vector2d& v_ref_W,
                                                               const Eigen::Vector2d& q_meas) {
  const Params& p = params_;
  Output out;
  const Eigen::Vector2d error = p_ref_W - ForwardKinematics(model_.geometry, q_meas);
  out.distance_m = error.norm();
  Eigen::Vector2d correction = p.kp_world_per_s * error;
  if (correction.norm() > p.max_tool_speed_m_s) correction *= p.max_tool_speed_m_s / correction.norm();
  out.v_W_m_s = v_ref_W + correction;
  return Resolve(out, q_meas);
}

JointFeedbackController::Output JointFeedbackController::Resolve(Output out, const Eigen::Vector2d& q_meas) {
  const Params& p = params_;
  Eigen::Vector2d qd;
  const double lambda2 = DampingSquared(p.singularity, std::sin(q_meas[1]));
  if (lambda2 == 0.0) {
    qd = Eq2WorldRateToJointRate(model_.geometry, q_meas, out.v_W_m_s);  // Eq. (2)
  } else {
    qd = DampedLeastSquares(JacobianWorld(model_.geometry, q_meas), lambda2, out.v_W_m_s);
    out.near_singular = true;
  }
  return Limit(out, qd);
}

JointFeedbackController::Output JointFeedbackController::Hold(const Eigen::Vector2d& q_ref,
                                                              const Eigen::Vector2d& q_meas) {
  Output out;
  return Limit(out, params_.kq_hold_per_s * (q_ref - q_meas));
}

}  // namespace beamguide::control
