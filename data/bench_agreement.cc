#include "beamguide/data/bench_agreement.h"
#include "beamguide/data/table.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "beamguide/common/errors.h"
#include "beamguide/common/task_pool.h"
#include "beamguide/data/bench_runner.h"
#include "beamguide/data/csv.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::data {

namespace {

// One detector over all frames: in order, then each frame twice from scratch.
struct Pass {
  std::vector<vision::SpotMeasurement> measurements;
  std::vector<double> us;
  bool repeatable = true;
  double repeat_max_diff_px = 0.0;
};

bool SameNumber(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool Identical(const vision::SpotMeasurement& a, const vision::SpotMeasurement& b) {
  return a.status == b.status && SameNumber(a.u_px, b.u_px) && SameNumber(a.v_px, b.v_px) &&
         SameNumber(a.cov_uu_px2, b.cov_uu_px2) && SameNumber(a.cov_vv_px2, b.cov_vv_px2) &&
         SameNumber(a.signal, b.signal) && SameNumber(a.sigma_px, b.sigma_px);
}

double CentreDifference(const vision::SpotMeasurement& a, const vision::SpotMeasurement& b) {
  if (a.status != b.status) return std::numeric_limits<double>::infinity();
  const double d = std::max(std::abs(a.u_px - b.u_px), std::abs(a.v_px - b.v_px));
  return std::isnan(d) ? 0.0 : d;
}

Pass RunDetector(const std::string& name, const DatasetManifest& manifest, const std::vector<FrameRecord>& frames,
                 const vision::CameraModel& camera, const YAML::Node& user_config) {
  const YAML::Node config = BenchDetectorConfig(name, manifest, DatasetCondition{}, user_config);
  Pass pass;
  auto detector = vision::MakeSpotDetector(name, config, camera);
  for (const FrameRecord& f : frames) {
    const auto a = std::chrono::steady_clock::now();
    pass.measurements.push_back(detector->Detect(f.frame));
    pass.us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
  }
  for (const FrameRecord& f : frames) {
    const vision::SpotMeasurement first = vision::MakeSpotDetector(name, config, camera)->Detect(f.frame);
    const vision::SpotMeasurement second = vision::MakeSpotDetector(name, config, camera)->Detect(f.frame);
    if (Identical(first, second)) continue;
    pass.repeatable = false;
    pass.repeat_max_diff_px = std::max(pass.repeat_max_diff_px, CentreDifference(first, second));
  }
  return pass;
}

double Median(std::vector<double> v) {
  if (v.empty()) return AgreementResult::kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Max(const std::vector<double>& v) {
  return v.empty() ? AgreementResult::kNaN : *std::max_element(v.begin(), v.end());
}

// ISO 11146-1's generalised beam diameter from the principal D4sigma diameters.
double BeamDiameter(const vision::SpotMeasurement& m) {
  return std::sqrt(0.5 * (m.d_major_px * m.d_major_px + m.d_minor_px * m.d_minor_px));
}

AgreementResult Summarise(const std::string& name, const Pass& pass, const Pass& reference) {
  AgreementResult r;
  r.detector = name;
  r.frames = static_cast<std::int64_t>(pass.measurements.size());
  std::int64_t found = 0;
  std::vector<double> px, rel;
  for (std::size_t i = 0; i < pass.measurements.size(); ++i) {
    const vision::SpotMeasurement& m = pass.measurements[i];
    const vision::SpotMeasurement& ref = reference.measurements[i];
    found += m.found() ? 1 : 0;
    double d = AgreementResult::kNaN, d_rel = AgreementResult::kNaN;
    if (m.found() && ref.found()) {
      d = std::hypot(m.u_px - ref.u_px, m.v_px - ref.v_px);
      const double diameter = BeamDiameter(ref);
      if (diameter > 0.0) d_rel = d / diameter;
      px.push_back(d);
      if (std::isfinite(d_rel)) rel.push_back(d_rel);
    }
    r.distance_px.push_back(d);
    r.distance_d4sigma.push_back(d_rel);
  }
  r.detection_rate = r.frames ? static_cast<double>(found) / static_cast<double>(r.frames) : 0.0;
  r.compared = static_cast<std::int64_t>(px.size());
  r.median_distance_px = Median(px);
  r.max_distance_px = Max(px);
  r.median_distance_d4sigma = Median(rel);
  r.max_distance_d4sigma = Max(rel);
  r.repeatable = pass.repeatable;
  r.repeat_max_diff_px = pass.repeat_max_diff_px;
  double total_us = 0.0;
  for (double us : pass.us) total_us += us;
  r.us_per_frame = r.frames ? total_us / static_cast<double>(r.frames) : 0.0;
  r.us_per_frame_median = pass.us.empty() ? AgreementResult::kNaN : Median(pass.us);
  return r;
}

}  // namespace

std::vector<AgreementResult> RunAgreement(const DatasetManifest& manifest, const std::vector<FrameRecord>& frames,
                                          const AgreementOptions& options) {
  const vision::CameraModel camera(manifest.camera);
  std::vector<std::string> names = options.detectors;
  if (std::find(names.begin(), names.end(), options.reference) == names.end()) names.push_back(options.reference);
  // fail early, in this thread, on an unknown detector or key
  for (const auto& n : names) {
    vision::MakeSpotDetector(n, BenchDetectorConfig(n, manifest, DatasetCondition{}, options.detector_config), camera);
  }
  std::vector<Pass> passes(names.size());
  RunTasks(names.size(), options.threads, [&](std::size_t i) {
    passes[i] = RunDetector(names[i], manifest, frames, camera, options.detector_config);
  });
  const Pass& reference =
      passes[static_cast<std::size_t>(std::find(names.begin(), names.end(), options.reference) - names.begin())];
  std::vector<AgreementResult> results;
  for (const ExternalAnswers& e : options.external) {
    if (e.answers.size() != frames.size()) {
      throw InputError(e.name + ": " + std::to_string(e.answers.size()) + " answers for " +
                       std::to_string(frames.size()) + " frames");
    }
    Pass pass;
    pass.measurements = e.answers;
    AgreementResult r = Summarise(e.name, pass, reference);
    r.external = true;
    r.us_per_frame = r.us_per_frame_median = AgreementResult::kNaN;
    r.repeat_max_diff_px = AgreementResult::kNaN;
    results.push_back(std::move(r));
  }
  for (std::size_t i = 0; i < options.detectors.size(); ++i) results.push_back(Summarise(names[i], passes[i], reference));
  return results;
}

std::string AgreementTable(const std::vector<AgreementResult>& results, bool markdown) {
  const std::vector<std::string> header = {
      "detector",           "frames",           "detection_rate",       "compared",
      "median_distance_px", "max_distance_px",  "median_distance_d4sigma", "max_distance_d4sigma",
      "repeatable",         "repeat_max_diff_px", "us_per_frame",       "us_per_frame_median"};
  ResultTable table(header, markdown);
  auto num = [&](double v, int precision) { return table.Number(v, precision); };
  for (const auto& r : results) {
    table.Row({r.detector, std::to_string(r.frames), num(r.detection_rate, 4), std::to_string(r.compared),
         num(r.median_distance_px, 3), num(r.max_distance_px, 3), num(r.median_distance_d4sigma, 3),
         num(r.max_distance_d4sigma, 3), r.external ? table.Missing() : r.repeatable ? "yes" : "no", num(r.repeat_max_diff_px, 3),
         num(r.us_per_frame, 3), num(r.us_per_frame_median, 3)});
  }
  return table.str();
}

}  // namespace beamguide::data
