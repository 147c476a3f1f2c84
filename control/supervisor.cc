#include "beamguide/control/supervisor.h"

#include <cmath>
#include <limits>

namespace beamguide::control {

const char* ToString(SupervisorMode mode) {
  switch (mode) {
    case SupervisorMode::kTracking: return "tracking";
    case SupervisorMode::kLost: return "lost";
    case SupervisorMode::kReacquiring: return "reacquiring";
    case SupervisorMode::kSafeStop: return "safe_stop";
    case SupervisorMode::kPredicting: return "predicting";
    case SupervisorMode::kHeadingToTarget: return "heading_to_target";
    case SupervisorMode::kSearching: return "searching";
  }
  return "unknown";
}

bool Recovering(SupervisorMode mode) {
  return mode == SupervisorMode::kLost || mode == SupervisorMode::kPredicting ||
         mode == SupervisorMode::kHeadingToTarget || mode == SupervisorMode::kSearching;
}

ActiveLaw Supervisor::LawOf(SupervisorMode mode) const {
  switch (mode) {
    case SupervisorMode::kTracking: return ActiveLaw::kEndpoint;
    case SupervisorMode::kSafeStop: return ActiveLaw::kStop;
    case SupervisorMode::kPredicting: return ActiveLaw::kPredict;
    case SupervisorMode::kSearching: return ActiveLaw::kSearch;
    case SupervisorMode::kReacquiring: return reacquire_law_;
    default: return ActiveLaw::kFallback;
  }
}

Supervisor::Supervisor(const Params& params)
    : params_(params),
      mode_(params.start_tracking ? SupervisorMode::kTracking : SupervisorMode::kLost),
      lost_since_s_(params.start_tracking ? std::numeric_limits<double>::quiet_NaN() : 0.0) {
  params_.Validate();
}

ActiveLaw Supervisor::law() const { return LawOf(mode_); }

void Supervisor::Transition(double time_s, SupervisorMode to, std::string reason) {
  const ActiveLaw from_law = LawOf(mode_);
  // a beam found while predicting or searching is servoed to where it is
  // seen (kPredict re-anchored on the sightings); otherwise the paper's law
  if (to == SupervisorMode::kReacquiring) {
    reacquire_law_ = (mode_ == SupervisorMode::kPredicting || mode_ == SupervisorMode::kSearching)
                         ? ActiveLaw::kPredict
                         : ActiveLaw::kFallback;
  }
  if (LawOf(to) != from_law) law_changed_ = true;
  events_.push_back({time_s, mode_, to, std::move(reason)});
  mode_ = to;
}

SupervisorMode Supervisor::Update(double time_s, bool valid, bool ready_to_track) {
  if (valid) {
    ++hits_;
    misses_ = 0;
  } else {
    ++misses_;
    hits_ = 0;
  }
  switch (mode_) {
    case SupervisorMode::kTracking:
      if (misses_ >= params_.lose_after_misses) {
        lost_since_s_ = time_s;
        Transition(time_s, SupervisorMode::kLost,
                   "no valid detection for " + std::to_string(misses_) + " ticks");
      }
      break;
    case SupervisorMode::kLost:
    case SupervisorMode::kPredicting:
    case SupervisorMode::kHeadingToTarget:
    case SupervisorMode::kSearching:
      if (valid) {
        Transition(time_s, SupervisorMode::kReacquiring,
                   mode_ == SupervisorMode::kSearching ? "beam found by the search" : "beam seen again");
      } else if (time_s - lost_since_s_ >= params_.lost_timeout_s) {
        Transition(time_s, SupervisorMode::kSafeStop,
                   "beam lost for " + std::to_string(time_s - lost_since_s_) + " s");
      }
      break;
    case SupervisorMode::kReacquiring:
      if (!valid) {
        Transition(time_s, SupervisorMode::kLost, "lost again while reacquiring");
      } else if (hits_ >= params_.reacquire_after_hits && ready_to_track) {
        Transition(time_s, SupervisorMode::kTracking,
                   std::to_string(hits_) + " consecutive good detections");
      }
      break;
    case SupervisorMode::kSafeStop:
      if (valid) Transition(time_s, SupervisorMode::kReacquiring, "beam seen after safe stop");
      break;
  }
  return mode_;
}

void Supervisor::Enter(double time_s, SupervisorMode to, std::string reason) {
  // only from a recovery phase, to another one or to a safe stop
  if (!Recovering(mode_) || to == mode_) return;
  if (!Recovering(to) && to != SupervisorMode::kSafeStop) return;
  Transition(time_s, to, std::move(reason));
}

Eigen::Vector2d Supervisor::Blend(double time_s, const Eigen::Vector2d& law_output) {
  if (law_changed_) {
    // the new law starts where the old one left off, then takes over linearly
    law_changed_ = false;
    blend_start_s_ = time_s;
    blend_offset_ = last_sent_ - law_output;
  }
  Eigen::Vector2d out = law_output;
  if (time_s - blend_start_s_ < params_.blend_time_s) {  // (no division once the blend is over)
    const double remaining = 1.0 - (time_s - blend_start_s_) / params_.blend_time_s;
    if (remaining > 0.0) out += remaining * blend_offset_;
  }
  last_sent_ = out;
  return out;
}

}  // namespace beamguide::control
