#include "beamguide/data/bench_runner.h"
#include "beamguide/data/table.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "beamguide/common/errors.h"
#include "beamguide/common/task_pool.h"
#include "beamguide/data/csv.h"
#include "beamguide/vision/accuracy_stats.h"
#include "beamguide/vision/crlb.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::data {

namespace {

struct Group {
  DatasetCondition condition;
  std::vector<const FrameRecord*> frames;
};

std::vector<Group> GroupFrames(const DatasetManifest& m, const std::vector<FrameRecord>& frames) {
  std::vector<Group> groups;
  std::map<std::string, std::size_t> at;
  for (const auto& c : m.conditions) {
    at[c.id] = groups.size();
    groups.push_back({c, {}});
  }
  for (const auto& f : frames) {
    const std::string id = f.condition.empty() ? "all" : f.condition;
    auto it = at.find(id);
    if (it == at.end()) {
      it = at.emplace(id, groups.size()).first;
      groups.push_back({DatasetCondition{id, {}}, {}});
    }
    groups[it->second].frames.push_back(&f);
  }
  std::vector<Group> used;
  for (auto& g : groups) {
    if (!g.frames.empty()) used.push_back(std::move(g));
  }
  return used;
}

}  // namespace

YAML::Node BenchDetectorConfig(const std::string& detector, const DatasetManifest& m, const DatasetCondition& c,
                               const YAML::Node& user) {
  YAML::Node config(YAML::NodeType::Map);
  config["gain_e_per_adu"] = m.gain_e_per_adu;
  config["offset_adu"] = m.black_level_adu;
  const double rn = c.Get("read_noise_e", m.read_noise_e);
  if (rn > 0.0) config["read_noise_e"] = rn;
  const double sigma = c.Get("spot_sigma_px", std::numeric_limits<double>::quiet_NaN());
  if (detector == "gauss-mle" && std::isfinite(sigma)) config["sigma_px"] = sigma;
  if (user && user.IsMap() && user[detector]) {
    const YAML::Node mine = user[detector];
    if (!mine.IsMap()) throw ConfigError("detector_config." + detector + ": expected a map of keys");
    for (const auto& kv : mine) config[kv.first.as<std::string>()] = kv.second;
  }
  return config;
}

namespace {

// per-frame bounds of a group, computed once for all detectors
struct Bounds {
  std::vector<double> sd_u, sd_v;  // 0 where unknown
};

Bounds GroupBounds(const DatasetManifest& m, const Group& g, bool exact) {
  Bounds b;
  const SensorNoise noise = NoiseOf(m, g.condition);
  for (const FrameRecord* f : g.frames) {
    double su = 0.0, sv = 0.0;
    if (!f->has_truth || !FrameCrlb(f->truth, noise, su, sv, exact)) su = sv = 0.0;
    b.sd_u.push_back(su);
    b.sd_v.push_back(sv);
  }
  return b;
}

// The statistics of one group from each frame's answer (`us` per frame, or
// empty when the answers were not timed here): what bench reports for a
// built-in detector and score for answers made elsewhere.
BenchResult Summarise(const std::string& detector_name, const Group& group, const Bounds& bounds,
                      const std::vector<vision::SpotMeasurement>& answers, const std::vector<double>& us,
                      bool keep_errors) {
  BenchResult r;
  r.detector = detector_name;
  r.condition = group.condition;
  r.frames = static_cast<std::int64_t>(group.frames.size());
  vision::AccuracyStats stats;
  double total_us = 0.0;
  std::int64_t found = 0;
  for (std::size_t i = 0; i < group.frames.size(); ++i) {
    const FrameRecord* f = group.frames[i];
    const vision::SpotMeasurement& meas = answers[i];
    const double frame_us = us.empty() ? 0.0 : us[i];
    total_us += frame_us;
    found += meas.found() ? 1 : 0;
    if (keep_errors && !us.empty()) r.us.push_back(static_cast<float>(frame_us));
    if (!f->has_truth) continue;
    r.has_truth = true;
    stats.Add(meas, f->truth, frame_us, bounds.sd_u[i], bounds.sd_v[i]);
    if (meas.found() && f->truth.beam_on && f->truth.on_active_area && keep_errors) {
      r.err_u_px.push_back(static_cast<float>(meas.u_px - f->truth.u_px));
      r.err_v_px.push_back(static_cast<float>(meas.v_px - f->truth.v_px));
    }
  }
  if (r.has_truth) {
    const vision::AccuracyStats::Summary s = stats.summary();
    r.detection_rate = s.detection_rate;
    r.false_detections = s.false_detections;
    if (s.detected > 0) {
      r.bias_u_px = s.bias_u_px;
      r.bias_v_px = s.bias_v_px;
      r.rmse_px = s.rmse_px;
    }
    // the bound is the condition's, whatever the detector found: rms over the spot frames
    double sum2 = 0.0;
    std::int64_t n = 0;
    for (std::size_t i = 0; i < bounds.sd_u.size(); ++i) {
      if (bounds.sd_u[i] > 0.0 && bounds.sd_v[i] > 0.0) {
        sum2 += 0.5 * (bounds.sd_u[i] * bounds.sd_u[i] + bounds.sd_v[i] * bounds.sd_v[i]);
        ++n;
      }
    }
    if (n > 0) r.crlb_px = std::sqrt(sum2 / static_cast<double>(n));
    if (s.detected > 0 && s.crlb_u_px > 0.0) r.rmse_over_crlb = s.rmse_over_crlb;
  } else {
    r.detection_rate = r.frames ? static_cast<double>(found) / static_cast<double>(r.frames) : 0.0;
  }
  if (us.empty()) {
    r.us_per_frame = r.us_per_frame_median = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.us_per_frame = r.frames ? total_us / static_cast<double>(r.frames) : 0.0;
  if (!r.us.empty()) {
    std::vector<float> sorted = r.us;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    r.us_per_frame_median = sorted[sorted.size() / 2];
  }
  return r;
}

BenchResult RunTask(const std::string& detector_name, const Group& group, const Bounds& bounds,
                    const DatasetManifest& m, const vision::CameraModel& camera, const BenchOptions& options) {
  auto detector = vision::MakeSpotDetector(
      detector_name, BenchDetectorConfig(detector_name, m, group.condition, options.detector_config), camera);
  detector->Reset();
  std::vector<vision::SpotMeasurement> answers;
  std::vector<double> us;
  answers.reserve(group.frames.size());
  us.reserve(group.frames.size());
  for (const FrameRecord* f : group.frames) {
    const auto a = std::chrono::steady_clock::now();
    answers.push_back(detector->Detect(f->frame));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
  }
  return Summarise(detector_name, group, bounds, answers, us, options.keep_errors);
}

}  // namespace

SensorNoise NoiseOf(const DatasetManifest& manifest, const DatasetCondition& condition) {
  SensorNoise n;
  n.background_e_per_px = condition.Get("background_e_per_px", std::numeric_limits<double>::quiet_NaN());
  n.read_noise_e = condition.Get("read_noise_e", manifest.read_noise_e);
  return n;
}

bool FrameCrlb(const vision::SpotTruth& truth, const SensorNoise& noise, double& sd_u_px, double& sd_v_px,
               bool exact) {
  if (!truth.beam_on || !truth.on_active_area || !std::isfinite(noise.background_e_per_px)) return false;
  if (!(truth.signal_e > 0.0) || !(truth.sigma_u_px > 0.0) || !(truth.sigma_v_px > 0.0)) return false;
  vision::CrlbSpot spot;
  spot.u_px = truth.u_px;
  spot.v_px = truth.v_px;
  spot.sigma_px = 0.5 * (truth.sigma_u_px + truth.sigma_v_px);
  spot.signal_e = truth.signal_e;
  spot.background_e = noise.background_e_per_px;
  spot.read_noise_e = noise.read_noise_e;
  spot.half_window_px = std::max(3, static_cast<int>(std::ceil(4.0 * spot.sigma_px)));
  try {
    const vision::CrlbResult b =
        vision::PixelGaussianCrlb(spot, exact ? vision::CrlbNoise::kExact : vision::CrlbNoise::kShiftedPoisson);
    sd_u_px = b.sd_u_px;
    sd_v_px = b.sd_v_px;
  } catch (const ConfigError&) {
    return false;
  }
  return std::isfinite(sd_u_px) && std::isfinite(sd_v_px) && sd_u_px > 0.0 && sd_v_px > 0.0;
}

std::vector<BenchResult> RunBench(const DatasetManifest& manifest, const std::vector<FrameRecord>& frames,
                                  const BenchOptions& options) {
  const std::vector<Group> groups = GroupFrames(manifest, frames);
  const vision::CameraModel camera(manifest.camera);
  // fail early, in this thread, on an unknown detector or key
  for (const auto& d : options.detectors) {
    for (const auto& g : groups) vision::MakeSpotDetector(d, BenchDetectorConfig(d, manifest, g.condition, options.detector_config), camera);
  }
  struct Task {
    std::size_t detector, group;
  };
  std::vector<Task> tasks;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (std::size_t d = 0; d < options.detectors.size(); ++d) tasks.push_back({d, g});
  }
  // the bounds of every group, in parallel too
  std::vector<Bounds> bounds(groups.size());
  RunTasks(groups.size(), options.threads,
           [&](std::size_t g) { bounds[g] = GroupBounds(manifest, groups[g], options.exact_crlb); });
  std::vector<BenchResult> results(tasks.size());
  std::mutex mutex;
  int done = 0;
  RunTasks(tasks.size(), options.threads, [&](std::size_t i) {
    const std::string& name = options.detectors[tasks[i].detector];
    const Group& group = groups[tasks[i].group];
    results[i] = RunTask(name, group, bounds[tasks[i].group], manifest, camera, options);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (options.progress) options.progress(done, static_cast<int>(tasks.size()), name, group.condition.id);
  });
  // detector-major order: every condition of the first detector, then the next
  std::vector<BenchResult> ordered;
  for (std::size_t d = 0; d < options.detectors.size(); ++d) {
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      if (tasks[i].detector == d) ordered.push_back(std::move(results[i]));
    }
  }
  return ordered;
}

std::vector<BenchResult> ScoreAnswers(const std::string& detector, const DatasetManifest& manifest,
                                      const std::vector<FrameRecord>& frames,
                                      const std::vector<vision::SpotMeasurement>& answers,
                                      const BenchOptions& options, const std::vector<double>& us) {
  if (answers.size() != frames.size() || (!us.empty() && us.size() != frames.size())) {
    throw ConfigError("ScoreAnswers: " + std::to_string(answers.size()) + " answers and " +
                      std::to_string(us.size()) + " timings for " + std::to_string(frames.size()) + " frames");
  }
  const std::vector<Group> groups = GroupFrames(manifest, frames);
  std::vector<BenchResult> results(groups.size());
  RunTasks(groups.size(), options.threads, [&](std::size_t g) {
    const Bounds bounds = GroupBounds(manifest, groups[g], options.exact_crlb);
    std::vector<vision::SpotMeasurement> mine;
    std::vector<double> mine_us;
    mine.reserve(groups[g].frames.size());
    for (const FrameRecord* f : groups[g].frames) {
      const auto i = static_cast<std::size_t>(f - frames.data());
      mine.push_back(answers[i]);
      if (!us.empty()) mine_us.push_back(us[i]);
    }
    results[g] = Summarise(detector, groups[g], bounds, mine, mine_us, options.keep_errors);
  });
  return results;
}

std::string BenchTable(const std::vector<BenchResult>& results, bool markdown) {
  // the union of condition keys, in first-seen order
  std::vector<std::string> keys;
  for (const auto& r : results) {
    for (const auto& [k, v] : r.condition.values) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  }
  std::vector<std::string> header = {"detector", "condition"};
  header.insert(header.end(), keys.begin(), keys.end());
  for (const char* h : {"frames", "bias_u_px", "bias_v_px", "rmse_px", "crlb_px", "rmse_over_crlb",
                        "detection_rate", "false_detections", "us_per_frame", "us_per_frame_median"}) {
    header.push_back(h);
  }
  ResultTable table(header, markdown);
  auto num = [&](double v, int precision) { return table.Number(v, precision); };
  for (const auto& r : results) {
    std::vector<std::string> cells = {r.detector, r.condition.id};
    for (const auto& k : keys) cells.push_back(num(r.condition.Get(k, std::numeric_limits<double>::quiet_NaN()), 6));
    cells.push_back(std::to_string(r.frames));
    cells.push_back(num(r.bias_u_px, 3));
    cells.push_back(num(r.bias_v_px, 3));
    cells.push_back(num(r.rmse_px, 3));
    cells.push_back(num(r.crlb_px, 3));
    cells.push_back(num(r.rmse_over_crlb, 3));
    cells.push_back(num(r.detection_rate, 4));
    cells.push_back(r.false_detections < 0 ? table.Missing() : std::to_string(r.false_detections));
    cells.push_back(num(r.us_per_frame, 3));
    cells.push_back(num(r.us_per_frame_median, 3));
    table.Row(cells);
  }
  return table.str();
}

}  // namespace beamguide::data
