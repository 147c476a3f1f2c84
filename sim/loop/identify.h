// System identification of one tool axis of the simulated arm, for
// compensator design: the frequency response that the endpoint
// follower actually drives, measured in the Bullet plant by stepped sines.
//
// For every frequency f a fresh plant (the scenario's arm block) gets the
// tool-velocity command
//   v_i(t) = bias + A sin(2 pi f t)            (tool axis i, the other axis 0)
// through Eq. (1) with the coarse encoder, exactly as EndpointFollower sends
// it. The true tip position along the initial tool axis is fitted, over whole
// periods after a settling time, by a + b t + complex amplitude at f; then
//   H(f) = tip velocity / commanded velocity   (1 for an ideal arm)
//   P(f) = H / (j 2 pi f)                      (tip position per m/s: the plant of the loop)
// A bias smaller than A would reverse the motion every period and measure the
// friction's describing function; a bias above A keeps the drive sliding in one
// direction with the backlash closed, which is the linear plant of tracking.
//
// The loop is then closed on paper with the scenario's follower gains:
//   C(f) = the follower's linear law on e_i (control::FollowerFeedbackResponse)
//   L(f) = C P exp(-j 2 pi f delay),  S = 1 / (1 + L)
// and the margins (gain crossover, phase margin, gain margin, peak |S|) say
// how robust a gain set is before it is run image-in-loop.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "beamguide/sim/loop/scenario.h"

namespace beamguide::sim {

struct FrequencyResponseParams {
  int axis = 1;                    // tool axis: 0 = x (along link 2), 1 = y (the flexible axis)
  double amplitude_m_s = 0.005;    // A
  double bias_speed_m_s = 0.02;    // constant tool speed along the axis (0: around rest)
  double min_frequency_hz = 0.5;
  double max_frequency_hz = 30.0;
  int points = 40;                 // log-spaced
  double settle_s = 1.0;           // before the fit
  int measure_periods = 4;         // whole periods in the fit ...
  double min_measure_s = 0.4;      // ... and at least this long
  double delay_s = -1.0;           // measurement delay in L; < 0: from the scenario's sensor
  void Validate() const;
};

struct FrequencyResponsePoint {
  double frequency_hz = 0.0;
  std::complex<double> h;           // tip velocity / commanded velocity
  std::complex<double> plant;       // P = H / (j w), m per (m/s)
  std::complex<double> controller;  // C, (m/s) per m
  std::complex<double> loop;        // L = C P exp(-j w delay)
  std::complex<double> sensitivity; // S = 1 / (1 + L)
};

struct LoopMargins {
  double resonance_hz = 0.0;        // peak of |H| above 1 Hz
  double resonance_gain = 0.0;      // |H| there
  double crossover_hz = -1.0;       // the |L| = 1 crossing with the smallest phase margin (< 0: none)
  double phase_margin_deg = 0.0;    // there (+inf if none)
  int crossovers = 0;               // how many |L| = 1 crossings the sweep saw
  double phase_crossover_hz = -1.0; // the arg L = -180 deg crossing with the smallest gain margin (< 0: none)
  double gain_margin_db = 0.0;      // there (+inf if none)
  double loop_gain_at_top = 0.0;    // |L| at the highest frequency: > 1 means the sweep ended too low
  double peak_sensitivity = 0.0;    // max |S|
  double peak_sensitivity_hz = 0.0;
};

// H fitted by a second-order resonance w^2 / (s^2 + 2 z w s + w^2) (least
// squares on the complex points up to three times the resonance).
struct ResonanceFit {
  double frequency_hz = 0.0;
  double damping_ratio = 0.0;
  double rms_residual = 0.0;  // of H, dimensionless
};
ResonanceFit FitResonance(const std::vector<FrequencyResponsePoint>& points, double resonance_hz);

struct FrequencyResponse {
  FrequencyResponseParams params;
  double delay_s = 0.0;
  std::vector<FrequencyResponsePoint> points;
  LoopMargins margins;
  ResonanceFit fit;
};

// Measures the arm's response and closes the loop with scenario.controller.follower.
FrequencyResponse MeasureFrequencyResponse(const Scenario& scenario, const FrequencyResponseParams& params);

// The margins of a measured response (points must be sorted by frequency).
LoopMargins ComputeMargins(const std::vector<FrequencyResponsePoint>& points);

// The delay between the tip's motion and the controller acting on it:
// camera: half the exposure + readout + one control period; PSD, quad cell:
// one control period.
double MeasurementDelay(const Scenario& scenario);

// frf.csv and loop.json of a response, written atomically into dir.
void WriteFrequencyResponse(const std::string& dir, const Scenario& scenario, const FrequencyResponse& r);

}  // namespace beamguide::sim
