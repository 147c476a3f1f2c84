#include "control/endpoint_follower.h"

#include <algorithm>
#include <cmath>

namespace beamguide::control {

void EndpointFollower::Params::Validate() const {
  geometry.Validate();
  encoder2.Validate();
  RequirePositive(period_s, "follower.period_s");
  RequireNonNegative(kp_x_per_s, "follower.kp_x_per_s");
  RequireNonNegative(kp_y_per_s, "follower.kp_y_per_s");
  RequireNonNegative(ki_x_per_s2, "follower.ki_x_per_s2");
  RequireNonNegative(ki_y_per_s2, "follower.ki_y_per_s2");
  RequireInRange(feedforward_gain, 0.0, 2.0, "follower.feedforward_gain");
  RequirePositive(max_integral_m_s, "follower.max_integral_m_s");
  RequireNonNegative(integral_deadband_m, "follower.integral_deadband_m");
  RequireNonNegative(damping_gain_x_per_s, "follower.damping_gain_x_per_s");
  RequireNonNegative(damping_gain_y_per_s, "follower.damping_gain_y_per_s");
  RequirePositive(deflection_highpass_hz, "follower.deflection_highpass_hz");
  RequirePositive(deflection_lowpass_hz, "follower.deflection_lowpass_hz");
  RequireNonNegative(hub_lag_s, "follower.hub_lag_s");
  if (deflection_estimator != "bandpass" && deflection_estimator != "hub-model") {
    throw ConfigError("follower.deflection_estimator must be bandpass or hub-model (got '" + deflection_estimator + "')");
  }
  RequireInRange(mode_hz, 1e-3, 0.45 / period_s, "follower.mode_hz");
  RequirePositive(bandpass_q, "follower.bandpass_q");
  RequireNonNegative(backlash_model_m, "follower.backlash_model_m");
  limits.Validate();
  singularity.Validate();
}

EndpointFollower::EndpointFollower(const Params& params)
    : params_(params), encoder2_((params.Validate(), params.encoder2)), table_(params.encoder2.counts_per_rev) {
  Reset();
}

void EndpointFollower::Reset() {
  integral_m_.setZero();
  previous_qd_.setZero();
  hub_velocity_model_.setZero();
  hub_minus_beam_m_.setZero();
  motor_side_m_.setZero();
  link_side_m_.setZero();
  beam_m_.setZero();
  highpass_x_ = Biquad::HighPass(params_.deflection_highpass_hz, M_SQRT1_2, params_.period_s);
  highpass_y_ = highpass_x_;
  deflection_.setZero();
  estimator_started_ = false;
  bandpass_x_ = Biquad::BandPass(params_.mode_hz, params_.bandpass_q, params_.period_s);
  bandpass_y_ = bandpass_x_;
}

EndpointFollower::Output EndpointFollower::Step(const Input& in) {
  const Params& p = params_;
  const Eigen::Vector2d e = in.offset_valid ? in.offset_T_m : Eigen::Vector2d::Zero();

  // tool-frame law, per axis
  const Eigen::Vector2d kp(p.kp_x_per_s, p.kp_y_per_s);
  const Eigen::Vector2d ki(p.ki_x_per_s2, p.ki_y_per_s2);
  Eigen::Vector2d integral_term = ki.cwiseProduct(integral_m_);
  Output out;
  out.v_T_m_s = kp.cwiseProduct(e) + integral_term + p.feedforward_gain * in.beam_velocity_T_m_s;

  // deflection estimate d_hat = LP(HP(integral(v_beam - v_hub) - e)), see the header
  const Eigen::Vector2d g(p.damping_gain_x_per_s, p.damping_gain_y_per_s);
  if (in.offset_valid && p.deflection_estimator == "bandpass") {
    deflection_ = {-bandpass_x_.Step(e.x()), -bandpass_y_.Step(e.y())};
  } else if (in.offset_valid) {
    Eigen::Vector2d raw = -hub_minus_beam_m_ - e;
    if (!estimator_started_) {
      // start the integral so that the first raw sample is zero (no step into the filter)
      beam_m_ = e;  // so that link_side - beam = -e at the start
      raw.setZero();
      estimator_started_ = true;
    }
    const Eigen::Vector2d highpassed(highpass_x_.Step(raw.x()), highpass_y_.Step(raw.y()));
    const double b_lp = 1.0 - std::exp(-2.0 * M_PI * p.deflection_lowpass_hz * p.period_s);
    deflection_ += b_lp * (highpassed - deflection_);
  }
  out.deflection_T_m = deflection_;
  out.v_T_m_s += g.cwiseProduct(deflection_);

  // sin, cos of theta2 from the coarse encoder: LUT (the paper) or libm
  double s2, c2;
  if (p.use_lookup_table) {
    s2 = table_.Sin(in.encoder2_count);
    c2 = table_.Cos(in.encoder2_count);
  } else {
    const double theta2 = encoder2_.Angle(in.encoder2_count);
    s2 = std::sin(theta2);
    c2 = std::cos(theta2);
  }

  // Eq. (1), or damped least squares near the singularity
  Eigen::Vector2d qd;
  const double lambda2 = DampingSquared(p.singularity, s2);
  if (lambda2 == 0.0) {
    qd = Eq1ToolRateToJointRate(p.geometry, s2, c2, out.v_T_m_s);
  } else {
    Eigen::Matrix2d j_t;
    j_t << p.geometry.link1_length_m * s2, 0.0,  //
        p.geometry.link2_length_m + p.geometry.link1_length_m * c2, p.geometry.link2_length_m;
    qd = DampedLeastSquares(j_t, lambda2, out.v_T_m_s);
    out.near_singular = true;
  }

  const LimitResult limited = ApplyJointLimits(p.limits, qd, previous_qd_, p.period_s);
  out.qd_ref_rad_s = limited.qd_rad_s;
  out.speed_limited = limited.speed_limited;
  out.accel_limited = limited.accel_limited;
  previous_qd_ = out.qd_ref_rad_s;

  // hub motion model: the tool velocity the limited joint rates command,
  // through the velocity loop's lag, relative to the announced beam velocity
  const Eigen::Vector2d v_cmd_T(p.geometry.link1_length_m * s2 * out.qd_ref_rad_s[0],
                                (p.geometry.link2_length_m + p.geometry.link1_length_m * c2) * out.qd_ref_rad_s[0] +
                                    p.geometry.link2_length_m * out.qd_ref_rad_s[1]);
  const double b_hub = p.hub_lag_s > 0.0 ? 1.0 - std::exp(-p.period_s / p.hub_lag_s) : 1.0;
  hub_velocity_model_ += b_hub * (v_cmd_T - hub_velocity_model_);
  motor_side_m_ += hub_velocity_model_ * p.period_s;
  const double half_play = 0.5 * p.backlash_model_m;
  for (int i = 0; i < 2; ++i) {  // play operator: the link moves only when pushed at an edge
    link_side_m_[i] = std::clamp(link_side_m_[i], motor_side_m_[i] - half_play, motor_side_m_[i] + half_play);
  }
  beam_m_ += in.beam_velocity_T_m_s * p.period_s;
  hub_minus_beam_m_ = link_side_m_ - beam_m_;

  // integrate the error unless the output is limited (anti-windup)
  if (in.offset_valid && !limited.speed_limited && !limited.accel_limited) {
    const double d = p.integral_deadband_m;
    const Eigen::Vector2d outside(e.x() - std::clamp(e.x(), -d, d), e.y() - std::clamp(e.y(), -d, d));
    integral_m_ += outside * p.period_s;
    for (int i = 0; i < 2; ++i) {
      if (ki[i] > 0.0) {
        const double bound = p.max_integral_m_s / ki[i];
        integral_m_[i] = std::clamp(integral_m_[i], -bound, bound);
      } else {
        integral_m_[i] = 0.0;
      }
    }
  }
  return out;
}

}  // namespace beamguide::control
