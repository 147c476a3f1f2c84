#include "beamguide/sim/optics/electrode_renderers.h"

#include <algorithm>
#include <cmath>

#include "beamguide/sim/optics/fast_gauss.h"

namespace beamguide::sim {

namespace {

constexpr double kElectron = 1.602176634e-19;  // C
constexpr double kBoltzmann = 1.380649e-23;    // J/K

// white current noise of one electrode carrying `current_a`
double NoiseSigma(const PhotodiodeParams& d, double current_a, double resistance_ohm) {
  const double b = d.bandwidth();
  const double var = 2.0 * kElectron * std::max(current_a, 0.0) * b +
                     4.0 * kBoltzmann * d.temperature_k * b / resistance_ohm +
                     d.amplifier_noise_a_per_rthz * d.amplifier_noise_a_per_rthz * b;
  return std::sqrt(var);
}

void FillTruth(const BeamHit& hit, const DetectorGeometry& g, double photocurrent_a, double period_s,
               ElectrodeRender& out) {
  out.truth.beam_on = hit.hit;
  out.truth.on_active_area = hit.hit && g.Contains(hit.x_D_m, hit.y_D_m);
  out.truth.x_m = hit.x_D_m;
  out.truth.y_m = hit.y_D_m;
  out.truth.incidence_rad = hit.incidence_rad;
  out.truth.signal_e = photocurrent_a * period_s / kElectron;
  out.photocurrent_a = photocurrent_a;
}

}  // namespace

void PhotodiodeParams::Validate(const std::string& k) const {
  RequirePositive(beam_diameter_m, k + "beam_diameter_m");
  RequireNonNegative(beam_power_w, k + "beam_power_w");
  RequirePositive(responsivity_a_per_w, k + "responsivity_a_per_w");
  RequireNonNegative(dark_current_a, k + "dark_current_a");
  RequireNonNegative(ambient_photocurrent_a, k + "ambient_photocurrent_a");
  RequirePositive(temperature_k, k + "temperature_k");
  RequireNonNegative(amplifier_noise_a_per_rthz, k + "amplifier_noise_a_per_rthz");
  RequirePositive(sample_period_s, k + "sample_period_s");
  RequireNonNegative(bandwidth_hz, k + "bandwidth_hz");
}

// ---------------------------------------------------------------------------
// PSD

void PsdRenderer::Params::Validate() const {
  diode.Validate("psd.");
  RequirePositive(active_length_m, "psd.active_length_m");
  RequireInRange(position_nonlinearity, -0.5, 0.5, "psd.position_nonlinearity");
  RequirePositive(interelectrode_resistance_ohm, "psd.interelectrode_resistance_ohm");
}

PsdRenderer::PsdRenderer(const Params& params) : params_(params) { params_.Validate(); }

DetectorGeometry PsdRenderer::geometry() const {
  DetectorGeometry g;
  g.x_min_m = g.y_min_m = -0.5 * params_.active_length_m;
  g.x_max_m = g.y_max_m = 0.5 * params_.active_length_m;
  return g;
}

ElectrodeRender PsdRenderer::Sample(const BeamHit& hit, std::int64_t index, double time_s, Rng& rng) const {
  const PhotodiodeParams& d = params_.diode;
  const double half = 0.5 * params_.active_length_m;
  ElectrodeRender out;
  out.sample.kind = vision::ElectrodeKind::kPsd;
  out.sample.index = index;
  out.sample.time_s = time_s;
  double photo = 0.0, xi = 0.0, eta = 0.0;
  if (hit.hit) {
    const Eigen::Matrix2d cov = FootprintCovariance(hit, 0.25 * d.beam_diameter_m);
    out.sigma_x_m = std::sqrt(cov(0, 0));
    out.sigma_y_m = std::sqrt(cov(1, 1));
    // the part of the spot on the area, and its centroid
    const NormalInterval fx = NormalOver((-half - hit.x_D_m) / out.sigma_x_m, (half - hit.x_D_m) / out.sigma_x_m);
    const NormalInterval fy = NormalOver((-half - hit.y_D_m) / out.sigma_y_m, (half - hit.y_D_m) / out.sigma_y_m);
    photo = d.beam_power_w * d.responsivity_a_per_w * fx.mass * fy.mass;
    const double cx = hit.x_D_m + out.sigma_x_m * fx.mean, cy = hit.y_D_m + out.sigma_y_m * fy.mean;
    // edge nonlinearity of the resistive layers
    const double k = params_.position_nonlinearity;
    xi = std::clamp(cx / half, -1.0, 1.0);
    eta = std::clamp(cy / half, -1.0, 1.0);
    xi *= 1.0 - k * xi * xi;
    eta *= 1.0 - k * eta * eta;
  }
  FillTruth(hit, geometry(), photo, d.sample_period_s, out);
  const double common = 0.5 * (d.dark_current_a + d.ambient_photocurrent_a);
  std::array<double, 4>& c = out.sample.current_a;
  c = {0.5 * photo * (1.0 - xi) + common, 0.5 * photo * (1.0 + xi) + common,
       0.5 * photo * (1.0 - eta) + common, 0.5 * photo * (1.0 + eta) + common};
  for (int i = 0; i < 4; ++i) {
    out.noise_sigma_a[i] = NoiseSigma(d, c[i], params_.interelectrode_resistance_ohm);
    if (d.noise) c[i] += out.noise_sigma_a[i] * rng.Normal();
  }
  return out;
}

Eigen::Vector2d PsdRenderer::StandardPosition(const vision::ElectrodeSample& s, double active_length_m) {
  const auto& c = s.current_a;
  const double sx = c[0] + c[1], sy = c[2] + c[3];
  return {sx != 0.0 ? 0.5 * active_length_m * (c[1] - c[0]) / sx : 0.0,
          sy != 0.0 ? 0.5 * active_length_m * (c[3] - c[2]) / sy : 0.0};
}

// ---------------------------------------------------------------------------
// quad cell

void QuadCellRenderer::Params::Validate() const {
  diode.Validate("quad_cell.");
  RequirePositive(cell_size_m, "quad_cell.cell_size_m");
  RequireNonNegative(gap_m, "quad_cell.gap_m");
  if (!(gap_m < cell_size_m)) throw ConfigError("quad_cell.gap_m must be smaller than quad_cell.cell_size_m");
  RequirePositive(shunt_resistance_ohm, "quad_cell.shunt_resistance_ohm");
}

QuadCellRenderer::QuadCellRenderer(const Params& params) : params_(params) { params_.Validate(); }

DetectorGeometry QuadCellRenderer::geometry() const {
  DetectorGeometry g;
  g.x_min_m = g.y_min_m = -0.5 * params_.cell_size_m;
  g.x_max_m = g.y_max_m = 0.5 * params_.cell_size_m;
  return g;
}

namespace {
// probability of the spot over the positive and the negative half (gap excluded)
void Halves(double mu, double sigma, double half_size, double half_gap, double& plus, double& minus) {
  plus = NormalCdf((half_size - mu) / sigma) - NormalCdf((half_gap - mu) / sigma);
  minus = NormalCdf((-half_gap - mu) / sigma) - NormalCdf((-half_size - mu) / sigma);
}
}  // namespace

double QuadCellRenderer::RatioAt(double x_m, double sigma_m) const {
  double p = 0.0, m = 0.0;
  Halves(x_m, sigma_m, 0.5 * params_.cell_size_m, 0.5 * params_.gap_m, p, m);
  return p + m > 0.0 ? (p - m) / (p + m) : 0.0;
}

double QuadCellRenderer::PositionFromRatio(double ratio, double sigma_m) const {
  double lo = -0.5 * params_.cell_size_m, hi = 0.5 * params_.cell_size_m;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (RatioAt(mid, sigma_m) < ratio ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ElectrodeRender QuadCellRenderer::Sample(const BeamHit& hit, std::int64_t index, double time_s, Rng& rng) const {
  const PhotodiodeParams& d = params_.diode;
  ElectrodeRender out;
  out.sample.kind = vision::ElectrodeKind::kQuadCell;
  out.sample.index = index;
  out.sample.time_s = time_s;
  std::array<double, 4> frac{0.0, 0.0, 0.0, 0.0};
  if (hit.hit) {
    const Eigen::Matrix2d cov = FootprintCovariance(hit, 0.25 * d.beam_diameter_m);
    out.sigma_x_m = std::sqrt(cov(0, 0));
    out.sigma_y_m = std::sqrt(cov(1, 1));
    double xp, xm, yp, ym;
    Halves(hit.x_D_m, out.sigma_x_m, 0.5 * params_.cell_size_m, 0.5 * params_.gap_m, xp, xm);
    Halves(hit.y_D_m, out.sigma_y_m, 0.5 * params_.cell_size_m, 0.5 * params_.gap_m, yp, ym);
    frac = {xp * yp, xm * yp, xm * ym, xp * ym};  // A (+,+), B (-,+), C (-,-), D (+,-)
  }
  const double full = d.beam_power_w * d.responsivity_a_per_w;
  FillTruth(hit, geometry(), full * (frac[0] + frac[1] + frac[2] + frac[3]), d.sample_period_s, out);
  const double common = d.dark_current_a + 0.25 * d.ambient_photocurrent_a;
  for (int i = 0; i < 4; ++i) {
    double& c = out.sample.current_a[i];
    c = full * frac[i] + common;
    out.noise_sigma_a[i] = NoiseSigma(d, c, params_.shunt_resistance_ohm);
    if (d.noise) c += out.noise_sigma_a[i] * rng.Normal();
  }
  return out;
}

Eigen::Vector2d QuadCellRenderer::StandardRatios(const vision::ElectrodeSample& s) {
  const auto& c = s.current_a;
  const double sum = c[0] + c[1] + c[2] + c[3];
  if (sum == 0.0) return Eigen::Vector2d::Zero();
  return {((c[0] + c[3]) - (c[1] + c[2])) / sum, ((c[0] + c[1]) - (c[2] + c[3])) / sum};
}

}  // namespace beamguide::sim
