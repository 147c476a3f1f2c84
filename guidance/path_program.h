// The guidance system's task program: where the beam spot should be on the
// work plane at every instant (Koren & Shoham 1987, section 3: "the required
// task program of the robot is programmed in the guidance system controller,
// and translated into laser beam motions").
//
// A program is a start point and a list of segments, run back to back:
//   move_to        straight move to `to_m`; with no speed limit it is a jump
//                  (the beam manipulator's motor lag shapes it), then `hold_s`
//   line           straight line to `to_m` with a trapezoidal speed profile
//   arc            arc about `center_m` by `sweep_deg` (+ counter-clockwise),
//                  trapezoidal along the arc; the speed is capped so that the
//                  total (tangential + centripetal) acceleration stays within
//                  the limit: a_t = a / sqrt(2), v <= sqrt(a r / sqrt(2))
//   dwell          stay for `duration_s`
//   velocity_step  from rest, accelerate at `accel_m_per_s2` (0: at once) to
//                  `speed_m_per_s` along `direction_deg` and keep going for a
//                  total `duration_s` (the paper's tracking test, section 4.3).
//                  It ends at speed; the next segment starts from rest.
// Every segment may say `beam_on: false` (the beam is off during it), and a
// schedule of interruptions (`[start_s, end_s)`) switches the beam off on purpose.
// Each sample announces the current segment's final location and the velocity
// the beam will have there, so the arm can head there when it loses the beam.
//
// YAML (all keys optional except start_m and segments):
//   start_m: [0.6, 0.3]
//   max_speed_m_per_s: 0.5        # default limits for every segment; a segment
//   max_accel_m_per_s2: 2.0       #   may ask for less, never for more (0 = none);
//                                 #   a segment's 0 or missing value means the default
//   segments:
//     - {type: line, to_m: [0.7, 0.3], speed_m_per_s: 0.1, accel_m_per_s2: 1.0}
//     - {type: dwell, duration_s: 0.5}
//     - {type: arc, center_m: [0.6, 0.3], sweep_deg: 90, speed_m_per_s: 0.05}
//     - {type: velocity_step, direction_deg: 90, speed_m_per_s: 0.1,
//        accel_m_per_s2: 0.5, duration_s: 2.0}
//     - {type: move_to, to_m: [0.5, 0.2], hold_s: 0.3, beam_on: false}
//   interruptions:
//     - {start_s: 1.0, end_s: 1.25}
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace beamguide::guidance {

// What the guidance controller commands at one instant.
struct BeamCommand {
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();  // commanded spot on the work plane, m
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();  // its velocity, m/s
  Eigen::Vector2d a_W = Eigen::Vector2d::Zero();  // its acceleration, m/s^2
  bool beam_on = true;                            // false: interrupted or segment with the beam off
  bool interrupted = false;                       // off because of the interruption schedule
  int segment = 0;                                // index of the current segment (last one after the end)
  bool finished = false;                          // t is past the end of the program
  Eigen::Vector2d target_W = Eigen::Vector2d::Zero();    // announced: the segment's final location
  Eigen::Vector2d target_v_W = Eigen::Vector2d::Zero();  // announced: the beam's velocity there
  double segment_end_s = 0.0;                     // when the segment ends
};

enum class SegmentType { kMoveTo, kLine, kArc, kDwell, kVelocityStep };
const char* ToString(SegmentType type);

// One segment, resolved: its start, geometry and speed profile.
struct Segment {
  SegmentType type = SegmentType::kDwell;
  bool beam_on = true;
  double t0_s = 0.0;        // start time in the program
  double duration_s = 0.0;  // total time of the segment
  Eigen::Vector2d start_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_W = Eigen::Vector2d::Zero();
  // straight segments: unit direction; arcs: centre, radius, start angle, sense
  Eigen::Vector2d dir_W = Eigen::Vector2d::UnitX();
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  double angle0_rad = 0.0;
  double sense = 1.0;  // +1 counter-clockwise, -1 clockwise
  // speed profile along the path: accelerate at accel to cruise, cruise, decelerate
  double length_m = 0.0;
  double cruise_m_per_s = 0.0;
  double accel_m_per_s2 = 0.0;  // 0: infinite (speed jumps)
  double t_accel_s = 0.0;       // duration of the acceleration ramp
  double t_cruise_s = 0.0;      // duration at cruise speed
  bool decelerates = true;      // false for velocity_step (ends at speed)
  double hold_s = 0.0;          // move_to: time held at the end (included in duration_s)
};

struct Interruption {
  double start_s = 0.0;
  double end_s = 0.0;
};

// One segment as a file states it. Only the keys of its type exist (a `line`
// has no `center_m`); a speed or acceleration of 0 means the program's limit.
struct SegmentParams {
  static constexpr double kRequired = std::numeric_limits<double>::quiet_NaN();
  std::string type;  // move_to | line | arc | dwell | velocity_step
  bool beam_on = true;
  std::array<double, 2> to_m{kRequired, kRequired};      // move_to, line
  double hold_s = 0.0;                                    // move_to
  std::array<double, 2> center_m{kRequired, kRequired};  // arc
  double sweep_rad = kRequired;                           // arc (sweep_deg in files)
  double direction_rad = kRequired;                       // velocity_step (direction_deg)
  double speed_m_per_s = 0.0;                             // all but dwell
  double accel_m_per_s2 = 0.0;
  double duration_s = kRequired;                          // dwell, velocity_step

  bool Known() const;  // a type this program understands
  template <class V>
  void VisitFields(V& v) {
    v("type", type);
    v("beam_on", beam_on);
    // an unknown type keeps every key, so that Validate() reports the type, not a key
    const bool any = !Known();
    if (any || type == "move_to" || type == "line") v("to_m", to_m);
    if (any || type == "move_to") v("hold_s", hold_s);
    if (any || type == "arc") {
      v("center_m", center_m);
      v.Angle("sweep_deg", sweep_rad);
    }
    if (any || type == "velocity_step") v.Angle("direction_deg", direction_rad);
    if (any || type != "dwell") {
      v("speed_m_per_s", speed_m_per_s);
      v("accel_m_per_s2", accel_m_per_s2);
    }
    if (any || type == "dwell" || type == "velocity_step") v("duration_s", duration_s);
  }
  void Validate() const;  // the type, and the keys it requires
};

struct InterruptionParams {
  double start_s = SegmentParams::kRequired;
  double end_s = SegmentParams::kRequired;
  template <class V>
  void VisitFields(V& v) {
    v("start_s", start_s);
    v("end_s", end_s);
  }
  void Validate() const;
};

class PathProgram {
 public:
  // The program as a file states it (the YAML of the header comment).
  struct Params {
    std::array<double, 2> start_m{SegmentParams::kRequired, SegmentParams::kRequired};
    double max_speed_m_per_s = 0.0;
    double max_accel_m_per_s2 = 0.0;
    std::vector<SegmentParams> segments;
    std::vector<InterruptionParams> interruptions;

    template <class V>
    void VisitFields(V& v) {
      v("start_m", start_m);
      v("max_speed_m_per_s", max_speed_m_per_s);
      v("max_accel_m_per_s2", max_accel_m_per_s2);
      v.List("segments", segments);
      v.List("interruptions", interruptions);
    }
    // Ranges only; the segments' geometry is checked when the program is built.
    void Validate() const;
  };

  // Builds the program; `where` names the file (and key) in errors. Throws
  // ConfigError naming the offending key (a speed above the limit, an arc of
  // zero radius, ...).
  static PathProgram FromParams(const Params& params, const std::string& where);
  // Builds a program from a YAML map; `where` names the file (and key) in errors.
  // Throws ConfigError naming the offending key.
  static PathProgram FromYaml(const YAML::Node& node, const std::string& where);
  static PathProgram FromFile(const std::string& path);

  // The command at time t (t < 0 gives the start; t past the end holds the end point).
  BeamCommand Sample(double t_s) const;

  double duration_s() const { return duration_s_; }
  const Eigen::Vector2d& start_W() const { return start_W_; }
  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<Interruption>& interruptions() const { return interruptions_; }
  // Highest speed and acceleration any segment may reach (0 = unlimited).
  double max_speed_m_per_s() const { return max_speed_; }
  double max_accel_m_per_s2() const { return max_accel_; }

  // Builders for programs made in code (tests, scenarios). Limits <= 0: none.
  explicit PathProgram(const Eigen::Vector2d& start_W, double max_speed_m_per_s = 0.0,
                       double max_accel_m_per_s2 = 0.0);
  PathProgram& MoveTo(const Eigen::Vector2d& to_W, double speed_m_per_s = 0.0,
                      double accel_m_per_s2 = 0.0, double hold_s = 0.0, bool beam_on = true);
  PathProgram& Line(const Eigen::Vector2d& to_W, double speed_m_per_s, double accel_m_per_s2 = 0.0,
                    bool beam_on = true);
  PathProgram& Arc(const Eigen::Vector2d& center_W, double sweep_rad, double speed_m_per_s,
                   double accel_m_per_s2 = 0.0, bool beam_on = true);
  PathProgram& Dwell(double duration_s, bool beam_on = true);
  PathProgram& VelocityStep(double direction_rad, double speed_m_per_s, double accel_m_per_s2,
                            double duration_s, bool beam_on = true);
  PathProgram& Interrupt(double start_s, double end_s);

 private:
  Segment& Append(Segment s, const std::string& key);
  double ResolveSpeed(double requested, const std::string& key) const;
  double ResolveAccel(double requested, const std::string& key) const;
  bool BeamInterrupted(double t_s) const;

  Eigen::Vector2d start_W_;
  double max_speed_ = 0.0;
  double max_accel_ = 0.0;
  std::vector<Segment> segments_;
  std::vector<Interruption> interruptions_;
  double duration_s_ = 0.0;
};

}  // namespace beamguide::guidance
