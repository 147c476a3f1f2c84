// Internal building blocks shared by the image spot detectors (not part of the
// public interface): input checks, the hot-pixel-proof peak search, the ring
// background, and the common detection / loss pipeline with a plain centre of
// gravity ("core") that every detector starts from.
#pragma once

#include <opencv2/core/mat.hpp>

#include <vector>

#include "beamguide/vision/camera_model.h"
#include "beamguide/vision/detectors.h"
#include "beamguide/vision/image_frame.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::vision::detail {

// Throws InputError unless the frame is a non-empty CV_8UC1 or CV_16UC1 image.
void CheckFrame(const ImageFrame& frame, const char* detector);

// Full-scale level for saturation tests (params.saturation_adu, or 2^bit_depth - 1).
double SaturationLevel(const DetectionParams& params, const ImageFrame& frame);

// A peak of the score s(x, y) = min(p(x, y), p(x+1, y), p(x, y+1)): a single
// hot pixel or a hot pair scores like its neighbours, a real spot like its
// third-brightest pixel.
struct Peak {
  int u = -1;
  int v = -1;
  double score_adu = 0.0;  // the score at (u, v) before the 3x3 refinement
};

struct Background {
  double level_adu = 0.0;  // mean of the two rings outside the window (3-sigma clipped)
  double noise_adu = 1.0;  // per-pixel noise: max(sensor model, ring scatter)
  int count = 0;           // ring pixels used
};

// What every detector starts from: detection, loss status and a plain
// background-subtracted centre of gravity in the window.
struct Core {
  SpotStatus status = SpotStatus::kNoSpot;
  Peak peak;
  Background bg;
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // window, inclusive, clipped to the image
  double u_px = 0.0, v_px = 0.0;         // centre of gravity
  double signal_adu = 0.0;               // background-subtracted window sum
  double signal_var_adu2 = 0.0;
  double snr = 0.0;
  double sigma_px = 0.0;                 // second-moment size over the window
  double peak_fraction = 1.0;            // 4 brightest / all excess in the 5x5 core
  double cov_uu = 0.0, cov_uv = 0.0, cov_vv = 0.0;
  double max_adu = 0.0;
  bool clipped = false;                  // window or rings leave the image
};

// Peak search over the whole image (one vectorisable pass over every
// row_stride-th row, then the rows next to the best). row_scores: per-row
// maxima, -1 for rows not scanned.
Peak FindPeak(const cv::Mat& image, int row_stride, std::vector<double>* row_scores);
// Best score outside the square of half-size `exclusion_half` around `first`
// if it reaches min_score and, climbed uphill, does not lead back into that
// square; score -1 (u = -1) if none.
Peak FindSeparatePeak(const cv::Mat& image, const Peak& first, int exclusion_half,
                      const std::vector<double>& row_scores, double min_score);
// Background from the rings at Chebyshev distance h+1 and h+2 around (u, v).
Background RingBackground(const cv::Mat& image, int u, int v, int h, const DetectionParams& params,
                          bool* clipped);

// Runs the common pipeline with window half-size h (params.window_half_px if h < 0).
Core MeasureCore(const ImageFrame& frame, const DetectionParams& params, int h = -1);
// Same around a given peak (no search; no ambiguity test).
Core MeasureAt(const ImageFrame& frame, const DetectionParams& params, const Peak& peak, int h);

// Re-centres the core's centre of gravity (WindowRecentring in detectors.h):
// the (2h+1) px box on the estimate with fractional edge pixels, Newton steps
// to its fixed point; the background stays the core's ring level. Updates
// u_px, v_px, the covariance (of the fixed point: the window follows the
// noise), signal and sigma_px. Only for a found / saturated / ambiguous core
// (a no-spot or on-border core is left as it is). Returns the passes run.
int RecentreWindow(const cv::Mat& image, const DetectionParams& params, const WindowRecentring& recentring,
                   int h, Core& c);

// Window [x0..x1] x [y0..y1] of the image as doubles in ADU, row-major.
void ExtractWindow(const cv::Mat& image, int x0, int y0, int x1, int y1, std::vector<double>& out);

// Per-pixel variance in ADU^2 of a pixel reading p_adu under the sensor model.
inline double PixelVarianceAdu2(double p_adu, const DetectionParams& params) {
  const double e = (p_adu - params.offset_adu) * params.gain_e_per_adu;
  const double var_e = (e > 0.0 ? e : 0.0) + params.read_noise_e * params.read_noise_e;
  return var_e / (params.gain_e_per_adu * params.gain_e_per_adu);
}

// Copies the core's centre, covariance, signal (in electrons), size and snr into
// a measurement and converts the centre to metres through the camera.
SpotMeasurement ToMeasurement(const Core& core, const DetectionParams& params, const CameraModel& camera);
// Sets x_m, y_m and the metre covariance from u, v and the pixel covariance.
void FillMetres(const CameraModel& camera, SpotMeasurement& m);

}  // namespace beamguide::vision::detail
