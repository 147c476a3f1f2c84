// The end-effector sensor as the controller experiences it: the optics
// render frames (or PSD / quad-cell samples) from the true beam hits, a
// detector measures them, and each measurement becomes available when it is
// finished: a camera frame after its exposure and readout latency, a PSD or
// quad-cell sample at the physics step that reads it (its front end
// integrates over the sample period; no further latency). The controller
// polls for the newest available measurement at each control tick.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "beamguide/common/rng.h"
#include "beamguide/sim/loop/scenario.h"
#include "beamguide/sim/optics/beam_hit.h"
#include "beamguide/vision/image_frame.h"
#include "beamguide/vision/spot_detector.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::sim {

struct TimedMeasurement {
  std::int64_t index = -1;
  double exposure_mid_s = 0.0;
  double available_s = 0.0;
  vision::SpotMeasurement measurement;
  vision::SpotTruth truth;
};

// Seconds spent per stage, summed over a run (for the real-time split).
struct SensorTiming {
  double render_s = 0.0;
  double detect_s = 0.0;
  std::int64_t frames = 0;
};

// Called with every rendered camera frame and its truth (for recording).
using FrameSink = std::function<void(const vision::ImageFrame&, const vision::SpotTruth&)>;

class SensorChain {
 public:
  virtual ~SensorChain() = default;
  // The true hit at the end of one physics step of length dt ending at t_s.
  virtual void OnPhysicsStep(double t_s, double dt_s, const BeamHit& hit) = 0;
  // The newest measurement available at t_s (nullptr before the first).
  const TimedMeasurement* Poll(double t_s);
  const SensorTiming& timing() const { return timing_; }
  void set_frame_sink(FrameSink sink) { sink_ = std::move(sink); }
  // The active area on the detector plane D.
  virtual DetectorGeometry geometry() const = 0;

 protected:
  void Publish(TimedMeasurement m) { pending_.push_back(std::move(m)); }
  SensorTiming timing_;
  FrameSink sink_;

 private:
  std::deque<TimedMeasurement> pending_;
  TimedMeasurement latest_;
  bool have_latest_ = false;
};

// Builds the chain of the sensor's type (camera, psd or quad-cell) with its
// optics and its detector; `rng` is the sensor's own stream. `camera_detector`,
// if given, is the camera's detector instead of the one `detector` names (one
// made outside the factory, e.g. a Python function); it needs a camera sensor.
std::unique_ptr<SensorChain> MakeSensorChain(const SensorSetup& sensor, const DetectorSetup& detector, const Rng& rng,
                                             std::unique_ptr<vision::SpotDetector> camera_detector = nullptr);

// Builds only the detector the chain would use: a ConfigError for an unknown
// name or key, or a bad value, before anything runs.
void CheckDetector(const SensorSetup& sensor, const DetectorSetup& detector);

}  // namespace beamguide::sim
