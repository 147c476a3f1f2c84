#include "beamguide/control/preview_shaper.h"

#include <cmath>

#include "beamguide/common/errors.h"

namespace beamguide::control {

void PreviewShaper::Push(const Eigen::Vector2d& ahead_W_m, double preview_s, double period_s) {
  if (window_.empty()) {
    // at rest before the start: the window full of the first sample
    if (!(preview_s >= period_s && period_s > 0.0)) {
      throw ConfigError("preview: preview_s (" + FormatValue(preview_s) + " s) must be at least one control period (" +
                        FormatValue(period_s) + " s)");
    }
    const int half = static_cast<int>(std::lround(preview_s / period_s));
    span_s_ = 2.0 * half * period_s;
    origin_W_m_ = ahead_W_m;
    sum_W_m_.setZero();
    for (int i = 0; i < 2 * half + 1; ++i) window_.push_back(Eigen::Vector2d::Zero());
  }
  const Eigen::Vector2d rel = ahead_W_m - origin_W_m_;
  sum_W_m_ += rel - window_.front();
  window_.pop_front();
  window_.push_back(rel);
}

}  // namespace beamguide::control
