#include "beamguide/control/measurement_gate.h"

#include <cmath>
#include <cstdlib>

#include "beamguide/common/errors.h"

namespace beamguide::control {

void SensorGateParams::Validate() const {
  if (!(stale_after_s >= 0.0) || !std::isfinite(stale_after_s)) {
    throw ConfigError("gate.stale_after_s must be >= 0 (0: three frame periods; got " + FormatValue(stale_after_s) + ")");
  }
  if (frozen_after_frames < 0) throw ConfigError("gate.frozen_after_frames must be >= 0 (0: off)");
  if (frozen_after_frames == 1) throw ConfigError("gate.frozen_after_frames must be 0 (off) or >= 2: one frame is always the same as itself");
  if (!(innovation_gate_m >= 0.0) || !std::isfinite(innovation_gate_m)) {
    throw ConfigError("gate.innovation_gate_m must be >= 0 (0: off; got " + FormatValue(innovation_gate_m) + ")");
  }
  if (max_rejections < 0) throw ConfigError("gate.max_rejections must be >= 0");
  if (encoder2_slack_counts < 0) throw ConfigError("gate.encoder2_slack_counts must be >= 0");
  if (encoder2_max_held_ticks < 0) throw ConfigError("gate.encoder2_max_held_ticks must be >= 0 (0: off)");
}

const char* ToString(GateVerdict v) {
  switch (v) {
    case GateVerdict::kNone: return "accepted";
    case GateVerdict::kNonFinite: return "non-finite measurement";
    case GateVerdict::kStale: return "stale: no fresh measurement";
    case GateVerdict::kFrozen: return "frozen: the same measurement repeated";
    case GateVerdict::kOutlier: return "outlier: beyond the innovation gate";
  }
  return "?";
}

MeasurementGate::MeasurementGate(const SensorGateParams& params, double stale_after_s)
    : p_(params), stale_after_s_(stale_after_s) {}

GateVerdict MeasurementGate::Classify(double t, const Eigen::Vector2d& offset) {
  if (!offset.allFinite()) {
    have_previous_ = false;
    same_in_a_row_ = 0;
    return GateVerdict::kNonFinite;
  }
  same_in_a_row_ = have_previous_ && offset == previous_offset_ ? same_in_a_row_ + 1 : 1;
  have_previous_ = true;
  previous_offset_ = offset;
  if (p_.frozen_after_frames > 0 && same_in_a_row_ >= p_.frozen_after_frames) return GateVerdict::kFrozen;
  const bool recent = accepted_in_use_ && t - accepted_at_s_ <= stale_after_s_;
  if (p_.innovation_gate_m > 0.0 && recent && (offset - accepted_offset_).norm() > p_.innovation_gate_m) {
    if (outliers_in_a_row_ < p_.max_rejections) {
      ++outliers_in_a_row_;
      return GateVerdict::kOutlier;
    }
  }
  return GateVerdict::kNone;
}

MeasurementGate::Result MeasurementGate::Check(double t, bool valid, bool fresh, const Eigen::Vector2d& offset) {
  Result r;
  if (!valid) {  // the newest frame found no spot: a miss, whatever came before
    if (fresh) {
      have_previous_ = false;
      same_in_a_row_ = 0;
    }
    accepted_in_use_ = false;
    newest_verdict_ = GateVerdict::kNone;
    return r;
  }
  if (fresh) {
    newest_verdict_ = Classify(t, offset);
    if (newest_verdict_ == GateVerdict::kNone) {
      outliers_in_a_row_ = 0;
      accepted_in_use_ = true;
      accepted_at_s_ = t;
      accepted_offset_ = offset;
      r.fresh = true;
    } else {
      ++rejected_;
    }
  }
  r.verdict = newest_verdict_;
  if (!accepted_in_use_) return r;
  if (t - accepted_at_s_ > stale_after_s_) {
    r.verdict = GateVerdict::kStale;
    return r;
  }
  r.valid = true;
  r.offset_T_m = accepted_offset_;
  return r;
}

std::int64_t Encoder2Gate::Check(std::int64_t count) {
  if (std::llabs(count - last_) <= max_step_ || held_ >= max_held_) {
    last_ = count;
    held_ = 0;
    return count;
  }
  ++held_;
  ++rejected_;
  return last_;
}

}  // namespace beamguide::control
