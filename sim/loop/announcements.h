// What the guidance system tells the controller, at the scenario's level
// (guidance.announce, control/announcement.h), and what the controller knows
// of its sensor. The loop fills Controller::Input only through Announce: a
// field the level does not announce is NaN (the segment: not announced), so
// the controller cannot use it.
//
//   every level  where the beam lands, at ticks where the sensor sees it (the
//                sighting that anchors theta1); NaN between sightings
//   final        + the current segment's final location and the beam's
//                velocity now (the paper; the follower's feed-forward)
//   segment      + the programmed spot now and the current segment's
//                geometry and timing
//   none         nothing more
// Joint control is the conventional robot running the program itself: it
// always gets the programmed spot and velocity.
// With guidance.preview_s > 0 (final or segment) it also announces where the
// beam will land preview_s ahead (the program then, less the mirror's lag).
// guidance.announce_error_m shifts everything announced about the path (not
// the beam): a guidance system whose announcements are wrong, to test the search.
#pragma once

#include "beamguide/control/controller.h"
#include "beamguide/control/search_pattern.h"
#include "beamguide/guidance/path_program.h"
#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {

// The controller's copy of a program segment, shifted by `error_W`.
control::SegmentAnnouncement SegmentAnnouncementOf(const guidance::Segment& g, const Eigen::Vector2d& error_W);

// Fills the announcement fields of `in` from the program's command at this tick.
// `sighted`: the sensor sees the beam this tick; `landing_W`: where the beam lands.
void Announce(const GuidanceSetup& guidance, bool joint_control, const guidance::PathProgram& program,
              const guidance::BeamCommand& command, bool sighted, const Eigen::Vector2d& landing_W,
              control::Controller::Input& in);

// The sensor's field of view (smaller side of its active area), frame period and latency.
control::SensorModel SensorModelOf(const SensorSetup& sensor);

}  // namespace beamguide::sim
