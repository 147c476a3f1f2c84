// Supervisor: which law drives the arm, and bumpless switching between laws.
//
//   Tracking --(lose_after_misses consecutive misses)--> Lost
//   Lost, Predicting, HeadingToTarget, Searching --(first good detection)--> Reacquiring
//   Reacquiring --(reacquire_after_hits consecutive good detections, and ready)--> Tracking
//   Reacquiring --(a miss)--> Lost
//   Lost, Predicting, HeadingToTarget, Searching --(lost for lost_timeout_s)--> SafeStop
//   SafeStop --(first good detection)--> Reacquiring
// and, moved by the controller's recovery plan (control/recovery.h) with Enter():
//   Lost --> Predicting (where the beam will be) or HeadingToTarget (the paper)
//   Predicting --(prediction horizon passed)--> HeadingToTarget
//   HeadingToTarget --(there, and no beam for search_wait_s)--> Searching
//   Searching --(the pattern is over)--> SafeStop
//
// Tracking uses the endpoint follower (Eq. 1). Lost and HeadingToTarget use
// the world-frame fallback (Eq. 2) toward the announced target, Predicting
// Eq. (2) along the predicted beam, Searching Eq. (2) along the search
// pattern; Reacquiring keeps the law it was found with (a beam found by
// prediction or search is servoed to where it is seen): the hysteresis keeps
// one good frame from switching back. SafeStop ramps the speed references to
// zero. Every switch of law is bumpless: the difference between the last sent
// reference and the new law's first output is faded out linearly over
// blend_time_s. Every transition is an event (time, reason).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"

namespace beamguide::control {

// the first four names are those of the runs before prediction and search existed
enum class SupervisorMode { kTracking, kLost, kReacquiring, kSafeStop, kPredicting, kHeadingToTarget, kSearching };
const char* ToString(SupervisorMode mode);

// kFallback: Eq. (2) toward the target; kPredict: Eq. (2) along the predicted
// (or, reacquiring, the sighted) beam; kSearch: Eq. (2) along the search pattern.
enum class ActiveLaw { kEndpoint, kFallback, kStop, kPredict, kSearch };

// The beam is not being tracked and the arm is on its own (every mode but
// Tracking, Reacquiring and SafeStop).
bool Recovering(SupervisorMode mode);

struct SupervisorEvent {
  double time_s = 0.0;
  SupervisorMode from = SupervisorMode::kTracking;
  SupervisorMode to = SupervisorMode::kTracking;
  std::string reason;
};

class Supervisor {
 public:
  struct Params {
    int lose_after_misses = 3;      // consecutive control ticks without a valid detection
    int reacquire_after_hits = 5;   // consecutive good detections before endpoint control resumes
    double lost_timeout_s = 10.0;   // lost this long: safe stop
    double blend_time_s = 0.05;     // bumpless fade of a law switch
    bool start_tracking = true;     // false: start in Lost (beam not yet seen)

    template <class V>
    void VisitFields(V& v) {
      v("lose_after_misses", lose_after_misses);
      v("reacquire_after_hits", reacquire_after_hits);
      v("lost_timeout_s", lost_timeout_s);
      v("blend_time_s", blend_time_s);
      v("start_tracking", start_tracking);
    }
    void Validate() const {
      if (lose_after_misses < 1) throw ConfigError("supervisor.lose_after_misses must be >= 1");
      if (reacquire_after_hits < 1) throw ConfigError("supervisor.reacquire_after_hits must be >= 1");
      RequirePositive(lost_timeout_s, "supervisor.lost_timeout_s");
      RequireNonNegative(blend_time_s, "supervisor.blend_time_s");
    }
  };

  explicit Supervisor(const Params& params);

  // Feeds one control tick's detection result; returns the mode for this tick.
  // `ready_to_track` false holds Reacquiring after its hits (the recovery
  // plan still brings a beam found far off the centre closer).
  SupervisorMode Update(double time_s, bool detection_valid, bool ready_to_track = true);
  ActiveLaw law() const;
  SupervisorMode mode() const { return mode_; }

  // A recovery phase decided by the controller's plan (only between the
  // modes Recovering() names); an event like every other switch.
  void Enter(double time_s, SupervisorMode to, std::string reason);

  // Passes the active law's output through the bumpless blend; returns what to send.
  Eigen::Vector2d Blend(double time_s, const Eigen::Vector2d& law_output_rad_s);
  // The active law's output changes source without a change of mode (a coast
  // that ends): the next Blend() fades from what was sent, as at a law switch.
  void RestartBlend() { law_changed_ = true; }

  const std::vector<SupervisorEvent>& events() const { return events_; }
  // Consecutive misses, hits, and when the beam was lost (NaN if never).
  int misses() const { return misses_; }
  int hits() const { return hits_; }
  double lost_since_s() const { return lost_since_s_; }

 private:
  void Transition(double time_s, SupervisorMode to, std::string reason);
  ActiveLaw LawOf(SupervisorMode mode) const;

  Params params_;
  SupervisorMode mode_;
  int misses_ = 0;
  int hits_ = 0;
  double lost_since_s_;
  ActiveLaw reacquire_law_ = ActiveLaw::kFallback;  // the law Reacquiring keeps
  std::vector<SupervisorEvent> events_;

  Eigen::Vector2d last_sent_ = Eigen::Vector2d::Zero();
  bool law_changed_ = false;
  double blend_start_s_ = 0.0;
  Eigen::Vector2d blend_offset_ = Eigen::Vector2d::Zero();
};

}  // namespace beamguide::control
