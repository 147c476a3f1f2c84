#include "beamguide/sim/loop/announcements.h"

#include <algorithm>

#include "beamguide/sim/optics/camera_renderer.h"
#include "beamguide/sim/optics/electrode_renderers.h"

namespace beamguide::sim {

control::SegmentAnnouncement SegmentAnnouncementOf(const guidance::Segment& g, const Eigen::Vector2d& error_W) {
  using Shape = control::SegmentAnnouncement::Shape;
  control::SegmentAnnouncement a;
  a.announced = true;
  switch (g.type) {
    case guidance::SegmentType::kDwell: a.shape = Shape::kHold; break;
    case guidance::SegmentType::kArc: a.shape = Shape::kArc; break;
    default: a.shape = g.length_m > 0.0 || !g.decelerates ? Shape::kLine : Shape::kHold; break;
  }
  a.t0_s = g.t0_s;
  a.duration_s = g.duration_s;
  a.start_W = g.start_W + error_W;
  a.end_W = g.end_W + error_W;
  a.dir_W = g.dir_W;
  a.center_W = g.center_W + error_W;
  a.radius_m = g.radius_m;
  a.angle0_rad = g.angle0_rad;
  a.sense = g.sense;
  a.cruise_m_s = g.cruise_m_per_s;
  a.accel_m_s2 = g.accel_m_per_s2;
  a.t_accel_s = g.t_accel_s;
  a.t_cruise_s = g.t_cruise_s;
  a.decelerates = g.decelerates;
  return a;
}

void Announce(const GuidanceSetup& guidance, bool joint_control, const guidance::PathProgram& program,
              const guidance::BeamCommand& command, bool sighted, const Eigen::Vector2d& landing_W,
              control::Controller::Input& in) {
  const Eigen::Vector2d error(guidance.announce_error_m[0], guidance.announce_error_m[1]);
  const bool final = guidance.announce != "none";
  const bool segment = guidance.announce == "segment";
  in.beam_W_m = sighted ? landing_W : control::NotAnnounced();
  in.target_W_m = final ? Eigen::Vector2d(command.target_W + error) : control::NotAnnounced();
  in.path_v_W_m_s = final || joint_control ? command.v_W : control::NotAnnounced();
  in.path_p_W_m = segment || joint_control ? Eigen::Vector2d(command.p_W + error) : control::NotAnnounced();
  if (final && guidance.preview_s > 0.0) {
    // the program preview_s ahead, less the mirror's lag: where the beam will land then
    in.preview_W_m = program.Sample(in.time_s + guidance.preview_s - guidance.manipulator.tau_s).p_W + error;
    in.preview_s = guidance.preview_s;
  } else {
    in.preview_W_m = control::NotAnnounced();
    in.preview_s = 0.0;
  }
  in.segment = control::SegmentAnnouncement{};
  if (segment && !program.segments().empty()) {
    const auto& segments = program.segments();
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(command.segment), segments.size() - 1);
    in.segment = SegmentAnnouncementOf(segments[i], error);
    in.segment.lag_s = guidance.manipulator.tau_s;  // the guidance system knows its own mirror
  }
}

control::SensorModel SensorModelOf(const SensorSetup& sensor) {
  control::SensorModel m;
  DetectorGeometry g;
  if (sensor.type == "camera") {
    g = CameraRenderer::GeometryOf(sensor.camera);
    m.frame_period_s = sensor.camera.frame_period_s;
    m.latency_s = sensor.camera.readout_latency_s;
  } else if (sensor.type == "psd") {
    g = PsdRenderer(sensor.psd).geometry();
    m.frame_period_s = sensor.psd.diode.sample_period_s;
    m.latency_s = 0.0;
  } else {
    g = QuadCellRenderer(sensor.quad_cell).geometry();
    m.frame_period_s = sensor.quad_cell.diode.sample_period_s;
    m.latency_s = 0.0;
  }
  m.fov_m = std::min(g.x_max_m - g.x_min_m, g.y_max_m - g.y_min_m);
  return m;
}

}  // namespace beamguide::sim
