// An outside user of the installed beamguide: a detector on a cv::Mat and one
// step of the tool-frame follower (Eq. (1)). Prints what it measured and exits
// non-zero if the detector misses the spot it drew.
#include <beamguide/control/endpoint_follower.h>
#include <beamguide/vision/camera_model.h>
#include <beamguide/vision/spot_detector.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

int main() {
  // a Gaussian spot of sigma 2 px at (40.3, 27.8) on a 16-bit 80 x 64 frame, background 100 ADU
  const double u0 = 40.3, v0 = 27.8, sigma = 2.0;
  cv::Mat image(64, 80, CV_16UC1);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double r2 = (u - u0) * (u - u0) + (v - v0) * (v - v0);
      image.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(100.0 + 3000.0 * std::exp(-r2 / (2 * sigma * sigma)));
    }
  }
  beamguide::vision::CameraModel::Params camera_params;
  camera_params.width_px = image.cols;
  camera_params.height_px = image.rows;
  const beamguide::vision::CameraModel camera(camera_params);
  auto detector = beamguide::vision::MakeSpotDetector("cog", camera);
  beamguide::vision::ImageFrame frame;
  frame.image = image;
  const beamguide::vision::SpotMeasurement m = detector->Detect(frame);
  std::printf("detector %s: %s at (%.3f, %.3f) px, truth (%.3f, %.3f), offset (%.3f, %.3f) mm\n",
              detector->name().c_str(), beamguide::vision::ToString(m.status), m.u_px, m.v_px, u0, v0,
              m.x_m * 1e3, m.y_m * 1e3);

  // one follower step on that offset, joint 2 at 90 degrees (128 of 512 counts)
  beamguide::control::EndpointFollower follower{beamguide::control::EndpointFollower::Params{},
                                                beamguide::control::NominalModel{}};
  beamguide::control::EndpointFollower::Input in;
  in.offset_T_m = {m.x_m, m.y_m};
  in.encoder2_count = 128;
  const auto out = follower.Step(in);
  std::printf("follower: v_T (%.4f, %.4f) m/s -> joint speeds (%.4f, %.4f) rad/s\n", out.v_T_m_s.x(),
              out.v_T_m_s.y(), out.qd_motion_rad_s.x(), out.qd_motion_rad_s.y());
  const bool ok = m.found() && std::abs(m.u_px - u0) < 0.05 && std::abs(m.v_px - v0) < 0.05 &&
                  std::isfinite(out.qd_motion_rad_s.x()) && std::isfinite(out.qd_motion_rad_s.y());
  return ok ? 0 : 1;
}
