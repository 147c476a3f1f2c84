// "Paper vs beamguide" as one table. Each experiment of the paper (section 4,
// and the tolerance claim of section 2) is a list of rows; a row is one line
// of report.md and holds the measures shown in its beamguide cell. A measure
// says what it reads from which runs, where it goes in summary.json, and the
// bound the paper test asserts: the paper's number with a stated tolerance
// (or, where the paper gives none, the target beamguide is held to).
//
// The runner (paper.h) runs the runs the table names, paper_report.h writes
// summary.json and report.md from it, and tests/sim/loop/paper_experiments_test.cc
// asserts its bounds: a run, a number and a bound are each written once, here.
//
// Text may name facts of the loaded configuration as {fact} (paper_facts.h):
// the report fills them in from the scenarios, never from prose.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "beamguide/sim/loop/paper_runs.h"

namespace beamguide::sim {

// What a run is held to; a NaN value never holds.
struct PaperBound {
  double at_least = -std::numeric_limits<double>::infinity();
  double at_most = std::numeric_limits<double>::infinity();
  std::string why;  // where the bound comes from, for the test's message

  bool bounded() const;
  bool Holds(double value) const;
  std::string ToString() const;  // e.g. "in [1, 1.4]", "<= 0.75"
};

PaperBound Near(double value, double tolerance, std::string why);
PaperBound AtMost(double value, std::string why);
PaperBound AtLeast(double value, std::string why);
PaperBound Between(double low, double high, std::string why);

// How a measure's number reads in report.md and summary.json.
enum class PaperFormat {
  kNumber,     // a number with `digits` decimals; JSON number (null if not finite)
  kYesNo,      // 0 / 1: "no" / "yes"; JSON boolean
  kDirection,  // 0 / 1: "along" / "across" (link 2); JSON string
  kLossNote,   // a loss count: " (beam lost)" if > 0, else nothing; not in JSON
};

struct PaperMeasure {
  std::string name;                // for messages, e.g. "impulse_joint settle_time_s"
  std::vector<PaperRunId> runs;    // the runs it reads
  std::function<double(const std::vector<PaperRun>&)> value;
  PaperFormat format = PaperFormat::kNumber;
  int digits = 2;
  std::string summary_key;  // under the experiment's key in summary.json, "joint/settle_time_s"; empty: none
  PaperBound bound;         // unbounded: the test asserts nothing

  PaperMeasure Digits(int d) const;
  PaperMeasure Format(PaperFormat f) const;
  PaperMeasure Json(std::string key) const;
  PaperMeasure Bound(PaperBound b) const;
};

struct PaperRow {
  std::string quantity;  // report's second column; empty: a check or a summary entry only, not in the report
  std::string paper;     // the paper's value as it states it: "1.2 s", "vanishes", "-"
  std::string cell;      // beamguide's column, one {} per measure: "{} / {} mm"
  std::vector<PaperMeasure> measures;
};

struct PaperExperiment {
  std::string key;    // its object in summary.json, e.g. "impulse"; the paper test's name
  std::string title;  // report's first column, e.g. "4.1 impulse (Figs. 4-6)"
  std::vector<PaperRow> rows;
};

// The table, in report order.
const std::vector<PaperExperiment>& PaperTable();

// The runs an experiment reads (in AllPaperRuns() order).
std::vector<PaperRunId> RunsOf(const PaperExperiment& experiment);

}  // namespace beamguide::sim
