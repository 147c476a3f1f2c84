#include "beamguide/control/preview_shaper.h"

#include <cmath>

namespace beamguide::control {

void PreviewShaper::Push(const Eigen::Vector2d& ahead_W, double preview_s, double period_s) {
  if (window_.empty()) {
    // at rest before the start: the window full of the first sample
    const int half = static_cast<int>(std::lround(preview_s / period_s));
    span_s_ = 2.0 * half * period_s;
    origin_W_ = ahead_W;
    sum_W_.setZero();
    for (int i = 0; i < 2 * half + 1; ++i) window_.push_back(Eigen::Vector2d::Zero());
  }
  const Eigen::Vector2d rel = ahead_W - origin_W_;
  sum_W_ += rel - window_.front();
  window_.pop_front();
  window_.push_back(rel);
}

}  // namespace beamguide::control
