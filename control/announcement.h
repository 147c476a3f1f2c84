// What the guidance system announces about its beam, as the controller holds
// it. control/ does not include guidance/: the loop copies the guidance
// controller's segment into this value type (sim/loop/announcements.h).
//
// Three levels (the scenario's guidance.announce):
//   final    the current segment's final location and the beam's velocity
//            now (the paper, section 3: the arm heads there when it loses the
//            beam; the velocity is the follower's feed-forward);
//   segment  also the current segment's geometry and timing: a line or an arc
//            with its trapezoidal speed profile, as the program runs it, so
//            the beam's position is known at any time of the segment;
//   none     nothing: the controller predicts from what it saw.
// A field that is not announced is NaN (or `announced` false): the controller
// can only use what its level gives it.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace beamguide::control {

// A position and velocity of the beam on the work plane.
struct BeamState {
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();
};

struct SegmentAnnouncement {
  enum class Shape { kHold, kLine, kArc };
  bool announced = false;
  Shape shape = Shape::kHold;
  double t0_s = 0.0;        // program time at the segment's start
  double duration_s = 0.0;  // it ends at t0_s + duration_s (and holds end_W after)
  Eigen::Vector2d start_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir_W = Eigen::Vector2d::UnitX();  // line: unit direction
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();  // arc
  double radius_m = 0.0;
  double angle0_rad = 0.0;
  double sense = 1.0;  // +1 counter-clockwise
  // trapezoidal speed profile along the path (accel 0: the speed jumps)
  double cruise_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double t_accel_s = 0.0;
  double t_cruise_s = 0.0;
  bool decelerates = true;  // false: the segment ends at speed (a velocity step)
  // the guidance system's own beam manipulator lags its program by about
  // its motor's time constant (a first-order lag follows a ramp that much
  // late): the beam lands where the program was lag_s ago
  double lag_s = 0.0;

  // Where the programmed beam is at program time t (clamped to the segment;
  // a segment that ends at speed is extrapolated at that speed).
  BeamState Programmed(double t_s) const;
  // Where the beam lands at time t: the program lag_s earlier.
  BeamState At(double t_s) const { return Programmed(t_s - lag_s); }
};

inline bool IsAnnounced(const Eigen::Vector2d& v) { return v.allFinite(); }
inline Eigen::Vector2d NotAnnounced() {
  return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace beamguide::control
