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
  }
  return "unknown";
}

namespace {
ActiveLaw LawOf(SupervisorMode mode) {
  switch (mode) {
    case SupervisorMode::kTracking: return ActiveLaw::kEndpoint;
    case SupervisorMode::kSafeStop: return ActiveLaw::kStop;
    default: return ActiveLaw::kFallback;
  }
}
}  // namespace

Supervisor::Supervisor(const Params& params)
    : params_(params),
      mode_(params.start_tracking ? SupervisorMode::kTracking : SupervisorMode::kLost),
      lost_since_s_(params.start_tracking ? std::numeric_limits<double>::quiet_NaN() : 0.0) {
  params_.Validate();
}

ActiveLaw Supervisor::law() const { return LawOf(mode_); }

void Supervisor::Transition(double time_s, SupervisorMode to, std::string reason) {
  if (LawOf(to) != LawOf(mode_)) law_changed_ = true;
  events_.push_back({time_s, mode_, to, std::move(reason)});
  mode_ = to;
}

SupervisorMode Supervisor::Update(double time_s, bool valid) {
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
      if (valid) {
        Transition(time_s, SupervisorMode::kReacquiring, "beam seen again");
      } else if (time_s - lost_since_s_ >= params_.lost_timeout_s) {
        Transition(time_s, SupervisorMode::kSafeStop,
                   "beam lost for " + std::to_string(time_s - lost_since_s_) + " s");
      }
      break;
    case SupervisorMode::kReacquiring:
      if (!valid) {
        Transition(time_s, SupervisorMode::kLost, "lost again while reacquiring");
      } else if (hits_ >= params_.reacquire_after_hits) {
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

Eigen::Vector2d Supervisor::Blend(double time_s, const Eigen::Vector2d& law_output) {
  if (law_changed_) {
    // the new law starts where the old one left off, then takes over linearly
    law_changed_ = false;
    blend_start_s_ = time_s;
    blend_offset_ = last_sent_ - law_output;
  }
  Eigen::Vector2d out = law_output;
  if (params_.blend_time_s > 0.0) {
    const double remaining = 1.0 - (time_s - blend_start_s_) / params_.blend_time_s;
    if (remaining > 0.0) out += remaining * blend_offset_;
  }
  last_sent_ = out;
  return out;
}

}  // namespace beamguide::control
