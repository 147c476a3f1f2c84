#include "beamguide/sim/loop/fault_injector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beamguide/common/errors.h"

namespace beamguide::sim {
namespace {

const char* const kKinds[] = {"frame_drop",      "latency_spike", "false_spot",        "nan_measurement", "saturated_frame",
                              "frozen_frame",    "encoder_glitch", "torque_saturation", "stuck_joint"};

// measurements kept to choose from: far more than a latency spike can hold back
constexpr std::size_t kHeldMeasurements = 256;

}  // namespace

void FaultSpec::Validate() const {
  if (std::find(std::begin(kKinds), std::end(kKinds), kind) == std::end(kKinds)) {
    std::string names;
    for (const char* k : kKinds) names += std::string(names.empty() ? "" : ", ") + k;
    throw ConfigError("kind: unknown fault '" + kind + "' (" + names + ")");
  }
  RequireNonNegative(start_s, "start_s");
  RequireFinite(end_s, "end_s");
  if (!(end_s > start_s)) {
    throw ConfigError("end_s: must be after start_s (got " + FormatValue(start_s) + " to " + FormatValue(end_s) + ")");
  }
  if (kind == "latency_spike") RequirePositive(extra_latency_s, "extra_latency_s");
  for (double x : offset_m) RequireFinite(x, "offset_m");
  if (kind == "encoder_glitch" && counts == 0) throw ConfigError("counts: an encoder glitch needs a jump (got 0)");
  if ((kind == "torque_saturation" || kind == "stuck_joint") && joint != 1 && joint != 2) {
    throw ConfigError("joint: 1 or 2 (got " + std::to_string(joint) + ")");
  }
  if (kind == "torque_saturation" && !(torque_limit_fraction > 0.0 && torque_limit_fraction < 1.0)) {
    throw ConfigError("torque_limit_fraction: must be in (0, 1) (got " + FormatValue(torque_limit_fraction) + ")");
  }
}

bool FaultSpec::is_sensor() const {
  return kind == "frame_drop" || kind == "latency_spike" || kind == "false_spot" || kind == "nan_measurement" ||
         kind == "saturated_frame" || kind == "frozen_frame";
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults) : faults_(std::move(faults)) {
  for (const FaultSpec& f : faults_) sensor_faults_ = sensor_faults_ || f.is_sensor();
}

FaultInjector::Held FaultInjector::Faulted(const TimedMeasurement& m) const {
  Held h{m, m.available_s, false};
  for (const FaultSpec& f : faults_) {
    if (f.kind == "frame_drop" && f.active(m.available_s)) h.dropped = true;
    if (f.kind == "latency_spike" && f.active(m.available_s)) h.arrives_s = m.available_s + f.extra_latency_s;
    if (!f.active(m.exposure_mid_s)) continue;
    vision::SpotMeasurement& s = h.m.measurement;
    if (f.kind == "false_spot") {  // offset from where the spot was measured (or truly is, if not found)
      const bool found = s.found();
      s.x_m = (found ? s.x_m : m.truth.x_m) + f.offset_m[0];
      s.y_m = (found ? s.y_m : m.truth.y_m) + f.offset_m[1];
      s.status = vision::SpotStatus::kFound;
    } else if (f.kind == "nan_measurement") {
      s.status = vision::SpotStatus::kFound;
      s.x_m = s.y_m = std::numeric_limits<double>::quiet_NaN();
    } else if (f.kind == "saturated_frame") {
      s.status = vision::SpotStatus::kSaturated;
    } else if (f.kind == "frozen_frame" && have_before_freeze_) {
      s = before_freeze_;
    }
  }
  return h;
}

const TimedMeasurement* FaultInjector::Measurement(double t_s, const TimedMeasurement* polled) {
  if (!sensor_faults_) return polled;
  if (polled && polled->index != last_index_) {
    last_index_ = polled->index;
    const bool freezing = std::any_of(faults_.begin(), faults_.end(), [&](const FaultSpec& f) {
      return f.kind == "frozen_frame" && f.active(polled->exposure_mid_s);
    });
    held_.push_back(Faulted(*polled));
    if (!freezing) {  // what the image showed before it froze
      before_freeze_ = polled->measurement;
      have_before_freeze_ = true;
    }
    if (held_.size() > kHeldMeasurements) held_.pop_front();
  }
  // the newest one that has arrived
  for (auto it = held_.rbegin(); it != held_.rend(); ++it) {
    if (!it->dropped && it->arrives_s <= t_s) return &it->m;
  }
  return nullptr;
}

std::int64_t FaultInjector::Encoder2(double t_s, std::int64_t counts) const {
  for (const FaultSpec& f : faults_) {
    if (f.kind == "encoder_glitch" && f.active(t_s)) counts += f.counts;
  }
  return counts;
}

void FaultInjector::ApplyToArm(double t_s, ArmPlant& plant) {
  for (int j = 0; j < 2; ++j) {
    double fraction = 1.0;
    bool seized = false;
    for (const FaultSpec& f : faults_) {
      if (f.joint != j + 1 || !f.active(t_s)) continue;
      if (f.kind == "torque_saturation") fraction = std::min(fraction, f.torque_limit_fraction);
      if (f.kind == "stuck_joint") seized = true;
    }
    const auto k = static_cast<std::size_t>(j);
    if (fraction != torque_fraction_[k] || seized != seized_[k]) {
      plant.SetDriveFault(j + 1, fraction, seized);
      torque_fraction_[k] = fraction;
      seized_[k] = seized;
    }
  }
}

}  // namespace beamguide::sim
