// JointFeedbackController: the conventional baseline of the paper, driven by
// joint encoders only (no end-effector sensor).
//
//  - MoveTo: world-frame resolved-rate motion toward a target through Eq. (2):
//      v_W = clamp_speed(k_p (p_target - FK(q_meas)))  with a deceleration
//      profile v <= sqrt(2 a d) near the target;   qd = Eq. (2)(q_meas) v_W.
//    This is the fallback law while the beam is lost (section 3 of the paper),
//    with q_meas = (estimated theta1, coarse theta2).
//  - Hold: a plain joint-space servo qd = k_q (q_ref - q_meas), the "locked
//    joint servo" of the impulse and constant-load experiments.
#pragma once

#include <Eigen/Core>

#include "beamguide/control/damped_inverse.h"
#include "beamguide/control/joint_limits.h"
#include "beamguide/control/kinematics.h"
#include "beamguide/control/nominal_model.h"

namespace beamguide::control {

class JointFeedbackController {
 public:
  struct Params {
    double kp_world_per_s = 8.0;        // position gain toward the target
    double max_tool_speed_m_s = 0.15;   // cruise speed while moving autonomously
    double max_tool_accel_m_s2 = 1.0;   // deceleration used for the approach profile
    double kq_hold_per_s = 40.0;        // joint-space hold gain
    double arrive_tolerance_m = 0.0;    // MoveTo: closer than this counts as arrived (speed 0);
                                        // set it above the encoders' resolution at the tip, or
                                        // the quantised position makes the command chatter
    JointLimits limits;
    SingularityParams singularity;

    template <class V>
    void VisitFields(V& v) {
      v("kp_world_per_s", kp_world_per_s);
      v("max_tool_speed_m_s", max_tool_speed_m_s);
      v("max_tool_accel_m_s2", max_tool_accel_m_s2);
      v("kq_hold_per_s", kq_hold_per_s);
      v("arrive_tolerance_m", arrive_tolerance_m);
      v.Child("limits", limits);
      v.Child("singularity", singularity);
    }
    void Validate() const;
  };

  struct Output {
    Eigen::Vector2d qd_ref_rad_s = Eigen::Vector2d::Zero();
    Eigen::Vector2d v_W_m_s = Eigen::Vector2d::Zero();  // MoveTo only
    double distance_m = 0.0;                            // MoveTo only: |p_target - FK(q)|
    bool near_singular = false;
    bool speed_limited = false;
  };

  // The nominal model gives the link lengths of Eq. (2) and the control period.
  JointFeedbackController(const Params& params, const NominalModel& model);

  Output MoveTo(const Eigen::Vector2d& target_W, const Eigen::Vector2d& q_meas);
  // Follows a moving set-point: v_W = v_ref + clamp(k_p (p_ref - FK(q))), then Eq. (2).
  // The conventional robot running its programmed path on joint feedback.
  Output Track(const Eigen::Vector2d& p_ref_W, const Eigen::Vector2d& v_ref_W, const Eigen::Vector2d& q_meas);
  Output Hold(const Eigen::Vector2d& q_ref, const Eigen::Vector2d& q_meas);
  void SetPreviousOutput(const Eigen::Vector2d& qd_rad_s) { previous_qd_ = qd_rad_s; }
  const Params& params() const { return params_; }

 private:
  Output Limit(Output out, const Eigen::Vector2d& qd);
  Output Resolve(Output out, const Eigen::Vector2d& q_meas);

  Params params_;
  NominalModel model_;
  Eigen::Vector2d previous_qd_ = Eigen::Vector2d::Zero();
};

}  // namespace beamguide::control
