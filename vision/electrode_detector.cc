#include "beamguide/vision/electrode_detector.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "beamguide/common/config_reader.h"
#include "beamguide/common/errors.h"

namespace beamguide::vision {

namespace {
void CheckSample(const ElectrodeSample& s, ElectrodeKind kind, const char* who) {
  if (s.kind != kind) {
    throw InputError(std::string(who) + ": sample " + std::to_string(s.index) + " is from the other detector kind");
  }
  for (double c : s.current_a) {
    if (!std::isfinite(c)) throw InputError(std::string(who) + ": sample " + std::to_string(s.index) + " has a non-finite current");
  }
}
}  // namespace

// ---------------------------------------------------------------- psd
void PsdDetector::Params::Validate() const {
  RequirePositive(active_length_m, "psd.active_length_m");
  RequirePositive(min_total_current_a, "psd.min_total_current_a");
  RequireNonNegative(current_noise_a, "psd.current_noise_a");
}

PsdDetector::PsdDetector(const Params& params) : params_(params) { params_.Validate(); }

SpotMeasurement PsdDetector::Detect(const ElectrodeSample& sample) {
  CheckSample(sample, ElectrodeKind::kPsd, "psd");
  const auto& c = sample.current_a;  // X1, X2, Y1, Y2
  SpotMeasurement m;
  const double sx = c[0] + c[1], sy = c[2] + c[3];
  m.signal = sx + sy;
  const double half = 0.5 * params_.active_length_m;
  const double noise = params_.current_noise_a;
  m.snr = noise > 0.0 ? std::min(sx, sy) / (std::sqrt(2.0) * noise) : INFINITY;
  if (!(sx >= params_.min_total_current_a) || !(sy >= params_.min_total_current_a)) {
    m.status = SpotStatus::kNoSpot;
    return m;
  }
  m.x_m = half * (c[1] - c[0]) / sx;
  m.y_m = half * (c[3] - c[2]) / sy;
  // var(x) = (L/2)^2 [ (dX2 - dX1)/S - (X2 - X1) (dX1 + dX2)/S^2 ]: two independent electrodes
  auto var = [&](double a, double b, double s) {
    const double da = -1.0 / s - (b - a) / (s * s), db = 1.0 / s - (b - a) / (s * s);
    return half * half * noise * noise * (da * da + db * db);
  };
  m.cov_xx_m2 = var(c[0], c[1], sx);
  m.cov_yy_m2 = var(c[2], c[3], sy);
  m.status = (std::fabs(m.x_m) >= half || std::fabs(m.y_m) >= half) ? SpotStatus::kOnBorder : SpotStatus::kFound;
  return m;
}

// ---------------------------------------------------------------- quad cell
void QuadCellDetector::Params::Validate() const {
  RequirePositive(active_size_m, "quad-cell.active_size_m");
  RequireNonNegative(gap_m, "quad-cell.gap_m");
  if (!(gap_m < active_size_m)) throw ConfigError("quad-cell.gap_m must be smaller than quad-cell.active_size_m");
  RequirePositive(spot_sigma_m, "quad-cell.spot_sigma_m");
  RequirePositive(min_total_current_a, "quad-cell.min_total_current_a");
  RequireNonNegative(current_noise_a, "quad-cell.current_noise_a");
  RequireInRange(max_ratio, 0.05, 0.9999, "quad-cell.max_ratio");
}

QuadCellDetector::QuadCellDetector(const Params& params) : params_(params) { params_.Validate(); }

double QuadCellDetector::RatioOf(double x) const {
  const double k = 1.0 / (std::sqrt(2.0) * params_.spot_sigma_m);
  const double g = 0.5 * params_.gap_m;
  const double plus = std::erfc((g - x) * k), minus = std::erfc((g + x) * k);
  return (plus - minus) / (plus + minus);
}

double QuadCellDetector::PositionOf(double ratio) const {
  // S(x) is odd and increasing: bisection bracket then Newton-free refinement
  const double r = std::clamp(ratio, -0.999999, 0.999999);
  double lo = 0.0, hi = params_.spot_sigma_m;
  const double target = std::fabs(r);
  while (RatioOf(hi) < target && hi < 1e3 * params_.spot_sigma_m) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RatioOf(mid) < target ? lo : hi) = mid;
  }
  const double x = 0.5 * (lo + hi);
  return r < 0.0 ? -x : x;
}

SpotMeasurement QuadCellDetector::Detect(const ElectrodeSample& sample) {
  CheckSample(sample, ElectrodeKind::kQuadCell, "quad-cell");
  const auto& c = sample.current_a;  // A(+x,+y), B(-x,+y), C(-x,-y), D(+x,-y)
  SpotMeasurement m;
  const double s = c[0] + c[1] + c[2] + c[3];
  m.signal = s;
  const double noise = params_.current_noise_a;
  m.snr = noise > 0.0 ? s / (2.0 * noise) : INFINITY;
  m.sigma_px = 0.0;
  if (!(s >= params_.min_total_current_a)) {
    m.status = SpotStatus::kNoSpot;
    return m;
  }
  const double rx = (c[0] + c[3] - c[1] - c[2]) / s;
  const double ry = (c[0] + c[1] - c[2] - c[3]) / s;
  m.x_m = PositionOf(rx);
  m.y_m = PositionOf(ry);
  // var(ratio) = 4 noise^2 (1 - r^2)/S^2-ish for four electrodes; map through dx/dS
  auto var = [&](double r, double x) {
    const double h = 1e-3 * params_.spot_sigma_m;
    const double slope = (RatioOf(x + h) - RatioOf(x - h)) / (2.0 * h);
    const double var_r = 4.0 * noise * noise * (1.0 + r * r) / (s * s);
    return slope > 0.0 ? var_r / (slope * slope) : INFINITY;
  };
  m.cov_xx_m2 = var(rx, m.x_m);
  m.cov_yy_m2 = var(ry, m.y_m);
  const bool out_of_range = std::fabs(rx) > params_.max_ratio || std::fabs(ry) > params_.max_ratio ||
                            std::fabs(m.x_m) >= 0.5 * params_.active_size_m ||
                            std::fabs(m.y_m) >= 0.5 * params_.active_size_m;
  m.status = out_of_range ? SpotStatus::kOnBorder : SpotStatus::kFound;
  return m;
}

std::vector<std::string> ElectrodeDetectorNames() { return {"psd", "quad-cell"}; }

std::unique_ptr<ElectrodeDetector> MakeElectrodeDetector(const std::string& name, const YAML::Node& config) {
  if (name == "psd") {
    PsdDetector::Params p;
    LoadParams(config, "detector 'psd'", p);
    return std::make_unique<PsdDetector>(p);
  }
  if (name == "quad-cell") {
    QuadCellDetector::Params p;
    LoadParams(config, "detector 'quad-cell'", p);
    return std::make_unique<QuadCellDetector>(p);
  }
  throw ConfigError("unknown electrode detector '" + name + "'; known: psd, quad-cell");
}

}  // namespace beamguide::vision
