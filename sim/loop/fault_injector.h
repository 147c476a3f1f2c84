// Applies a scenario's faults (sim/loop/fault_spec.h) to what the closed loop
// passes between its blocks: the measurement the controller polls, the
// joint-2 count it reads, and the drives of the plant. The sensor chain and
// the plant themselves are untouched, so a fault-free run is bit for bit the
// run without an injector.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "beamguide/sim/arm/arm_plant.h"
#include "beamguide/sim/loop/fault_spec.h"
#include "beamguide/sim/loop/sensor_chain.h"

namespace beamguide::sim {

class FaultInjector {
 public:
  explicit FaultInjector(std::vector<FaultSpec> faults);

  // The measurement the controller receives at t_s in place of `polled`
  // (the sensor chain's newest available one; nullptr: none yet).
  const TimedMeasurement* Measurement(double t_s, const TimedMeasurement* polled);
  // The joint-2 count read at t_s in place of the true `counts`.
  std::int64_t Encoder2(double t_s, std::int64_t counts) const;
  // Sets the drives' faults for the physics step starting at t_s.
  void ApplyToArm(double t_s, ArmPlant& plant);

  bool empty() const { return faults_.empty(); }
  const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  struct Held {  // one measurement of the chain, as the faults make it
    TimedMeasurement m;
    double arrives_s = 0.0;
    bool dropped = false;
  };
  Held Faulted(const TimedMeasurement& m) const;

  std::vector<FaultSpec> faults_;
  bool sensor_faults_ = false;
  std::deque<Held> held_;                    // the newest measurements, oldest first
  std::int64_t last_index_ = -1;
  vision::SpotMeasurement before_freeze_;    // the last report before a frozen_frame window
  bool have_before_freeze_ = false;
  std::array<double, 2> torque_fraction_{1.0, 1.0};
  std::array<bool, 2> seized_{false, false};
};

}  // namespace beamguide::sim
