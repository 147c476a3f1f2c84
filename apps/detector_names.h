// The camera-frame detector names, as listed in the help of replay and bench.
#pragma once

#include <string>

#include "beamguide/vision/spot_detector.h"

namespace beamguide::apps {

// "moments-binary, cog, ..." in the factory's order.
inline std::string DetectorNamesText() {
  std::string s;
  for (const auto& n : vision::SpotDetectorNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace beamguide::apps
