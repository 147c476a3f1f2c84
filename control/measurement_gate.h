// What the controller believes of its sensors. Eq. (1) integrates whatever
// offset it is given, and the theta2 estimate trusts every encoder count, so
// a faulty reading reaches the drives at once; these gates stand between.
//
// MeasurementGate, on the end-effector sensor's newest measurement. A fresh
// sighting is accepted unless it is
//  - non-finite (a detector's NaN or inf centre);
//  - frozen: the frozen_after_frames-th fresh sighting in a row with the very
//    same offset, bit for bit (a frozen image: a camera, PSD or quad cell's
//    noise never repeats a centre exactly);
//  - an outlier: further than innovation_gate_m from the last accepted one
//    while that one is recent (a reflection, a false spot), for up to
//    max_rejections sightings in a row; the next is accepted (the beam did jump).
// A refused sighting is not a miss: the last accepted one stays in use, as
// between frames, until it is stale_after_s old (frames dropped, refused or
// late): then each tick is a miss (the supervisor's loss counts them). A
// frame that found no spot is a miss at once.
// Encoder2Gate, on the joint-2 count: a change between two ticks larger than
// the joint can turn at its speed limit (plus encoder2_slack_counts) is a
// glitch; the last plausible count is held for up to encoder2_max_held_ticks, then
// the new count is accepted (it was not a glitch but a real slip).
#pragma once

#include <Eigen/Core>

#include <cstdint>

#include "beamguide/common/config_reader.h"

namespace beamguide::control {

struct SensorGateParams {
  double stale_after_s = 0.0;      // 0: three sensor frame periods, at least two control periods
  int frozen_after_frames = 4;     // 0: off
  double innovation_gate_m = 4e-3; // 0: off
  int max_rejections = 3;
  int encoder2_slack_counts = 2;     // beyond the counts the joint turns in a tick at its speed limit
  int encoder2_max_held_ticks = 25;  // 20 ms at the paper's 0.8 ms period

  template <class V>
  void VisitFields(V& v) {
    v("stale_after_s", stale_after_s);
    v("frozen_after_frames", frozen_after_frames);
    v("innovation_gate_m", innovation_gate_m);
    v("max_rejections", max_rejections);
    v("encoder2_slack_counts", encoder2_slack_counts);
    v("encoder2_max_held_ticks", encoder2_max_held_ticks);
  }
  void Validate() const;
};

// Why a measurement was not used (kNone: it was, or there was none to use).
enum class GateVerdict { kNone, kNonFinite, kStale, kFrozen, kOutlier };
const char* ToString(GateVerdict verdict);

class MeasurementGate {
 public:
  struct Result {
    bool valid = false;  // use offset_T_m
    bool fresh = false;  // ... and it is a sighting accepted this tick
    Eigen::Vector2d offset_T_m = Eigen::Vector2d::Zero();  // the last accepted sighting's
    GateVerdict verdict = GateVerdict::kNone;  // why the newest sighting is not in use (kNone: it is)
  };

  // `stale_after_s` resolved (> 0).
  MeasurementGate(const SensorGateParams& params, double stale_after_s);
  Result Check(double time_s, bool valid, bool fresh, const Eigen::Vector2d& offset_T_m);
  std::int64_t rejected() const { return rejected_; }  // fresh sightings refused

 private:
  GateVerdict Classify(double time_s, const Eigen::Vector2d& offset_T_m);

  SensorGateParams p_;
  double stale_after_s_;
  bool accepted_in_use_ = false;  // a spot-bearing sighting was accepted since the last frame without a spot
  double accepted_at_s_ = 0.0;
  Eigen::Vector2d accepted_offset_ = Eigen::Vector2d::Zero();
  bool have_previous_ = false;    // the previous fresh sighting had a spot
  Eigen::Vector2d previous_offset_ = Eigen::Vector2d::Zero();
  int same_in_a_row_ = 0;
  int outliers_in_a_row_ = 0;
  GateVerdict newest_verdict_ = GateVerdict::kNone;
  std::int64_t rejected_ = 0;
};

class Encoder2Gate {
 public:
  // `max_step_counts`: the most the count may change in one tick.
  Encoder2Gate(std::int64_t max_step_counts, int max_held_ticks) : max_step_(max_step_counts), max_held_(max_held_ticks) {}
  void Start(std::int64_t count) { last_ = count; held_ = 0; }
  // The count to use this tick.
  std::int64_t Check(std::int64_t count);
  std::int64_t rejected() const { return rejected_; }

 private:
  std::int64_t max_step_;
  int max_held_;
  std::int64_t last_ = 0;
  int held_ = 0;
  std::int64_t rejected_ = 0;
};

}  // namespace beamguide::control
