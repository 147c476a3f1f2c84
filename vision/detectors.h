// The concrete image spot detectors and their Params (names as in the factory).
//
// All share DetectionParams (sensor model and loss tests), read from the same
// flat YAML map as the detector's own keys:
//   gain_e_per_adu   1.0   photo-electrons per ADU
//   offset_adu       0.0   pedestal subtracted before the gain
//   read_noise_e     2.0   read noise, electrons rms
//   saturation_adu   0     peak at or above it -> saturated; 0: 2^bit_depth - 1
//   window_half_px   5     measurement window is (2h+1)^2 around the peak; the
//                          background comes from the two rings just outside it
//   detect_sigmas    5.0   hot-pixel-proof peak (min of two adjacent pixels)
//                          must exceed the background by this many noise sigmas
//   min_snr          5.0   window signal / its noise below this -> no spot
//   max_peak_fraction 0.85 share of the 5x5 core's excess in its 4 brightest
//                          pixels above which the "spot" is a hot-pixel cluster
//                          (2x2 cluster ~1.0, a 1.5 px spot ~0.35) -> no spot
//   ambiguous_ratio  0.7   a separate second peak above this fraction of the
//                          first -> ambiguous
//   search_row_stride 2    the peak search scans every n-th row (then the rows
//                          next to the best): halves the memory traffic; any
//                          spot with sigma >= ~0.7 px spans two rows
//
// Loss detection order: no spot, on the border, ambiguous, saturated, found.
#pragma once

#include <memory>
#include <string>

#include "beamguide/vision/spot_detector.h"

namespace beamguide::vision {

struct DetectionParams {
  double gain_e_per_adu = 1.0;
  double offset_adu = 0.0;
  double read_noise_e = 2.0;
  double saturation_adu = 0.0;
  int window_half_px = 5;
  double detect_sigmas = 5.0;
  double min_snr = 5.0;
  double max_peak_fraction = 0.85;
  double ambiguous_ratio = 0.7;
  int search_row_stride = 2;

  template <class V>
  void VisitDetection(V& v) {
    v("gain_e_per_adu", gain_e_per_adu);
    v("offset_adu", offset_adu);
    v("read_noise_e", read_noise_e);
    v("saturation_adu", saturation_adu);
    v("window_half_px", window_half_px);
    v("detect_sigmas", detect_sigmas);
    v("min_snr", min_snr);
    v("max_peak_fraction", max_peak_fraction);
    v("ambiguous_ratio", ambiguous_ratio);
    v("search_row_stride", search_row_stride);
  }
  // Throws ConfigError naming `prefix + key`.
  void ValidateDetection(const std::string& prefix) const;
};

// Window re-centring (cog, blob). The first centroid comes from the window
// on the peak pixel; for a spot off that pixel's centre (worst on a pixel
// corner, where the closed loop holds it) that window is asymmetric and the
// truncated spot pulls the centroid toward the peak pixel (~0.06 px for
// sigma 1.5 px in a 7x7 window, up to 0.04 px at a quarter-pixel phase). Each
// pass centres a (2h+1) px wide box with 2 px wide linear ramps at its edges (full
// weight to h - 1/2 from the estimate, none beyond h + 3/2) on the estimate and
// takes a Newton step toward the fixed point "the box centred on u has its
// centroid at u" (the slope comes from the ramps). It stops when the box's
// centroid is within recentre_tolerance_px of its centre, or after
// recentre_passes (the box stays within 1 px of the peak pixel).
//   recentre_passes        3     0: the window stays on the peak pixel (old cog)
//   recentre_tolerance_px  0.01
struct WindowRecentring {
  int recentre_passes = 3;
  double recentre_tolerance_px = 1e-2;
  template <class V>
  void VisitRecentring(V& v) {
    v("recentre_passes", recentre_passes);
    v("recentre_tolerance_px", recentre_tolerance_px);
  }
  // Throws ConfigError naming `prefix + key`.
  void ValidateRecentring(const std::string& prefix) const;
};

// cog: background-subtracted, intensity-weighted centre of gravity in the
// window around the brightest (hot-pixel-proof) peak, re-centred on its own
// estimate (WindowRecentring). Its window defaults to window_half_px = 3
// (about 2 sigma of a 1.5 px spot: a wider window only adds background noise,
// 0.14 px rms at 5 against 0.088 px at 3).
class CogDetector : public SpotDetector {
 public:
  struct Params : DetectionParams, WindowRecentring {
    Params() { window_half_px = 3; }
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      VisitRecentring(v);
    }
    void Validate() const {
      ValidateDetection("cog.");
      ValidateRecentring("cog.");
    }
  };
  CogDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "cog"; }

 private:
  Params params_;
  CameraModel camera_;
};

// cog-threshold: centre of gravity of (p - T) over pixels above
// T = background + threshold_sigmas * noise.
class CogThresholdDetector : public SpotDetector {
 public:
  struct Params : DetectionParams {
    double threshold_sigmas = 3.0;
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      v("threshold_sigmas", threshold_sigmas);
    }
    void Validate() const;
  };
  CogThresholdDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "cog-threshold"; }

 private:
  Params params_;
  CameraModel camera_;
};

// iwcog: iteratively weighted centre of gravity; the weight is a Gaussian of
// weight_sigma_px that follows the estimate until it moves < tolerance_px.
class IwcogDetector : public SpotDetector {
 public:
  struct Params : DetectionParams {
    double weight_sigma_px = 1.5;
    int max_iterations = 30;
    double tolerance_px = 1e-4;
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      v("weight_sigma_px", weight_sigma_px);
      v("max_iterations", max_iterations);
      v("tolerance_px", tolerance_px);
    }
    void Validate() const;
  };
  IwcogDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "iwcog"; }

 private:
  Params params_;
  CameraModel camera_;
};

// moments-binary: cv::threshold at background + threshold_fraction of the peak
// excess, then binary cv::moments in the window: the classic baseline.
class MomentsBinaryDetector : public SpotDetector {
 public:
  struct Params : DetectionParams {
    double threshold_fraction = 0.5;
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      v("threshold_fraction", threshold_fraction);
    }
    void Validate() const;
  };
  MomentsBinaryDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "moments-binary"; }

 private:
  Params params_;
  CameraModel camera_;
};

// gauss-mle: maximum-likelihood fit of a pixel-integrated Gaussian (u, v,
// signal, background, and sigma if fit_sigma) under Poisson noise plus read
// noise (shifted-Poisson likelihood), Fisher-scoring Newton steps from the cog
// start; covariance = inverse Fisher information at the estimate. Works in
// electrons through gain_e_per_adu and offset_adu.
class GaussMleDetector : public SpotDetector {
 public:
  struct Params : DetectionParams {
    double sigma_px = 1.5;  // PSF sigma (start value when fit_sigma)
    bool fit_sigma = false;
    int max_iterations = 20;
    double tolerance_px = 1e-4;
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      v("sigma_px", sigma_px);
      v("fit_sigma", fit_sigma);
      v("max_iterations", max_iterations);
      v("tolerance_px", tolerance_px);
    }
    void Validate() const;
  };
  GaussMleDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "gauss-mle"; }

 private:
  Params params_;
  CameraModel camera_;
};

// correlation: normalised cross-correlation (cv::matchTemplate, TM_CCOEFF_NORMED)
// with a Gaussian template of template_sigma_px over a search region of
// +-search_half_px around the peak, then a sub-pixel peak from a 3x3
// log-parabola (Gaussian) fit of the correlation surface.
class CorrelationDetector : public SpotDetector {
 public:
  struct Params : DetectionParams {
    double template_sigma_px = 1.5;
    int search_half_px = 3;
    double min_correlation = 0.5;
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      v("template_sigma_px", template_sigma_px);
      v("search_half_px", search_half_px);
      v("min_correlation", min_correlation);
    }
    void Validate() const;
  };
  CorrelationDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "correlation"; }

 private:
  Params params_;
  CameraModel camera_;
  cv::Mat template_;
};

// blob: threshold the frame at background + threshold_sigmas * noise,
// cv::connectedComponentsWithStats, score every component (signal, area,
// roundness), drop hot pixels (area < min_area_px) and elongated streaks
// (roundness < min_roundness), keep the strongest; a runner-up with more than
// ambiguous_ratio of its signal -> ambiguous. Centre: background-subtracted
// centre of gravity in the window (default half-size 3, as cog) around the
// component's peak, re-centred on its estimate as in cog (WindowRecentring).
class BlobDetector : public SpotDetector {
 public:
  struct Params : DetectionParams, WindowRecentring {
    Params() { window_half_px = 3; }  // as cog
    double threshold_sigmas = 4.0;
    int min_area_px = 3;
    double min_roundness = 0.2;  // minor/major second-moment axis ratio
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      VisitRecentring(v);
      v("threshold_sigmas", threshold_sigmas);
      v("min_area_px", min_area_px);
      v("min_roundness", min_roundness);
    }
    void Validate() const;
  };
  BlobDetector(const Params& params, const CameraModel& camera);
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override {}
  std::string name() const override { return "blob"; }

 private:
  Params params_;
  CameraModel camera_;
  cv::Mat mask_, labels_, stats_, centroids_;
};

// vpdot2: ViSP's vpDot2 as a headless tracker (setGraphics(false)) on a vpImage
// that wraps the 8-bit frame's buffer without a copy (16-bit frames are scaled
// into one reused 8-bit buffer). Seeded at the hot-pixel-proof peak; on a loss
// (vpTrackingException, a spot on the border, or the common loss tests) it
// reports no spot and, when the spot returns, a new vpDot2 is seeded there
// (DESIGN.md section 6).
class VpDot2Detector : public SpotDetector {
 public:
  struct Params : DetectionParams {
    double gray_level_precision = 0.5;
    double size_precision = 0.5;
    double ellipsoid_shape_precision = 0.0;
    template <class V>
    void VisitFields(V& v) {
      VisitDetection(v);
      v("gray_level_precision", gray_level_precision);
      v("size_precision", size_precision);
      v("ellipsoid_shape_precision", ellipsoid_shape_precision);
    }
    void Validate() const;
  };
  VpDot2Detector(const Params& params, const CameraModel& camera);
  ~VpDot2Detector() override;
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override;
  std::string name() const override { return "vpdot2"; }
  bool tracking() const;

 private:
  struct Impl;
  Params params_;
  CameraModel camera_;
  std::unique_ptr<Impl> impl_;
};

// iso11146: the ISO 11146-1/-3 second-moment beam centre and D4sigma widths
// (vision/beam_moments.h), as beam profilers report them: a background plane
// fitted outside the beam and removed, then centre and second moments over an
// integration area of area_factor (3) times the beam diameters, iterated to
// convergence (pixels above the background by nT noise sigmas, ISO 11146-3's
// approximation method). Acquired in the whole frame (vision/acquisition.h: found when
// its SNR reaches detect_sigmas); while it holds the beam, each frame starts
// from the last answer. Reports the D4sigma diameters, ellipticity (through
// d_minor / d_major) and orientation; on_border when the integration area
// leaves the frame, saturated when a pixel in it is at full scale, ambiguous
// when the acquisition sees a second candidate above ambiguous_ratio of the
// spot's SNR away from it.
class Iso11146Detector : public SpotDetector {
 public:
  struct Params {
    // the sensor model, as the other detectors take it: the shot-noise term of
    // the covariance and the signal in electrons (the offset drops out with the
    // background), a floor under the measured pixel noise
    double gain_e_per_adu = 1.0;
    double offset_adu = 0.0;
    double read_noise_e = 2.0;
    double saturation_adu = 0.0;   // 0: 2^bit_depth - 1
    double detect_sigmas = 6.0;
    double ambiguous_ratio = 0.6;  // a second candidate this strong elsewhere: ambiguous
    double area_factor = 3.0;      // integration area / beam diameter (ISO 11146: 3)
    // ISO 11146-3 background: the approximation method subtracts nT pixel
    // noise sigmas and clips at zero (robust on real frames); 0 selects the
    // statistical method (negative values kept)
    double noise_threshold_sigmas = 3.0;
    int max_iterations = 20;
    double tolerance_px = 0.01;
    int background_tiles = 16;
    template <class V>
    void VisitFields(V& v) {
      v("gain_e_per_adu", gain_e_per_adu);
      v("offset_adu", offset_adu);
      v("read_noise_e", read_noise_e);
      v("saturation_adu", saturation_adu);
      v("detect_sigmas", detect_sigmas);
      v("ambiguous_ratio", ambiguous_ratio);
      v("area_factor", area_factor);
      v("noise_threshold_sigmas", noise_threshold_sigmas);
      v("max_iterations", max_iterations);
      v("tolerance_px", tolerance_px);
      v("background_tiles", background_tiles);
    }
    void Validate() const;
  };
  Iso11146Detector(const Params& params, const CameraModel& camera);
  ~Iso11146Detector() override;
  SpotMeasurement Detect(const ImageFrame& frame) override;
  void Reset() override;
  std::string name() const override { return "iso11146"; }

 private:
  struct Track;
  Params params_;
  CameraModel camera_;
  std::unique_ptr<Track> track_;
};

}  // namespace beamguide::vision
