// The detector benchmark: every chosen detector on the same in-memory frames,
// per condition of the set, in parallel (RunTasks, common/task_pool.h) on the available cores.
//
//   data::BenchOptions opt;  opt.detectors = vision::SpotDetectorNames();  opt.threads = 2;
//   auto results = data::RunBench(manifest, frames, opt);   // detector x condition
//
// Frames are grouped by FrameRecord::condition (manifest order; frames without
// one form the group "all"). Each (detector, condition) task builds its own
// detector, Reset()s it and runs the group's frames in order, so the numbers
// do not depend on the thread count (only the timings do).
//
// Each detector gets what a calibrated system would know: gain_e_per_adu,
// offset_adu (= black_level_adu) and read_noise_e from the manifest, the
// condition's read_noise_e if it sets one; gauss-mle also gets sigma_px =
// spot_sigma_px (its fixed PSF width). Keys in BenchOptions::detector_config[name]
// override these.
//
// Statistics are vision::AccuracyStats (bias, per-axis RMSE, detection rate,
// false detections), with each frame's Cramer-Rao bound (vision::PixelGaussianCrlb
// at the true centre, signal and spot sigma) when the background is known
// (the condition's background_e_per_px). Without truth only the detection rate
// (found / frames) is known here; data/bench_agreement.h adds what can be
// known without it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "beamguide/data/dataset.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::data {

struct BenchOptions {
  std::vector<std::string> detectors;
  YAML::Node detector_config;  // optional map: detector name -> map of its keys
  int threads = 2;
  // Called after each finished task (from worker threads, serialised).
  std::function<void(int done, int total, const std::string& detector, const std::string& condition)> progress;
  bool keep_errors = true;  // keep per-frame errors (for histograms)
  bool exact_crlb = false;  // FrameCrlb(exact): the exact Poisson (x) Gaussian bound, slow
};

struct BenchResult {
  std::string detector;
  DatasetCondition condition;  // id and values ("all" and none without conditions)
  std::int64_t frames = 0;
  bool has_truth = false;
  double bias_u_px = std::numeric_limits<double>::quiet_NaN();
  double bias_v_px = std::numeric_limits<double>::quiet_NaN();
  double rmse_px = std::numeric_limits<double>::quiet_NaN();  // per axis: sqrt((rmse_u^2 + rmse_v^2) / 2)
  double crlb_px = std::numeric_limits<double>::quiet_NaN();  // same for the bound; NaN if unknown
  double rmse_over_crlb = std::numeric_limits<double>::quiet_NaN();
  double detection_rate = 0.0;   // found / frames with the spot on the sensor (all frames without truth)
  std::int64_t false_detections = -1;  // found without a spot or on a wrong spot; -1 without truth
  double us_per_frame = 0.0;     // mean Detect() wall time per frame (NaN: not timed here)
  double us_per_frame_median = 0.0;  // its median (robust to preemption on a shared machine)
  std::vector<float> err_u_px, err_v_px;  // measured - true, found frames with truth
  std::vector<float> us;                  // per-frame Detect() time
};

// The read noise and background a frame of `condition` was taken with (NaN: unknown).
struct SensorNoise {
  double background_e_per_px = std::numeric_limits<double>::quiet_NaN();
  double read_noise_e = 0.0;
};
SensorNoise NoiseOf(const DatasetManifest& manifest, const DatasetCondition& condition);
// The per-axis Cramer-Rao bound of one frame (sd_u, sd_v); false if unknown
// (no spot, or the background is not known).
// `exact` selects vision::CrlbNoise::kExact (a numerical integral per pixel: slow); the default is
// kShiftedPoisson (Huang 2013: Fisher information 1 / (mu + rn^2) per pixel, microseconds).
bool FrameCrlb(const vision::SpotTruth& truth, const SensorNoise& noise, double& sd_u_px, double& sd_v_px,
               bool exact = false);

// The keys `detector` gets for frames of `condition`: the sensor model from the
// manifest and condition (see above), overridden by user[detector].
YAML::Node BenchDetectorConfig(const std::string& detector, const DatasetManifest& manifest,
                               const DatasetCondition& condition, const YAML::Node& user);

// Runs the benchmark. Throws ConfigError for an unknown detector or key.
std::vector<BenchResult> RunBench(const DatasetManifest& manifest, const std::vector<FrameRecord>& frames,
                                  const BenchOptions& options);

// Scores answers made elsewhere (`answers[i]` is the answer for `frames[i]`)
// exactly as RunBench scores a built-in detector: the same groups, bounds and
// statistics, one result per condition named `detector`. `us[i]`, if given,
// is the time answers[i] took; without it us_per_frame and its median are NaN.
std::vector<BenchResult> ScoreAnswers(const std::string& detector, const DatasetManifest& manifest,
                                      const std::vector<FrameRecord>& frames,
                                      const std::vector<vision::SpotMeasurement>& answers,
                                      const BenchOptions& options, const std::vector<double>& us = {});

// Table with one row per result: detector, condition id and values, frames,
// bias_u_px, bias_v_px, rmse_px, crlb_px, rmse_over_crlb, detection_rate,
// false_detections, us_per_frame. `markdown` selects a Markdown table, else CSV.
std::string BenchTable(const std::vector<BenchResult>& results, bool markdown);

}  // namespace beamguide::data
