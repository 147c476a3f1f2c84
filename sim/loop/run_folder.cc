#include "beamguide/sim/loop/run_folder.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "beamguide/common/atomic_file.h"
#include "beamguide/common/csv_cell.h"
#include "beamguide/common/revision.h"
#include "beamguide/common/errors.h"
#include "beamguide/sim/loop/json_number.h"
#include "beamguide/sim/loop/timeseries.h"

namespace beamguide::sim {

std::string EventsCsv(const RunResult& r) {
  std::ostringstream out;
  out << "time_s,kind,detail\n";
  // the detail is free text, always quoted
  for (const auto& e : r.events) out << CsvNumber(e.time_s) << ',' << CsvCell(e.kind) << ',' << QuotedCsvCell(e.detail) << '\n';
  return out.str();
}

std::string MetricsJson(const Scenario& s, const RunResult& r, const RunMetrics& m) {
  nlohmann::json j;
  j["beamguide"] = {{"version", BuildVersion()}, {"revision", BuildRevision()}};
  j["scenario"] = s.name;
  j["controller"] = s.controller.mode;
  j["sensor"] = s.sensor.type;
  j["detector"] = s.detector_name();
  j["seed"] = s.seed;
  // an interrupted run's metrics are those of the time it simulated
  j["complete"] = !r.interrupted;
  if (r.interrupted) j["interrupted_at_s"] = r.timing.simulated_s;
  j["settle_time_s"] = JsonNumber(m.settle_time_s);
  j["steady_error_mm"] = JsonNumber(m.steady_error_mm);
  j["steady_error_norm_mm"] = JsonNumber(m.steady_error_norm_mm);
  j["steady_vibration_mm"] = JsonNumber(m.steady_vibration_mm);
  j["lag_constant_x_mm"] = JsonNumber(m.lag_constant_x_mm);
  j["lag_constant_y_mm"] = JsonNumber(m.lag_constant_y_mm);
  j["max_error_mm"] = JsonNumber(m.max_error_mm);
  j["peak_error_accel_mm"] = JsonNumber(m.peak_error_accel_mm);
  j["lag_constant_mm"] = JsonNumber(m.lag_constant_mm);
  j["rms_error_constant_mm"] = JsonNumber(m.rms_error_constant_mm);
  j["final_error_mm"] = JsonNumber(m.final_error_mm);
  j["losses"] = m.losses;
  j["reacquired"] = m.reacquired;
  j["lost_at_s"] = JsonNumber(m.lost_at_s >= 0 ? m.lost_at_s : NAN);
  j["reacquired_at_s"] = JsonNumber(m.reacquired_at_s >= 0 ? m.reacquired_at_s : NAN);
  j["time_without_tracking_s"] = JsonNumber(m.time_without_tracking_s);
  j["max_error_untracked_mm"] = JsonNumber(m.max_error_untracked_mm);
  j["return_to_tracking_s"] = JsonNumber(m.return_to_tracking_s);
  j["search_path_m"] = JsonNumber(m.search_path_m);
  j["safe_stop_at_s"] = JsonNumber(m.safe_stop_at_s >= 0 ? m.safe_stop_at_s : NAN);
  j["realtime_factor"] = m.realtime_factor;
  j["frames"] = r.timing.frames;
  j["gate_rejected"] = {{"measurements", r.measurements_rejected}, {"encoder2_counts", r.encoder2_counts_rejected}};
  j["timing_s"] = {{"physics", r.timing.physics_s}, {"render", r.timing.render_s}, {"detect", r.timing.detect_s},
                   {"control", r.timing.control_s},  {"logging", r.timing.logging_s}, {"wall", r.timing.wall_s},
                   {"simulated", r.timing.simulated_s}};
  return j.dump(2) + "\n";
}

void WriteRunFolder(const std::string& dir, const Scenario& s, const RunResult& r, const RunMetrics& m) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create run folder " + dir + ": " + ec.message());
  YAML::Emitter config;
  config << s.Resolved();
  WriteFileAtomic(dir + "/config.yaml", std::string(config.c_str()) + "\n");
  WriteFileAtomic(dir + "/timeseries.csv", TimeSeriesCsv(r));
  WriteFileAtomic(dir + "/events.csv", EventsCsv(r));
  // metrics last: its presence says the folder is complete
  WriteFileAtomic(dir + "/metrics.json", MetricsJson(s, r, m));
}

}  // namespace beamguide::sim
