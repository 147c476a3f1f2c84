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
// v prescribed, the tip deflection d obeys d'' + 2 z w d' + w^2 d = -v', so the
// proportional term feeds -kp d' back and removes damping; commanding v = +g d
// (the hub moves WITH the deflection) adds it. d is not measured, but near the
// mode the tip error is the deflection, so
//   d_hat = -BP(e),  BP a unity-gain band-pass at mode_hz with quality bandpass_q,
//   v_i  += damping_gain_i d_hat_i.
// Near the mode the command is (kp - g) e: the joint moves with the tip error,
// not against it; at low frequency, where backlash and friction live, the law
// stays plain P + I. Seen as a filter on e, kp - g BP(s) is a notch:
//   kp (s^2 + (w/Q)(1 - g/kp) s + w^2) / (s^2 + (w/Q) s + w^2),
// zeros of damping (1 - g/kp) / 2Q that cancel a resonance of that damping,
// poles of damping 1 / 2Q in their place. The gains are chosen on the arm's
// measured frequency response (`beamguide identify`, sim/loop/identify.h;
// FollowerFeedbackResponse below is this law's own response), see
// sim/loop/scenarios/endpoint_control.yaml and docs/flexible_axis.md.
//
// Frequency scaling (flexible axis). A heavier payload lowers the arm's
// resonance but leaves its shape (tool speed -> tip speed is 1 at low
// frequency, the same peak and damping): H'(s) = H(s / r). The feedback law
// C'(s) = r C(s / r) (kp_y, g_y and the band-pass centre times r, ki_y times
// r^2) then gives the same loop L'(s) = L(s / r), with the same margins, at
// any r. (The feed-forward inverse is a model of the plant, not part of the
// loop: it stays at the resonance it is given.) The gains are stated for a design resonance
// (schedule_design_resonance_hz, the arm they were tuned on) and applied at
// schedule_resonance_hz: r = the ratio. A law scaled to a resonance BELOW the
// plant's is safe (margins grow), above it is not, so a controller that does
// not know its payload is scaled to the lowest resonance it may meet.
//
// Dither: with the beam still, the drive's Coulomb friction sticks and the
// linear design does not apply. An optional zero-mean sine (dither1/2_rad_s at
// dither_hz, well above the modes, ramped in over dither_ramp_s so that its
// first half period does not step the motor) is added to each joint's speed reference
// after the limits and keeps the motor sliding. Its motor excursion,
// amplitude / (2 pi dither_hz), is best about the transmission's backlash
// width: smaller breaks stiction but leaves the link free in the dead band,
// and at 125 Hz the link does not follow it (0.2-0.6 um at the tip).
//
// Near theta2 = 0 / pi the inverse is replaced by damped least squares
// (control/damped_inverse.h) and `near_singular` is set. The integrator stops
// while the output is limited (anti-windup).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include "beamguide/control/biquad.h"
#include "beamguide/control/damped_inverse.h"
#include "beamguide/control/encoder.h"
#include "beamguide/control/joint_limits.h"
#include "beamguide/control/kinematics.h"
#include "beamguide/control/nominal_model.h"
#include "beamguide/control/sine_oscillator.h"
#include "beamguide/control/trig_table.h"

namespace beamguide::control {

class EndpointFollower {
 public:
  struct Params {
    bool use_lookup_table = true;    // false: std::sin / std::cos of the count angle
    double kp_x_per_s = 30.0;        // proportional gain along link 2 (stiff axis)
    double kp_y_per_s = 30.0;        // proportional gain across link 2 (flexible axis)
    double ki_x_per_s2 = 0.0;        // integral gains
    double ki_y_per_s2 = 0.0;
    double feedforward_gain = 0.0;   // 0: no feed-forward of the beam velocity, 1: full
    // Model-inverse shaping of the flexible axis' feed-forward (0 Hz: off):
    // the announced v_y goes through (s^2 + 2 z w s + w^2) / (w^2 (1 + s/w_f)^2),
    // the inverse of the arm's identified resonance (w, z) rolled off at w_f.
    double feedforward_inverse_mode_hz = 0.0;
    double feedforward_inverse_damping = 0.2;
    double feedforward_inverse_rolloff_hz = 20.0;
    double max_integral_m_s = 0.25;  // clamp on each integral term's contribution (m/s)
    double damping_gain_x_per_s = 0.0;   // deflection feedback g (0: the paper's law)
    double damping_gain_y_per_s = 0.0;
    double mode_hz = 6.0;                // band-pass centre: the link's first mode
    double bandpass_q = 1.0;
    // Frequency scaling of the flexible axis' law (header comment); 0: off.
    double schedule_design_resonance_hz = 0.0;  // the resonance the y gains were designed for
    double schedule_resonance_hz = 0.0;         // the resonance they are applied at
    // Dither against stiction: a zero-mean sine added to each joint's speed
    // reference after the limits (0: none). See the header comment.
    double dither1_rad_s = 0.0;
    double dither2_rad_s = 0.0;
    double dither_hz = 125.0;
    double dither_ramp_s = 0.0;  // the amplitude rises linearly over this time after a start or Reset()
    JointLimits limits;
    SingularityParams singularity;

    template <class V>
    void VisitFields(V& v) {
      v("use_lookup_table", use_lookup_table);
      v("kp_x_per_s", kp_x_per_s);
      v("kp_y_per_s", kp_y_per_s);
      v("ki_x_per_s2", ki_x_per_s2);
      v("ki_y_per_s2", ki_y_per_s2);
      v("feedforward_gain", feedforward_gain);
      v("feedforward_inverse_mode_hz", feedforward_inverse_mode_hz);
      v("feedforward_inverse_damping", feedforward_inverse_damping);
      v("feedforward_inverse_rolloff_hz", feedforward_inverse_rolloff_hz);
      v("max_integral_m_s", max_integral_m_s);
      v("damping_gain_x_per_s", damping_gain_x_per_s);
      v("damping_gain_y_per_s", damping_gain_y_per_s);
      v("mode_hz", mode_hz);
      v("bandpass_q", bandpass_q);
      v("schedule_design_resonance_hz", schedule_design_resonance_hz);
      v("schedule_resonance_hz", schedule_resonance_hz);
      v("dither1_rad_s", dither1_rad_s);
      v("dither2_rad_s", dither2_rad_s);
      v("dither_hz", dither_hz);
      v("dither_ramp_s", dither_ramp_s);
      v.Child("limits", limits);
      v.Child("singularity", singularity);
    }
    void Validate() const;
    // The frequencies the control cycle can represent (below its Nyquist rate).
    void ValidateFor(double period_s) const;
    // r = schedule_resonance_hz / schedule_design_resonance_hz (1 when off).
    double ScheduleRatio() const;
    // These gains with the flexible axis' law scaled by ScheduleRatio()
    // (the schedule keys then off): the law Step() runs.
    Params Scheduled() const;
  };

  struct Input {
    Eigen::Vector2d offset_T_m = Eigen::Vector2d::Zero();  // spot minus tool point, in T
    bool offset_valid = true;            // false: hold the integral, use zero error
    bool integrate = true;               // false: hold the integral (an offset held over a gap)
    std::int64_t encoder2_count = 0;
    Eigen::Vector2d beam_velocity_T_m_s = Eigen::Vector2d::Zero();  // announced, rotated into T
    // the start-up self-test (control/self_test.h): the feedback across link 2
    // held off (false), and a tool speed across it added to what is sent
    bool y_feedback = true;
    double test_speed_y_m_s = 0.0;
  };

  struct Output {
    Eigen::Vector2d qd_motion_rad_s = Eigen::Vector2d::Zero();  // Eq. (1) after the limits
    Eigen::Vector2d v_T_m_s = Eigen::Vector2d::Zero();  // commanded tool velocity before limits
    Eigen::Vector2d deflection_T_m = Eigen::Vector2d::Zero();  // d_hat (filtered)
    Eigen::Vector2d dither_rad_s = Eigen::Vector2d::Zero();    // to add to the motion at the drive
    bool near_singular = false;
    bool speed_limited = false;
    bool accel_limited = false;
  };

  // The nominal model gives the link lengths of Eq. (1), the joint-2 encoder
  // and the control period.
  EndpointFollower(const Params& params, const NominalModel& model);

  Output Step(const Input& input);
  void Reset();
  // Bumpless transfer: start from the speed the previous law was sending.
  void SetPreviousOutput(const Eigen::Vector2d& qd_rad_s) { previous_qd_ = qd_rad_s; }
  // Applies the flexible axis' law at another resonance (the design's
  // frequency scaling; needs schedule_design_resonance_hz > 0), keeping the
  // integral and the filters' state: the gains and the band-pass change, the
  // motion goes on.
  void Reschedule(double resonance_hz);
  // Moves (or switches on) the feed-forward's model inverse at another
  // resonance (> 0), e.g. a measured one, settled at the feed-forward it had
  // last so that the command does not jump; Reschedule leaves it there.
  void PlaceFeedforwardInverse(double mode_hz);
  const Params& params() const { return params_; }  // as given
  const Params& applied() const { return applied_; }  // after the schedule
  Eigen::Vector2d integral_m() const { return integral_m_; }

 private:
  void SetIntegralBounds();
  Biquad FeedforwardInverse() const;  // of applied_ (identity when off)

  Params params_;
  Params applied_;
  double inverse_mode_hz_;  // where the feed-forward's model inverse is (0: off)
  NominalModel model_;
  Encoder encoder2_;
  TrigTable table_;
  Eigen::Vector2d integral_m_ = Eigen::Vector2d::Zero();  // integral of e, m*s
  Eigen::Vector2d integral_bound_m_ = Eigen::Vector2d::Zero();  // |integral_m_| at most this
  Eigen::Vector2d previous_qd_ = Eigen::Vector2d::Zero();
  // deflection estimator: band-pass per axis
  Biquad bandpass_x_, bandpass_y_;
  Biquad feedforward_inverse_y_;  // used only where feedforward_inverse_mode_hz > 0
  double last_feedforward_y_m_s_ = 0.0;  // its last input (where a newly placed model starts)
  Eigen::Vector2d deflection_ = Eigen::Vector2d::Zero();
  std::int64_t tick_ = 0;  // ticks since the start or Reset() (the dither's ramp)
  SineOscillator dither_phase_;
};

// The linear part of the law on one tool axis (0 = x, 1 = y), from the error
// e_i to the commanded tool velocity v_i at frequency f, as the digital law
// computes it: kp + ki T z^-1 / (1 - z^-1) - g BP(z). No limits, no
// feed-forward, after the schedule. For loop design on a measured plant
// (sim/loop/identify.h).
std::complex<double> FollowerFeedbackResponse(const EndpointFollower::Params& p, double period_s, int axis,
                                              double frequency_hz);

}  // namespace beamguide::control
