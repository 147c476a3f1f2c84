// What joint control should miss by in the tolerance run: the paper's
// section-2 argument in numbers, checked against the simulated miss.
#pragma once

#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {

// Predicted miss of joint control from the tolerance scenario's geometry errors (m).
double PredictedToleranceMiss(const Scenario& joint_scenario);

}  // namespace beamguide::sim
