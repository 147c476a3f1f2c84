// report.md: the campaign's counts, every metric's distribution per variant,
// the failed runs and the figures.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "beamguide/common/errors.h"
#include "beamguide/sim/campaign/campaign_outputs.h"
#include "beamguide/sim/campaign/stats.h"

namespace beamguide::sim::campaign {
namespace {

// 4 significant digits: metrics span 1e-4 mm (a settled run) to mm (an unstable one)
std::string Cell(double x) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

std::string ReportMarkdown(const Campaign& c, const std::vector<RunRecord>& records,
                           const std::vector<std::string>& figures) {
  std::ostringstream md;
  int ok = 0, failed = 0, missing = 0;
  for (const RunRecord& r : records) {
    ok += r.status == "ok";
    failed += r.status == "failed";
    missing += r.status == "missing";
  }
  md << "# Campaign " << c.spec.name << "\n\n";
  md << "From `" << c.source << "`: " << c.spec.variants.size() << " variant(s) x " << c.points << " point(s) x "
     << c.spec.seeds_per_point << " seed(s) = " << c.runs.size() << " runs; " << ok << " ok, " << failed
     << " failed, " << missing << " missing.\n\n";
  if (!c.grid_keys.empty()) {
    md << "Grid:";
    for (const GridAxisSpec& a : c.spec.grid) md << " `" << a.key << "` (" << a.values.size() << " values)";
    md << ".\n\n";
  }
  if (!c.sample_keys.empty()) {
    md << c.spec.samples.count << " random samples (seed " << c.spec.samples.seed << "):";
    for (const SampleKeySpec& k : c.spec.samples.keys) md << " `" << k.key << "` " << k.distribution << ";";
    md << "\n\n";
  }
  md << "## Metrics over the ok runs (mean, p5, p50, p95, max; n: finite values)\n\n";
  md << "| metric | variant | n | mean | p5 | p50 | p95 | max |\n|---|---|---|---|---|---|---|---|\n";
  const auto& columns = MetricColumns();
  for (std::size_t m = 0; m < columns.size(); ++m) {
    for (const VariantSpec& v : c.spec.variants) {
      std::vector<double> values;
      for (std::size_t i = 0; i < c.runs.size(); ++i) {
        if (c.runs[i].variant == v.name && records[i].status == "ok") values.push_back(records[i].metrics[m]);
      }
      const Stats s = ComputeStats(values);
      if (s.n == 0) continue;
      md << "| " << columns[m].name << " | " << v.name << " | " << s.n << " | " << Cell(s.mean) << " | " << Cell(s.p5)
         << " | " << Cell(s.p50) << " | " << Cell(s.p95) << " | " << Cell(s.max) << " |\n";
    }
  }
  if (failed + missing > 0) {
    md << "\n## Runs not ok\n\n| id | status | exit | error |\n|---|---|---|---|\n";
    int shown = 0;
    for (const RunRecord& r : records) {
      if (r.status == "ok") continue;
      if (++shown > 50) {
        md << "| ... | | | (see campaign.csv) |\n";
        break;
      }
      std::string error = r.error;
      for (char& ch : error) ch = (ch == '|' || ch == '\n') ? ' ' : ch;
      md << "| " << r.id << " | " << r.status << " | " << r.exit_status << " | " << error << " |\n";
    }
  }
  if (!figures.empty()) {
    md << "\n## Figures\n\n";
    for (const std::string& f : figures) md << "![" << f << "](" << f << ")\n";
  }
  md << "\nEvery run's folder is `runs/<id>/` (config.yaml reruns it with `beamguide run`); one row per run in "
        "`campaign.csv`; the statistics per variant and per axis value in `summary.json`.\n";
  return md.str();
}

}  // namespace beamguide::sim::campaign
