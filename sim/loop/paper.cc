#include "beamguide/sim/loop/paper.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "beamguide/common/errors.h"
#include "beamguide/common/revision.h"
#include "beamguide/common/threads.h"
#include "beamguide/control/kinematics.h"
#include "beamguide/guidance/path_program.h"
#include "beamguide/sim/loop/closed_loop.h"
#include "beamguide/sim/loop/json_number.h"
#include "beamguide/sim/loop/run_folder.h"

namespace beamguide::sim {

std::vector<PaperRun> PaperRuns(const std::string& dir) {
  const char* table[][2] = {
      {"impulse_joint", "impulse_joint.yaml"},
      {"impulse_endpoint", "impulse_endpoint.yaml"},
      {"load_joint", "load_joint.yaml"},
      {"load_endpoint", "load_endpoint.yaml"},
      {"tracking_paper_along", "tracking_paper_along.yaml"},
      {"tracking_paper_across", "tracking_paper_across.yaml"},
      {"tracking_improved_along", "tracking_improved_along.yaml"},
      {"tracking_improved_across", "tracking_improved_across.yaml"},
      {"reacquisition", "reacquisition.yaml"},
      {"tolerance_joint", "tolerance_joint.yaml"},
      {"tolerance_endpoint", "tolerance_endpoint.yaml"},
  };
  std::vector<PaperRun> runs;
  for (const auto& row : table) {
    PaperRun r;
    r.key = row[0];
    r.scenario = dir + "/" + row[1];
    r.loaded = LoadScenario(r.scenario);
    // LoadScenario checked every block: all configuration errors surface before any run
    runs.push_back(std::move(r));
  }
  return runs;
}

void RunPaper(std::vector<PaperRun>& runs, const std::string& out, int threads, bool plots) {
  std::atomic<size_t> next{0};
  std::mutex io;
  std::exception_ptr failure;
  auto worker = [&]() {
    for (size_t i; (i = next++) < runs.size();) {
      try {
        PaperRun& r = runs[i];
        const RunResult result = RunScenario(r.loaded);
        r.metrics = ComputeMetrics(r.loaded, result);
        r.wall_s = result.timing.wall_s;
        WriteRunFolder(out + "/" + r.key, r.loaded, result, r.metrics);
        if (plots) PlotRunFolder(out + "/" + r.key);
        std::lock_guard<std::mutex> lock(io);
        std::fprintf(stderr, "paper: %-26s done (%.1f s simulated in %.1f s)\n", r.key.c_str(),
                     result.timing.simulated_s, result.timing.wall_s);
      } catch (...) {
        std::lock_guard<std::mutex> lock(io);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  // at most one thread per run (and no more than the system sensibly runs)
  const std::size_t most = std::max<std::size_t>(1, std::min<std::size_t>(runs.size(), MaxWorkerThreads()));
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), 1, most);
  StartThreads(pool, workers, worker, [&] { next = runs.size(); });
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

namespace {

const PaperRun& Find(const std::vector<PaperRun>& runs, const std::string& key) {
  for (const auto& r : runs) {
    if (r.key == key) return r;
  }
  throw std::runtime_error("paper: no run " + key);
}

// The runs that the summary and the report quote, looked up once.
struct PaperNumbers {
  RunMetrics impulse_joint, impulse_endpoint, load_joint, load_endpoint;
  RunMetrics tracking_paper_along, tracking_paper_across, tracking_improved_along, tracking_improved_across;
  RunMetrics reacquisition, tolerance_joint, tolerance_endpoint;
  double tolerance_predicted_mm = 0.0;
};

PaperNumbers Collect(const std::vector<PaperRun>& runs) {
  PaperNumbers n;
  n.impulse_joint = Find(runs, "impulse_joint").metrics;
  n.impulse_endpoint = Find(runs, "impulse_endpoint").metrics;
  n.load_joint = Find(runs, "load_joint").metrics;
  n.load_endpoint = Find(runs, "load_endpoint").metrics;
  n.tracking_paper_along = Find(runs, "tracking_paper_along").metrics;
  n.tracking_paper_across = Find(runs, "tracking_paper_across").metrics;
  n.tracking_improved_along = Find(runs, "tracking_improved_along").metrics;
  n.tracking_improved_across = Find(runs, "tracking_improved_across").metrics;
  n.reacquisition = Find(runs, "reacquisition").metrics;
  n.tolerance_joint = Find(runs, "tolerance_joint").metrics;
  n.tolerance_endpoint = Find(runs, "tolerance_endpoint").metrics;
  n.tolerance_predicted_mm = PredictedToleranceMiss(Find(runs, "tolerance_joint").loaded) * 1e3;
  return n;
}


std::string Fmt(double x, int digits = 2) {
  if (!std::isfinite(x)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

}  // namespace

double PredictedToleranceMiss(const Scenario& s) {
  // the joint controller servoes the nominal inverse kinematics of the
  // target; the true arm puts the tip at FK_true of those joint readings
  Eigen::Vector2d target(0, 0);
  for (const auto& seg : s.guidance.program.segments) {
    if (seg.type == "move_to" || seg.type == "line") target = {seg.to_m[0], seg.to_m[1]};
  }
  const ArmPlant::GeometryParams& g = s.arm.plant.geometry;
  const control::TwoLinkGeometry nominal = s.NominalModel().geometry;
  const control::TwoLinkGeometry truth{g.true_link1_m(), g.true_link2_m()};
  Eigen::Vector2d q;
  if (!control::InverseKinematics(nominal, target, control::ElbowBranch::kPositive, &q)) return NAN;
  q[0] += g.joint1_zero_offset_rad;
  q[1] += g.joint2_zero_offset_rad + g.link_angle_error_rad;
  return (control::ForwardKinematics(truth, q) - target).norm();
}

std::string PaperSummaryJson(const std::vector<PaperRun>& runs, double realtime_factor) {
  const PaperNumbers n = Collect(runs);
  const auto &ij = n.impulse_joint, &ie = n.impulse_endpoint, &lj = n.load_joint, &le = n.load_endpoint;
  const auto &tp = n.tracking_paper_along, &ta = n.tracking_improved_along, &tc = n.tracking_improved_across;
  const auto& re = n.reacquisition;
  // "improved" reports the worse of the two directions
  const bool across_worse = tc.rms_error_constant_mm > ta.rms_error_constant_mm;
  const auto& worse = across_worse ? tc : ta;
  nlohmann::json j;
  j["beamguide"] = {{"version", BuildVersion()}, {"revision", BuildRevision()}};
  j["impulse"]["joint"] = {{"settle_time_s", JsonNumber(ij.settle_time_s)}, {"steady_error_mm", JsonNumber(ij.steady_error_mm)}};
  j["impulse"]["endpoint"] = {{"settle_time_s", JsonNumber(ie.settle_time_s)}, {"steady_error_mm", JsonNumber(ie.steady_error_mm)}};
  j["constant_load"]["joint"] = {{"steady_deviation_mm", JsonNumber(lj.steady_error_mm)}};
  j["constant_load"]["endpoint"] = {{"steady_deviation_mm", JsonNumber(le.steady_error_mm)}};
  j["tracking"]["paper_law"] = {{"peak_error_accel_mm", JsonNumber(tp.peak_error_accel_mm)},
                                {"steady_error_mm", JsonNumber(tp.rms_error_constant_mm)},
                                {"lag_mm", JsonNumber(tp.lag_constant_mm)}};
  j["tracking"]["improved"] = {{"peak_error_accel_mm", JsonNumber(std::max(ta.peak_error_accel_mm, tc.peak_error_accel_mm))},
                               {"steady_error_mm", JsonNumber(worse.rms_error_constant_mm)},
                               {"lag_mm", JsonNumber(worse.lag_constant_mm)},
                               {"worse_direction", across_worse ? "across" : "along"}};
  j["reacquisition"] = {{"reacquired", re.reacquired},
                        {"lost_at_s", JsonNumber(re.lost_at_s >= 0 ? re.lost_at_s : NAN)},
                        {"reacquired_at_s", JsonNumber(re.reacquired_at_s >= 0 ? re.reacquired_at_s : NAN)},
                        {"final_error_mm", JsonNumber(re.final_error_mm)}};
  j["tolerance"] = {{"joint_miss_mm", JsonNumber(n.tolerance_joint.final_error_mm)},
                    {"joint_predicted_miss_mm", JsonNumber(n.tolerance_predicted_mm)},
                    {"endpoint_final_error_mm", JsonNumber(n.tolerance_endpoint.final_error_mm)}};
  j["realtime_factor"] = realtime_factor;
  return j.dump(2) + "\n";
}

std::string PaperReportMarkdown(const std::vector<PaperRun>& runs, double rtf, double wall_s) {
  const PaperNumbers n = Collect(runs);
  const auto &ij = n.impulse_joint, &ie = n.impulse_endpoint, &lj = n.load_joint, &le = n.load_endpoint;
  const auto &tp = n.tracking_paper_along, &tpx = n.tracking_paper_across;
  const auto &ta = n.tracking_improved_along, &tc = n.tracking_improved_across;
  const auto &re = n.reacquisition, &te = n.tolerance_endpoint;
  std::ostringstream o;
  o << "# Koren & Shoham (1987), section 4, reproduced by beamguide\n\n"
    << "Every run is image-in-loop: a Bullet arm with a 6 Hz flexible link, a steering mirror with a "
       "0.01 s motor lag, a 128 x 128 camera rendered every 0.8 ms with shot, read and dark noise, the "
    << Find(runs, "impulse_endpoint").loaded.detector_name()
    << " detector, and the controller seeing only the detector, the coarse 512-count joint-2 encoder and "
       "the guidance system's announcements (joint control: fine encoders on both joints). Each row's run "
       "folder holds the configuration, time series, events, metrics and plots.\n\n"
    << "| experiment | quantity | paper | beamguide |\n|---|---|---|---|\n"
    << "| 4.1 impulse (Figs. 4-6) | time to stay within 0.12 mm, joint control | 1.2 s | " << Fmt(ij.settle_time_s) << " s |\n"
    << "| | same, endpoint control | 0.75 s | " << Fmt(ie.settle_time_s) << " s |\n"
    << "| | ratio joint / endpoint | 1.6 | " << Fmt(ij.settle_time_s / ie.settle_time_s) << " |\n"
    << "| | steady error, joint control (backlash) | visible | " << Fmt(ij.steady_error_mm, 3) << " mm |\n"
    << "| | steady error, endpoint control | vanishes | " << Fmt(ie.steady_error_mm, 4) << " mm |\n"
    << "| | residual vibration (RMS about it), endpoint control | - | " << Fmt(ie.steady_vibration_mm, 4)
    << " mm |\n"
    << "| 4.2 constant 5 N load (Figs. 7-9) | deviation, joint control | ~0.6 mm | " << Fmt(lj.steady_error_mm) << " mm |\n"
    << "| | deviation, endpoint control | cancelled | " << Fmt(le.steady_error_mm, 4) << " mm |\n"
    << "| 4.3 tracking 0.1 m/s (Fig. 10), 1987 law (proportional; across link 2 the designed compensator), "
       "along link 2 | peak error while accelerating | ~2 mm | "
    << Fmt(tp.peak_error_accel_mm) << " mm |\n"
    << "| | error at constant speed: lag (mean) / RMS | ~0.5 mm | " << Fmt(tp.lag_constant_mm) << " / "
    << Fmt(tp.rms_error_constant_mm) << " mm |\n"
    << "| | of it along link 2 (v / kp_x) / across (the beam's direction turns in T) | - | "
    << Fmt(tp.lag_constant_x_mm) << " / " << Fmt(tp.lag_constant_y_mm) << " mm |\n"
    << "| | 1987 law across link 2 (flexible axis): constant-speed RMS error | - | " << Fmt(tpx.rms_error_constant_mm)
    << " mm" << (tpx.losses ? " (beam lost)" : "") << " |\n"
    << "| | improved law (integral + feed-forward), along: peak / lag / RMS at constant speed | - | "
    << Fmt(ta.peak_error_accel_mm) << " / " << Fmt(ta.lag_constant_mm, 3) << " / " << Fmt(ta.rms_error_constant_mm, 3)
    << " mm |\n"
    << "| | improved law, across: peak / lag / RMS at constant speed | - | " << Fmt(tc.peak_error_accel_mm) << " / "
    << Fmt(tc.lag_constant_mm, 3) << " / " << Fmt(tc.rms_error_constant_mm, 3) << " mm |\n"
    << "| 4.4 re-acquisition (Fig. 11) | beam found again, endpoint control takes over | yes | "
    << (re.reacquired ? "yes" : "no") << " (lost " << Fmt(re.lost_at_s) << " s, back " << Fmt(re.reacquired_at_s)
    << " s) |\n"
    << "| | final error | within 0.1 mm | " << Fmt(re.final_error_mm, 3) << " mm |\n"
    << "| section 2: tolerances (links +1 mm, joint-2 zero +0.5 deg) | joint control miss (predicted) | - | "
    << Fmt(n.tolerance_joint.final_error_mm) << " mm (" << Fmt(n.tolerance_predicted_mm) << " mm) |\n"
    << "| | endpoint control final error | within 0.1 mm | " << Fmt(te.final_error_mm, 3) << " mm |\n\n"
    << "Made by beamguide " << BuildVersion() << " (revision " << BuildRevision() << ").\n\n"
    << "Real-time factor of the image-in-loop runs: " << Fmt(rtf, 1) << " simulated seconds per wall second; "
    << "all runs took " << Fmt(wall_s, 1) << " s of wall time.\n\n"
    << "Settling is measured as the paper did: the time after the event from which the vibration about the "
       "final position stays within 0.12 mm; the final offset is the steady error.\n\n"
    << "The flexible axis of every endpoint run uses one compensator, designed on the arm's measured "
       "frequency response (`beamguide identify`, docs/flexible_axis.md): a notch at the 4 Hz resonance of "
       "the sliding drive and link, and a dither on joint 2 that keeps its motor out of stiction.\n\n"
    << "## Figures\n\n"
    << "- `fig04_05_impulse.png`: tip error along the flexible axis after the impulse, joint vs endpoint control\n"
    << "- `fig06_impulse_speed_ref.png`: joint-2 speed reference after the impulse\n"
    << "- `fig07_08_load.png`, `fig09_load_speed_ref.png`: the 5 N load\n"
    << "- `fig10_tracking.png`: tracking error and joint-2 speed reference, along link 2\n"
    << "- `fig10b_tracking_across.png`: the same across link 2 (the flexible axis)\n"
    << "- `fig11_reacquisition.png`: loss, autonomous motion and re-acquisition\n";
  return o.str();
}

}  // namespace beamguide::sim
