// What the end-effector camera sees: the beam's spot on a screen on the
// detector plane D, imaged onto a pixel sensor (vision::CameraModel: size,
// metric field of view, principal point on D's origin, x_D with u, y_D with v).
//
// Image formation, per frame:
//  - signal: S = P lambda / (h c) * collection_efficiency * QE * exposure_s
//    photo-electrons, a Gaussian spot of 1/e^2 diameter `beam_diameter_m`
//    (sigma = d / 4), elliptical by the incidence angle (FootprintCovariance);
//  - exact pixel integration: each pixel gets the Gaussian's probability over
//    its square (separable erf differences per column and row; for a tilted
//    ellipse, per column the conditional normal in v, also exact in total and
//    centroid); the window rendered is the spot +- `window_sigmas`;
//  - motion blur: the spot moves linearly from its position at exposure start
//    to that at exposure end; the exposure is split into K equal sub-exposures
//    (midpoint rule), K so that the spot moves at most `motion_step_sigmas`
//    sigma between them;
//  - noise: photon shot noise (Poisson) of signal + ambient + dark, full-well
//    clipping of the charge, Gaussian read noise, gain e-/ADU, black level,
//    rounding and clipping to `bit_depth` bits; hot pixels (a fixed pattern
//    drawn once from the fixed-pattern seed) with a high dark current;
//    optional row noise (a Gaussian offset per row and frame, added in ADU
//    with dithered rounding so that its mean and variance hold); an
//    optional dimmer second "reflection" spot (a ghost from a cover glass:
//    larger by reflection_diameter_scale, axis-aligned, at a fixed offset on
//    D, moving with the main spot; not part of the ground truth);
//  - random numbers (`noise_generator`): "counter" (default) makes every
//    pixel's value a pure function of (the caller's stream, frame index,
//    pixel): its draws are Philox4x32-10 blocks (common/philox.h) keyed by
//    the stream and counted by (frame, pixel or row, draw), so a window
//    rendered alone is byte-identical to the same window of the whole frame
//    and the stream is not advanced; "sequential" draws from the stream in
//    pixel order (xoshiro256++, as before; the frozen benchmark-v1 dataset is
//    made with it), whole frames only;
//  - cheap background: pixels without signal take their ADU value from a
//    table of the exact background ADU distribution (Poisson (x) normal,
//    then quantised) drawn with 16 random bits each; pixels with signal go
//    through the per-pixel model: below 30 e- of signal, a background
//    draw in electrons (quantile table of Poisson (x) read noise) plus an
//    exact Poisson draw of the signal; above, Poisson(signal + background) by
//    its normal approximation (mean and variance exact), full-well clipping,
//    then read noise.
//
// Readout (`readout`): "full" (default) reads every row of every frame, one
// frame per frame_period_s, available readout_latency_s after its exposure.
// "roi" models a spot camera that reads only a window around the spot: the
// rows of the detector's tracking window (SpotDetector::ReadWindow; all rows
// while it has none: the first frame and after a loss, when the camera falls
// back to full frames to find the spot again); a frame is available
// rows x roi_row_time_s after its exposure ends and the next exposure starts
// then (a global shutter that exposes, then reads); frame_period_s and
// readout_latency_s are not used. The default row time reads the 128 rows in
// the 0.3 ms of the default latency, so that a full frame with the 0.5 ms
// exposure takes the 0.8 ms of "full". The sensor chain runs it
// (sim/loop/sensor_chain.h); ReadoutS gives the time.
//
// Ground truth (vision::SpotTruth) is the spot centre at mid-exposure (for a
// linear motion this is also the blurred spot's centroid), total signal
// photo-electrons over the exposure, the footprint sigmas and the incidence.
#pragma once

#include <array>
#include <memory>
#include <cstdint>
#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/sim/optics/beam_hit.h"
#include "beamguide/vision/camera_model.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::sim {

struct BackgroundNoise;

struct CameraRender {
  vision::ImageFrame frame;
  vision::SpotTruth truth;
  int saturated_pixels = 0;  // pixels clipped at full well or full scale
  int substeps = 0;          // sub-exposures used for the motion blur
};

// When frame `index` is exposed and when it can be read.
struct FrameTiming {
  double start_s = 0.0;      // exposure start
  double mid_s = 0.0;        // middle of the exposure (ImageFrame::time_s)
  double end_s = 0.0;        // exposure end
  double available_s = 0.0;  // end + readout latency: when a detector may use it
};

class CameraRenderer {
 public:
  struct Params {
    vision::CameraModel::Params camera;
    double frame_period_s = 0.8e-3;      // one frame per control cycle of the paper
    double exposure_s = 0.5e-3;
    double readout_latency_s = 0.3e-3;
    double beam_diameter_m = 1.0e-3;     // 1/e^2 diameter of the beam (transverse)
    double beam_power_w = 1.0e-3;        // power in the beam at the screen
    double wavelength_m = 632.8e-9;      // HeNe
    double collection_efficiency = 2.0e-7;  // fraction of the beam power reaching the sensor
                                            // (screen scatter, lens, ND filter)
    double quantum_efficiency = 0.6;
    double ambient_e_per_px_per_s = 2.0e4;  // stray and room light
    double dark_current_e_per_s = 100.0;
    double read_noise_e = 5.0;
    double gain_e_per_adu = 2.4;
    double black_level_adu = 64.0;
    int bit_depth = 12;
    double full_well_e = 10000.0;
    bool shot_noise = true;              // false: no Poisson noise (read noise is read_noise_e)
    double row_noise_e = 0.0;            // CMOS row noise: one Gaussian offset per row and frame
    double hot_pixel_fraction = 1.0e-4;  // fraction of pixels that are hot (0: none)
    double hot_pixel_dark_e_per_s = 2.0e6;
    double reflection_relative_intensity = 0.0;  // second spot's signal / main signal (0: off)
    std::array<double, 2> reflection_offset_m{1.5e-3, 0.0};  // on D, from the main spot
    double reflection_diameter_scale = 1.5;      // its size relative to the main spot
    double window_sigmas = 6.0;          // half-width of the rendered window, in spot sigmas
    double motion_step_sigmas = 0.5;     // max spot travel between blur sub-exposures
    double exact_noise_threshold_e = 0.05;  // pixels with less signal use the background table
    std::string noise_generator = "counter";  // counter | sequential (see the header comment)
    std::string readout = "full";        // full | roi (see the header comment)
    double roi_row_time_s = 0.3e-3 / 128.0;  // roi readout: time to read one row

    template <class V>
    void VisitFields(V& v) {
      v.Child("camera", camera);
      v("frame_period_s", frame_period_s);
      v("exposure_s", exposure_s);
      v("readout_latency_s", readout_latency_s);
      v("beam_diameter_m", beam_diameter_m);
      v("beam_power_w", beam_power_w);
      v("wavelength_m", wavelength_m);
      v("collection_efficiency", collection_efficiency);
      v("quantum_efficiency", quantum_efficiency);
      v("ambient_e_per_px_per_s", ambient_e_per_px_per_s);
      v("dark_current_e_per_s", dark_current_e_per_s);
      v("read_noise_e", read_noise_e);
      v("gain_e_per_adu", gain_e_per_adu);
      v("black_level_adu", black_level_adu);
      v("bit_depth", bit_depth);
      v("full_well_e", full_well_e);
      v("shot_noise", shot_noise);
      v("row_noise_e", row_noise_e);
      v("hot_pixel_fraction", hot_pixel_fraction);
      v("hot_pixel_dark_e_per_s", hot_pixel_dark_e_per_s);
      v("reflection_relative_intensity", reflection_relative_intensity);
      v("reflection_offset_m", reflection_offset_m);
      v("reflection_diameter_scale", reflection_diameter_scale);
      v("window_sigmas", window_sigmas);
      v("motion_step_sigmas", motion_step_sigmas);
      v("exact_noise_threshold_e", exact_noise_threshold_e);
      v("noise_generator", noise_generator);
      v("readout", readout);
      v("roi_row_time_s", roi_row_time_s);
    }
    void Validate() const;  // throws ConfigError naming camera_renderer.<key>
  };

  // `fixed_pattern` seeds what does not change from frame to frame (hot pixels).
  explicit CameraRenderer(const Params& params, Rng fixed_pattern = Rng(1));

  // Renders one frame. `start` and `end` are the beam hits at the start and
  // the end of the exposure; `time_s` is stamped on the frame (mid-exposure).
  // `rng` is the frames' stream: with the counter generator it keys the noise
  // and is left as it is (frame `index` is what makes frames differ); with
  // the sequential one it advances.
  CameraRender Render(const BeamHit& start, const BeamHit& end, std::int64_t index, double time_s,
                      Rng& rng) const;
  // Same, reusing `out`'s image buffer when nobody else holds it (no allocation).
  void RenderInto(const BeamHit& start, const BeamHit& end, std::int64_t index, double time_s, Rng& rng,
                  CameraRender& out) const;
  // Renders only the pixels of `window` (clipped to the frame; empty: the
  // whole frame) into a full-size image whose other pixels are left as they
  // were (not rendered). Counter generator only (std::logic_error otherwise):
  // the window's bytes are those of the whole frame. saturated_pixels counts
  // the rendered pixels.
  void RenderInto(const BeamHit& start, const BeamHit& end, std::int64_t index, double time_s, Rng& rng,
                  CameraRender& out, const cv::Rect& window) const;

  // The noise-free signal image in photo-electrons (CV_64FC1, main spot and
  // reflection, no background): what the noisy frames scatter about.
  cv::Mat ExpectedSignal(const BeamHit& start, const BeamHit& end) const;
  // Mean background (ambient + dark) per pixel per exposure, photo-electrons.
  double background_e() const { return background_e_; }
  // Signal photo-electrons of the main spot over one exposure.
  double signal_e() const { return signal_e_; }
  // The screen area the sensor sees, as a detector geometry (for IntersectBeam).
  DetectorGeometry geometry() const;
  // the same without building a renderer (its hot pixels and noise tables)
  static DetectorGeometry GeometryOf(const Params& params);
  FrameTiming Timing(std::int64_t index) const;
  // roi readout: the time to read `rows` rows.
  double ReadoutS(int rows) const { return rows * params_.roi_row_time_s; }
  const vision::CameraModel& model() const { return model_; }
  const Params& params() const { return params_; }
  const std::vector<int>& hot_pixels() const { return hot_pixels_; }  // row-major indices
  // The background ADU distribution's quantile table (2^16 entries).
  const std::vector<std::uint16_t>& background_table() const;

 private:
  struct Spot {  // one spot in pixels over the exposure
    double u0, v0, u1, v1;  // centre at exposure start and end
    double cuu, cuv, cvv;   // covariance, px^2
    double signal_e;
  };
  // Builds the spots of a frame (main, and the reflection when enabled).
  int MakeSpots(const BeamHit& start, const BeamHit& end, std::array<Spot, 2>& spots,
                vision::SpotTruth& truth) const;
  // Accumulates a spot's expected electrons into the window buffer.
  void AccumulateSpot(const Spot& s, int& substeps) const;
  // Fixes the window [u_lo, u_hi) x [v_lo, v_hi) covering all spots.
  void PlaceWindow(const std::array<Spot, 2>& spots, int n) const;
  // the per-pixel model (G: Rng or CounterStream)
  template <class G>
  std::uint16_t DrawPixel(double mean_e, G& rng, bool& saturated) const;
  template <class G>
  std::uint16_t FaintPixel(double signal_e, G& rng) const;
  std::uint16_t DrawAdu(double n, double read_z, bool& saturated) const;
  double FaintBackground(std::uint64_t r) const;
  std::uint16_t FaintAdu(double x) const;
  void RenderSequential(int n_spots, Rng& rng, CameraRender& out) const;
  void RenderCounter(int n_spots, const Rng& rng, CameraRender& out, const cv::Rect& window) const;
  struct CounterFrame {  // what keys and counts a frame's counter draws
    std::array<std::uint32_t, 2> key;
    std::uint32_t f0, f1;  // frame index, low and high words
  };
  void CounterBackground(const CounterFrame& f, cv::Mat& img, const cv::Rect& window) const;
  void CounterSignal(const CounterFrame& f, CameraRender& out, const cv::Rect& window) const;
  struct SignalBatch;
  void DrawSignalBatch(const CounterFrame& f, SignalBatch& b, CameraRender& out) const;
  void DrawFaint(const SignalBatch& b) const;
  void DrawBright(const CounterFrame& f, const SignalBatch& b, CameraRender& out) const;

  Params params_;
  vision::CameraModel model_;
  bool counter_ = true;  // noise_generator == "counter"
  double sigma_m_;
  double signal_e_;
  double background_e_;
  double hot_e_;
  double adc_max_;
  double inv_gain_;  // 1 / gain_e_per_adu
  std::vector<int> hot_pixels_;
  std::vector<std::uint8_t> hot_mask_;  // one byte per pixel
  std::shared_ptr<const BackgroundNoise> tables_;  // background_noise.h
  // per-frame scratch (the renderer is not thread-safe; one per thread)
  mutable std::vector<double> window_;
  mutable std::vector<double> col_w_, col_mean_, row_edge_;
  mutable int wu0_ = 0, wu1_ = 0, wv0_ = 0, wv1_ = 0;
};

}  // namespace beamguide::sim
