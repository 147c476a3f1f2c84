#include "beamguide/sim/loop/paper_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "beamguide/sim/loop/paper_prediction.h"

namespace beamguide::sim {

namespace {

using Id = PaperRunId;
using Runs = std::vector<PaperRun>;

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

PaperMeasure Derived(std::string name, std::vector<Id> ids, std::function<double(const Runs&)> value) {
  PaperMeasure m;
  m.name = std::move(name);
  m.runs = std::move(ids);
  m.value = std::move(value);
  return m;
}

template <class T>
PaperMeasure Metric(Id id, T RunMetrics::*field, const std::string& field_name) {
  return Derived(PaperRunKey(id) + " " + field_name, {id},
                 [id, field](const Runs& runs) { return static_cast<double>(FindPaperRun(runs, id).metrics.*field); });
}
#define BEAMGUIDE_METRIC(id, field) Metric(id, &RunMetrics::field, #field)

const RunMetrics& M(const Runs& runs, Id id) { return FindPaperRun(runs, id).metrics; }

// the improved law's summary quotes the worse of its two directions
bool AcrossIsWorse(const Runs& runs) {
  return M(runs, Id::kTrackingImprovedAcross).rms_error_constant_mm >
         M(runs, Id::kTrackingImprovedAlong).rms_error_constant_mm;
}
const RunMetrics& Worse(const Runs& runs) {
  return M(runs, AcrossIsWorse(runs) ? Id::kTrackingImprovedAcross : Id::kTrackingImprovedAlong);
}

double NanIfNegative(double t_s) { return t_s >= 0 ? t_s : NAN; }

PaperExperiment Impulse() {
  const PaperMeasure joint_settle = BEAMGUIDE_METRIC(Id::kImpulseJoint, settle_time_s);
  const PaperMeasure endpoint_settle = BEAMGUIDE_METRIC(Id::kImpulseEndpoint, settle_time_s);
  return {"impulse",
          "4.1 impulse (Figs. 4-6)",
          {
              {"time to stay within {settle_band_mm} mm, joint control", "1.2 s", "{} s",
               {joint_settle.Json("joint/settle_time_s").Bound(Near(1.2, 0.2, "paper: joint control rings for 1.2 s"))}},
              {"same, endpoint control", "0.75 s", "{} s",
               {endpoint_settle.Json("endpoint/settle_time_s")
                    .Bound(AtMost(0.75, "paper: endpoint control settles within 0.75 s"))}},
              {"ratio joint / endpoint", "1.6", "{}",
               {Derived("impulse settle time ratio joint / endpoint", {Id::kImpulseJoint, Id::kImpulseEndpoint},
                        [](const Runs& r) {
                          return M(r, Id::kImpulseJoint).settle_time_s / M(r, Id::kImpulseEndpoint).settle_time_s;
                        })
                    .Bound(AtLeast(1.6, "paper: 1.2 s / 0.75 s"))}},
              {"steady error, joint control (backlash)", "visible", "{} mm",
               {BEAMGUIDE_METRIC(Id::kImpulseJoint, steady_error_mm).Digits(3).Json("joint/steady_error_mm")}},
              {"steady error, endpoint control", "vanishes", "{} mm",
               {BEAMGUIDE_METRIC(Id::kImpulseEndpoint, steady_error_mm)
                    .Digits(4)
                    .Json("endpoint/steady_error_mm")
                    .Bound(AtMost(0.02, "paper: no steady error (joint control's backlash offset is ~0.02 mm)"))}},
              {"residual vibration (RMS about it), endpoint control", "-", "{} mm",
               {BEAMGUIDE_METRIC(Id::kImpulseEndpoint, steady_vibration_mm)
                    .Digits(4)
                    .Bound(AtMost(0.01, "no limit cycle hides behind the vanishing mean"))}},
              {"", "", "",
               {BEAMGUIDE_METRIC(Id::kImpulseJoint, max_error_mm).Bound(AtLeast(0.2, "the impulse moves the tip"))}},
          }};
}

PaperExperiment ConstantLoad() {
  return {"constant_load",
          "4.2 constant {load_n} N load (Figs. 7-9)",
          {
              {"deviation, joint control", "~0.6 mm", "{} mm",
               {BEAMGUIDE_METRIC(Id::kLoadJoint, steady_error_mm)
                    .Json("joint/steady_deviation_mm")
                    .Bound(Near(0.6, 0.1, "paper: ~0.6 mm"))}},
              {"deviation, endpoint control", "cancelled", "{} mm",
               {BEAMGUIDE_METRIC(Id::kLoadEndpoint, steady_error_mm)
                    .Digits(4)
                    .Json("endpoint/steady_deviation_mm")
                    .Bound(AtMost(0.05, "paper: the deviation is cancelled"))}},
              {"", "", "",
               {BEAMGUIDE_METRIC(Id::kLoadEndpoint, steady_vibration_mm)
                    .Bound(AtMost(0.01, "no limit cycle hides behind the cancelled mean"))}},
          }};
}

PaperExperiment Tracking() {
  const PaperBound target = AtMost(0.05, "the improved law's target: 0.05 mm at constant speed");
  const PaperBound never_lost = AtMost(0, "the beam is never lost");
  auto improved_row = [&](const std::string& quantity, Id id) {
    return PaperRow{quantity, "-", "{} / {} / {} mm",
                    {BEAMGUIDE_METRIC(id, peak_error_accel_mm),
                     BEAMGUIDE_METRIC(id, lag_constant_mm).Digits(3).Bound(target),
                     BEAMGUIDE_METRIC(id, rms_error_constant_mm).Digits(3).Bound(target)}};
  };
  const std::vector<Id> improved = {Id::kTrackingImprovedAlong, Id::kTrackingImprovedAcross};
  // 0.1 m/s is the scenarios' program speed, written here until the program block is typed
  return {"tracking",
          "4.3 tracking 0.1 m/s (Fig. 10), 1987 law (proportional; across link 2 the designed compensator), along link 2",
          {
              {"peak error while accelerating", "~2 mm", "{} mm",
               {BEAMGUIDE_METRIC(Id::kTrackingPaperAlong, peak_error_accel_mm)
                    .Json("paper_law/peak_error_accel_mm")
                    .Bound(Near(2.0, 1.0, "paper: ~2 mm"))}},
              {"error at constant speed: lag (mean) / RMS", "~0.5 mm", "{} / {} mm",
               {BEAMGUIDE_METRIC(Id::kTrackingPaperAlong, lag_constant_mm)
                    .Json("paper_law/lag_mm")
                    .Bound(Near(0.5, 0.2, "paper: ~0.5 mm")),
                BEAMGUIDE_METRIC(Id::kTrackingPaperAlong, rms_error_constant_mm).Json("paper_law/steady_error_mm")}},
              {"of it along link 2 (v / kp_x) / across (the beam's direction turns in T)", "-", "{} / {} mm",
               {BEAMGUIDE_METRIC(Id::kTrackingPaperAlong, lag_constant_x_mm),
                BEAMGUIDE_METRIC(Id::kTrackingPaperAlong, lag_constant_y_mm)}},
              {"1987 law across link 2 (flexible axis): constant-speed RMS error", "-", "{} mm{}",
               {BEAMGUIDE_METRIC(Id::kTrackingPaperAcross, rms_error_constant_mm),
                BEAMGUIDE_METRIC(Id::kTrackingPaperAcross, losses).Format(PaperFormat::kLossNote)}},
              improved_row("improved law (integral + feed-forward), along: peak / lag / RMS at constant speed",
                           Id::kTrackingImprovedAlong),
              improved_row("improved law, across: peak / lag / RMS at constant speed", Id::kTrackingImprovedAcross),
              {"", "", "",
               {Derived("improved peak error, worse direction", improved,
                        [](const Runs& r) {
                          return std::max(M(r, Id::kTrackingImprovedAlong).peak_error_accel_mm,
                                          M(r, Id::kTrackingImprovedAcross).peak_error_accel_mm);
                        })
                    .Json("improved/peak_error_accel_mm"),
                Derived("improved RMS, worse direction", improved,
                        [](const Runs& r) { return Worse(r).rms_error_constant_mm; })
                    .Json("improved/steady_error_mm"),
                Derived("improved lag, worse direction", improved, [](const Runs& r) { return Worse(r).lag_constant_mm; })
                    .Json("improved/lag_mm"),
                Derived("improved worse direction", improved, [](const Runs& r) { return AcrossIsWorse(r) ? 1.0 : 0.0; })
                    .Format(PaperFormat::kDirection)
                    .Json("improved/worse_direction"),
                BEAMGUIDE_METRIC(Id::kTrackingPaperAlong, losses).Bound(never_lost),
                BEAMGUIDE_METRIC(Id::kTrackingImprovedAlong, losses).Bound(never_lost),
                BEAMGUIDE_METRIC(Id::kTrackingImprovedAcross, losses).Bound(never_lost)}},
          }};
}

PaperExperiment Reacquisition() {
  const Id re = Id::kReacquisition;
  return {"reacquisition",
          "4.4 re-acquisition (Fig. 11)",
          {
              {"beam found again, endpoint control takes over", "yes", "{} (lost {} s, back {} s)",
               {BEAMGUIDE_METRIC(re, reacquired)
                    .Format(PaperFormat::kYesNo)
                    .Json("reacquired")
                    .Bound(AtLeast(1, "paper: the beam is found again")),
                Derived(PaperRunKey(re) + " lost_at_s", {re},
                        [=](const Runs& r) { return NanIfNegative(M(r, re).lost_at_s); })
                    .Json("lost_at_s")
                    .Bound(Near(0.8, 0.01, "the scenario's interruption starts at 0.8 s")),
                Derived(PaperRunKey(re) + " reacquired_at_s", {re},
                        [=](const Runs& r) { return NanIfNegative(M(r, re).reacquired_at_s); })
                    .Json("reacquired_at_s")
                    .Bound(Between(2.6, 2.7, "the interruption ends at 2.6 s; found within 0.1 s"))}},
              {"final error", "within 0.1 mm", "{} mm",
               {BEAMGUIDE_METRIC(re, final_error_mm).Digits(3).Json("final_error_mm").Bound(AtMost(0.1, "paper"))}},
              {"", "", "", {BEAMGUIDE_METRIC(re, losses).Bound(Between(1, 1, "one loss: the interruption"))}},
          }};
}

PaperExperiment Tolerance() {
  const Id joint = Id::kToleranceJoint;
  const PaperMeasure predicted_mm =
      Derived(PaperRunKey(joint) + " predicted miss", {joint},
              [=](const Runs& r) { return PredictedToleranceMiss(FindPaperRun(r, joint).loaded) * 1e3; });
  return {"tolerance",
          "section 2: tolerances (links +{link_error_mm} mm, joint-2 zero +{joint2_zero_deg} deg)",
          {
              {"joint control miss (predicted)", "-", "{} mm ({} mm)",
               {BEAMGUIDE_METRIC(joint, final_error_mm).Json("joint_miss_mm"), predicted_mm.Json("joint_predicted_miss_mm")}},
              {"endpoint control final error", "within 0.1 mm", "{} mm",
               {BEAMGUIDE_METRIC(Id::kToleranceEndpoint, final_error_mm)
                    .Digits(3)
                    .Json("endpoint_final_error_mm")
                    .Bound(AtMost(0.1, "paper: endpoint control does not see the errors"))}},
              {"", "", "",
               {Derived(PaperRunKey(joint) + " miss / predicted miss", {joint},
                        [=](const Runs& r) {
                          return M(r, joint).final_error_mm / predicted_mm.value(r);
                        })
                    .Bound(Near(1.0, 0.05, "joint control misses by what the geometry predicts"))}},
          }};
}

#undef BEAMGUIDE_METRIC

}  // namespace

bool PaperBound::bounded() const { return std::isfinite(at_least) || std::isfinite(at_most); }

bool PaperBound::Holds(double value) const { return value >= at_least && value <= at_most; }

std::string PaperBound::ToString() const {
  if (!bounded()) return "any";
  if (!std::isfinite(at_least)) return "<= " + Num(at_most);
  if (!std::isfinite(at_most)) return ">= " + Num(at_least);
  return "in [" + Num(at_least) + ", " + Num(at_most) + "]";
}

PaperBound Near(double value, double tolerance, std::string why) {
  return {value - tolerance, value + tolerance, std::move(why)};
}
PaperBound AtMost(double value, std::string why) {
  return {-std::numeric_limits<double>::infinity(), value, std::move(why)};
}
PaperBound AtLeast(double value, std::string why) {
  return {value, std::numeric_limits<double>::infinity(), std::move(why)};
}
PaperBound Between(double low, double high, std::string why) { return {low, high, std::move(why)}; }

PaperMeasure PaperMeasure::Digits(int d) const {
  PaperMeasure m = *this;
  m.digits = d;
  return m;
}
PaperMeasure PaperMeasure::Format(PaperFormat f) const {
  PaperMeasure m = *this;
  m.format = f;
  return m;
}
PaperMeasure PaperMeasure::Json(std::string key) const {
  PaperMeasure m = *this;
  m.summary_key = std::move(key);
  return m;
}
PaperMeasure PaperMeasure::Bound(PaperBound b) const {
  PaperMeasure m = *this;
  m.bound = std::move(b);
  return m;
}

const std::vector<PaperExperiment>& PaperTable() {
  static const std::vector<PaperExperiment> table = {Impulse(), ConstantLoad(), Tracking(), Reacquisition(),
                                                     Tolerance()};
  return table;
}

std::vector<PaperRunId> RunsOf(const PaperExperiment& experiment) {
  std::vector<PaperRunId> ids;
  for (const PaperRunId id : AllPaperRuns()) {
    for (const auto& row : experiment.rows) {
      for (const auto& m : row.measures) {
        if (std::find(m.runs.begin(), m.runs.end(), id) != m.runs.end() &&
            std::find(ids.begin(), ids.end(), id) == ids.end()) {
          ids.push_back(id);
        }
      }
    }
  }
  return ids;
}

}  // namespace beamguide::sim
