#include "beamguide/vision/camera_model.h"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>

namespace beamguide::vision {

void CameraModel::Params::Validate() const {
  const std::string sides = "2.." + std::to_string(kMaxImageSidePx);
  if (width_px < 2 || width_px > kMaxImageSidePx) {
    throw ConfigError("camera.width_px must be in " + sides + " (got " + std::to_string(width_px) + ")");
  }
  if (height_px < 2 || height_px > kMaxImageSidePx) {
    throw ConfigError("camera.height_px must be in " + sides + " (got " + std::to_string(height_px) + ")");
  }
  if (!ImageSizeIsSupported(width_px, height_px)) {
    throw ConfigError("camera.width_px x camera.height_px must be at most " + std::to_string(kMaxImagePixels) +
                      " pixels (got " + std::to_string(width_px) + "x" + std::to_string(height_px) + ")");
  }
  RequirePositive(field_of_view_x_m, "camera.field_of_view_x_m");
  RequirePositive(screen_distance_m, "camera.screen_distance_m");
  RequireFinite(u0_px, "camera.u0_px");
  RequireFinite(v0_px, "camera.v0_px");
}

CameraModel::CameraModel(const Params& params) : params_(params) {
  params_.Validate();
  metres_per_px_ = params_.field_of_view_x_m / params_.width_px;
  u0_ = params_.u0_px >= 0.0 ? params_.u0_px : 0.5 * (params_.width_px - 1);
  v0_ = params_.v0_px >= 0.0 ? params_.v0_px : 0.5 * (params_.height_px - 1);
}

void CameraModel::PixelToDetector(double u_px, double v_px, double& x_m, double& y_m) const {
  const vpCameraParameters cam(px(), py(), u0_, v0_);
  double x_norm = 0.0, y_norm = 0.0;
  vpPixelMeterConversion::convertPoint(cam, u_px, v_px, x_norm, y_norm);
  x_m = x_norm * params_.screen_distance_m;
  y_m = y_norm * params_.screen_distance_m;
}

void CameraModel::DetectorToPixel(double x_m, double y_m, double& u_px, double& v_px) const {
  const vpCameraParameters cam(px(), py(), u0_, v0_);
  vpMeterPixelConversion::convertPoint(cam, x_m / params_.screen_distance_m,
                                       y_m / params_.screen_distance_m, u_px, v_px);
}

}  // namespace beamguide::vision
