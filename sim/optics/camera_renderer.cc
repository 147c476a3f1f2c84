#include "beamguide/sim/optics/camera_renderer.h"

#include <algorithm>
#include <cmath>

#include <stdexcept>

#include "beamguide/common/philox.h"
#include "beamguide/sim/optics/fast_gauss.h"
#include "beamguide/sim/optics/background_noise.h"

namespace beamguide::sim {

namespace {

constexpr double kPlanck = 6.62607015e-34;   // J s
constexpr double kLight = 299792458.0;       // m/s
constexpr int kMaxSubsteps = 256;


}  // namespace

void CameraRenderer::Params::Validate() const {
  camera.Validate();
  const std::string k = "camera_renderer.";
  RequirePositive(frame_period_s, k + "frame_period_s");
  RequirePositive(exposure_s, k + "exposure_s");
  if (exposure_s > frame_period_s) {
    throw ConfigError(k + "exposure_s (" + std::to_string(exposure_s) + ") must not exceed frame_period_s (" +
                      std::to_string(frame_period_s) + ")");
  }
  RequireNonNegative(readout_latency_s, k + "readout_latency_s");
  RequirePositive(beam_diameter_m, k + "beam_diameter_m");
  RequireNonNegative(beam_power_w, k + "beam_power_w");
  RequirePositive(wavelength_m, k + "wavelength_m");
  RequireInRange(collection_efficiency, 0.0, 1.0, k + "collection_efficiency");
  RequireInRange(quantum_efficiency, 0.0, 1.0, k + "quantum_efficiency");
  RequireNonNegative(ambient_e_per_px_per_s, k + "ambient_e_per_px_per_s");
  RequireNonNegative(dark_current_e_per_s, k + "dark_current_e_per_s");
  RequireNonNegative(read_noise_e, k + "read_noise_e");
  RequireNonNegative(row_noise_e, k + "row_noise_e");
  RequirePositive(gain_e_per_adu, k + "gain_e_per_adu");
  RequireNonNegative(black_level_adu, k + "black_level_adu");
  if (bit_depth < 1 || bit_depth > 16) {
    throw ConfigError(k + "bit_depth must be in [1, 16] (got " + std::to_string(bit_depth) + ")");
  }
  if (!(black_level_adu < (1 << bit_depth) - 1)) {
    throw ConfigError(k + "black_level_adu must be below full scale 2^bit_depth - 1");
  }
  RequirePositive(full_well_e, k + "full_well_e");
  RequireInRange(hot_pixel_fraction, 0.0, 1.0, k + "hot_pixel_fraction");
  RequireNonNegative(hot_pixel_dark_e_per_s, k + "hot_pixel_dark_e_per_s");
  RequireNonNegative(reflection_relative_intensity, k + "reflection_relative_intensity");
  RequireFinite(reflection_offset_m[0], k + "reflection_offset_m[0]");
  RequireFinite(reflection_offset_m[1], k + "reflection_offset_m[1]");
  RequirePositive(reflection_diameter_scale, k + "reflection_diameter_scale");
  RequireInRange(window_sigmas, 3.0, 20.0, k + "window_sigmas");
  RequireInRange(motion_step_sigmas, 0.01, 10.0, k + "motion_step_sigmas");
  RequireNonNegative(exact_noise_threshold_e, k + "exact_noise_threshold_e");
  if (readout != "full" && readout != "roi") {
    throw ConfigError(k + "readout must be full or roi (got '" + readout + "')");
  }
  RequirePositive(roi_row_time_s, k + "roi_row_time_s");
  if (noise_generator != "counter" && noise_generator != "sequential") {
    throw ConfigError(k + "noise_generator must be counter or sequential (got '" + noise_generator + "')");
  }
}

CameraRenderer::CameraRenderer(const Params& params, Rng fixed_pattern)
    : params_(params), model_((params.Validate(), params.camera)) {
  const Params& p = params_;
  counter_ = p.noise_generator == "counter";
  sigma_m_ = p.beam_diameter_m / 4.0;
  const double photons_per_s = p.beam_power_w * p.wavelength_m / (kPlanck * kLight);
  signal_e_ = photons_per_s * p.collection_efficiency * p.quantum_efficiency * p.exposure_s;
  background_e_ = (p.ambient_e_per_px_per_s + p.dark_current_e_per_s) * p.exposure_s;
  hot_e_ = (p.ambient_e_per_px_per_s + p.hot_pixel_dark_e_per_s) * p.exposure_s;
  adc_max_ = static_cast<double>((1 << p.bit_depth) - 1);
  inv_gain_ = 1.0 / p.gain_e_per_adu;

  // hot pixels: a fixed pattern, distinct positions
  const int n_px = p.camera.width_px * p.camera.height_px;
  const int n_hot = static_cast<int>(std::lround(p.hot_pixel_fraction * n_px));
  std::vector<char> taken(n_px, 0);
  while (static_cast<int>(hot_pixels_.size()) < n_hot) {
    const int i = static_cast<int>(fixed_pattern.Uniform() * n_px);
    if (i < n_px && !taken[i]) {
      taken[i] = 1;
      hot_pixels_.push_back(i);
    }
  }
  std::sort(hot_pixels_.begin(), hot_pixels_.end());
  hot_mask_.assign(taken.begin(), taken.end());

  tables_ = SharedBackgroundNoise(p, background_e_);
}

namespace {
DetectorGeometry GeometryOfModel(const vision::CameraModel& model, const vision::CameraModel::Params& camera) {
  DetectorGeometry g;
  const double m = model.metres_per_px();
  g.x_min_m = (-0.5 - model.u0_px()) * m;
  g.x_max_m = (camera.width_px - 0.5 - model.u0_px()) * m;
  g.y_min_m = (-0.5 - model.v0_px()) * m;
  g.y_max_m = (camera.height_px - 0.5 - model.v0_px()) * m;
  return g;
}
}  // namespace

const std::vector<std::uint16_t>& CameraRenderer::background_table() const { return tables_->adu; }

DetectorGeometry CameraRenderer::geometry() const { return GeometryOfModel(model_, params_.camera); }

DetectorGeometry CameraRenderer::GeometryOf(const Params& params) {
  params.Validate();
  return GeometryOfModel(vision::CameraModel(params.camera), params.camera);
}

FrameTiming CameraRenderer::Timing(std::int64_t index) const {
  FrameTiming t;
  t.start_s = static_cast<double>(index) * params_.frame_period_s;
  t.end_s = t.start_s + params_.exposure_s;
  t.mid_s = t.start_s + 0.5 * params_.exposure_s;
  t.available_s = t.end_s + params_.readout_latency_s;
  return t;
}

int CameraRenderer::MakeSpots(const BeamHit& start, const BeamHit& end, std::array<Spot, 2>& spots,
                              vision::SpotTruth& truth) const {
  truth = vision::SpotTruth{};
  if (!start.hit && !end.hit) return 0;
  // beam switched on or off during the exposure: half the light, at the hit we have
  const BeamHit& a = start.hit ? start : end;
  const BeamHit& b = end.hit ? end : start;
  const double fraction = (start.hit && end.hit) ? 1.0 : 0.5;
  const double m = model_.metres_per_px();
  const Eigen::Matrix2d cov_px =
      0.5 * (FootprintCovariance(a, sigma_m_) + FootprintCovariance(b, sigma_m_)) / (m * m);
  Spot& s = spots[0];
  s.u0 = model_.u0_px() + a.x_D_m / m;
  s.v0 = model_.v0_px() + a.y_D_m / m;
  s.u1 = model_.u0_px() + b.x_D_m / m;
  s.v1 = model_.v0_px() + b.y_D_m / m;
  s.cuu = cov_px(0, 0);
  s.cuv = cov_px(0, 1);
  s.cvv = cov_px(1, 1);
  s.signal_e = signal_e_ * fraction;

  truth.beam_on = true;
  truth.x_m = 0.5 * (a.x_D_m + b.x_D_m);
  truth.y_m = 0.5 * (a.y_D_m + b.y_D_m);
  model_.DetectorToPixel(truth.x_m, truth.y_m, truth.u_px, truth.v_px);
  truth.on_active_area = geometry().Contains(truth.x_m, truth.y_m);
  truth.signal_e = s.signal_e;
  truth.sigma_u_px = std::sqrt(s.cuu);
  truth.sigma_v_px = std::sqrt(s.cvv);
  truth.incidence_rad = 0.5 * (a.incidence_rad + b.incidence_rad);

  if (params_.reflection_relative_intensity <= 0.0) return 1;
  Spot& r = spots[1];
  const double du = params_.reflection_offset_m[0] / m, dv = params_.reflection_offset_m[1] / m;
  const double k2 = params_.reflection_diameter_scale * params_.reflection_diameter_scale;
  r = s;
  r.u0 += du;
  r.u1 += du;
  r.v0 += dv;
  r.v1 += dv;
  // a ghost: a defocused round-ish blob, axis-aligned (separable, cheap)
  r.cuu *= k2;
  r.cuv = 0.0;
  r.cvv *= k2;
  r.signal_e = s.signal_e * params_.reflection_relative_intensity;
  return 2;
}

void CameraRenderer::PlaceWindow(const std::array<Spot, 2>& spots, int n) const {
  const int w = params_.camera.width_px, h = params_.camera.height_px;
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  for (int i = 0; i < n; ++i) {
    const Spot& s = spots[i];
    const double hu = params_.window_sigmas * std::sqrt(s.cuu), hv = params_.window_sigmas * std::sqrt(s.cvv);
    u_lo = std::min(u_lo, std::min(s.u0, s.u1) - hu);
    u_hi = std::max(u_hi, std::max(s.u0, s.u1) + hu);
    v_lo = std::min(v_lo, std::min(s.v0, s.v1) - hv);
    v_hi = std::max(v_hi, std::max(s.v0, s.v1) + hv);
  }
  // pixel i covers [i - 0.5, i + 0.5]
  auto to_px = [](double x, int lim) { return static_cast<int>(std::clamp(std::floor(x + 0.5), 0.0, double(lim))); };
  wu0_ = to_px(u_lo, w);
  wu1_ = to_px(u_hi + 1.0, w);
  wv0_ = to_px(v_lo, h);
  wv1_ = to_px(v_hi + 1.0, h);
  const std::size_t size = static_cast<std::size_t>(std::max(0, wu1_ - wu0_)) * std::max(0, wv1_ - wv0_);
  if (window_.size() < size) window_.resize(size);
  std::fill(window_.begin(), window_.begin() + size, 0.0);
}

void CameraRenderer::AccumulateSpot(const Spot& s, int& substeps) const {
  const int ww = wu1_ - wu0_, wh = wv1_ - wv0_;
  if (ww <= 0 || wh <= 0 || s.signal_e <= 0.0) return;
  const double su = std::sqrt(s.cuu), sv = std::sqrt(s.cvv);
  const double travel = std::hypot(s.u1 - s.u0, s.v1 - s.v0);
  const int k_steps = std::clamp(static_cast<int>(std::ceil(travel / (params_.motion_step_sigmas * std::min(su, sv)))),
                                 1, kMaxSubsteps);
  substeps = std::max(substeps, k_steps);
  const double rho = s.cuv / (su * sv);
  const bool separable = std::fabs(rho) < 1e-6;
  // conditional normal of v given u (exact for a tilted ellipse)
  const double slope = s.cuv / s.cuu;
  const double sc = separable ? sv : std::sqrt(std::max(s.cvv - s.cuv * slope, 1e-12 * s.cvv));
  const double inv_sc = 1.0 / sc;
  col_w_.resize(ww + 1);
  col_mean_.resize(ww + 1);
  row_edge_.resize(wh + 1);
  const double e = s.signal_e / k_steps;
  for (int k = 0; k < k_steps; ++k) {
    const double f = (k + 0.5) / k_steps;
    const double mu = s.u0 + f * (s.u1 - s.u0), mv = s.v0 + f * (s.v1 - s.v0);
    // this sub-step's own range inside the window
    const int i0 = std::max(wu0_, static_cast<int>(std::floor(mu - params_.window_sigmas * su + 0.5)));
    const int i1 = std::min(wu1_, static_cast<int>(std::floor(mu + params_.window_sigmas * su + 0.5)) + 1);
    const int j0 = std::max(wv0_, static_cast<int>(std::floor(mv - params_.window_sigmas * sv + 0.5)));
    const int j1 = std::min(wv1_, static_cast<int>(std::floor(mv + params_.window_sigmas * sv + 0.5)) + 1);
    if (i0 >= i1 || j0 >= j1) continue;
    // columns: probability of each pixel column, and (for a tilted ellipse)
    // the mean u inside it
    double prev = NormalCdf((i0 - 0.5 - mu) / su);
    double prev_pdf = separable ? 0.0 : NormalPdf((i0 - 0.5 - mu) / su);
    for (int i = i0; i < i1; ++i) {
      const double z = (i + 0.5 - mu) / su;
      const double c = NormalCdf(z);
      const double mass = c - prev;
      col_w_[i - wu0_] = mass;
      prev = c;
      if (separable) continue;
      const double d = NormalPdf(z);
      col_mean_[i - wu0_] = mass > 1e-7 ? mu + su * (prev_pdf - d) / mass : double(i);
      prev_pdf = d;
    }
    if (separable) {
      double rp = NormalCdf((j0 - 0.5 - mv) / sv);
      for (int j = j0; j < j1; ++j) {
        const double c = NormalCdf((j + 0.5 - mv) / sv);
        row_edge_[j - wv0_] = c - rp;
        rp = c;
      }
      for (int j = j0; j < j1; ++j) {
        const double rj = e * row_edge_[j - wv0_];
        if (rj == 0.0) continue;
        double* row = &window_[static_cast<std::size_t>(j - wv0_) * ww];
        for (int i = i0; i < i1; ++i) row[i - wu0_] += rj * col_w_[i - wu0_];
      }
    } else {
      for (int i = i0; i < i1; ++i) {
        const double wi = e * col_w_[i - wu0_];
        if (wi < 1e-300) continue;
        const double m = mv + slope * (col_mean_[i - wu0_] - mu);
        // only the rows the conditional normal reaches
        const int jc0 = std::max(j0, static_cast<int>(std::floor(m - params_.window_sigmas * sc + 0.5)));
        const int jc1 = std::min(j1, static_cast<int>(std::floor(m + params_.window_sigmas * sc + 0.5)) + 1);
        double rp = NormalCdfFast((jc0 - 0.5 - m) * inv_sc);
        for (int j = jc0; j < jc1; ++j) {
          const double c = NormalCdfFast((j + 0.5 - m) * inv_sc);
          window_[static_cast<std::size_t>(j - wv0_) * ww + (i - wu0_)] += wi * (c - rp);
          rp = c;
        }
      }
    }
  }
}

template <class G>
std::uint16_t CameraRenderer::DrawPixel(double mean_e, G& rng, bool& saturated) const {
  double n = mean_e;
  if (params_.shot_noise) {
    n = mean_e < 30.0 ? static_cast<double>(rng.Poisson(mean_e)) : mean_e + std::sqrt(mean_e) * rng.Normal();
  }
  return DrawAdu(n, params_.read_noise_e > 0.0 ? rng.Normal() : 0.0, saturated);
}

// charge n (before clipping) and a standard normal for the read noise (not
// used without it) to ADU
std::uint16_t CameraRenderer::DrawAdu(double n, double read_z, bool& saturated) const {
  n = std::max(n, 0.0);
  saturated = n >= params_.full_well_e;
  n = std::min(n, params_.full_well_e);
  const double x = params_.read_noise_e > 0.0 ? n + params_.read_noise_e * read_z : n;
  const double adu = std::floor(x / params_.gain_e_per_adu + params_.black_level_adu + 0.5);
  if (adu >= adc_max_) saturated = true;
  return static_cast<std::uint16_t>(std::clamp(adu, 0.0, adc_max_));
}

// faint: background (table, electrons) plus the signal's own Poisson draw
template <class G>
std::uint16_t CameraRenderer::FaintPixel(double signal_e, G& rng) const {
  const double bg = FaintBackground(rng());
  return FaintAdu(bg + (params_.shot_noise ? static_cast<double>(rng.Poisson(signal_e)) : signal_e));
}

// a background draw in electrons from 64 random bits
double CameraRenderer::FaintBackground(std::uint64_t r) const {
  const std::size_t q = r >> (64 - BackgroundNoise::kElectronTableBits);
  const double f = static_cast<double>(r & 0xffffffffu) * 0x1.0p-32;
  return tables_->electrons[q] + f * (tables_->electrons[q + 1] - tables_->electrons[q]);
}

std::uint16_t CameraRenderer::FaintAdu(double x) const {
  const double adu = std::floor(x * inv_gain_ + params_.black_level_adu + 0.5);
  return static_cast<std::uint16_t>(std::clamp(adu, 0.0, adc_max_));
}

cv::Mat CameraRenderer::ExpectedSignal(const BeamHit& start, const BeamHit& end) const {
  cv::Mat out(params_.camera.height_px, params_.camera.width_px, CV_64FC1, cv::Scalar(0.0));
  std::array<Spot, 2> spots;
  vision::SpotTruth truth;
  const int n = MakeSpots(start, end, spots, truth);
  if (n == 0) return out;
  PlaceWindow(spots, n);
  int substeps = 0;
  for (int i = 0; i < n; ++i) AccumulateSpot(spots[i], substeps);
  const int ww = wu1_ - wu0_;
  for (int j = wv0_; j < wv1_; ++j) {
    for (int i = wu0_; i < wu1_; ++i) out.at<double>(j, i) = window_[static_cast<std::size_t>(j - wv0_) * ww + (i - wu0_)];
  }
  return out;
}

CameraRender CameraRenderer::Render(const BeamHit& start, const BeamHit& end, std::int64_t index, double time_s,
                                    Rng& rng) const {
  CameraRender out;
  RenderInto(start, end, index, time_s, rng, out);
  return out;
}

void CameraRenderer::RenderInto(const BeamHit& start, const BeamHit& end, std::int64_t index, double time_s,
                                Rng& rng, CameraRender& out) const {
  RenderInto(start, end, index, time_s, rng, out, cv::Rect());
}

void CameraRenderer::RenderInto(const BeamHit& start, const BeamHit& end, std::int64_t index, double time_s,
                                Rng& rng, CameraRender& out, const cv::Rect& window) const {
  const int w = params_.camera.width_px, h = params_.camera.height_px;
  const cv::Rect frame(0, 0, w, h);
  const cv::Rect r = window.empty() ? frame : (window & frame);
  if (!counter_ && r != frame) {
    throw std::logic_error("CameraRenderer: a window needs noise_generator: counter");
  }
  cv::Mat& img = out.frame.image;
  // reuse the buffer only if nobody else holds it
  if (img.u != nullptr && img.u->refcount > 1) img.release();
  img.create(h, w, CV_16UC1);
  out.frame.index = index;
  out.frame.time_s = time_s;
  out.frame.bit_depth = params_.bit_depth;
  out.saturated_pixels = 0;
  out.substeps = 0;
  // the expected signal of the spots (the same whatever window is read)
  std::array<Spot, 2> spots;
  const int n = MakeSpots(start, end, spots, out.truth);
  if (n > 0) {
    PlaceWindow(spots, n);
    for (int s = 0; s < n; ++s) AccumulateSpot(spots[s], out.substeps);
  }
  if (counter_) {
    RenderCounter(n, rng, out, r);
  } else {
    RenderSequential(n, rng, out);
  }
}

namespace {
// what word 3 of a counter counts (the element's draws below 2^28)
constexpr std::uint32_t kBackgroundDraws = 0u;
constexpr std::uint32_t kPixelDraws = 1u << 28;
constexpr std::uint32_t kRowDraws = 2u << 28;
constexpr int kBatch = 64;  // Philox blocks computed together
}  // namespace

void CameraRenderer::RenderCounter(int n_spots, const Rng& stream, CameraRender& out, const cv::Rect& r) const {
  const int w = params_.camera.width_px;
  cv::Mat& img = out.frame.image;
  const auto index = static_cast<std::uint64_t>(out.frame.index);
  const CounterFrame f{Philox4x32::KeyOf(stream), static_cast<std::uint32_t>(index),
                       static_cast<std::uint32_t>(index >> 32)};
  const Philox4x32::Key& key = f.key;
  const std::uint32_t f0 = f.f0, f1 = f.f1;
  CounterBackground(f, img, r);
  if (n_spots > 0) CounterSignal(f, out, r);
  const int ww = wu1_ - wu0_;
  // hot pixels inside r that the spot did not cover
  for (const int idx : hot_pixels_) {
    const int u = idx % w, v = idx / w;
    if (!r.contains(cv::Point(u, v))) continue;
    if (n_spots > 0 && u >= wu0_ && u < wu1_ && v >= wv0_ && v < wv1_ &&
        window_[static_cast<std::size_t>(v - wv0_) * ww + (u - wu0_)] >= params_.exact_noise_threshold_e) {
      continue;
    }
    CounterStream s(key, {f0, f1, static_cast<std::uint32_t>(idx), kPixelDraws});
    bool sat = false;
    img.ptr<std::uint16_t>(v)[u] = DrawPixel(hot_e_, s, sat);
    out.saturated_pixels += sat;
  }
  // row noise: one offset per row, dithered to whole ADU
  if (params_.row_noise_e > 0.0) {
    const double s_adu = params_.row_noise_e / params_.gain_e_per_adu;
    for (int v = r.y; v < r.y + r.height; ++v) {
      CounterStream s(key, {f0, f1, static_cast<std::uint32_t>(v), kRowDraws});
      const int off = static_cast<int>(std::floor(s_adu * s.Normal() + s.Uniform()));
      if (off == 0) continue;
      std::uint16_t* row = img.ptr<std::uint16_t>(v);
      for (int u = r.x; u < r.x + r.width; ++u) {
        row[u] = static_cast<std::uint16_t>(std::clamp(static_cast<int>(row[u]) + off, 0, static_cast<int>(adc_max_)));
      }
    }
  }
}

namespace {
// a background block's 8 pixels, 16 bits each
void DecodeBackground(const Philox4x32::Counter& b, const std::uint16_t* table, std::uint16_t* d) {
  for (int k = 0; k < 4; ++k) {
    d[2 * k] = table[b[k] & 0xffffu];
    d[2 * k + 1] = table[b[k] >> 16];
  }
}
}  // namespace

// background: 16 bits per pixel, 8 pixels of a row per Philox block; the
// blocks of r, row after row, computed kBatch at a time
void CameraRenderer::CounterBackground(const CounterFrame& f, cv::Mat& img, const cv::Rect& r) const {
  const std::uint16_t* table = tables_->adu.data();
  const int groups_per_row = (params_.camera.width_px + 7) / 8;
  const int g0 = r.x / 8, g1 = (r.x + r.width - 1) / 8;
  const int n_blocks = (g1 - g0 + 1) * r.height;
  Philox4x32::Counter counters[kBatch], blocks[kBatch];
  int fill_v = r.y, fill_g = g0;  // the next block to count
  int v = r.y, g = g0;            // the next block to write
  for (int t0 = 0; t0 < n_blocks; t0 += kBatch) {
    const int n = std::min(kBatch, n_blocks - t0);
    for (int t = 0; t < n; ++t) {
      counters[t] = {f.f0, f.f1, static_cast<std::uint32_t>(fill_v * groups_per_row + fill_g), kBackgroundDraws};
      if (++fill_g > g1) {
        fill_g = g0;
        ++fill_v;
      }
    }
    Philox4x32::Blocks(counters, blocks, n, f.key);
    for (int t = 0; t < n; ++t) {
      std::uint16_t* row = img.ptr<std::uint16_t>(v);
      const int u0 = std::max(r.x, 8 * g), u1 = std::min(r.x + r.width, 8 * g + 8);
      if (u0 == 8 * g && u1 == 8 * g + 8) {
        DecodeBackground(blocks[t], table, row + 8 * g);
      } else {  // a block across an edge of r
        std::uint16_t lanes[8];
        DecodeBackground(blocks[t], table, lanes);
        std::copy(lanes + (u0 - 8 * g), lanes + (u1 - 8 * g), row + u0);
      }
      if (++g > g1) {
        g = g0;
        ++v;
      }
    }
  }
}

// The per-pixel draws also in a clone for CPUs with AVX2 (floor is one
// instruction there); AVX2 is not FMA, so the roundings are the same. Not in
// a sanitizer build (CMakeLists.txt says why).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(BEAMGUIDE_NO_TARGET_CLONES)
#define BEAMGUIDE_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define BEAMGUIDE_AVX2_CLONE
#endif

// A batch of pixels with signal: where they go, their signal and their
// streams' first blocks; the faint ones and the others apart.
struct CameraRenderer::SignalBatch {
  int n = 0;
  std::uint16_t* dst[kBatch];
  double sig[kBatch];
  double mean[kBatch];  // signal + background or hot pixel's dark charge
  Philox4x32::Counter base[kBatch], first[kBatch];
  int faint[kBatch], bright[kBatch];
  int n_faint = 0, n_bright = 0;
};

// the spot window's pixels inside r: the per-pixel model where there is
// signal, kBatch pixels at a time
void CameraRenderer::CounterSignal(const CounterFrame& f, CameraRender& out, const cv::Rect& r) const {
  const int w = params_.camera.width_px;
  cv::Mat& img = out.frame.image;
  const int ww = wu1_ - wu0_;
  const int su0 = std::max(r.x, wu0_), su1 = std::min(r.x + r.width, wu1_);
  const int sv0 = std::max(r.y, wv0_), sv1 = std::min(r.y + r.height, wv1_);
  SignalBatch b;
  for (int v = sv0; v < sv1; ++v) {
    const double* sig_row = window_.data() + static_cast<std::size_t>(v - wv0_) * ww;
    std::uint16_t* dst = img.ptr<std::uint16_t>(v);
    for (int u = su0; u < su1; ++u) {
      const double sig = sig_row[u - wu0_];
      if (sig < params_.exact_noise_threshold_e) continue;
      b.dst[b.n] = dst + u;
      b.sig[b.n] = sig;
      b.base[b.n] = {f.f0, f.f1, static_cast<std::uint32_t>(v * w + u), kPixelDraws};
      if (++b.n == kBatch) DrawSignalBatch(f, b, out);
    }
  }
  if (b.n > 0) DrawSignalBatch(f, b, out);
}

// FaintPixel of each faint pixel, in steps over the batch so that the pixels'
// latencies (table, exp, the Poisson loop) overlap; the same numbers
BEAMGUIDE_AVX2_CLONE void CameraRenderer::DrawFaint(const SignalBatch& b) const {
  double x[kBatch], u[kBatch], mean[kBatch], p0[kBatch];
  for (int i = 0; i < b.n_faint; ++i) {
    const int k = b.faint[i];
    x[i] = FaintBackground(CounterStream::Bits(b.first[k], 0));
    u[i] = CounterStream::UniformOf(CounterStream::Bits(b.first[k], 1));
    mean[i] = std::min(b.sig[k], CounterStream::kMaxPoissonMean);
  }
  if (params_.shot_noise) {
    for (int i = 0; i < b.n_faint; ++i) p0[i] = std::exp(-mean[i]);
    for (int i = 0; i < b.n_faint; ++i) {
      // CounterStream::Poisson: none drawn for a zero mean
      x[i] += mean[i] > 0.0 ? static_cast<double>(CounterStream::PoissonInversion(u[i], mean[i], p0[i])) : 0.0;
    }
  } else {
    for (int i = 0; i < b.n_faint; ++i) x[i] += b.sig[b.faint[i]];
  }
  for (int i = 0; i < b.n_faint; ++i) *b.dst[b.faint[i]] = FaintAdu(x[i]);
}

// DrawPixel of the other pixels. Those whose shot noise is the normal
// approximation in steps over the batch: PolarNormal's tries from their
// blocks 0, 1, 2 (computed together), the log calls side by side; the rest
// (three tries outside the disc, 1 %; small means; no shot noise) through
// DrawPixel and their streams.
BEAMGUIDE_AVX2_CLONE void CameraRenderer::DrawBright(const CounterFrame& f, const SignalBatch& b, CameraRender& out) const {
  auto draw_pixel = [&](int k) {
    CounterStream stream(f.key, b.base[k], b.first[k]);
    bool sat = false;
    *b.dst[k] = DrawPixel(b.mean[k], stream, sat);
    out.saturated_pixels += sat;
  };
  int todo[kBatch], n_todo = 0;
  for (int i = 0; i < b.n_bright; ++i) {
    const int k = b.bright[i];
    if (params_.shot_noise && b.mean[k] >= 30.0) {
      todo[n_todo++] = k;
    } else {
      draw_pixel(k);
    }
  }
  int fast[kBatch], n_fast = 0;
  double pu[kBatch], pv[kBatch], ps[kBatch];
  Philox4x32::Counter bases[kBatch], blocks[kBatch];
  for (std::uint32_t block = 0; block < 3 && n_todo > 0; ++block) {
    if (block > 0) {
      for (int i = 0; i < n_todo; ++i) {
        bases[i] = b.base[todo[i]];
        bases[i][3] += block;
      }
      Philox4x32::Blocks(bases, blocks, n_todo, f.key);
    }
    int n_left = 0;
    for (int i = 0; i < n_todo; ++i) {
      const int k = todo[i];
      const Philox4x32::Counter& x = block == 0 ? b.first[k] : blocks[i];
      const double u = 2.0 * CounterStream::UniformOf(CounterStream::Bits(x, 0)) - 1.0;
      const double v = 2.0 * CounterStream::UniformOf(CounterStream::Bits(x, 1)) - 1.0;
      const double s = u * u + v * v;
      const bool inside = !(s >= 1.0 || s == 0.0);  // kept in one list or the other without a branch
      todo[n_left] = k;
      fast[n_fast] = k;
      pu[n_fast] = u;
      pv[n_fast] = v;
      ps[n_fast] = s;
      n_left += !inside;
      n_fast += inside;
    }
    n_todo = n_left;
  }
  for (int i = 0; i < n_todo; ++i) draw_pixel(todo[i]);
  for (int i = 0; i < n_fast; ++i) ps[i] = PolarScale(ps[i]);
  for (int i = 0; i < n_fast; ++i) {
    const int k = fast[i];
    // the stream's two normals: u f for the shot noise, v f (the spare) for the read noise
    bool sat = false;
    *b.dst[k] = DrawAdu(b.mean[k] + std::sqrt(b.mean[k]) * (pu[i] * ps[i]), pv[i] * ps[i], sat);
    out.saturated_pixels += sat;
  }
}

void CameraRenderer::DrawSignalBatch(const CounterFrame& f, SignalBatch& b, CameraRender& out) const {
  Philox4x32::Blocks(b.base, b.first, b.n, f.key);
  b.n_faint = b.n_bright = 0;
  for (int k = 0; k < b.n; ++k) {  // without a branch: the split is not predictable
    const bool hot = hot_mask_[b.base[k][2]] != 0;
    const bool faint = b.sig[k] < 30.0 && !hot;
    b.mean[k] = b.sig[k] + (hot ? hot_e_ : background_e_);
    b.faint[b.n_faint] = k;
    b.bright[b.n_bright] = k;
    b.n_faint += faint;
    b.n_bright += !faint;
  }
  DrawFaint(b);
  DrawBright(f, b, out);
  b.n = 0;
}

// The generator of before, byte for byte: the frame stream drawn in pixel order.
void CameraRenderer::RenderSequential(int n_spots, Rng& caller_rng, CameraRender& out) const {
  // a local copy keeps the generator's state in registers (written back at the end)
  Rng rng = caller_rng;
  const int w = params_.camera.width_px, h = params_.camera.height_px;
  cv::Mat& img = out.frame.image;

  // background everywhere: 16 random bits per pixel index the quantile table
  std::uint16_t* px = img.ptr<std::uint16_t>(0);
  const std::size_t n_px = static_cast<std::size_t>(w) * h;
  const std::uint16_t* table = tables_->adu.data();
  std::size_t i = 0;
  for (; i + 4 <= n_px; i += 4) {
    const std::uint64_t r = rng();
    px[i] = table[r & 0xffff];
    px[i + 1] = table[(r >> 16) & 0xffff];
    px[i + 2] = table[(r >> 32) & 0xffff];
    px[i + 3] = table[r >> 48];
  }
  for (std::uint64_t r = rng(); i < n_px; ++i, r >>= 16) px[i] = table[r & 0xffff];

  // the spot window: full per-pixel model where there is signal
  int ww = 0, wh = 0;
  if (n_spots > 0) {
    ww = wu1_ - wu0_;
    wh = wv1_ - wv0_;
  }
  for (int j = 0; j < wh; ++j) {
    const double* row = &window_[static_cast<std::size_t>(j) * ww];
    std::uint16_t* dst = img.ptr<std::uint16_t>(wv0_ + j) + wu0_;
    for (int ii = 0; ii < ww; ++ii) {
      const double sig = row[ii];
      if (sig < params_.exact_noise_threshold_e) continue;
      const int idx = (wv0_ + j) * w + wu0_ + ii;
      const bool hot = !hot_pixels_.empty() && hot_mask_[idx] != 0;
      if (sig < 30.0 && !hot) {
        dst[ii] = FaintPixel(sig, rng);
        continue;
      }
      bool sat = false;
      dst[ii] = DrawPixel(sig + (hot ? hot_e_ : background_e_), rng, sat);
      out.saturated_pixels += sat;
    }
  }
  // hot pixels not handled in the window
  for (const int idx : hot_pixels_) {
    const int u = idx % w, v = idx / w;
    if (u >= wu0_ && u < wu0_ + ww && v >= wv0_ && v < wv0_ + wh &&
        window_[static_cast<std::size_t>(v - wv0_) * ww + (u - wu0_)] >= params_.exact_noise_threshold_e) {
      continue;
    }
    bool sat = false;
    img.ptr<std::uint16_t>(v)[u] = DrawPixel(hot_e_, rng, sat);
    out.saturated_pixels += sat;
  }
  // row noise: one offset per row, dithered to whole ADU
  if (params_.row_noise_e > 0.0) {
    const double s_adu = params_.row_noise_e / params_.gain_e_per_adu;
    for (int v = 0; v < h; ++v) {
      const int off = static_cast<int>(std::floor(s_adu * rng.Normal() + rng.Uniform()));
      if (off == 0) continue;
      std::uint16_t* row = img.ptr<std::uint16_t>(v);
      for (int u = 0; u < w; ++u) {
        row[u] = static_cast<std::uint16_t>(std::clamp(static_cast<int>(row[u]) + off, 0, static_cast<int>(adc_max_)));
      }
    }
  }
  caller_rng = rng;
}

}  // namespace beamguide::sim
