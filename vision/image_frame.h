// One detector frame as the vision module receives it, and the ground truth
// that a simulator or a recorded dataset may carry with it.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>

namespace beamguide::vision {

// A grey image from the end-effector camera: CV_8UC1 or CV_16UC1.
struct ImageFrame {
  cv::Mat image;
  std::int64_t index = 0;  // frame number in its sequence
  double time_s = 0.0;     // time at the middle of the exposure
  int bit_depth = 16;      // significant bits of each pixel (e.g. 12 in a 16-bit container)
};

// What was really there when a frame was taken (simulation or dataset truth).
struct SpotTruth {
  bool beam_on = false;         // false: the beam was interrupted or missed the sensor
  bool on_active_area = false;  // spot centre on the detector's active area
  double u_px = 0.0;            // exact spot centre, pixel frame (u right, v down,
  double v_px = 0.0;            //   (0,0) at the centre of the top-left pixel)
  double x_m = 0.0;             // exact spot centre on the detector plane D, metres
  double y_m = 0.0;
  double signal_e = 0.0;        // photo-electrons in the spot over the exposure
  double sigma_u_px = 0.0;      // Gaussian sigma along u and v (1/e^2 radius / 2)
  double sigma_v_px = 0.0;
  double incidence_rad = 0.0;   // angle between the beam and the detector normal
};

}  // namespace beamguide::vision
