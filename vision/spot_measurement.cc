#include "beamguide/vision/spot_measurement.h"

namespace beamguide::vision {

const char* ToString(SpotStatus status) {
  switch (status) {
    case SpotStatus::kFound: return "found";
    case SpotStatus::kNoSpot: return "no_spot";
    case SpotStatus::kOnBorder: return "on_border";
    case SpotStatus::kSaturated: return "saturated";
    case SpotStatus::kAmbiguous: return "ambiguous";
  }
  return "unknown";
}

}  // namespace beamguide::vision
