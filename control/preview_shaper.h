// Reference shaping with preview of the announced path. A guidance system that
// knows its program can announce where its beam will be preview_s ahead
// (guidance.preview_s). The controller then steers the tool point not onto the
// beam itself but onto the beam's path averaged over [t - preview_s,
// t + preview_s]: a box filter, centred, so that it needs the path preview_s
// ahead and nothing more. A velocity step of the beam becomes a ramp of
// 2 preview_s the flexible arm can follow (with the feed-forward's model
// inverse, control/endpoint_follower.h), instead of an instant jump that
// rings the arm's coupled mode long after the beam is at speed. Where the
// path is straight at constant speed the average is the path itself: nothing
// changes there. The price is a planned offset from the beam around each change
// of speed, at most v preview_s / 4 for a step to speed v.
//
// Per tick one announced position enters a window of 2 preview_s / period + 1
// samples; the window's mean is the shaped position, its ends' difference over
// 2 preview_s the shaped velocity, and its middle sample the path now.
#pragma once

#include <Eigen/Core>

#include "beamguide/control/ring_buffer.h"

namespace beamguide::control {

class PreviewShaper {
 public:
  // the path's announced position preview_s ahead (at least one period);
  // the first call sets the window and starts at rest there
  void Push(const Eigen::Vector2d& ahead_W_m, double preview_s, double period_s);
  bool ready() const { return !window_.empty(); }
  void Reset() { window_.clear(); }

  Eigen::Vector2d shaped_W_m() const { return origin_W_m_ + sum_W_m_ / static_cast<double>(window_.size()); }
  Eigen::Vector2d shaped_v_W_m_s() const { return (window_.back() - window_.front()) / span_s_; }
  Eigen::Vector2d path_now_W_m() const { return origin_W_m_ + window_[window_.size() / 2]; }

 private:
  RingBuffer<Eigen::Vector2d> window_;  // relative to origin_W_m_ (small numbers in the running sum)
  Eigen::Vector2d origin_W_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum_W_m_ = Eigen::Vector2d::Zero();
  double span_s_ = 0.0;
};

}  // namespace beamguide::control
