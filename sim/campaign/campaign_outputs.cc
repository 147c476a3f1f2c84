#include "beamguide/sim/campaign/campaign_outputs.h"

#include <cmath>
#include <map>
#include <sstream>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/csv_cell.h"
#include "beamguide/common/errors.h"
#include "beamguide/sim/campaign/stats.h"

namespace beamguide::sim::campaign {
namespace {

nlohmann::ordered_json Number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json StatsJson(const Stats& s) {
  return {{"n", s.n},           {"n_nan", s.n_nan},     {"mean", Number(s.mean)}, {"p5", Number(s.p5)},
          {"p50", Number(s.p50)}, {"p95", Number(s.p95)}, {"max", Number(s.max)}};
}

// every metric's statistics over the ok runs among `rows`
nlohmann::ordered_json MetricsJson(const std::vector<const RunRecord*>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  const auto& columns = MetricColumns();
  for (std::size_t m = 0; m < columns.size(); ++m) {
    std::vector<double> values;
    for (const RunRecord* r : rows) {
      if (r->status == "ok") values.push_back(r->metrics[m]);
    }
    out[columns[m].name] = StatsJson(ComputeStats(values));
  }
  return out;
}

int Count(const std::vector<const RunRecord*>& rows, const std::string& status) {
  int n = 0;
  for (const RunRecord* r : rows) n += r->status == status ? 1 : 0;
  return n;
}

// the keys whose values repeat over points: the grid axes and the choice sample keys
std::vector<std::string> DiscreteKeys(const Campaign& c) {
  std::vector<std::string> keys = c.grid_keys;
  for (const SampleKeySpec& k : c.spec.samples.keys) {
    if (k.distribution == "choice") keys.push_back(k.key);
  }
  return keys;
}

std::string ValueOf(const RunSpec& run, const std::string& key) {
  for (const auto& [k, v] : run.values) {
    if (k == key) return v;
  }
  return {};
}

}  // namespace

std::string CampaignCsv(const Campaign& c, const std::vector<RunRecord>& records) {
  std::ostringstream out;
  out << "id,variant,point,seed_index,seed";
  for (const std::string& k : c.varied_keys()) out << ',' << CsvCell(k);
  for (const MetricColumn& m : MetricColumns()) out << ',' << m.name;
  out << ",status,exit_status,error,wall_time_s,realtime_factor\n";
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    const RunSpec& run = c.runs[i];
    const RunRecord& r = records[i];
    out << run.id << ',' << run.variant << ',' << run.point << ',' << run.seed_index << ',' << run.seed;
    for (const auto& kv : run.values) out << ',' << CsvCell(kv.second);
    for (std::size_t m = 0; m < MetricColumns().size(); ++m) {
      out << ',' << (r.status == "ok" ? FormatValue(r.metrics[m]) : std::string());
    }
    out << ',' << r.status << ',' << r.exit_status << ',' << CsvCell(r.error) << ',' << FormatValue(r.wall_time_s)
        << ',' << FormatValue(r.realtime_factor) << '\n';
  }
  return out.str();
}

nlohmann::ordered_json SummaryJson(const Campaign& c, const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) all.push_back(&r);
  nlohmann::ordered_json j;
  j["campaign"] = c.spec.name;
  j["runs"] = records.size();
  j["ok"] = Count(all, "ok");
  j["failed"] = Count(all, "failed");
  j["missing"] = Count(all, "missing");
  j["statistics_over"] = "the ok runs; n_nan counts the runs where a metric is NaN (never settled, no such window)";
  nlohmann::ordered_json variants = nlohmann::ordered_json::object();
  const std::vector<std::string> discrete = DiscreteKeys(c);
  for (const VariantSpec& v : c.spec.variants) {
    std::vector<const RunRecord*> rows;
    std::vector<const RunSpec*> specs;
    for (std::size_t i = 0; i < c.runs.size(); ++i) {
      if (c.runs[i].variant == v.name) {
        rows.push_back(&records[i]);
        specs.push_back(&c.runs[i]);
      }
    }
    nlohmann::ordered_json vj;
    vj["runs"] = rows.size();
    vj["ok"] = Count(rows, "ok");
    vj["failed"] = Count(rows, "failed");
    vj["metrics"] = MetricsJson(rows);
    nlohmann::ordered_json axes = nlohmann::ordered_json::object();
    for (const std::string& key : discrete) {
      // values in the order they first appear (the axis order)
      std::vector<std::string> order;
      std::map<std::string, std::vector<const RunRecord*>> by_value;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::string value = ValueOf(*specs[i], key);
        if (by_value.find(value) == by_value.end()) order.push_back(value);
        by_value[value].push_back(rows[i]);
      }
      nlohmann::ordered_json kj = nlohmann::ordered_json::object();
      for (const std::string& value : order) kj[value] = MetricsJson(by_value[value]);
      axes[key] = kj;
    }
    vj["by_axis"] = axes;
    variants[v.name] = vj;
  }
  j["variants"] = variants;
  if (c.spec.variants.size() == 2) {
    // paired: the two variants of one point and seed index share their random numbers
    const std::string a = c.spec.variants[0].name, b = c.spec.variants[1].name;
    const std::size_t half = c.runs.size() / 2;  // variant slowest: run i of a pairs with run half + i of b
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    for (std::size_t m = 0; m < MetricColumns().size(); ++m) {
      std::vector<double> diffs;
      for (std::size_t i = 0; i < half; ++i) {
        if (records[i].status == "ok" && records[half + i].status == "ok") {
          diffs.push_back(records[half + i].metrics[m] - records[i].metrics[m]);
        }
      }
      metrics[MetricColumns()[m].name] = StatsJson(ComputeStats(diffs));
    }
    j["difference"] = {{"of", b + " - " + a}, {"paired_by", "point and seed index, both runs ok"}, {"metrics", metrics}};
  }
  return j;
}

void WriteCampaignTables(const Campaign& c, const std::vector<RunRecord>& records, const std::string& out) {
  WriteFileAtomic(out + "/runs.json", RunListJson(c).dump(2) + "\n");
  WriteFileAtomic(out + "/campaign.csv", CampaignCsv(c, records));
  WriteFileAtomic(out + "/summary.json", SummaryJson(c, records).dump(2) + "\n");
}

}  // namespace beamguide::sim::campaign
