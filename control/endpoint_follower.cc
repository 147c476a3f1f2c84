#include "beamguide/control/endpoint_follower.h"

#include <algorithm>
#include <cmath>


namespace beamguide::control {

void EndpointFollower::Params::Validate() const {
  RequireNonNegative(kp_x_per_s, "follower.kp_x_per_s");
  RequireNonNegative(kp_y_per_s, "follower.kp_y_per_s");
  RequireNonNegative(ki_x_per_s2, "follower.ki_x_per_s2");
  RequireNonNegative(ki_y_per_s2, "follower.ki_y_per_s2");
  RequireInRange(feedforward_gain, 0.0, 2.0, "follower.feedforward_gain");
  RequirePositive(max_integral_m_s, "follower.max_integral_m_s");
  RequireNonNegative(feedforward_inverse_mode_hz, "follower.feedforward_inverse_mode_hz");
  RequireInRange(feedforward_inverse_damping, 0.0, 2.0, "follower.feedforward_inverse_damping");
  RequirePositive(feedforward_inverse_rolloff_hz, "follower.feedforward_inverse_rolloff_hz");
  RequireNonNegative(damping_gain_x_per_s, "follower.damping_gain_x_per_s");
  RequireNonNegative(damping_gain_y_per_s, "follower.damping_gain_y_per_s");
  RequirePositive(mode_hz, "follower.mode_hz");
  RequirePositive(bandpass_q, "follower.bandpass_q");
  RequireNonNegative(schedule_design_resonance_hz, "follower.schedule_design_resonance_hz");
  RequireNonNegative(schedule_resonance_hz, "follower.schedule_resonance_hz");
  if ((schedule_design_resonance_hz > 0.0) != (schedule_resonance_hz > 0.0)) {
    throw ConfigError("follower.schedule_design_resonance_hz and follower.schedule_resonance_hz go together: both 0 "
                      "(no scaling) or both positive (got " + FormatValue(schedule_design_resonance_hz) + " and " +
                      FormatValue(schedule_resonance_hz) + ")");
  }
  RequireNonNegative(dither1_rad_s, "follower.dither1_rad_s");
  RequireNonNegative(dither2_rad_s, "follower.dither2_rad_s");
  RequirePositive(dither_hz, "follower.dither_hz");
  RequireNonNegative(dither_ramp_s, "follower.dither_ramp_s");
  limits.Validate();
  singularity.Validate();
}

namespace {

// `hz` must stay below `fraction` of the control rate 1 / period_s.
void RequireBelowRate(double hz, double fraction, double period_s, const char* key) {
  const double limit_hz = fraction / period_s;
  if (!(hz <= limit_hz)) {
    throw ConfigError(std::string(key) + " (" + FormatValue(hz) + " Hz) must be at most " + FormatValue(fraction) +
                      " / control_period_s = " + FormatValue(limit_hz) + " Hz (control_period_s " +
                      FormatValue(period_s) + " s)");
  }
}

}  // namespace

void EndpointFollower::Params::ValidateFor(double period_s) const {
  // the frequencies the law runs at, after the schedule
  const Params a = Scheduled();
  RequireBelowRate(feedforward_inverse_mode_hz, 0.2, period_s, "follower.feedforward_inverse_mode_hz");
  RequireBelowRate(feedforward_inverse_rolloff_hz, 0.45, period_s, "follower.feedforward_inverse_rolloff_hz");
  RequireBelowRate(a.mode_hz, 0.45, period_s, "follower.mode_hz (scheduled)");
  RequireBelowRate(dither_hz, 0.5, period_s, "follower.dither_hz");
}

double EndpointFollower::Params::ScheduleRatio() const {
  return schedule_design_resonance_hz > 0.0 ? schedule_resonance_hz / schedule_design_resonance_hz : 1.0;
}

EndpointFollower::Params EndpointFollower::Params::Scheduled() const {
  const double r = ScheduleRatio();
  Params a = *this;
  a.kp_y_per_s = r * kp_y_per_s;
  a.ki_y_per_s2 = r * r * ki_y_per_s2;
  a.damping_gain_y_per_s = r * damping_gain_y_per_s;
  a.mode_hz = r * mode_hz;
  a.schedule_design_resonance_hz = 0.0;
  a.schedule_resonance_hz = 0.0;
  return a;
}

EndpointFollower::EndpointFollower(const Params& params, const NominalModel& model)
    : params_((params.Validate(), model.Validate(), params.ValidateFor(model.period_s), params)),
      applied_(params.Scheduled()),
      inverse_mode_hz_(params.feedforward_inverse_mode_hz),
      model_(model),
      encoder2_(model.encoder2),
      table_(model.encoder2.counts_per_rev) {
  SetIntegralBounds();
  Reset();
}

void EndpointFollower::SetIntegralBounds() {
  // the integral's clamp, max_integral_m_s / ki per axis (unused where ki = 0)
  const double ki[2] = {applied_.ki_x_per_s2, applied_.ki_y_per_s2};
  for (int i = 0; i < 2; ++i) integral_bound_m_[i] = ki[i] > 0.0 ? applied_.max_integral_m_s / ki[i] : 0.0;
}

void EndpointFollower::Reschedule(double resonance_hz) {
  if (!(params_.schedule_design_resonance_hz > 0.0)) {
    throw ConfigError("follower: a law is rescheduled only with schedule_design_resonance_hz > 0");
  }
  Params p = params_;
  p.schedule_resonance_hz = resonance_hz;
  p.ValidateFor(model_.period_s);
  applied_ = p.Scheduled();
  applied_.feedforward_inverse_mode_hz = inverse_mode_hz_;  // the model stays where it was placed
  SetIntegralBounds();
  const Biquad bandpass = Biquad::BandPass(applied_.mode_hz, applied_.bandpass_q, model_.period_s);
  bandpass_x_.TakeCoefficients(bandpass);
  bandpass_y_.TakeCoefficients(bandpass);
}

void EndpointFollower::Reset() {
  integral_m_.setZero();
  previous_qd_.setZero();
  deflection_.setZero();
  tick_ = 0;
  dither_phase_ = SineOscillator(2.0 * M_PI * applied_.dither_hz * model_.period_s);
  bandpass_x_ = Biquad::BandPass(applied_.mode_hz, applied_.bandpass_q, model_.period_s);
  bandpass_y_ = bandpass_x_;
  feedforward_inverse_y_ = FeedforwardInverse();
}

Biquad EndpointFollower::FeedforwardInverse() const {
  if (!(applied_.feedforward_inverse_mode_hz > 0.0)) return Biquad();
  const double w = 2.0 * M_PI * applied_.feedforward_inverse_mode_hz;
  const double wf = 2.0 * M_PI * applied_.feedforward_inverse_rolloff_hz;
  return Biquad::Bilinear(1.0, 2.0 * applied_.feedforward_inverse_damping * w, w * w, w * w / (wf * wf),
                          2.0 * w * w / wf, w * w, applied_.feedforward_inverse_mode_hz, model_.period_s);
}

void EndpointFollower::PlaceFeedforwardInverse(double mode_hz) {
  RequirePositive(mode_hz, "follower.feedforward_inverse_mode_hz");
  Params p = params_;
  p.feedforward_inverse_mode_hz = mode_hz;
  p.Validate();
  p.ValidateFor(model_.period_s);
  inverse_mode_hz_ = mode_hz;
  applied_.feedforward_inverse_mode_hz = mode_hz;
  // placed in flight (the beam may be moving): the new model starts settled
  // at the feed-forward it is given now, not with the old one's state, which
  // would step the speed command
  feedforward_inverse_y_.TakeCoefficients(FeedforwardInverse());
  feedforward_inverse_y_.SettleAt(last_feedforward_y_m_s_);
}

EndpointFollower::Output EndpointFollower::Step(const Input& in) {
  const Params& p = applied_;
  const Eigen::Vector2d e = in.offset_valid ? in.offset_T_m : Eigen::Vector2d::Zero();

  // tool-frame law, per axis
  const Eigen::Vector2d kp(p.kp_x_per_s, p.kp_y_per_s);
  const Eigen::Vector2d ki(p.ki_x_per_s2, p.ki_y_per_s2);
  Eigen::Vector2d integral_term = ki.cwiseProduct(integral_m_);
  Output out;
  Eigen::Vector2d v_ff = p.feedforward_gain * in.beam_velocity_T_m_s;
  last_feedforward_y_m_s_ = v_ff.y();
  if (applied_.feedforward_inverse_mode_hz > 0.0) v_ff.y() = feedforward_inverse_y_.Step(v_ff.y());  // model-inverse shaping
  out.v_T_m_s = kp.cwiseProduct(e) + integral_term + v_ff;

  // deflection estimate d_hat = -BP(e) (see the header)
  // (no measurement: no deflection feedback either, rather than a stale one)
  if (in.offset_valid) {
    deflection_ = {-bandpass_x_.Step(e.x()), -bandpass_y_.Step(e.y())};
  } else {
    deflection_.setZero();
  }
  out.deflection_T_m = deflection_;
  out.v_T_m_s += Eigen::Vector2d(p.damping_gain_x_per_s, p.damping_gain_y_per_s).cwiseProduct(deflection_);
  if (!in.y_feedback) out.v_T_m_s.y() = v_ff.y();
  out.v_T_m_s.y() += in.test_speed_y_m_s;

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
    qd = Eq1ToolRateToJointRate(model_.geometry, s2, c2, out.v_T_m_s);
  } else {
    qd = DampedLeastSquares(JacobianTool(model_.geometry, s2, c2), lambda2, out.v_T_m_s);
    out.near_singular = true;
  }

  const LimitResult limited = ApplyJointLimits(p.limits, qd, previous_qd_, model_.period_s);
  out.qd_motion_rad_s = limited.qd_rad_s;
  out.speed_limited = limited.speed_limited;
  out.accel_limited = limited.accel_limited;
  previous_qd_ = out.qd_motion_rad_s;
  // the dither is not part of the motion the limits protect: the drive adds it
  const double elapsed_s = model_.period_s * static_cast<double>(tick_++);
  const double ramp = p.dither_ramp_s > 0.0 ? std::min(1.0, elapsed_s / p.dither_ramp_s) : 1.0;
  out.dither_rad_s = ramp * dither_phase_.Next() * Eigen::Vector2d(p.dither1_rad_s, p.dither2_rad_s);

  // integrate the error unless the output is limited (anti-windup)
  if (in.offset_valid && in.integrate && !limited.speed_limited && !limited.accel_limited) {
    integral_m_.x() += e.x() * model_.period_s;
    if (in.y_feedback) integral_m_.y() += e.y() * model_.period_s;
    for (int i = 0; i < 2; ++i) {
      integral_m_[i] = ki[i] > 0.0 ? std::clamp(integral_m_[i], -integral_bound_m_[i], integral_bound_m_[i]) : 0.0;
    }
  }
  return out;
}

std::complex<double> FollowerFeedbackResponse(const EndpointFollower::Params& p, double period_s, int axis,
                                              double frequency_hz) {
  const EndpointFollower::Params a = p.Scheduled();
  const double kp = axis == 0 ? a.kp_x_per_s : a.kp_y_per_s;
  const double ki = axis == 0 ? a.ki_x_per_s2 : a.ki_y_per_s2;
  const double g = axis == 0 ? a.damping_gain_x_per_s : a.damping_gain_y_per_s;
  const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * frequency_hz * period_s);  // z^-1
  const std::complex<double> bandpass = Biquad::BandPass(a.mode_hz, a.bandpass_q, period_s).Response(frequency_hz, period_s);
  return kp + ki * period_s * z1 / (1.0 - z1) - g * bandpass;
}

}  // namespace beamguide::control
