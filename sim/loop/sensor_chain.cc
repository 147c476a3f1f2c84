#include "beamguide/sim/loop/sensor_chain.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "beamguide/common/config_reader.h"
#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/optics/electrode_renderers.h"
#include "beamguide/vision/electrode_detector.h"
#include "beamguide/vision/spot_detector.h"

namespace beamguide::sim {

const TimedMeasurement* SensorChain::Poll(double t_s) {
  while (!pending_.empty() && pending_.front().available_s <= t_s + 1e-12) {
    latest_ = std::move(pending_.front());
    pending_.pop_front();
    have_latest_ = true;
  }
  return have_latest_ ? &latest_ : nullptr;
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// Camera: render each frame when its exposure ends, detect it at once, and
// publish the measurement when the readout latency has passed. The camera
// renders the pixels that are read: when the detector tracks in a window
// (SpotDetector::ReadWindow) only that window is rendered (the counter noise
// makes it the same bytes as in the whole frame), and the rest only if the
// detector then needs it; a recorder gets whole frames. With roi readout the
// camera read only the window: a spot not held there is no spot, and the
// next frame is read whole (CameraRenderer's header).
class CameraChain : public SensorChain {
 public:
  CameraChain(const CameraRenderer::Params& params, std::unique_ptr<vision::SpotDetector> detector, const Rng& rng)
      : renderer_(params, rng.Split("fixed-pattern")), detector_(std::move(detector)), rng_(rng.Split("frames")),
        roi_readout_(params.readout == "roi"), window_render_(params.noise_generator == "counter") {
    next_ = TimingOf(0, FrameTiming{});
  }

  DetectorGeometry geometry() const override { return renderer_.geometry(); }

  void OnPhysicsStep(double t_s, double /*dt_s*/, const BeamHit& hit) override {
    // the hit at the first physics step at or after the exposure start
    if (!have_start_ && t_s >= next_.start_s - 1e-12) {
      start_hit_ = hit;
      have_start_ = true;
    }
    if (t_s < next_.end_s - 1e-12) return;
    if (!have_start_) start_hit_ = hit;
    const auto t0 = Clock::now();
    const bool whole = window_.empty() || !window_render_ || sink_;
    renderer_.RenderInto(start_hit_, hit, index_, next_.mid_s, rng_, render_, whole ? cv::Rect() : window_);
    auto t1 = Clock::now();
    timing_.render_s += std::chrono::duration<double>(t1 - t0).count();
    TimedMeasurement m;
    m.index = index_;
    m.exposure_mid_s = next_.mid_s;
    m.available_s = next_.available_s;
    std::optional<vision::SpotMeasurement> tracked;
    if (!window_.empty()) tracked = detector_->DetectInWindow(render_.frame);
    if (tracked) {
      m.measurement = *tracked;
    } else if (!window_.empty() && roi_readout_) {
      m.measurement = vision::SpotMeasurement{};  // not in the rows read: no spot; the next frame is read whole
      detector_->Reset();
    } else {
      if (!whole) {  // the detector reads beyond the window: the rest of the frame
        renderer_.RenderInto(start_hit_, hit, index_, next_.mid_s, rng_, render_);
        const auto t2 = Clock::now();
        timing_.render_s += std::chrono::duration<double>(t2 - t1).count();
        t1 = t2;
      }
      m.measurement = detector_->Detect(render_.frame);
    }
    m.truth = render_.truth;
    timing_.detect_s += Since(t1);
    ++timing_.frames;
    if (sink_) sink_(render_.frame, render_.truth);
    Publish(std::move(m));
    ++index_;
    window_ = detector_->ReadWindow();
    next_ = TimingOf(index_, next_);
    have_start_ = false;
    if (t_s >= next_.start_s - 1e-12) {  // back-to-back exposures: this hit starts the next
      start_hit_ = hit;
      have_start_ = true;
    }
  }

 private:
  // frame `index`'s timing (roi readout: it starts when the previous one is read)
  FrameTiming TimingOf(std::int64_t index, const FrameTiming& previous) const {
    if (!roi_readout_) return renderer_.Timing(index);
    const double exposure_s = renderer_.params().exposure_s;
    const int rows = window_.empty() ? renderer_.params().camera.height_px : window_.height;
    FrameTiming t;
    t.start_s = index == 0 ? 0.0 : previous.available_s;
    t.end_s = t.start_s + exposure_s;
    t.mid_s = t.start_s + 0.5 * exposure_s;
    t.available_s = t.end_s + renderer_.ReadoutS(rows);
    return t;
  }

  CameraRenderer renderer_;
  std::unique_ptr<vision::SpotDetector> detector_;
  Rng rng_;
  bool roi_readout_;
  bool window_render_;
  CameraRender render_;
  cv::Rect window_;  // the pixels the detector reads in the next frame (empty: all)
  FrameTiming next_;
  std::int64_t index_ = 0;
  BeamHit start_hit_;
  bool have_start_ = false;
};

// PSD or quad cell: one sample of the electrode currents per sample period,
// read at the end of the period (the analogue front end integrates over it).
template <class Renderer>
class ElectrodeChain : public SensorChain {
 public:
  ElectrodeChain(const typename Renderer::Params& params, std::unique_ptr<vision::ElectrodeDetector> detector,
                 const Rng& rng)
      : renderer_(params), detector_(std::move(detector)), rng_(rng.Split("samples")),
        period_s_(params.diode.sample_period_s) {}

  DetectorGeometry geometry() const override { return renderer_.geometry(); }

  void OnPhysicsStep(double t_s, double /*dt_s*/, const BeamHit& hit) override {
    if (t_s < (index_ + 1) * period_s_ - 1e-12) return;
    const auto t0 = Clock::now();
    const ElectrodeRender r = renderer_.Sample(hit, index_, t_s, rng_);
    const auto t1 = Clock::now();
    timing_.render_s += std::chrono::duration<double>(t1 - t0).count();
    TimedMeasurement m;
    m.index = index_;
    m.exposure_mid_s = t_s - 0.5 * period_s_;
    m.available_s = t_s;
    m.measurement = detector_->Detect(r.sample);
    m.truth = r.truth;
    timing_.detect_s += Since(t1);
    ++timing_.frames;
    Publish(std::move(m));
    ++index_;
  }

 private:
  Renderer renderer_;
  std::unique_ptr<vision::ElectrodeDetector> detector_;
  Rng rng_;
  double period_s_;
  std::int64_t index_ = 0;
};

// The detector reads ADU; unless told otherwise it knows the camera's gain,
// black level and read noise (a real user would calibrate them).
YAML::Node DetectorConfigFor(const YAML::Node& given, const CameraRenderer::Params& cam) {
  YAML::Node cfg = given ? YAML::Clone(given) : YAML::Node(YAML::NodeType::Map);
  if (!cfg["gain_e_per_adu"]) cfg["gain_e_per_adu"] = cam.gain_e_per_adu;
  if (!cfg["offset_adu"]) cfg["offset_adu"] = cam.black_level_adu;
  if (!cfg["read_noise_e"]) cfg["read_noise_e"] = cam.read_noise_e;
  return cfg;
}

}  // namespace

namespace {

// The detector of the chain. It is told what it was calibrated for: the
// camera's gain, black level and read noise; the PSD's length; the quad cell's
// size, gap and spot.
std::unique_ptr<vision::SpotDetector> MakeCameraDetector(const SensorSetup& sensor, const DetectorSetup& detector) {
  const vision::CameraModel model(sensor.camera.camera);
  return vision::MakeSpotDetector(detector.name, DetectorConfigFor(detector.params, sensor.camera), model);
}

std::unique_ptr<vision::ElectrodeDetector> MakeElectrodeDetector(const SensorSetup& sensor,
                                                                 const DetectorSetup& detector) {
  YAML::Node cfg = detector.params ? YAML::Clone(detector.params) : YAML::Node(YAML::NodeType::Map);
  // a camera detector's tracking window means nothing to electrodes (a PSD
  // scenario built on a camera one inherits it)
  if (cfg.IsMap()) cfg.remove("tracking_window_half_px");
  if (sensor.type == "psd") {
    if (!cfg["active_length_m"]) cfg["active_length_m"] = sensor.psd.active_length_m;
    return vision::MakeElectrodeDetector("psd", cfg);
  }
  const QuadCellRenderer::Params& quad = sensor.quad_cell;
  if (!cfg["active_size_m"]) cfg["active_size_m"] = quad.cell_size_m;
  if (!cfg["gap_m"]) cfg["gap_m"] = quad.gap_m;
  if (!cfg["spot_sigma_m"]) cfg["spot_sigma_m"] = quad.diode.beam_diameter_m / 4.0;
  return vision::MakeElectrodeDetector("quad-cell", cfg);
}

}  // namespace

std::unique_ptr<SensorChain> MakeSensorChain(const SensorSetup& sensor, const DetectorSetup& detector,
                                             const Rng& rng, std::unique_ptr<vision::SpotDetector> camera_detector) {
  if (camera_detector && sensor.type != "camera") {
    throw ConfigError("a camera detector (" + camera_detector->name() + ") needs sensor.type camera, not " + sensor.type);
  }
  if (sensor.type == "camera") {
    if (!camera_detector) camera_detector = MakeCameraDetector(sensor, detector);
    return std::make_unique<CameraChain>(sensor.camera, std::move(camera_detector), rng);
  }
  if (sensor.type == "psd") {
    return std::make_unique<ElectrodeChain<PsdRenderer>>(sensor.psd, MakeElectrodeDetector(sensor, detector), rng);
  }
  if (sensor.type == "quad-cell") {
    return std::make_unique<ElectrodeChain<QuadCellRenderer>>(sensor.quad_cell,
                                                               MakeElectrodeDetector(sensor, detector), rng);
  }
  throw ConfigError("sensor.type '" + sensor.type + "' is not camera, psd or quad-cell");
}

void CheckDetector(const SensorSetup& sensor, const DetectorSetup& detector) {
  try {
    if (sensor.type == "camera") {
      (void)MakeCameraDetector(sensor, detector);
    } else {
      (void)MakeElectrodeDetector(sensor, detector);
    }
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("detector: ") + e.what());
  }
}

}  // namespace beamguide::sim
