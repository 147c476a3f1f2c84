// EndpointFollower: the paper's tool-frame resolved-motion-rate law (Eq. 1).
//
// Input: the measured beam offset e_T (the spot relative to the tool point,
// expressed in the tool frame T, metres), the coarse joint-2 encoder count, and
// optionally the beam velocity announced by the guidance system (rotated into
// T by the caller). Per tool axis i in {x, y}:
//
//   v_i = kp_i e_i + ki_i integral(e_i) + kff v_beam_i           (tool-point velocity in T)
//   qd  = Eq. (1)(s2, c2) v                                       (s2, c2 from the encoder LUT)
//
// With ki = kff = 0 this is the 1987 law: a proportional follower whose steady
// lag behind a beam moving at speed v is v / kp. Integral action or the
// feed-forward remove that lag.
//
// Flexible axis: deflection feedback. The sensor sits at the tip of a lightly
// damped link driven at its hub (a non-collocated pair). With the hub velocity
// v as input, the tip deflection d obeys d'' + 2 z w d' + w^2 d = -v', and the
// proportional term alone feeds -kp d' back: it REMOVES damping (unstable for
// kp > ~2 z w, 3.5 /s on the koren1987 arm). Commanding v = +g d instead (the
// hub moves WITH the tip's deflection) adds damping g. d is not measured, but
// the tip offset is, and the hub's own motion is known from what we commanded:
//   d_hat = HP( integral(v_beam - v_hub_model) dt - e )
// where v_hub_model is the commanded tool velocity J_T qd through the velocity
// loop's lag, and the high-pass (deflection_highpass_hz, below the mode)
// removes the drift of that open-loop integral (backlash, speed error, the
// beam's unannounced motion). It is second order on purpose: when the link
// stands still in the backlash while the law commands a constant speed v, the
// integral ramps, and a first-order high-pass would turn that ramp into a
// constant d_hat = -v / w_c that cancels the proportional term (the arm stalls
// short of the beam); a second-order one rejects the ramp too. With
// backlash_model_m > 0 the model passes the commanded (motor-side) motion
// through a play operator of that width, so motor travel inside the dead band
// is not mistaken for link motion. A low-pass (deflection_lowpass_hz) keeps the
// higher modes and pixel noise out. Then
//   v_i += damping_gain_i d_hat_i,
// which gives the closed-loop mode a damping of about 2 z w + g - kp. A
// one-mode model (6 Hz, z = 0.047, 1.6 ms sensing delay) settles an impulse into
// 0.12 mm in 0.21 s with kp = 20, g = 40 against 1.14 s with the joints held.
//
// That "hub-model" estimator trusts the hub to do what was commanded. Backlash
// breaks that trust at low speed (the motor crosses the dead band while the
// link stands still) and the drifting estimate then pushes the wrong way. The
// default "bandpass" estimator needs no hub model: near the mode the tip error
// is the deflection (the hub hardly moves at 6 Hz), so
//   d_hat = -BP(e),  BP a unity-gain band-pass at mode_hz with quality bandpass_q,
// and at low frequency, where backlash and friction live, the law is plain
// P + I. Near the mode the command is (kp - g) e: the joint moves with the tip
// error, not against it. Near theta2 = 0 / pi the inverse is replaced
// by damped least squares (control/damped_inverse.h) and `near_singular` is set.
// The integrator stops while the output is limited (anti-windup), and, with
// integral_deadband_m > 0, integrates only the part of the error outside the
// dead band: with backlash and Coulomb friction in the joint an integrator
// that never rests drives a stick-slip limit cycle ("hunting").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "control/biquad.h"
#include "control/damped_inverse.h"
#include "control/encoder.h"
#include "control/joint_limits.h"
#include "control/kinematics.h"
#include "control/trig_table.h"

namespace beamguide::control {

class EndpointFollower {
 public:
  struct Params {
    TwoLinkGeometry geometry;        // the controller's nominal model
    Encoder::Params encoder2;        // joint-2 encoder (512 counts in the paper)
    bool use_lookup_table = true;    // false: std::sin / std::cos of the count angle
    double period_s = 0.0008;        // control cycle (the paper's 0.8 ms)
    double kp_x_per_s = 30.0;        // proportional gain along link 2 (stiff axis)
    double kp_y_per_s = 30.0;        // proportional gain across link 2 (flexible axis)
    double ki_x_per_s2 = 0.0;        // integral gains
    double ki_y_per_s2 = 0.0;
    double feedforward_gain = 0.0;   // 0: no feed-forward of the beam velocity, 1: full
    double max_integral_m_s = 0.25;  // clamp on each integral term's contribution (m/s)
    double integral_deadband_m = 0.0;  // errors inside +-this are not integrated (stops stick-slip hunting)
    double damping_gain_x_per_s = 0.0;   // deflection feedback g (0: the paper's law)
    double damping_gain_y_per_s = 0.0;
    double deflection_highpass_hz = 1.0;
    double deflection_lowpass_hz = 30.0;
    double hub_lag_s = 0.003;            // model of the joint velocity loop's time constant
    std::string deflection_estimator = "bandpass";  // "bandpass" or "hub-model" (see above)
    double mode_hz = 6.0;                // band-pass centre: the link's first mode
    double bandpass_q = 1.0;
    double backlash_model_m = 0.0;       // hub-model: joint-2 dead band seen at the tip (m)
    JointLimits limits;
    SingularityParams singularity;

    template <class V>
    void VisitFields(V& v) {
      v.Child("geometry", geometry);
      v.Child("encoder2", encoder2);
      v("use_lookup_table", use_lookup_table);
      v("period_s", period_s);
      v("kp_x_per_s", kp_x_per_s);
      v("kp_y_per_s", kp_y_per_s);
      v("ki_x_per_s2", ki_x_per_s2);
      v("ki_y_per_s2", ki_y_per_s2);
      v("feedforward_gain", feedforward_gain);
      v("max_integral_m_s", max_integral_m_s);
      v("integral_deadband_m", integral_deadband_m);
      v("damping_gain_x_per_s", damping_gain_x_per_s);
      v("damping_gain_y_per_s", damping_gain_y_per_s);
      v("deflection_highpass_hz", deflection_highpass_hz);
      v("deflection_lowpass_hz", deflection_lowpass_hz);
      v("hub_lag_s", hub_lag_s);
      v("deflection_estimator", deflection_estimator);
      v("mode_hz", mode_hz);
      v("bandpass_q", bandpass_q);
      v("backlash_model_m", backlash_model_m);
      v.Child("limits", limits);
      v.Child("singularity", singularity);
    }
    void Validate() const;
  };

  struct Input {
    Eigen::Vector2d offset_T_m = Eigen::Vector2d::Zero();  // spot minus tool point, in T
    bool offset_valid = true;            // false: hold the integral, use zero error
    std::int64_t encoder2_count = 0;
    Eigen::Vector2d beam_velocity_T_m_s = Eigen::Vector2d::Zero();  // announced, rotated into T
  };

  struct Output {
    Eigen::Vector2d qd_ref_rad_s = Eigen::Vector2d::Zero();
    Eigen::Vector2d v_T_m_s = Eigen::Vector2d::Zero();  // commanded tool velocity before limits
    Eigen::Vector2d deflection_T_m = Eigen::Vector2d::Zero();  // d_hat (filtered)
    bool near_singular = false;
    bool speed_limited = false;
    bool accel_limited = false;
  };

  explicit EndpointFollower(const Params& params);

  Output Step(const Input& input);
  void Reset();
  // Bumpless transfer: start from the speed the previous law was sending.
  void SetPreviousOutput(const Eigen::Vector2d& qd_rad_s) { previous_qd_ = qd_rad_s; }
  const Params& params() const { return params_; }
  Eigen::Vector2d integral_m() const { return integral_m_; }

 private:
  Params params_;
  Encoder encoder2_;
  TrigTable table_;
  Eigen::Vector2d integral_m_ = Eigen::Vector2d::Zero();  // integral of e, m*s
  Eigen::Vector2d previous_qd_ = Eigen::Vector2d::Zero();
  // deflection estimator state
  Eigen::Vector2d hub_velocity_model_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d hub_minus_beam_m_ = Eigen::Vector2d::Zero();  // link-side hub minus beam
  Eigen::Vector2d motor_side_m_ = Eigen::Vector2d::Zero();      // motor-side hub (before the play)
  Eigen::Vector2d link_side_m_ = Eigen::Vector2d::Zero();       // after the backlash play
  Eigen::Vector2d beam_m_ = Eigen::Vector2d::Zero();            // integral of the beam velocity
  Biquad highpass_x_, highpass_y_;
  Eigen::Vector2d deflection_ = Eigen::Vector2d::Zero();
  bool estimator_started_ = false;
  Biquad bandpass_x_, bandpass_y_;
};

}  // namespace beamguide::control
