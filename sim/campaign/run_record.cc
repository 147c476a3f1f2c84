#include "beamguide/sim/campaign/run_record.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace beamguide::sim::campaign {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
double FromJson(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

const std::vector<MetricColumn>& MetricColumns() {
  static const std::vector<MetricColumn> columns = {
      {"settle_time_s", [](const RunMetrics& m) { return m.settle_time_s; }},
      {"steady_error_mm", [](const RunMetrics& m) { return m.steady_error_mm; }},
      {"steady_error_norm_mm", [](const RunMetrics& m) { return m.steady_error_norm_mm; }},
      {"steady_vibration_mm", [](const RunMetrics& m) { return m.steady_vibration_mm; }},
      {"max_error_mm", [](const RunMetrics& m) { return m.max_error_mm; }},
      {"peak_error_accel_mm", [](const RunMetrics& m) { return m.peak_error_accel_mm; }},
      {"lag_constant_mm", [](const RunMetrics& m) { return m.lag_constant_mm; }},
      {"rms_error_constant_mm", [](const RunMetrics& m) { return m.rms_error_constant_mm; }},
      {"lag_constant_x_mm", [](const RunMetrics& m) { return m.lag_constant_x_mm; }},
      {"lag_constant_y_mm", [](const RunMetrics& m) { return m.lag_constant_y_mm; }},
      {"final_error_mm", [](const RunMetrics& m) { return m.final_error_mm; }},
      {"losses", [](const RunMetrics& m) { return static_cast<double>(m.losses); }},
      {"reacquired", [](const RunMetrics& m) { return m.reacquired ? 1.0 : 0.0; }},
      {"lost_at_s", [](const RunMetrics& m) { return m.lost_at_s; }},
      {"reacquired_at_s", [](const RunMetrics& m) { return m.reacquired_at_s; }},
      {"time_without_tracking_s", [](const RunMetrics& m) { return m.time_without_tracking_s; }},
      {"max_error_untracked_mm", [](const RunMetrics& m) { return m.max_error_untracked_mm; }},
      {"return_to_tracking_s", [](const RunMetrics& m) { return m.return_to_tracking_s; }},
      {"search_path_m", [](const RunMetrics& m) { return m.search_path_m; }},
      {"safe_stop_at_s", [](const RunMetrics& m) { return m.safe_stop_at_s; }},
  };
  return columns;
}

RunRecord OkRecord(const std::string& id, const RunMetrics& m, double wall_time_s) {
  RunRecord r;
  r.id = id;
  r.status = "ok";
  r.wall_time_s = wall_time_s;
  r.realtime_factor = m.realtime_factor;
  for (const MetricColumn& c : MetricColumns()) r.metrics.push_back(c.get(m));
  return r;
}

std::string RecordJson(const RunRecord& r) {
  nlohmann::json metrics = nlohmann::json::object();
  for (std::size_t i = 0; i < r.metrics.size() && i < MetricColumns().size(); ++i) {
    metrics[MetricColumns()[i].name] = Number(r.metrics[i]);
  }
  const nlohmann::json j = {{"id", r.id},
                            {"status", r.status},
                            {"exit_status", r.exit_status},
                            {"error", r.error},
                            {"wall_time_s", r.wall_time_s},
                            {"realtime_factor", Number(r.realtime_factor)},
                            {"metrics", metrics}};
  return j.dump(2) + "\n";
}

RunRecord ReadRecord(const std::string& path, const std::string& id) {
  RunRecord r;
  r.id = id;
  std::ifstream in(path);
  if (!in) return r;
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("status") || !j["status"].is_string()) return r;
  r.status = j["status"].get<std::string>();
  if (r.status != "ok" && r.status != "failed") r.status = "missing";
  r.exit_status = j.value("exit_status", 0);
  r.error = j.value("error", std::string());
  r.wall_time_s = j.contains("wall_time_s") ? FromJson(j["wall_time_s"]) : 0.0;
  r.realtime_factor = j.contains("realtime_factor") ? FromJson(j["realtime_factor"]) : 0.0;
  if (r.status == "ok") {
    const nlohmann::json& m = j.contains("metrics") ? j["metrics"] : nlohmann::json::object();
    for (const MetricColumn& c : MetricColumns()) {
      if (!m.is_object() || !m.contains(c.name)) {  // an older or damaged record: rerun it
        r.status = "missing";
        r.metrics.clear();
        return r;
      }
      r.metrics.push_back(FromJson(m[c.name]));
    }
  }
  return r;
}

}  // namespace beamguide::sim::campaign
