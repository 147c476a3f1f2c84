#include "beamguide/sim/arm/arm_inspect.h"

#include <chrono>
#include <cmath>
#include <vector>

namespace beamguide::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

ArmPlant::Params Locked(ArmPlant::Params p) {
  p.joint1.locked = true;
  p.joint2.locked = true;
  return p;
}

}  // namespace

ModeMeasurement MeasureMode(const ArmPlant::Params& params, int mode, double duration_s) {
  ArmPlant plant(Locked(params));
  // a small impulse along the flexible axis keeps the motion linear (tens of um)
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 0.01), ForceFrame::kTool);
  const double h = plant.step_s();
  const auto steps = static_cast<std::int64_t>(std::llround(duration_s / h));
  std::vector<double> crossings;  // times of upward and downward zero crossings
  std::vector<double> peaks;      // |eta| at the extrema between crossings
  double prev = 0.0, peak = 0.0;
  for (std::int64_t i = 0; i < steps; ++i) {
    plant.Step();
    const double eta = plant.ModalCoordinates()[mode];
    const double t = static_cast<double>(i + 1) * h;
    if (i > 0 && ((prev < 0.0 && eta >= 0.0) || (prev > 0.0 && eta <= 0.0))) {
      crossings.push_back(t - h * eta / (eta - prev));
      if (crossings.size() > 1) peaks.push_back(peak);
      peak = 0.0;
    }
    peak = std::max(peak, std::fabs(eta));
    prev = eta;
  }
  ModeMeasurement out;
  out.zero_crossings = static_cast<int>(crossings.size());
  if (crossings.size() < 4) return out;
  // use at most the first 40 half periods (higher modes decay fast)
  const size_t last = std::min<size_t>(crossings.size() - 1, 40);
  const double half_period = (crossings[last] - crossings[0]) / static_cast<double>(last);
  out.damped_frequency_hz = 1.0 / (2.0 * half_period);
  // logarithmic decrement over whole periods between peaks of equal sign
  const size_t np = std::min<size_t>(peaks.size(), last);
  if (np >= 3) {
    const size_t cycles = (np - 1) / 2;
    const double delta = std::log(peaks[0] / peaks[2 * cycles]) / static_cast<double>(cycles);
    out.damping_ratio = delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
  }
  out.frequency_hz = out.damped_frequency_hz / std::sqrt(1.0 - out.damping_ratio * out.damping_ratio);
  return out;
}

double MeasureStaticDeflection(const ArmPlant::Params& params, double force_n) {
  ArmPlant::Params p = Locked(params);
  p.link2.damping_ratio = 0.7;
  ArmPlant plant(p);
  const ArmState s0 = plant.State();
  // the flexible axis of the undeflected link, fixed in W
  const Eigen::Vector2d y_W = s0.X_WT.linear().block<2, 1>(0, 1);
  plant.SetTipForce(force_n * y_W, ForceFrame::kWorld);
  plant.Advance(std::round(1.5 / plant.step_s()) * plant.step_s());
  return plant.State().tip_deflection_m;
}

double MeasureMicrosecondsPerSimMs(const ArmPlant::Params& params, double sim_s) {
  ArmPlant plant(params);
  plant.ApplyTipImpulse(Eigen::Vector2d(0.0, 0.1), ForceFrame::kTool);
  const auto steps = static_cast<std::int64_t>(std::llround(sim_s / plant.step_s()));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < steps; ++i) plant.Step();
  const auto t1 = std::chrono::steady_clock::now();
  const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  return us / (static_cast<double>(steps) * plant.step_s() * 1000.0);
}

ArmInspection InspectArm(const ArmPlant::Params& p) {
  ArmInspection r;
  r.derived = ArmPlant::Analyse(p);
  const double f1 = r.derived.locked_modes_hz.at(0);
  const ModeMeasurement m1 = MeasureMode(p, 0, std::max(2.0, 15.0 / f1));
  r.first_mode_hz = m1.frequency_hz;
  r.damping_ratio = m1.damping_ratio;
  if (r.derived.locked_modes_hz.size() > 1) {
    const double f2 = r.derived.locked_modes_hz[1];
    r.second_mode_hz = MeasureMode(p, 1, std::max(0.05, 15.0 / f2)).frequency_hz;
  }
  const double d5 = MeasureStaticDeflection(p, 5.0);
  r.deflection_5n_mm = d5 * 1000.0;
  r.tip_stiffness_n_per_mm = 5.0 / r.deflection_5n_mm;
  r.step_s = p.step_s;
  r.us_per_sim_ms = MeasureMicrosecondsPerSimMs(p, 2.0);
  r.total_mass_kg = r.derived.total_mass_kg;
  r.tip_mass_kg = r.derived.tip_mass_kg;
  return r;
}

}  // namespace beamguide::sim
