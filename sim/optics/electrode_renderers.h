// Non-imaging end-effector detectors: a duo-lateral PSD and a quad cell. Each
// gives four electrode currents per sample (vision::ElectrodeSample's
// conventions) with the spot's ground truth.
//
// PSD (duo-lateral, square active area L x L): the photocurrent I of the part
// of the spot on the area flows in each resistive layer and splits between its
// two electrodes by the spot's (truncated) centroid xi = 2 x / L, with the
// edge nonlinearity  xi' = xi (1 - k xi^2)  (k = position_nonlinearity):
//   X2 = I (1 + xi') / 2 + (I_dark + I_ambient) / 2,   X1 = I (1 - xi') / 2 + ...
// so the standard formula x = (L / 2) (X2 - X1) / (X2 + X1) gives (L/2) xi'
// when dark and ambient currents are zero.
// Quad cell (square of side S with a cross-shaped gap g): each quadrant's
// current is the spot's probability over it (separable in x and y, using the
// footprint's diagonal variances) times R P, plus its dark and ambient share.
//   X = ((A + D) - (B + C)) / sum,  Y = ((A + B) - (C + D)) / sum,
// and QuadCellRenderer::PositionFromRatio inverts X(x) for a known spot size.
// Noise per electrode, in a bandwidth B (default 1 / (2 sample_period_s)):
//   sigma^2 = 2 q I_k B  (signal, ambient and dark shot noise)
//           + 4 k T B / R  (Johnson noise of the inter-electrode / shunt resistance)
//           + i_n^2 B      (amplifier input current noise density i_n, A/sqrt(Hz))
#pragma once

#include <array>
#include <cstdint>

#include "beamguide/common/errors.h"
#include "beamguide/common/rng.h"
#include "beamguide/sim/optics/beam_hit.h"
#include "beamguide/vision/electrode_sample.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::sim {

struct ElectrodeRender {
  vision::ElectrodeSample sample;
  vision::SpotTruth truth;               // u_px, v_px, sigma_*_px unused (0)
  double sigma_x_m = 0.0;                // footprint sigmas on D
  double sigma_y_m = 0.0;
  double photocurrent_a = 0.0;           // signal photocurrent reaching the active area
  std::array<double, 4> noise_sigma_a{};  // modelled noise of each electrode
};

// Parameters shared by both detectors.
struct PhotodiodeParams {
  double beam_diameter_m = 1.0e-3;      // 1/e^2 diameter of the beam
  double beam_power_w = 1.0e-4;         // power reaching the detector (attenuated)
  double responsivity_a_per_w = 0.4;    // silicon at 633 nm
  double dark_current_a = 1.0e-9;
  double ambient_photocurrent_a = 0.0;  // uniform background light over the area
  double temperature_k = 300.0;
  double amplifier_noise_a_per_rthz = 1.0e-12;
  double sample_period_s = 0.8e-3;
  double bandwidth_hz = 0.0;            // 0: 1 / (2 sample_period_s)
  bool noise = true;

  template <class V>
  void VisitFields(V& v) {
    v("beam_diameter_m", beam_diameter_m);
    v("beam_power_w", beam_power_w);
    v("responsivity_a_per_w", responsivity_a_per_w);
    v("dark_current_a", dark_current_a);
    v("ambient_photocurrent_a", ambient_photocurrent_a);
    v("temperature_k", temperature_k);
    v("amplifier_noise_a_per_rthz", amplifier_noise_a_per_rthz);
    v("sample_period_s", sample_period_s);
    v("bandwidth_hz", bandwidth_hz);
    v("noise", noise);
  }
  void Validate(const std::string& prefix) const;
  double bandwidth() const { return bandwidth_hz > 0.0 ? bandwidth_hz : 0.5 / sample_period_s; }
};

class PsdRenderer {
 public:
  struct Params {
    PhotodiodeParams diode;
    double active_length_m = 10.0e-3;              // L: side of the square active area
    double position_nonlinearity = 0.02;           // k: 2 % compression at the edge
    double interelectrode_resistance_ohm = 10.0e3;

    template <class V>
    void VisitFields(V& v) {
      diode.VisitFields(v);  // flat: the diode keys sit beside the PSD's
      v("active_length_m", active_length_m);
      v("position_nonlinearity", position_nonlinearity);
      v("interelectrode_resistance_ohm", interelectrode_resistance_ohm);
    }
    void Validate() const;  // throws ConfigError naming psd.<key>
  };
  explicit PsdRenderer(const Params& params);

  ElectrodeRender Sample(const BeamHit& hit, std::int64_t index, double time_s, Rng& rng) const;
  // x = (L/2)(X2 - X1)/(X2 + X1), y likewise: the standard duo-lateral formula.
  static Eigen::Vector2d StandardPosition(const vision::ElectrodeSample& s, double active_length_m);
  DetectorGeometry geometry() const;
  const Params& params() const { return params_; }

 private:
  Params params_;
};

class QuadCellRenderer {
 public:
  struct Params {
    PhotodiodeParams diode;
    double cell_size_m = 3.0e-3;          // S: side of the whole square cell
    double gap_m = 0.1e-3;                // g: width of the gap between quadrants
    double shunt_resistance_ohm = 100e6;  // per quadrant

    template <class V>
    void VisitFields(V& v) {
      diode.VisitFields(v);
      v("cell_size_m", cell_size_m);
      v("gap_m", gap_m);
      v("shunt_resistance_ohm", shunt_resistance_ohm);
    }
    void Validate() const;  // throws ConfigError naming quad_cell.<key>
  };
  explicit QuadCellRenderer(const Params& params);

  ElectrodeRender Sample(const BeamHit& hit, std::int64_t index, double time_s, Rng& rng) const;
  // X = ((A + D) - (B + C)) / sum, Y = ((A + B) - (C + D)) / sum.
  static Eigen::Vector2d StandardRatios(const vision::ElectrodeSample& s);
  // The model's X for a spot centred at `x_m` with sigma `sigma_m` along x
  // (no dark or ambient current), and its inverse by bisection.
  double RatioAt(double x_m, double sigma_m) const;
  double PositionFromRatio(double ratio, double sigma_m) const;
  DetectorGeometry geometry() const;
  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace beamguide::sim
