#include "beamguide/sim/loop/timeseries.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "beamguide/common/csv_cell.h"
#include "beamguide/control/supervisor.h"

namespace beamguide::sim {

namespace {

std::string Flag(bool b) { return b ? "1" : "0"; }

}  // namespace

const std::vector<TimeSeriesColumn>& TimeSeriesColumns() {
  // clang-format off
  static const std::vector<TimeSeriesColumn> columns = {
      {"time_s", "s", "control tick time", true, [](const LoopSample& r) { return CsvNumber(r.time_s); }},
      {"mode", "", "supervisor mode (tracking, lost, predicting, heading_to_target, searching, reacquiring, safe_stop) or joint", false,
       [](const LoopSample& r) { return std::string(r.joint_control ? "joint" : control::ToString(r.mode)); }},
      {"beam_on", "", "1: the guidance system's beam is on", true, [](const LoopSample& r) { return Flag(r.beam_on); }},
      {"true_x_m", "m", "true beam offset on the detector along link 2", true, [](const LoopSample& r) { return CsvNumber(r.true_x_m); }},
      {"true_y_m", "m", "true beam offset across link 2 (the flexible axis)", true, [](const LoopSample& r) { return CsvNumber(r.true_y_m); }},
      {"meas_found", "", "1: the newest measurement found the spot", true, [](const LoopSample& r) { return Flag(r.meas_found); }},
      {"meas_status", "", "status of the newest measurement", false,
       [](const LoopSample& r) { return std::string(vision::ToString(r.meas_status)); }},
      {"meas_x_m", "m", "measured offset along link 2 (0 when not found)", true, [](const LoopSample& r) { return CsvNumber(r.meas_x_m); }},
      {"meas_y_m", "m", "measured offset across link 2", true, [](const LoopSample& r) { return CsvNumber(r.meas_y_m); }},
      {"q1_rad", "rad", "true joint-1 angle", true, [](const LoopSample& r) { return CsvNumber(r.q1_rad); }},
      {"q2_rad", "rad", "true joint-2 angle", true, [](const LoopSample& r) { return CsvNumber(r.q2_rad); }},
      {"theta1_est_rad", "rad", "the controller's joint-1 estimate", true, [](const LoopSample& r) { return CsvNumber(r.theta1_est_rad); }},
      {"theta2_est_rad", "rad", "the controller's joint-2 estimate", true, [](const LoopSample& r) { return CsvNumber(r.theta2_est_rad); }},
      {"encoder2", "count", "joint-2 encoder count", true, [](const LoopSample& r) { return std::to_string(r.encoder2); }},
      {"qd1_motion_rad_s", "rad/s", "joint-1 motion command (the law, blended)", true, [](const LoopSample& r) { return CsvNumber(r.qd1_motion_rad_s); }},
      {"qd2_motion_rad_s", "rad/s", "joint-2 motion command", true, [](const LoopSample& r) { return CsvNumber(r.qd2_motion_rad_s); }},
      {"qd1_dither_rad_s", "rad/s", "joint-1 drive dither (the drive gets motion + dither)", true, [](const LoopSample& r) { return CsvNumber(r.qd1_dither_rad_s); }},
      {"qd2_dither_rad_s", "rad/s", "joint-2 drive dither", true, [](const LoopSample& r) { return CsvNumber(r.qd2_dither_rad_s); }},
      {"beam_x_m", "m", "where the beam lands on the work plane (x)", true, [](const LoopSample& r) { return CsvNumber(r.beam_x_m); }},
      {"beam_y_m", "m", "where the beam lands on the work plane (y)", true, [](const LoopSample& r) { return CsvNumber(r.beam_y_m); }},
      {"cmd_x_m", "m", "programmed spot (x)", true, [](const LoopSample& r) { return CsvNumber(r.cmd_x_m); }},
      {"cmd_y_m", "m", "programmed spot (y)", true, [](const LoopSample& r) { return CsvNumber(r.cmd_y_m); }},
      {"tip_x_m", "m", "true tip (x)", true, [](const LoopSample& r) { return CsvNumber(r.tip_x_m); }},
      {"tip_y_m", "m", "true tip (y)", true, [](const LoopSample& r) { return CsvNumber(r.tip_y_m); }},
      {"target_x_m", "m", "announced final location of the segment (x)", true, [](const LoopSample& r) { return CsvNumber(r.target_x_m); }},
      {"target_y_m", "m", "announced final location (y)", true, [](const LoopSample& r) { return CsvNumber(r.target_y_m); }},
      {"deflection_m", "m", "tip bending along the flexible axis", true, [](const LoopSample& r) { return CsvNumber(r.deflection_m); }},
      {"ref_x_m", "m", "the recovery law's reference while the beam is lost (x; empty when none)", true, [](const LoopSample& r) { return CsvNumber(r.ref_x_m); }},
      {"ref_y_m", "m", "the recovery law's reference (y)", true, [](const LoopSample& r) { return CsvNumber(r.ref_y_m); }},
      {"resonance_est_hz", "Hz", "the controller's on-line estimate of the flexible axis' resonance, the last accepted (nan: none yet)", true, [](const LoopSample& r) { return CsvNumber(r.resonance_est_hz); }},
      {"resonance_fit_hz", "Hz", "the estimator's last fit, accepted or not (nan: none yet)", true, [](const LoopSample& r) { return CsvNumber(r.resonance_fit_hz); }},
      {"resonance_fit_accepted", "", "1: the last fit passed the estimator's confidence tests", true, [](const LoopSample& r) { return Flag(r.resonance_fit_accepted); }},
      {"law_resonance_hz", "Hz", "the resonance the follower's law is applied at (0: not frequency-scaled)", true, [](const LoopSample& r) { return CsvNumber(r.law_resonance_hz); }},
  };
  // clang-format on
  return columns;
}

std::string TimeSeriesCsv(const RunResult& result) {
  const auto& columns = TimeSeriesColumns();
  std::ostringstream out;
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c].name;
  out << '\n';
  for (const LoopSample& row : result.samples) {
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c].cell(row);
    out << '\n';
  }
  return out.str();
}

}  // namespace beamguide::sim
