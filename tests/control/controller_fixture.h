// Set-ups shared by the controller's tests: a controller started on a still
// beam, and the input of a tick that sees it there.
#pragma once

#include "beamguide/control/controller.h"

namespace beamguide::control {

// started on the beam at (0.3, 0.75), theta2 at 128 counts (90 deg)
inline Controller Started(const Controller::Params& p) {
  Controller c(p, NominalModel{});
  c.Start(0, 128, {0.3, 0.75});
  return c;
}

// a fresh, valid measurement of the beam there (the offset left for the test)
inline Controller::Input TrackedInput() {
  Controller::Input in;
  in.detection_valid = in.detection_fresh = true;
  in.beam_W_m = in.target_W_m = {0.3, 0.75};
  in.encoder2_count = 128;
  return in;
}

}  // namespace beamguide::control
