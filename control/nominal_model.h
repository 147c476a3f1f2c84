// What a controller knows of the arm it drives: the nominal link lengths (not
// the true ones, which carry tolerances), its encoders' calibration, and its
// cycle. It is passed to the controllers' constructors, as Pinocchio passes
// its model, and is never part of their tunable Params.
#pragma once

#include "beamguide/common/errors.h"
#include "beamguide/control/encoder.h"
#include "beamguide/control/kinematics.h"

namespace beamguide::control {

struct NominalModel {
  TwoLinkGeometry geometry;  // nominal link lengths
  Encoder::Params encoder1;  // joint 1 (read only by joint control: endpoint mode has no joint-1 encoder)
  Encoder::Params encoder2;  // the coarse joint-2 encoder (512 counts in the paper)
  double period_s = 0.0008;  // control cycle (the paper's 0.8 ms)

  void Validate() const {
    geometry.Validate();
    encoder1.Validate();
    encoder2.Validate();
    RequirePositive(period_s, "control_period_s");
  }
};

}  // namespace beamguide::control
