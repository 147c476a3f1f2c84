// The end-effector camera's geometry: a screen on the detector plane D imaged
// onto a pixel sensor. Pixel <-> detector-plane metres go through ViSP's
// vpCameraParameters (in camera_model.cc, so ViSP stays out of this header).
//
// Convention: x_D grows with u, y_D grows with v; the principal point (u0, v0)
// sits on the detector origin (the tool frame's tip point, DESIGN.md section 4).
#pragma once

#include "beamguide/common/errors.h"

namespace beamguide::vision {

// The largest frames any reader or renderer accepts: sides up to 16384 px and
// 2^26 pixels in all (128 MiB of 16-bit pixels), so that width * height fits
// an int with room to spare and a bad size is an error, not a huge allocation.
inline constexpr int kMaxImageSidePx = 16384;
inline constexpr long long kMaxImagePixels = 1LL << 26;

// True if a w x h image is within the limits above (and at least 1 x 1).
inline bool ImageSizeIsSupported(long long w, long long h) {
  return w >= 1 && h >= 1 && w <= kMaxImageSidePx && h <= kMaxImageSidePx && w * h <= kMaxImagePixels;
}

class CameraModel {
 public:
  struct Params {
    int width_px = 128;
    int height_px = 128;
    double field_of_view_x_m = 12.8e-3;  // width of the screen seen by the sensor
    double screen_distance_m = 0.05;     // pinhole to screen (sets ViSP's px, py)
    double u0_px = -1.0;                 // principal point; < 0 means the image centre
    double v0_px = -1.0;

    template <class V>
    void VisitFields(V& v) {
      v("width_px", width_px);
      v("height_px", height_px);
      v("field_of_view_x_m", field_of_view_x_m);
      v("screen_distance_m", screen_distance_m);
      v("u0_px", u0_px);
      v("v0_px", v0_px);
    }
    void Validate() const;
  };

  explicit CameraModel(const Params& params);

  const Params& params() const { return params_; }
  double metres_per_px() const { return metres_per_px_; }
  double u0_px() const { return u0_; }
  double v0_px() const { return v0_; }
  // ViSP's focal lengths in pixels (normalised coordinate = (u - u0) / px).
  double px() const { return params_.screen_distance_m / metres_per_px_; }
  double py() const { return px(); }

  // Pixel (u, v) to detector-plane metres (x_D, y_D), through ViSP.
  void PixelToDetector(double u_px, double v_px, double& x_m, double& y_m) const;
  // Detector-plane metres to pixel, through ViSP.
  void DetectorToPixel(double x_m, double y_m, double& u_px, double& v_px) const;

 private:
  Params params_;
  double metres_per_px_;
  double u0_;
  double v0_;
};

}  // namespace beamguide::vision
