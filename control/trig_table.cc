#include "beamguide/control/trig_table.h"

#include <cmath>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::control {

TrigTable::TrigTable(int counts_per_rev) {
  if (counts_per_rev < 4) {
    throw ConfigError("trig table: counts_per_rev must be >= 4 (got " + std::to_string(counts_per_rev) + ")");
  }
  if ((counts_per_rev & (counts_per_rev - 1)) == 0) mask_ = counts_per_rev - 1;
  sin_.resize(counts_per_rev);
  cos_.resize(counts_per_rev);
  for (int k = 0; k < counts_per_rev; ++k) {
    const double angle = (k + 0.5) * 2.0 * M_PI / counts_per_rev;
    sin_[k] = std::sin(angle);
    cos_[k] = std::cos(angle);
  }
}

}  // namespace beamguide::control
