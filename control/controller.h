// Controller: the "decide" stage of the loop, one block that owns every law
// and every estimate a real arm controller would hold.
//
// Endpoint mode (the paper's system, section 3):
//   estimate  theta2 from the coarse joint-2 encoder, read between its edges
//             (EncoderInterpolator) when theta2_interpolation is on;
//             theta1 anchored at every fresh sighting (Theta1Estimator) and
//             propagated with the joint-1 speed sent while the beam is lost;
//   decide    the Supervisor picks the law: the tool-frame follower (Eq. 1)
//             while tracking; while the beam is lost the recovery plan
//             (control/recovery.h) runs the world-frame law (Eq. 2) toward
//             the announced target, along the predicted beam or along a
//             search pattern; a switch of law is bumpless (the new law
//             starts from the motion that was sent; the supervisor fades the
//             step out);
//   drive     the follower's stiction dither is added once, after the blend,
//             to what goes to the drives; it is never part of the motion.
// Joint mode (the conventional baseline): fine encoders on both joints; the
// joint law follows the program through Eq. (2) or holds the start angles.
//
// The controller sees only what the real one would: detector output, encoder
// counts and the guidance system's announcements, at the level the scenario
// chose (control/announcement.h): what is not announced is NaN in Input.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "beamguide/control/announcement.h"
#include "beamguide/control/encoder.h"
#include "beamguide/control/endpoint_follower.h"
#include "beamguide/control/joint_feedback.h"
#include "beamguide/control/measurement_gate.h"
#include "beamguide/control/nominal_model.h"
#include "beamguide/control/preview_shaper.h"
#include "beamguide/control/recovery.h"
#include "beamguide/control/resonance_estimator.h"
#include "beamguide/control/search_pattern.h"
#include "beamguide/control/self_test.h"
#include "beamguide/control/sincos_table.h"
#include "beamguide/control/supervisor.h"
#include "beamguide/control/theta1_estimator.h"

namespace beamguide::control {

enum class ControlMode { kEndpoint, kJoint };
enum class JointTask { kPath, kHold };

class Controller {
 public:
  struct Params {
    std::string mode = "endpoint";    // endpoint (Eq. 1 + supervisor) | joint (Eq. 2 on encoders)
    std::string joint_task = "path";  // joint mode: path (follow the program) | hold (servo the start angles)
    bool theta2_interpolation = true;  // endpoint mode: read the coarse encoder between its edges
    EndpointFollower::Params follower;
    JointFeedbackController::Params joint;
    Supervisor::Params supervisor;
    Recovery::Params reacquisition;  // endpoint mode: prediction and search while the beam is lost
    SensorGateParams gate;           // endpoint mode: what a measurement or count must be to be used
    ResonanceEstimator::Params resonance_estimate;  // endpoint mode: the flexible axis' resonance, and the law on it
    SelfTest::Params self_test;      // endpoint mode: the resonance read at start-up, before the work

    template <class V>
    void VisitFields(V& v) {
      v("mode", mode);
      v("joint_task", joint_task);
      v("theta2_interpolation", theta2_interpolation);
      v.Child("follower", follower);
      v.Child("joint", joint);
      v.Child("supervisor", supervisor);
      v.Child("reacquisition", reacquisition);
      v.Child("gate", gate);
      v.Child("resonance_estimate", resonance_estimate);
      v.Child("self_test", self_test);
    }
    void Validate() const;  // also the blocks' own Validate()
    ControlMode control_mode() const { return mode == "joint" ? ControlMode::kJoint : ControlMode::kEndpoint; }
    JointTask task() const { return joint_task == "hold" ? JointTask::kHold : JointTask::kPath; }
  };

  // What the controller receives at one tick.
  struct Input {
    double time_s = 0.0;
    bool detection_valid = false;  // the newest measurement found the spot
    bool detection_fresh = false;  // ... and it is a new one
    Eigen::Vector2d offset_T_m = Eigen::Vector2d::Zero();  // spot minus tool point (valid only)
    std::int64_t encoder1_count = 0;  // joint mode only
    std::int64_t encoder2_count = 0;
    // the guidance system's announcements (NaN: not announced at this level)
    Eigen::Vector2d beam_W_m = Eigen::Vector2d::Zero();   // where its beam lands now (read at sightings)
    Eigen::Vector2d path_p_W_m = Eigen::Vector2d::Zero();  // programmed spot
    Eigen::Vector2d path_v_W_m_s = Eigen::Vector2d::Zero();
    Eigen::Vector2d target_W_m = Eigen::Vector2d::Zero();  // the segment's final location
    SegmentAnnouncement segment;                            // level segment: its geometry and timing
    // with guidance.preview_s > 0: where the beam will land preview_s from now
    Eigen::Vector2d preview_W_m = NotAnnounced();
    double preview_s = 0.0;
  };

  struct Output {
    Eigen::Vector2d qd_motion_rad_s = Eigen::Vector2d::Zero();  // the active law's motion, blended
    Eigen::Vector2d dither_rad_s = Eigen::Vector2d::Zero();     // the follower's stiction dither
    SupervisorMode mode = SupervisorMode::kTracking;            // endpoint mode
    double theta1_est_rad = 0.0;
    double theta2_est_rad = 0.0;
    // the world-frame reference of the recovery law (NaN while tracking or stopped)
    Eigen::Vector2d recovery_ref_W_m = NotAnnounced();
    // the on-line resonance estimate: the last accepted one, and the last fit with its verdict (NaN: none yet)
    double resonance_hz = std::numeric_limits<double>::quiet_NaN();
    double resonance_fit_hz = std::numeric_limits<double>::quiet_NaN();
    bool resonance_fit_accepted = false;
    double law_resonance_hz = 0.0;  // the resonance the follower's law is applied at (0: no scaling)
    // what goes to the drives
    Eigen::Vector2d qd_ref_rad_s() const { return qd_motion_rad_s + dither_rad_s; }
  };

  // `sensor` sizes the search pattern (its field of view and frame period).
  Controller(const Params& params, const NominalModel& model, const SensorModel& sensor = {});

  // Starts at the arm's first encoder reading, with the beam on the sensor at
  // the program's start point (theta1 from the inverse kinematics of it).
  void Start(std::int64_t encoder1_count, std::int64_t encoder2_count, const Eigen::Vector2d& program_start_W);
  // One tick in two stages: the joint-angle estimates, then the law.
  void Estimate(const Input& in);
  Output Decide(const Input& in);
  Output Step(const Input& in) {
    Estimate(in);
    return Decide(in);
  }

  ControlMode mode() const { return mode_; }
  const std::vector<SupervisorEvent>& events() const { return supervisor_.events(); }
  // Endpoint mode: this tick's verdict on the measurement, and the totals refused.
  GateVerdict gate_verdict() const { return gated_.verdict; }
  std::int64_t measurements_rejected() const { return gate_.rejected(); }
  std::int64_t encoder2_counts_rejected() const { return encoder2_gate_.rejected(); }

 private:
  Output DecideEndpoint(const Input& in);
  Output DecideJoint(const Input& in);
  // with controller.resonance_estimate.schedule_ratio or feedforward_ratio > 0:
  // the law, and the feed-forward's model, at the estimate
  void ScheduleOnTheEstimate();
  static Recovery::Announced AnnouncedOf(const Input& in);
  // with the path previewed: the follower's offset and feed-forward taken from
  // the shaped path instead of the beam
  void SteerOntoThePreview(const SinCos& theta12, EndpointFollower::Input& f) const;

  Params params_;
  NominalModel model_;
  ControlMode mode_;
  EndpointFollower follower_;
  JointFeedbackController joint_;
  Supervisor supervisor_;
  Recovery recovery_;
  Theta1Estimator theta1_;
  ResonanceEstimator resonance_;
  SelfTest self_test_;
  PreviewShaper preview_;
  bool previewed_ = false;  // this tick's input announced the path ahead
  double law_resonance_hz_;
  int fits_seen_ = 0;  // the estimator's fits already acted on
  Encoder encoder1_, encoder2_;
  EncoderInterpolator theta2_reader_;
  MeasurementGate gate_;
  Encoder2Gate encoder2_gate_;
  MeasurementGate::Result gated_;      // this tick's measurement, as the gate let it through
  std::int64_t encoder2_used_ = 0;     // this tick's joint-2 count, as its gate let it through
  ActiveLaw previous_law_;
  bool sensor_started_ = false;  // a first measurement has arrived
  bool coasting_ = false;     // a short gap: the follower's output is sent, not the joint law's
  double gap_start_s_ = 0.0;  // when the law left Eq. (1)
  Eigen::Vector2d last_offset_T_m_ = Eigen::Vector2d::Zero();  // of the last valid fresh measurement
  bool warm_follower_ = true;  // the follower runs beside the prediction: no reset at the return
  Eigen::Vector2d q_hold_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d q_est_ = Eigen::Vector2d::Zero();  // this tick's estimate (theta1, theta2)
  Eigen::Vector2d last_motion_ = Eigen::Vector2d::Zero();  // blended motion sent last tick
  Eigen::Vector2d last_sent_ = Eigen::Vector2d::Zero();    // motion + dither sent last tick
};

}  // namespace beamguide::control
