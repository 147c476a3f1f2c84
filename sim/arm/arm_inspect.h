// Measurements on the simulated arm (`beamguide arm inspect`): every
// number is taken from a Bullet simulation, not from the design formulas.
//
// - modes: both joints locked, a small tip impulse along the flexible axis,
//   free vibration recorded every step and split into the locked-joint modal
//   coordinates; each mode's damped period from its zero crossings, its damping
//   ratio from the logarithmic decrement of its peaks, the undamped frequency
//   f = f_d / sqrt(1 - zeta^2).
// - static stiffness: both joints locked, first-mode damping raised to 0.7 so
//   that the link settles quickly, a constant force along the flexible axis,
//   the settled tip deflection.
// - speed: wall-clock time of the free (servo-holding) plant per simulated ms.
#pragma once

#include "beamguide/sim/arm/arm_plant.h"

namespace beamguide::sim {

struct ModeMeasurement {
  double frequency_hz = 0.0;  // undamped
  double damped_frequency_hz = 0.0;
  double damping_ratio = 0.0;
  int zero_crossings = 0;
};

// Free vibration of locked-joint mode `mode` (0 = first) after a tip impulse.
ModeMeasurement MeasureMode(const ArmPlant::Params& p, int mode, double duration_s);
// Settled tip deflection (m, along the flexible axis) under force_n, joints locked.
double MeasureStaticDeflection(const ArmPlant::Params& p, double force_n);
// Wall-clock microseconds per simulated millisecond of the free plant.
double MeasureMicrosecondsPerSimMs(const ArmPlant::Params& p, double sim_s);

struct ArmInspection {
  double first_mode_hz = 0.0;
  double second_mode_hz = 0.0;
  double damping_ratio = 0.0;
  double tip_stiffness_n_per_mm = 0.0;
  double deflection_5n_mm = 0.0;
  double step_s = 0.0;
  double us_per_sim_ms = 0.0;
  double total_mass_kg = 0.0;
  double tip_mass_kg = 0.0;
  ArmPlant::Derived derived;
};

ArmInspection InspectArm(const ArmPlant::Params& p);

}  // namespace beamguide::sim
