#include "beamguide/control/announcement.h"

#include <algorithm>
#include <cmath>

namespace beamguide::control {

namespace {

// distance and speed along the path tau into the segment
struct Along {
  double s = 0.0, v = 0.0;
};

Along Profile(const SegmentAnnouncement& g, double tau) {
  const double a = g.accel_m_s2, vc = g.cruise_m_s;
  if (tau <= 0.0) return {};
  if (tau < g.t_accel_s) return {0.5 * a * tau * tau, a * tau};
  const double s1 = 0.5 * a * g.t_accel_s * g.t_accel_s;
  const double tc = tau - g.t_accel_s;
  if (tc < g.t_cruise_s || !g.decelerates) return {s1 + vc * tc, vc};
  const double s2 = s1 + vc * g.t_cruise_s;
  const double td = std::min(tc - g.t_cruise_s, g.t_accel_s);
  return {s2 + vc * td - 0.5 * a * td * td, std::max(0.0, vc - a * td)};
}

}  // namespace

BeamState SegmentAnnouncement::Programmed(double t_s) const {
  BeamState b;
  const double tau = decelerates ? std::clamp(t_s - t0_s, 0.0, duration_s) : std::max(0.0, t_s - t0_s);
  if (shape == Shape::kHold || (decelerates && tau >= duration_s)) {
    b.p_W = end_W;
    return b;
  }
  const Along st = Profile(*this, tau);
  if (shape == Shape::kLine) {
    b.p_W = start_W + st.s * dir_W;
    b.v_W = st.v * dir_W;
    return b;
  }
  const double phi = angle0_rad + sense * st.s / radius_m;
  const Eigen::Vector2d radial(std::cos(phi), std::sin(phi));
  b.p_W = center_W + radius_m * radial;
  b.v_W = st.v * sense * Eigen::Vector2d(-radial.y(), radial.x());
  return b;
}

}  // namespace beamguide::control
