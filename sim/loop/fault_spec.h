// One injected fault of a scenario's `faults:` list (docs/faults.md), active
// over [start_s, end_s):
//   sensor (at the detector's output, which is all the controller sees):
//     frame_drop       no measurement that becomes available in the window reaches the controller
//     latency_spike    each one that becomes available in the window arrives extra_latency_s later
//     false_spot       frames exposed in the window report a spot at offset_m from the true one
//     nan_measurement  ... report a spot at a NaN centre (a detector's numerical failure)
//     saturated_frame  ... report the spot saturated (its peak clipped), no centre
//     frozen_frame     ... report what the last frame before the window reported (the image froze)
//   arm:
//     encoder_glitch     the joint-2 count reads `counts` off
//     torque_saturation  joint `joint`'s drive gives torque_limit_fraction of its torque limit
//     stuck_joint        joint `joint` seizes (its motor side held at rest)
#pragma once

#include <array>
#include <string>

namespace beamguide::sim {

struct FaultSpec {
  std::string kind;
  double start_s = 0.0;
  double end_s = 0.0;
  double extra_latency_s = 0.02;                // latency_spike
  std::array<double, 2> offset_m{0.006, 0.0};   // false_spot, on the detector plane D
  int counts = 40;                              // encoder_glitch
  int joint = 2;                                // torque_saturation, stuck_joint
  double torque_limit_fraction = 0.1;           // torque_saturation

  template <class V>
  void VisitFields(V& v) {
    v("kind", kind);
    v("start_s", start_s);
    v("end_s", end_s);
    v("extra_latency_s", extra_latency_s);
    v("offset_m", offset_m);
    v("counts", counts);
    v("joint", joint);
    v("torque_limit_fraction", torque_limit_fraction);
  }
  // ConfigError naming the key (the list's index is added by the reader).
  void Validate() const;
  bool is_sensor() const;
  bool active(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

}  // namespace beamguide::sim
