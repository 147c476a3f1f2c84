// Scale adaptation for the image detectors (internal; the factory wraps every
// detector in it unless the user fixes its size keys).
//
// Every detector's defaults are designed for the closed loop's spot, a
// Gaussian of sigma ~1.5 px. A spot of another size (scale: the acquisition's
// sigma, vision/acquisition.h) below 2.25 px runs as it is; a larger one is
// box-binned by
//   b = round(scale / target)
// with target 1.5 px (2.5 px for the thresholding vpdot2 and moments-binary,
// whose region needs a few dozen pixels), so that the spot has about the
// design size again; a model or template width (gauss-mle's sigma_px,
// correlation's template_sigma_px, iwcog's weight_sigma_px) is set to the
// binned spot's.
// The detector runs on the binned frame and the detector runs on the binned frame
// with the binned sensor model (offset b^2 o / d, gain
// g d, read noise b r, for bins summed and divided by d to stay in 16 bits).
// The answer maps back exactly for first moments, u = b u_b + (b - 1)/2, its
// covariance times b^2; saturation is tested on the frame's own pixels. Before
// binning the frame is flattened to the acquisition's background plane (a
// gradient would otherwise pull the detectors' constant ring background). For
// b = 1 the detector runs unchanged on the frame itself (the closed loop's
// case: the same numbers as without the adapter).
//
// Tracking window (tracking_window_half_px > 0, unbinned tracking only):
// the detector first runs on the (2 H + 1)^2 window around the last centre
// (its search, background rings and ambiguity test inside the window); the
// spot held there, found or saturated and of the same size, is the answer;
// otherwise the frame is read whole as below.
//
// Acquisition runs on the first frame, after a frame without a spot, and when
// the detector's own size estimate leaves [1/1.6, 1.6] times the one it had at
// acquisition; otherwise (tracking) the detector runs directly at the
// resolved binning. While the beam is gone (the last acquisition found
// nothing) it runs on every kAcquireEvery-th frame, or as soon as the
// unbinned detector sees a spot: a loss costs the closed loop little.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "beamguide/vision/acquisition.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::vision::detail {

class AdaptiveScaleDetector : public SpotDetector {
 public:
  using Builder = std::function<std::unique_ptr<SpotDetector>(const YAML::Node& config)>;
  // `config`: the detector's keys as given (gain_e_per_adu, offset_adu and
  // read_noise_e are read from it for the binned sensor model).
  // `target_sigma_px`: the spot sigma a frame is binned to; `sigma_keys`: the
  // detector's keys that take the binned spot's sigma (a model or template
  // width), set only on binned frames.
  AdaptiveScaleDetector(std::string name, const YAML::Node& config, const CameraModel& camera, Builder build,
                        double target_sigma_px, std::vector<std::string> sigma_keys,
                        int tracking_window_half_px = 0);

  SpotMeasurement Detect(const ImageFrame& frame) override;
  cv::Rect ReadWindow() const override;
  std::optional<SpotMeasurement> DetectInWindow(const ImageFrame& frame) override;
  void Reset() override;
  std::string name() const override { return name_; }

  // The spot scale and binning resolved at the last acquisition.
  double scale_px() const { return scale_px_; }
  int binning() const { return binning_; }

  // The closed loop's spot sigma, which most detectors' defaults are made for.
  static constexpr double kDesignSigmaPx = 1.5;
  // While nothing is seen, the acquisition runs on every kAcquireEvery-th frame.
  static constexpr int kAcquireEvery = 8;

 private:
  SpotMeasurement RunAt(const ImageFrame& frame, int b);
  SpotMeasurement DetectWhole(const ImageFrame& frame);
  bool Holds(const SpotMeasurement& m) const;
  SpotDetector& BinnedDetector(int b, double divisor, double sigma_b);

  std::string name_;
  YAML::Node config_;
  CameraModel camera_;
  Builder build_;
  double target_sigma_px_;
  std::vector<std::string> sigma_keys_;
  std::unique_ptr<SpotDetector> nominal_;
  std::map<std::pair<int, int>, std::unique_ptr<SpotDetector>> binned_;  // by (b, divisor)
  double binned_sigma_px_ = 0.0;  // the sigma the binned detectors were built for
  double gain_e_per_adu_ = 1.0, offset_adu_ = 0.0, read_noise_e_ = 2.0, saturation_adu_ = 0.0;
  bool tracking_ = false;
  int binning_ = 1;
  double scale_px_ = 0.0;
  double sigma_ref_px_ = 0.0;
  bool last_acquisition_empty_ = false;
  int frames_since_acquisition_ = 0;
  int window_half_px_ = 0;               // tracking window half-size (0: whole frames)
  int frame_w_ = 0, frame_h_ = 0;        // the last frame's size
  double last_u_px_ = 0.0, last_v_px_ = 0.0;  // the last held centre
  BackgroundPlane tilt_;  // the last acquisition's background plane, flattened away before binning
  ImageFrame binned_frame_;
};

// box-bins a frame by b (the last cols % b, rows % b pixels dropped) into 16 bits,
// each bin the sum of its b^2 pixels divided by `divisor` (rounded); with a
// background, the pixels are first flattened to it (p - b(u, v) + b at the
// frame centre), so that a gradient or a stripe does not pull the detectors'
// constant ring background
void BinFrame(const ImageFrame& frame, int b, double divisor, const BackgroundPlane* background, ImageFrame& out);

}  // namespace beamguide::vision::detail
