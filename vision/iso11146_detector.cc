// iso11146: the ISO 11146 second-moment beam centre and widths as a detector.
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

#include "beamguide/common/errors.h"
#include "beamguide/vision/acquisition.h"
#include "beamguide/vision/beam_moments.h"
#include "beamguide/vision/detector_common.h"
#include "beamguide/vision/detectors.h"

namespace beamguide::vision {

struct Iso11146Detector::Track {
  bool holding = false;
  double u_px = 0.0, v_px = 0.0, sigma_px = 0.0;
};

void Iso11146Detector::Params::Validate() const {
  RequirePositive(gain_e_per_adu, "iso11146.gain_e_per_adu");
  RequireFinite(offset_adu, "iso11146.offset_adu");
  RequireNonNegative(read_noise_e, "iso11146.read_noise_e");
  RequireNonNegative(saturation_adu, "iso11146.saturation_adu");
  RequirePositive(detect_sigmas, "iso11146.detect_sigmas");
  RequireInRange(ambiguous_ratio, 0.0, 1.0, "iso11146.ambiguous_ratio");
  RequireInRange(area_factor, 1.0, 10.0, "iso11146.area_factor");
  if (max_iterations < 1 || max_iterations > 1000) throw ConfigError("iso11146.max_iterations must be in [1, 1000]");
  RequirePositive(tolerance_px, "iso11146.tolerance_px");
  if (noise_threshold_sigmas != 0.0) RequireInRange(noise_threshold_sigmas, 2.0, 4.0, "iso11146.noise_threshold_sigmas");
  if (background_tiles < 2 || background_tiles > 64) throw ConfigError("iso11146.background_tiles must be in [2, 64]");
}

Iso11146Detector::Iso11146Detector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera), track_(std::make_unique<Track>()) {
  params_.Validate();
}

Iso11146Detector::~Iso11146Detector() = default;

void Iso11146Detector::Reset() { *track_ = Track{}; }

namespace {

// sum over x0..x1 of (x - c)^2 and of (x - c)
void AxisSums(int x0, int x1, double c, double& s2, double& s1) {
  s2 = s1 = 0.0;
  for (int x = x0; x <= x1; ++x) {
    s1 += x - c;
    s2 += (x - c) * (x - c);
  }
}

}  // namespace

SpotMeasurement Iso11146Detector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "iso11146");
  const cv::Mat& img = frame.image;
  SpotMeasurement m;
  MomentOptions opt;
  opt.area_factor = params_.area_factor;
  opt.max_iterations = params_.max_iterations;
  opt.tolerance_px = params_.tolerance_px;

  double u = track_->u_px, v = track_->v_px, sigma = track_->sigma_px;
  double noise = 0.0;
  BackgroundPlane bg;
  double snr = 0.0;
  bool ambiguous = false;
  if (track_->holding) {
    // tracking: the background outside the last beam, the moments from the last answer
    noise = EstimatePixelNoiseAdu(img);
    bg = FitBackgroundPlane(img, params_.background_tiles, u, v, 0.5 * params_.area_factor * 4.0 * sigma + 2.0);
  } else {
    AcquisitionParams ap;
    ap.detect_sigmas = params_.detect_sigmas;
    ap.background_tiles = params_.background_tiles;
    ap.find_second = true;
    const SpotAcquisition a = AcquireSpot(frame, ap);
    m.snr = a.snr;
    if (!a.found) return m;  // no spot
    u = a.u_px;
    v = a.v_px;
    sigma = a.sigma_px;
    noise = a.noise_adu;
    bg = a.background;
    snr = a.snr;
    ambiguous = a.second_ratio > params_.ambiguous_ratio;
  }
  noise = std::max(noise, params_.read_noise_e / params_.gain_e_per_adu);
  opt.noise_clip_adu = params_.noise_threshold_sigmas * noise;
  opt.hot_pixel_adu = 5.0 * noise;
  // the ISO iteration, then once more with the background refitted outside
  // its integration area; where it runs away (sigma grown past twice the
  // acquisition's, or invalid) the area stays at 3 start diameters
  BeamMoments bm = Iso11146Moments(img, bg, u, v, sigma, opt);
  if (track_->holding && (!bm.valid || std::hypot(bm.u_px - u, bm.v_px - v) > 2.0 * std::max(sigma, 1.0))) {
    // the beam left the area it was tracked in: acquire it in this frame
    track_->holding = false;
    return Detect(frame);
  }
  if (bm.valid) {
    const double radius = 0.5 * params_.area_factor * std::max(bm.d_u_px, bm.d_v_px) + 2.0;
    bg = FitBackgroundPlane(img, params_.background_tiles, bm.u_px, bm.v_px, radius);
    bm = Iso11146Moments(img, bg, bm.u_px, bm.v_px, bm.sigma_px(), opt);
  }
  // (a second spot or a reflection inside the growing area makes it run away)
  const bool ran_away = !bm.valid || !bm.converged || bm.sigma_px() > 2.0 * std::max(sigma, 1.0);
  if (ran_away) {
    MomentOptions fixed = opt;
    fixed.fixed_diameter_px = 4.0 * std::max(sigma, 1.0);
    bm = Iso11146Moments(img, bg, u, v, sigma, fixed);
  }
  if (!bm.valid) {
    track_->holding = false;
    return m;
  }
  // detection statistic: the area's background-corrected energy against its noise
  const double npix = double(bm.x1 - bm.x0 + 1) * double(bm.y1 - bm.y0 + 1);
  const double g = params_.gain_e_per_adu;
  const double energy_var = noise * noise * npix + std::max(0.0, bm.energy_adu) / g;
  const double energy_snr = bm.energy_adu / std::sqrt(std::max(energy_var, 1e-300));
  m.snr = track_->holding ? energy_snr : std::max(snr, 0.0);
  if (!(energy_snr >= params_.detect_sigmas)) {
    track_->holding = false;
    m.status = SpotStatus::kNoSpot;
    return m;
  }
  m.u_px = bm.u_px;
  m.v_px = bm.v_px;
  // covariance of the first moments: background noise over the area plus shot noise of the beam
  double sx2, sx1, sy2, sy1;
  AxisSums(bm.x0, bm.x1, bm.u_px, sx2, sx1);
  AxisSums(bm.y0, bm.y1, bm.v_px, sy2, sy1);
  const double e2 = bm.energy_adu * bm.energy_adu;
  const double nx = bm.x1 - bm.x0 + 1, ny = bm.y1 - bm.y0 + 1;
  m.cov_uu_px2 = (noise * noise * ny * sx2 + bm.energy_adu * bm.s_uu_px2 / g) / e2;
  m.cov_vv_px2 = (noise * noise * nx * sy2 + bm.energy_adu * bm.s_vv_px2 / g) / e2;
  m.cov_uv_px2 = (noise * noise * sx1 * sy1 + bm.energy_adu * bm.s_uv_px2 / g) / e2;
  m.signal = bm.energy_adu * g;
  m.sigma_px = bm.sigma_px();
  m.scale_px = m.sigma_px;
  m.d_major_px = bm.d_major_px;
  m.d_minor_px = bm.d_minor_px;
  m.orientation_rad = bm.orientation_rad;
  detail::FillMetres(camera_, m);
  const double full = params_.saturation_adu > 0.0 ? params_.saturation_adu : detail::SaturationLevel(DetectionParams{}, frame);
  // on the border when the beam itself (+-3 sigma) leaves the frame; an
  // integration area cut by the frame holds only background there
  const bool beam_clipped = bm.u_px - 0.75 * bm.d_u_px < 0.0 || bm.v_px - 0.75 * bm.d_v_px < 0.0 ||
                            bm.u_px + 0.75 * bm.d_u_px > img.cols - 1 || bm.v_px + 0.75 * bm.d_v_px > img.rows - 1;
  if (beam_clipped) m.status = SpotStatus::kOnBorder;
  else if (ambiguous) m.status = SpotStatus::kAmbiguous;
  else if (bm.peak_adu >= full) m.status = SpotStatus::kSaturated;
  else m.status = SpotStatus::kFound;
  track_->holding = m.status == SpotStatus::kFound || m.status == SpotStatus::kSaturated;
  track_->u_px = bm.u_px;
  track_->v_px = bm.v_px;
  track_->sigma_px = m.sigma_px;
  return m;
}

}  // namespace beamguide::vision
