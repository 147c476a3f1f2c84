#include "beamguide/guidance/path_program.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"

namespace beamguide::guidance {

namespace {

// distance, speed and acceleration along the path at time tau into the motion
struct PathState {
  double s = 0.0, v = 0.0, a = 0.0;
};

PathState Profile(const Segment& g, double tau) {
  PathState st;
  const double a = g.accel_m_per_s2;
  const double vc = g.cruise_m_per_s;
  if (tau <= 0.0) return st;
  // acceleration ramp
  if (tau < g.t_accel_s) {
    st.s = 0.5 * a * tau * tau;
    st.v = a * tau;
    st.a = a;
    return st;
  }
  const double s1 = 0.5 * a * g.t_accel_s * g.t_accel_s;
  // cruise
  const double tc = tau - g.t_accel_s;
  if (tc < g.t_cruise_s || !g.decelerates) {
    st.s = s1 + vc * tc;
    st.v = vc;
    return st;
  }
  // deceleration ramp (symmetric with the acceleration)
  const double s2 = s1 + vc * g.t_cruise_s;
  const double td = tc - g.t_cruise_s;
  if (td < g.t_accel_s) {
    st.s = s2 + vc * td - 0.5 * a * td * td;
    st.v = vc - a * td;
    st.a = -a;
    return st;
  }
  st.s = g.length_m;
  return st;
}

// fills t_accel_s, t_cruise_s, cruise speed for a profile that stops at the end
void PlanStopping(Segment& g, double speed, double accel) {
  g.accel_m_per_s2 = accel;
  g.decelerates = true;
  if (g.length_m <= 0.0) {
    g.cruise_m_per_s = 0.0;
    return;
  }
  if (accel <= 0.0) {
    g.cruise_m_per_s = speed;
    g.t_accel_s = 0.0;
    g.t_cruise_s = g.length_m / speed;
    return;
  }
  if (g.length_m >= speed * speed / accel) {
    g.cruise_m_per_s = speed;
    g.t_accel_s = speed / accel;
    g.t_cruise_s = (g.length_m - speed * speed / accel) / speed;
  } else {  // triangle: never reaches the cruise speed
    g.cruise_m_per_s = std::sqrt(accel * g.length_m);
    g.t_accel_s = g.cruise_m_per_s / accel;
    g.t_cruise_s = 0.0;
  }
}

double MotionTime(const Segment& g) {
  return g.decelerates ? 2.0 * g.t_accel_s + g.t_cruise_s : g.t_accel_s + g.t_cruise_s;
}

// one segment as written in the file; VisitFields lists only the keys its type allows
Eigen::Vector2d ToVec(const std::array<double, 2>& a, const std::string& key) {
  RequireFinite(a[0], key + "[0]");
  RequireFinite(a[1], key + "[1]");
  return {a[0], a[1]};
}

}  // namespace

const char* ToString(SegmentType type) {
  switch (type) {
    case SegmentType::kMoveTo: return "move_to";
    case SegmentType::kLine: return "line";
    case SegmentType::kArc: return "arc";
    case SegmentType::kDwell: return "dwell";
    case SegmentType::kVelocityStep: return "velocity_step";
  }
  return "?";
}

PathProgram::PathProgram(const Eigen::Vector2d& start_W, double max_speed_m_per_s,
                         double max_accel_m_per_s2)
    : start_W_(start_W), max_speed_(max_speed_m_per_s), max_accel_(max_accel_m_per_s2) {
  RequireFinite(start_W.x(), "start_m[0]");
  RequireFinite(start_W.y(), "start_m[1]");
  RequireNonNegative(max_speed_, "max_speed_m_per_s");
  RequireNonNegative(max_accel_, "max_accel_m_per_s2");
}

double PathProgram::ResolveSpeed(double requested, const std::string& key) const {
  if (requested == 0.0) return max_speed_;  // 0: the program's limit
  RequireNonNegative(requested, key);
  if (max_speed_ > 0.0 && requested > max_speed_ * (1.0 + 1e-12)) {
    throw ConfigError(key + " (" + std::to_string(requested) + ") exceeds max_speed_m_per_s (" +
                      std::to_string(max_speed_) + ")");
  }
  return requested;
}

double PathProgram::ResolveAccel(double requested, const std::string& key) const {
  if (requested == 0.0) return max_accel_;
  RequireNonNegative(requested, key);
  if (max_accel_ > 0.0 && requested > max_accel_ * (1.0 + 1e-12)) {
    throw ConfigError(key + " (" + std::to_string(requested) + ") exceeds max_accel_m_per_s2 (" +
                      std::to_string(max_accel_) + ")");
  }
  return requested;
}

Segment& PathProgram::Append(Segment s, const std::string& key) {
  RequireNonNegative(s.duration_s, key + ".duration_s");
  s.t0_s = duration_s_;
  duration_s_ += s.duration_s;
  segments_.push_back(s);
  return segments_.back();
}

PathProgram& PathProgram::MoveTo(const Eigen::Vector2d& to_W, double speed_m_per_s,
                                 double accel_m_per_s2, double hold_s, bool beam_on) {
  const std::string key = "segments[" + std::to_string(segments_.size()) + "]";
  Segment g;
  g.type = SegmentType::kMoveTo;
  g.beam_on = beam_on;
  g.start_W = segments_.empty() ? start_W_ : segments_.back().end_W;
  g.end_W = ToVec({to_W.x(), to_W.y()}, key + ".to_m");
  RequireNonNegative(hold_s, key + ".hold_s");
  const Eigen::Vector2d d = g.end_W - g.start_W;
  g.length_m = d.norm();
  if (g.length_m > 0.0) g.dir_W = d / g.length_m;
  const double v = ResolveSpeed(speed_m_per_s, key + ".speed_m_per_s");
  const double a = ResolveAccel(accel_m_per_s2, key + ".accel_m_per_s2");
  if (v > 0.0) {
    PlanStopping(g, v, a);
  } else {  // a jump: the manipulator's lag shapes it
    g.length_m = 0.0;
    g.start_W = g.end_W;
  }
  g.hold_s = hold_s;
  g.duration_s = MotionTime(g) + hold_s;
  Append(g, key);
  return *this;
}

PathProgram& PathProgram::Line(const Eigen::Vector2d& to_W, double speed_m_per_s, double accel_m_per_s2,
                               bool beam_on) {
  const std::string key = "segments[" + std::to_string(segments_.size()) + "]";
  Segment g;
  g.type = SegmentType::kLine;
  g.beam_on = beam_on;
  g.start_W = segments_.empty() ? start_W_ : segments_.back().end_W;
  g.end_W = ToVec({to_W.x(), to_W.y()}, key + ".to_m");
  const Eigen::Vector2d d = g.end_W - g.start_W;
  g.length_m = d.norm();
  if (g.length_m > 0.0) g.dir_W = d / g.length_m;
  const double v = ResolveSpeed(speed_m_per_s, key + ".speed_m_per_s");
  if (!(v > 0.0)) throw ConfigError(key + ".speed_m_per_s must be > 0 (or set max_speed_m_per_s)");
  PlanStopping(g, v, ResolveAccel(accel_m_per_s2, key + ".accel_m_per_s2"));
  g.duration_s = MotionTime(g);
  Append(g, key);
  return *this;
}

PathProgram& PathProgram::Arc(const Eigen::Vector2d& center_W, double sweep_rad, double speed_m_per_s,
                              double accel_m_per_s2, bool beam_on) {
  const std::string key = "segments[" + std::to_string(segments_.size()) + "]";
  Segment g;
  g.type = SegmentType::kArc;
  g.beam_on = beam_on;
  g.start_W = segments_.empty() ? start_W_ : segments_.back().end_W;
  g.center_W = ToVec({center_W.x(), center_W.y()}, key + ".center_m");
  RequireFinite(sweep_rad, key + ".sweep_deg");
  const Eigen::Vector2d r = g.start_W - g.center_W;
  g.radius_m = r.norm();
  if (!(g.radius_m > 1e-9)) throw ConfigError(key + ".center_m must differ from the arc's start point");
  g.angle0_rad = std::atan2(r.y(), r.x());
  g.sense = sweep_rad >= 0.0 ? 1.0 : -1.0;
  g.length_m = g.radius_m * std::fabs(sweep_rad);
  const double a_end = g.angle0_rad + sweep_rad;
  g.end_W = g.center_W + g.radius_m * Eigen::Vector2d(std::cos(a_end), std::sin(a_end));
  double v = ResolveSpeed(speed_m_per_s, key + ".speed_m_per_s");
  if (!(v > 0.0)) throw ConfigError(key + ".speed_m_per_s must be > 0 (or set max_speed_m_per_s)");
  double a = ResolveAccel(accel_m_per_s2, key + ".accel_m_per_s2");
  if (a > 0.0) {
    // split the acceleration budget between tangential and centripetal parts
    a /= std::sqrt(2.0);
    v = std::min(v, std::sqrt(a * g.radius_m));
  }
  PlanStopping(g, v, a);
  g.duration_s = MotionTime(g);
  Append(g, key);
  return *this;
}

PathProgram& PathProgram::Dwell(double duration_s, bool beam_on) {
  const std::string key = "segments[" + std::to_string(segments_.size()) + "]";
  Segment g;
  g.type = SegmentType::kDwell;
  g.beam_on = beam_on;
  g.start_W = g.end_W = segments_.empty() ? start_W_ : segments_.back().end_W;
  RequireNonNegative(duration_s, key + ".duration_s");
  g.hold_s = duration_s;
  g.duration_s = duration_s;
  Append(g, key);
  return *this;
}

PathProgram& PathProgram::VelocityStep(double direction_rad, double speed_m_per_s, double accel_m_per_s2,
                                       double duration_s, bool beam_on) {
  const std::string key = "segments[" + std::to_string(segments_.size()) + "]";
  Segment g;
  g.type = SegmentType::kVelocityStep;
  g.beam_on = beam_on;
  g.start_W = segments_.empty() ? start_W_ : segments_.back().end_W;
  RequireFinite(direction_rad, key + ".direction_deg");
  g.dir_W = Eigen::Vector2d(std::cos(direction_rad), std::sin(direction_rad));
  const double v = ResolveSpeed(speed_m_per_s, key + ".speed_m_per_s");
  if (!(v > 0.0)) throw ConfigError(key + ".speed_m_per_s must be > 0");
  const double a = ResolveAccel(accel_m_per_s2, key + ".accel_m_per_s2");
  RequirePositive(duration_s, key + ".duration_s");
  g.decelerates = false;
  g.cruise_m_per_s = v;
  g.accel_m_per_s2 = a;
  g.t_accel_s = a > 0.0 ? std::min(v / a, duration_s) : 0.0;
  if (a > 0.0 && v / a > duration_s) g.cruise_m_per_s = a * duration_s;  // never reaches the speed
  g.t_cruise_s = duration_s - g.t_accel_s;
  g.length_m = 0.5 * a * g.t_accel_s * g.t_accel_s + g.cruise_m_per_s * g.t_cruise_s;
  g.end_W = g.start_W + g.length_m * g.dir_W;
  g.duration_s = duration_s;
  Append(g, key);
  return *this;
}

PathProgram& PathProgram::Interrupt(double start_s, double end_s) {
  const std::string key = "interruptions[" + std::to_string(interruptions_.size()) + "]";
  RequireNonNegative(start_s, key + ".start_s");
  RequireFinite(end_s, key + ".end_s");
  if (!(end_s > start_s)) throw ConfigError(key + ".end_s must be > start_s");
  interruptions_.push_back({start_s, end_s});
  return *this;
}

bool PathProgram::BeamInterrupted(double t_s) const {
  for (const auto& i : interruptions_) {
    if (t_s >= i.start_s && t_s < i.end_s) return true;
  }
  return false;
}

BeamCommand PathProgram::Sample(double t_s) const {
  BeamCommand c;
  c.interrupted = BeamInterrupted(t_s);
  if (segments_.empty()) {
    c.p_W = c.target_W = start_W_;
    c.finished = true;
    c.beam_on = !c.interrupted;
    return c;
  }
  // the segment with t0 <= t < t0 + duration (zero-length segments are passed over)
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                                   [](double t, const Segment& g) { return t < g.t0_s + g.duration_s; });
  const bool past_end = it == segments_.end();
  const Segment& g = past_end ? segments_.back() : (t_s < 0.0 ? segments_.front() : *it);
  c.segment = static_cast<int>(&g - segments_.data());
  c.finished = past_end;
  c.segment_end_s = g.t0_s + g.duration_s;
  c.target_W = g.end_W;
  if (g.type == SegmentType::kVelocityStep) c.target_v_W = g.cruise_m_per_s * g.dir_W;
  c.beam_on = g.beam_on && !c.interrupted;

  const double tau = std::clamp(t_s - g.t0_s, 0.0, g.duration_s);
  if (past_end) {
    c.p_W = g.end_W;  // a program that ends at speed stops there
    return c;
  }
  const PathState st = Profile(g, tau);
  switch (g.type) {
    case SegmentType::kDwell:
      c.p_W = g.end_W;
      break;
    case SegmentType::kMoveTo:
    case SegmentType::kLine:
    case SegmentType::kVelocityStep:
      c.p_W = g.start_W + st.s * g.dir_W;
      c.v_W = st.v * g.dir_W;
      c.a_W = st.a * g.dir_W;
      break;
    case SegmentType::kArc: {
      const double phi = g.angle0_rad + g.sense * st.s / g.radius_m;
      const Eigen::Vector2d radial(std::cos(phi), std::sin(phi));
      const Eigen::Vector2d tangent = g.sense * Eigen::Vector2d(-radial.y(), radial.x());
      c.p_W = g.center_W + g.radius_m * radial;
      c.v_W = st.v * tangent;
      c.a_W = st.a * tangent - (st.v * st.v / g.radius_m) * radial;
      break;
    }
  }
  return c;
}

bool SegmentParams::Known() const {
  return type == "move_to" || type == "line" || type == "arc" || type == "dwell" || type == "velocity_step";
}

void SegmentParams::Validate() const {
  if (!Known()) {
    throw ConfigError("type: unknown segment type '" + type + "' (move_to, line, arc, dwell, velocity_step)");
  }
  auto need = [&](bool given, const char* key) {
    if (!given) throw ConfigError(std::string(key) + " is required for type " + type);
  };
  if (type == "move_to" || type == "line") need(std::isfinite(to_m[0]) && std::isfinite(to_m[1]), "to_m");
  if (type == "arc") {
    need(std::isfinite(center_m[0]) && std::isfinite(center_m[1]), "center_m");
    need(std::isfinite(sweep_rad), "sweep_deg");
  }
  if (type == "velocity_step") {
    need(std::isfinite(direction_rad), "direction_deg");
    need(speed_m_per_s > 0.0, "speed_m_per_s (> 0)");
  }
  if (type == "dwell" || type == "velocity_step") need(std::isfinite(duration_s), "duration_s");
}

void InterruptionParams::Validate() const {
  if (!std::isfinite(start_s) || !std::isfinite(end_s)) throw ConfigError("start_s and end_s are required");
}

void PathProgram::Params::Validate() const {
  if (!std::isfinite(start_m[0]) || !std::isfinite(start_m[1])) {
    throw ConfigError("start_m is required ([x, y] in metres)");
  }
  RequireNonNegative(max_speed_m_per_s, "max_speed_m_per_s");
  RequireNonNegative(max_accel_m_per_s2, "max_accel_m_per_s2");
  if (segments.empty()) throw ConfigError("segments must be a non-empty list");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    WithKeyPrefix("segments[" + std::to_string(i) + "].", [&] { segments[i].Validate(); });
  }
  for (std::size_t i = 0; i < interruptions.size(); ++i) {
    WithKeyPrefix("interruptions[" + std::to_string(i) + "]: ", [&] { interruptions[i].Validate(); });
  }
}

PathProgram PathProgram::FromParams(const Params& spec, const std::string& where) {
  const std::string pre = where + ": ";
  WithKeyPrefix(pre, [&] { spec.Validate(); });
  std::optional<PathProgram> prog;
  WithKeyPrefix(pre, [&] {
    prog.emplace(ToVec(spec.start_m, "start_m"), spec.max_speed_m_per_s, spec.max_accel_m_per_s2);
    for (const SegmentParams& s : spec.segments) {
      if (s.type == "move_to") {
        prog->MoveTo({s.to_m[0], s.to_m[1]}, s.speed_m_per_s, s.accel_m_per_s2, s.hold_s, s.beam_on);
      } else if (s.type == "line") {
        prog->Line({s.to_m[0], s.to_m[1]}, s.speed_m_per_s, s.accel_m_per_s2, s.beam_on);
      } else if (s.type == "arc") {
        prog->Arc({s.center_m[0], s.center_m[1]}, s.sweep_rad, s.speed_m_per_s, s.accel_m_per_s2, s.beam_on);
      } else if (s.type == "dwell") {
        prog->Dwell(s.duration_s, s.beam_on);
      } else {
        prog->VelocityStep(s.direction_rad, s.speed_m_per_s, s.accel_m_per_s2, s.duration_s, s.beam_on);
      }
    }
    for (const InterruptionParams& i : spec.interruptions) prog->Interrupt(i.start_s, i.end_s);
  });
  return *prog;
}

PathProgram PathProgram::FromYaml(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsMap()) throw ConfigError(where + ": expected a map with start_m and segments");
  Params spec;
  ParamsLoader loader = ParamsLoader::ForFile(node, where);
  spec.VisitFields(loader);
  loader.Finish();
  return FromParams(spec, where);
}

PathProgram PathProgram::FromFile(const std::string& path) {
  return FromYaml(LoadYamlFile(path), path);
}

}  // namespace beamguide::guidance
