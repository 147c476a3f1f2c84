// Position from a non-imaging detector: a duo-lateral PSD or a quad cell
// (conventions in vision/electrode_sample.h). Returns x_m, y_m on the detector
// plane and their covariance (cov_*_m2); u/v fields are unused (0).
//
//  psd:       x = (L/2)(X2 - X1)/(X2 + X1), y likewise; loss when a pair's sum is
//             below min_total_current_a; on the border beyond the active length.
//  quad-cell: ratios Sx = (A + D - B - C)/S, Sy = (A + B - C - D)/S, inverted for
//             a Gaussian spot of sigma spot_sigma_m behind a dead cross of width
//             gap_m: Sx(x) = [erfc((g/2 - x)/(sqrt2 s)) - erfc((g/2 + x)/(sqrt2 s))] /
//             [erfc((g/2 - x)/(sqrt2 s)) + erfc((g/2 + x)/(sqrt2 s))]
//             (g = 0: x = sqrt2 s erfinv(Sx)); |S| above max_ratio is outside the
//             usable range -> on the border.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "beamguide/vision/electrode_sample.h"
#include "beamguide/vision/spot_measurement.h"

namespace YAML {
class Node;
}

namespace beamguide::vision {

class ElectrodeDetector {
 public:
  virtual ~ElectrodeDetector() = default;
  // Throws InputError for a sample of the other kind or non-finite currents.
  virtual SpotMeasurement Detect(const ElectrodeSample& sample) = 0;
  virtual std::string name() const = 0;
};

class PsdDetector : public ElectrodeDetector {
 public:
  struct Params {
    double active_length_m = 10e-3;       // L: electrode to electrode, both axes
    double min_total_current_a = 1e-7;    // per axis pair: below -> no spot
    double current_noise_a = 1e-9;        // rms per electrode, for the covariance
    template <class V>
    void VisitFields(V& v) {
      v("active_length_m", active_length_m);
      v("min_total_current_a", min_total_current_a);
      v("current_noise_a", current_noise_a);
    }
    void Validate() const;
  };
  explicit PsdDetector(const Params& params);
  SpotMeasurement Detect(const ElectrodeSample& sample) override;
  std::string name() const override { return "psd"; }

 private:
  Params params_;
};

class QuadCellDetector : public ElectrodeDetector {
 public:
  struct Params {
    double active_size_m = 3e-3;          // side of the square cell
    double gap_m = 0.1e-3;                // width of the dead cross between quadrants
    double spot_sigma_m = 0.5e-3;         // Gaussian sigma of the spot (1/e^2 radius / 2)
    double min_total_current_a = 1e-7;
    double current_noise_a = 1e-9;
    double max_ratio = 0.95;              // |Sx|, |Sy| above: out of range -> on the border
    template <class V>
    void VisitFields(V& v) {
      v("active_size_m", active_size_m);
      v("gap_m", gap_m);
      v("spot_sigma_m", spot_sigma_m);
      v("min_total_current_a", min_total_current_a);
      v("current_noise_a", current_noise_a);
      v("max_ratio", max_ratio);
    }
    void Validate() const;
  };
  explicit QuadCellDetector(const Params& params);
  SpotMeasurement Detect(const ElectrodeSample& sample) override;
  std::string name() const override { return "quad-cell"; }
  // The ratio S(x) of the model above and its inverse (|s| < 1).
  double RatioOf(double x_m) const;
  double PositionOf(double ratio) const;

 private:
  Params params_;
};

std::vector<std::string> ElectrodeDetectorNames();  // {"psd", "quad-cell"}
// Unknown name or key, invalid value: ConfigError naming it.
std::unique_ptr<ElectrodeDetector> MakeElectrodeDetector(const std::string& name, const YAML::Node& config);

}  // namespace beamguide::vision
