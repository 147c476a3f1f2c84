// What a benchmark can know about frames without ground truth: per detector,
// the detection rate, how far its centre lies from the iso11146 detector's on
// the same frame, whether it gives the same answer twice, and its speed.
//
//   data::AgreementOptions opt;  opt.detectors = {"cog", "iso11146"};
//   auto rows = data::RunAgreement(manifest, frames, opt);
//   std::cout << data::AgreementTable(rows, true);
//
// Each detector runs over the frames in order (tracking, as in a replay); its
// centre is compared with the reference detector's (iso11146) on every frame
// both found a spot, in px and as a fraction of the reference's D4sigma beam
// diameter d = sqrt((d_major^2 + d_minor^2) / 2) (ISO 11146-1's generalised
// diameter, D4sigma for a round beam). Repeatability: every frame is detected
// twice, each time by a freshly built detector; the two answers must be the
// same (repeat_max_diff_px is the largest centre difference, infinite when the
// found state or status differs).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "beamguide/data/dataset.h"
#include "beamguide/data/frame_source.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::data {

// Detections made elsewhere (`beamguide score`), one per frame in frame order.
struct ExternalAnswers {
  std::string name;
  std::vector<vision::SpotMeasurement> answers;
};

struct AgreementOptions {
  std::vector<std::string> detectors;
  std::vector<ExternalAnswers> external;  // rows before the detectors' (not timed, not repeated here)
  std::string reference = "iso11146";
  YAML::Node detector_config;  // optional map: detector name -> map of its keys
  int threads = 2;
};

struct AgreementResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string detector;
  std::int64_t frames = 0;
  double detection_rate = 0.0;    // found / frames
  std::int64_t compared = 0;      // frames on which this detector and the reference both found a spot
  double median_distance_px = kNaN;  // |centre - reference centre| over the compared frames
  double max_distance_px = kNaN;
  double median_distance_d4sigma = kNaN;  // the same over the reference's D4sigma diameter
  double max_distance_d4sigma = kNaN;
  bool external = false;           // made elsewhere: no repeatability, no timing here
  bool repeatable = true;          // every frame's two fresh detections identical
  double repeat_max_diff_px = 0.0;
  double us_per_frame = 0.0;       // mean Detect() time in the in-order pass
  double us_per_frame_median = 0.0;
  // per frame, in frame order (NaN where not compared)
  std::vector<double> distance_px, distance_d4sigma;
};

// Runs every detector (and the reference) in parallel; the external answers
// are compared with the same reference. Throws ConfigError for an
// unknown detector or key.
std::vector<AgreementResult> RunAgreement(const DatasetManifest& manifest, const std::vector<FrameRecord>& frames,
                                          const AgreementOptions& options);

// One row per detector: detector, frames, detection_rate, compared,
// median_distance_px, max_distance_px, median_distance_d4sigma,
// max_distance_d4sigma, repeatable, repeat_max_diff_px, us_per_frame,
// us_per_frame_median. `markdown` selects a Markdown table, else CSV.
std::string AgreementTable(const std::vector<AgreementResult>& results, bool markdown);

}  // namespace beamguide::data
