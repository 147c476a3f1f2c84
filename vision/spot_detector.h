// The spot detector family (DESIGN.md section 3, after OpenCV's Feature2D):
// an abstract SpotDetector, concrete detectors built from their own Params
// (vision/detectors.h), and one factory that builds any of them by name from a
// YAML config node. A benchmark or the closed loop just iterates over names.
//
// Every detector:
//  - accepts CV_8UC1 or CV_16UC1 frames (values in ADU); an empty, multi-channel
//    or other-depth image is an InputError (bad input), never a status;
//  - reports no spot / on the border / saturated / ambiguous as a status in the
//    returned SpotMeasurement; a spot that is not there is never reported found;
//  - fills (u_px, v_px), the covariance, signal (photo-electrons through
//    gain_e_per_adu), sigma_px, snr, and (x_m, y_m) through the CameraModel.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "beamguide/vision/camera_model.h"
#include "beamguide/vision/image_frame.h"
#include "beamguide/vision/spot_measurement.h"

namespace YAML {
class Node;
}

namespace beamguide::vision {

class SpotDetector {
 public:
  virtual ~SpotDetector() = default;
  // Measures the spot in one frame. Throws InputError for an unusable image.
  virtual SpotMeasurement Detect(const ImageFrame& frame) = 0;
  // Forgets any tracking state (a new sequence starts).
  virtual void Reset() = 0;
  // The factory name of this detector ("cog", "gauss-mle", ...).
  virtual std::string name() const = 0;

  // Tracking window: while it holds a spot a detector may read only a window
  // around it, so a camera need render (or read out) no more. ReadWindow()
  // is that window for the next frame, in frame pixels (empty: the next
  // Detect reads the whole frame). DetectInWindow(frame) measures a frame of
  // which only ReadWindow()'s pixels need be valid: the measurement Detect
  // returns on the whole frame whenever the spot is held inside the window
  // (the state updated alike), or nothing, the state untouched, when Detect
  // would read beyond it (the spot lost, or at the window's edge).
  virtual cv::Rect ReadWindow() const { return {}; }
  virtual std::optional<SpotMeasurement> DetectInWindow(const ImageFrame& frame) {
    (void)frame;
    return std::nullopt;
  }
};

// Names accepted by MakeSpotDetector, in a stable order: the built-ins, then
// those loaded detector plugins registered (vision/plugin_loader.h).
std::vector<std::string> SpotDetectorNames();

// Builds the detector `name` from `config` (a map of its Params keys; a null or
// missing node gives the defaults). Unknown name or key, or an invalid value:
// ConfigError naming it (for an unknown name the message lists the names).
// The camera model converts pixels to detector-plane metres.
std::unique_ptr<SpotDetector> MakeSpotDetector(const std::string& name, const YAML::Node& config,
                                               const CameraModel& camera);
// Same with all defaults.
std::unique_ptr<SpotDetector> MakeSpotDetector(const std::string& name, const CameraModel& camera);

}  // namespace beamguide::vision
