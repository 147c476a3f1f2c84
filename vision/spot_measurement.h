// What a spot detector says about one frame (or one PSD / quad-cell sample).
#pragma once

#include <string>

namespace beamguide::vision {

enum class SpotStatus {
  kFound,      // one spot, fully inside the image, measured
  kNoSpot,     // too little signal / SNR: no beam on the sensor
  kOnBorder,   // the spot touches the image border: centre would be biased
  kSaturated,  // the spot's peak is clipped at full scale
  kAmbiguous,  // more than one plausible spot
};

const char* ToString(SpotStatus status);

struct SpotMeasurement {
  SpotStatus status = SpotStatus::kNoSpot;
  double u_px = 0.0;  // sub-pixel centre (valid when status == kFound, best effort otherwise)
  double v_px = 0.0;
  double cov_uu_px2 = 0.0;  // covariance of (u, v)
  double cov_uv_px2 = 0.0;
  double cov_vv_px2 = 0.0;
  double signal = 0.0;       // background-subtracted signal (photo-electrons or ADU, as the input)
  double sigma_px = 0.0;     // spot size (Gaussian sigma estimate)
  double snr = 0.0;          // signal-to-noise ratio of the detection
  double x_m = 0.0;          // offset on the detector plane, metres (camera model)
  double y_m = 0.0;
  double cov_xx_m2 = 0.0;    // covariance of (x_m, y_m), metres^2 (PSD / quad cell too)
  double cov_xy_m2 = 0.0;
  double cov_yy_m2 = 0.0;
  // ISO 11146 D4sigma beam diameters and the major axis' angle from +u toward
  // +v (iso11146 only; 0 from the other detectors)
  double d_major_px = 0.0;
  double d_minor_px = 0.0;
  double orientation_rad = 0.0;
  // What the detector was sized for: the acquisition's spot scale (Gaussian
  // sigma, px; 0 when the detector ran with fixed parameters) and the box
  // binning applied to the frame before it ran (1: none).
  double scale_px = 0.0;
  int binning = 1;

  bool found() const { return status == SpotStatus::kFound; }
};

}  // namespace beamguide::vision
