// vpdot2: ViSP's vpDot2 blob tracker, headless (DESIGN.md section 6).
#include <opencv2/core.hpp>
#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "beamguide/common/errors.h"
#include "beamguide/vision/detector_common.h"
#include "beamguide/vision/detectors.h"

namespace beamguide::vision {

struct VpDot2Detector::Impl {
  vpImage<unsigned char> image;  // wraps the frame (8-bit) or buf8 (16-bit): no ownership
  cv::Mat buf8;
  std::unique_ptr<vpDot2> dot;
};

void VpDot2Detector::Params::Validate() const {
  ValidateDetection("vpdot2.");
  RequireInRange(gray_level_precision, 0.05, 1.0, "vpdot2.gray_level_precision");
  RequireInRange(size_precision, 0.0, 1.0, "vpdot2.size_precision");
  RequireInRange(ellipsoid_shape_precision, 0.0, 1.0, "vpdot2.ellipsoid_shape_precision");
}

VpDot2Detector::VpDot2Detector(const Params& params, const CameraModel& camera)
    : params_(params), camera_(camera), impl_(std::make_unique<Impl>()) {
  params_.Validate();
}

VpDot2Detector::~VpDot2Detector() = default;

void VpDot2Detector::Reset() { impl_->dot.reset(); }

bool VpDot2Detector::tracking() const { return impl_->dot != nullptr; }

SpotMeasurement VpDot2Detector::Detect(const ImageFrame& frame) {
  detail::CheckFrame(frame, "vpdot2");
  const detail::Core core = detail::MeasureCore(frame, params_);
  SpotMeasurement m = detail::ToMeasurement(core, params_, camera_);
  // a loss the common tests see: drop the tracker, a new one is seeded on return
  if (core.status == SpotStatus::kNoSpot || core.status == SpotStatus::kOnBorder) {
    impl_->dot.reset();
    return m;
  }
  const cv::Mat& img = frame.image;
  // vpDot2 keeps the pixels within a grey-level window around its dot's mean
  // grey (lower edge 255 (g - (1 - precision))^1.5 at g = grey/255, gamma 1.5);
  // an 8-bit frame where that edge clears the background is wrapped as it is,
  // without a copy; otherwise (16-bit, a pedestal, a dim spot) the background
  // goes to 0 and the peak to 255 in one reused buffer
  const double bg = core.bg.level_adu;
  auto lower_of = [&](double peak) {
    return 255.0 * std::pow(std::max(0.0, peak / 255.0 - (1.0 - params_.gray_level_precision)), 1.5);
  };
  double lower = lower_of(core.max_adu);
  unsigned char* data = nullptr;
  if (img.depth() == CV_8U && img.isContinuous() && lower > bg + params_.detect_sigmas * core.bg.noise_adu) {
    data = const_cast<unsigned char*>(img.ptr<unsigned char>(0));  // vpDot2 only reads
  } else {
    const double alpha = 255.0 / std::max(core.max_adu - bg, 1.0);
    img.convertTo(impl_->buf8, CV_8U, alpha, -bg * alpha);
    data = impl_->buf8.ptr<unsigned char>(0);
    lower = lower_of(255.0);
  }
  if (impl_->image.bitmap != data || impl_->image.getWidth() != unsigned(img.cols) ||
      impl_->image.getHeight() != unsigned(img.rows)) {
    impl_->image.init(data, unsigned(img.rows), unsigned(img.cols), false);
  }
  const vpImage<unsigned char>& I = impl_->image;
  // track; on any vpDot2 failure (or a lock elsewhere) seed a new tracker at the peak
  // vpDot2 must agree with the common centre of gravity (their difference is
  // ~0.15 px rms on a 1.5 px spot), or it holds something else
  const double agree_px = std::max(0.75, 0.5 * core.sigma_px);
  vpImagePoint cog;
  bool ok = false;
  if (impl_->dot) {
    try {
      // vpDot2 re-derives its grey window from the dot's mean grey after each
      // track, which lets it leak into the background noise: pin it per frame
      impl_->dot->setGrayLevelMin(static_cast<unsigned int>(lower));
      impl_->dot->setGrayLevelMax(255);
      impl_->dot->track(I);
      cog = impl_->dot->getCog();
      ok = std::hypot(cog.get_u() - core.u_px, cog.get_v() - core.v_px) <= agree_px;
    } catch (const vpException&) {
      ok = false;
    }
  }
  if (!ok) {
    impl_->dot = std::make_unique<vpDot2>();
    vpDot2& d = *impl_->dot;
    d.setGraphics(false);
    d.setComputeMoments(true);
    d.setGrayLevelPrecision(params_.gray_level_precision);
    d.setSizePrecision(params_.size_precision);
    d.setEllipsoidShapePrecision(params_.ellipsoid_shape_precision);
    try {
      d.initTracking(I, vpImagePoint(core.peak.v, core.peak.u));
      cog = d.getCog();
      ok = std::hypot(cog.get_u() - core.u_px, cog.get_v() - core.v_px) <= agree_px;
    } catch (const vpException&) {
      ok = false;
    }
  }
  if (!ok) {
    impl_->dot.reset();
    m.status = SpotStatus::kNoSpot;
    return m;
  }
  // vpDot2 keeps a biased lock on a clipped spot: reject a box on the border
  const vpRect box = impl_->dot->getBBox();
  if (box.getLeft() <= 0 || box.getTop() <= 0 || box.getRight() >= img.cols - 1 ||
      box.getBottom() >= img.rows - 1) {
    m.status = SpotStatus::kOnBorder;
  }
  m.u_px = cog.get_u();
  m.v_px = cog.get_v();
  detail::FillMetres(camera_, m);
  return m;
}

}  // namespace beamguide::vision
