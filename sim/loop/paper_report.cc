#include "beamguide/sim/loop/paper_report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "beamguide/common/revision.h"
#include "beamguide/sim/loop/json_number.h"
#include "beamguide/sim/loop/paper_facts.h"
#include "beamguide/sim/loop/paper_table.h"

namespace beamguide::sim {

namespace {

std::string Fmt(double x, int digits = 2) {
  if (!std::isfinite(x)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string ReportText(const PaperMeasure& m, double v) {
  switch (m.format) {
    case PaperFormat::kYesNo: return v != 0.0 ? "yes" : "no";
    case PaperFormat::kDirection: return v != 0.0 ? "across" : "along";
    case PaperFormat::kLossNote: return v > 0.0 ? " (beam lost)" : "";
    case PaperFormat::kNumber: break;
  }
  return Fmt(v, m.digits);
}

nlohmann::json JsonValue(const PaperMeasure& m, double v) {
  switch (m.format) {
    case PaperFormat::kYesNo: return v != 0.0;
    case PaperFormat::kDirection: return v != 0.0 ? "across" : "along";
    case PaperFormat::kLossNote:
    case PaperFormat::kNumber: break;
  }
  return JsonNumber(v);
}

// The row's cell with each {} replaced by the next measure.
std::string Cell(const PaperRow& row, const std::vector<PaperRun>& runs) {
  std::string out;
  std::size_t next = 0, i = 0;
  for (std::size_t at; (at = row.cell.find("{}", i)) != std::string::npos; i = at + 2) {
    if (next >= row.measures.size()) throw std::logic_error("paper: more {} than measures in \"" + row.cell + "\"");
    const PaperMeasure& m = row.measures[next++];
    out += row.cell.substr(i, at - i) + ReportText(m, m.value(runs));
  }
  if (next != row.measures.size()) throw std::logic_error("paper: fewer {} than measures in \"" + row.cell + "\"");
  return out + row.cell.substr(i);
}

}  // namespace

std::string PaperSummaryJson(const std::vector<PaperRun>& runs, double realtime_factor) {
  nlohmann::json j;
  j["beamguide"] = {{"version", BuildVersion()}, {"revision", BuildRevision()}};
  for (const auto& experiment : PaperTable()) {
    for (const auto& row : experiment.rows) {
      for (const auto& m : row.measures) {
        if (m.summary_key.empty()) continue;
        j[nlohmann::json::json_pointer("/" + experiment.key + "/" + m.summary_key)] = JsonValue(m, m.value(runs));
      }
    }
  }
  j["realtime_factor"] = realtime_factor;
  return j.dump(2) + "\n";
}

std::string PaperReportMarkdown(const std::vector<PaperRun>& runs, double rtf, double wall_s) {
  const PaperFacts facts = CollectPaperFacts(runs);
  const auto fill = [&](const std::string& text) { return FillFacts(text, facts); };
  std::ostringstream o;
  o << "# Koren & Shoham (1987), section 4, reproduced by beamguide\n\n"
    << fill("Every run is image-in-loop: a Bullet arm with a {first_mode_hz} Hz flexible link, a steering mirror "
            "with a {mirror_tau_s} s motor lag, a {camera_width_px} x {camera_height_px} camera rendered every "
            "{frame_period_ms} ms with shot, read and dark noise, the {detector} detector, and the controller seeing "
            "only the detector, the coarse {encoder2_counts}-count joint-2 encoder and the guidance system's "
            "announcements (joint control: fine {joint_encoder_counts}-count encoders on both joints). Each row's run "
            "folder holds the configuration, time series, events, metrics and plots.\n\n")
    << "| experiment | quantity | paper | beamguide |\n|---|---|---|---|\n";
  for (const auto& experiment : PaperTable()) {
    bool first = true;
    for (const auto& row : experiment.rows) {
      if (row.quantity.empty()) continue;  // a check or a summary entry only
      o << "| " << (first ? fill(experiment.title) : std::string()) << (first ? " " : "") << "| "
        << fill(row.quantity) << " | " << row.paper << " | " << Cell(row, runs) << " |\n";
      first = false;
    }
  }
  o << "\n"
    << "Made by beamguide " << BuildVersion() << " (revision " << BuildRevision() << ").\n\n"
    << "Real-time factor of the image-in-loop runs: " << Fmt(rtf, 1) << " simulated seconds per wall second; "
    << "all runs took " << Fmt(wall_s, 1) << " s of wall time.\n\n"
    << fill("Settling is measured as the paper did: the time after the event from which the vibration about the "
            "final position stays within {settle_band_mm} mm; the final offset is the steady error.\n\n")
    << fill("The flexible axis of every endpoint run uses one compensator, designed on the arm's measured "
            "frequency response (`beamguide identify`, docs/flexible_axis.md): a notch (a band-pass at "
            "{notch_hz} Hz, Q {notch_q}) at the resonance of the sliding drive and link, and a {dither_hz} Hz "
            "dither on joint 2 that keeps its motor out of stiction.\n\n")
    << "## Figures\n\n"
    << "- `fig04_05_impulse.png`: tip error along the flexible axis after the impulse, joint vs endpoint control\n"
    << "- `fig06_impulse_speed_ref.png`: joint-2 speed reference after the impulse\n"
    << fill("- `fig07_08_load.png`, `fig09_load_speed_ref.png`: the {load_n} N load\n")
    << "- `fig10_tracking.png`: tracking error and joint-2 speed reference, along link 2\n"
    << "- `fig10b_tracking_across.png`: the same across link 2 (the flexible axis)\n"
    << "- `fig11_reacquisition.png`: loss, autonomous motion and re-acquisition\n";
  return o.str();
}

}  // namespace beamguide::sim
