// Accuracy of a spot detector over many frames against ground truth: bias,
// RMSE, RMSE / CRLB, detection rate, false detections and time per frame.
//
// A frame "has a spot" when truth.beam_on && truth.on_active_area. A found
// measurement on a frame without a spot is a false detection; a found
// measurement farther than gross_error_px from the truth is a wrong spot
// (counted as a false detection too and left out of bias and RMSE).
#pragma once

#include <cstdint>
#include <string>

#include "beamguide/vision/image_frame.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::vision {

class AccuracyStats {
 public:
  explicit AccuracyStats(double gross_error_px = 3.0);

  // One frame. crlb_sd_*_px > 0 adds that frame's bound (variances are averaged).
  void Add(const SpotMeasurement& m, const SpotTruth& truth, double elapsed_us = 0.0,
           double crlb_sd_u_px = 0.0, double crlb_sd_v_px = 0.0);

  struct Summary {
    std::int64_t frames = 0;
    std::int64_t with_spot = 0;         // frames whose truth has a spot
    std::int64_t detected = 0;          // found, on a spot frame, within gross_error_px
    std::int64_t false_detections = 0;  // found without a spot, or on the wrong spot
    std::int64_t wrong_spot = 0;        // subset of false_detections: farther than gross_error_px
    double detection_rate = 0.0;        // detected / with_spot
    double bias_u_px = 0.0;             // mean (measured - truth)
    double bias_v_px = 0.0;
    double rmse_u_px = 0.0;
    double rmse_v_px = 0.0;
    double rmse_px = 0.0;               // per-axis rms: sqrt((rmse_u^2 + rmse_v^2) / 2)
    double crlb_u_px = 0.0;             // rms of the per-frame bounds (0 if none given)
    double crlb_v_px = 0.0;
    double rmse_over_crlb = 0.0;        // rmse_px / sqrt((crlb_u^2 + crlb_v^2) / 2)
    double mean_us = 0.0;
    double max_us = 0.0;
    std::string ToString() const;
  };
  Summary summary() const;

 private:
  double gross_error_px_;
  std::int64_t frames_ = 0, with_spot_ = 0, detected_ = 0, false_ = 0, wrong_ = 0;
  double su_ = 0.0, sv_ = 0.0, suu_ = 0.0, svv_ = 0.0;
  double crlb_uu_ = 0.0, crlb_vv_ = 0.0;
  std::int64_t crlb_n_ = 0;
  double sum_us_ = 0.0, max_us_ = 0.0;
};

}  // namespace beamguide::vision
