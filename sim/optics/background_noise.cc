#include "beamguide/sim/optics/background_noise.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <list>
#include <mutex>
#include <utility>

namespace beamguide::sim {

namespace {

double ExactCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

BackgroundNoise Build(const CameraRenderer::Params& p, double background_e) {
  BackgroundNoise t;
  const double adc_max = static_cast<double>((1 << p.bit_depth) - 1);  // the renderer's full scale
  // exact ADU distribution of a background pixel: Poisson charge (clipped at
  // full well), Gaussian read noise, gain, black level, rounding, clipping
  const int n_adu = (1 << p.bit_depth);
  std::vector<double> pmf(n_adu, 0.0);
  auto add_charge = [&](double n_e, double weight) {
    n_e = std::min(n_e, p.full_well_e);
    const double centre = n_e / p.gain_e_per_adu + p.black_level_adu;
    if (p.read_noise_e <= 0.0) {
      pmf[static_cast<int>(std::clamp(std::floor(centre + 0.5), 0.0, adc_max))] += weight;
      return;
    }
    const double spread = 12.0 * p.read_noise_e / p.gain_e_per_adu + 2.0;
    const int k_lo = static_cast<int>(std::clamp(std::floor(centre - spread), 0.0, adc_max));
    const int k_hi = static_cast<int>(std::clamp(std::ceil(centre + spread), 0.0, adc_max));
    for (int k = k_lo; k <= k_hi; ++k) {
      const double lo = k == 0 ? -1e300 : ((k - 0.5 - p.black_level_adu) * p.gain_e_per_adu - n_e) / p.read_noise_e;
      const double hi = k == n_adu - 1 ? 1e300
                                       : ((k + 0.5 - p.black_level_adu) * p.gain_e_per_adu - n_e) / p.read_noise_e;
      pmf[k] += weight * (ExactCdf(hi) - ExactCdf(lo));
    }
  };
  const double lam = background_e;
  // the background charge: Poisson(lam) over +-12 sigma, or lam itself without shot noise
  std::vector<double> n_val, n_w;
  if (p.shot_noise && lam > 0.0) {
    const int n_lo = static_cast<int>(std::max(0.0, std::floor(lam - 12.0 * std::sqrt(lam) - 5.0)));
    const int n_hi = static_cast<int>(std::ceil(lam + 12.0 * std::sqrt(lam) + 10.0));
    for (int n = n_lo; n <= n_hi; ++n) {
      n_val.push_back(n);
      n_w.push_back(std::exp(n * std::log(lam) - lam - std::lgamma(n + 1.0)));
    }
  } else {
    n_val.push_back(lam);
    n_w.push_back(1.0);
  }
  for (std::size_t i = 0; i < n_val.size(); ++i) add_charge(n_val[i], n_w[i]);
  t.adu.resize(std::size_t{1} << BackgroundNoise::kAduTableBits);
  double cdf = 0.0;
  int k = 0;
  double total = 0.0;
  for (double w : pmf) total += w;
  for (std::size_t j = 0; j < t.adu.size(); ++j) {
    const double q = (j + 0.5) / t.adu.size() * total;
    while (k < n_adu - 1 && cdf + pmf[k] < q) cdf += pmf[k++];
    t.adu[j] = static_cast<std::uint16_t>(k);
  }

  // the same background in electrons before quantisation: quantiles of
  // X = Poisson(lam) + N(0, read^2), by inverting its CDF on a fine grid
  t.electrons.resize((std::size_t{1} << BackgroundNoise::kElectronTableBits) + 1);
  const double sr = p.read_noise_e;
  double w_total = 0.0;
  for (double w : n_w) w_total += w;
  auto cdf_e = [&](double x) {
    double c = 0.0;
    for (std::size_t i = 0; i < n_val.size(); ++i) {
      c += n_w[i] * (sr > 0.0 ? ExactCdf((x - n_val[i]) / sr) : (x >= n_val[i] ? 1.0 : 0.0));
    }
    return c / w_total;
  };
  const double x_lo = n_val.front() - 7.0 * sr - 1.0, x_hi = n_val.back() + 7.0 * sr + 1.0;
  const double step = sr > 0.0 ? std::min(0.05, 0.05 * sr) : 1.0;
  double x = x_lo, c_prev = cdf_e(x_lo);
  // entry j is the quantile at (j + 0.5) / (N + 1): draws interpolate between entries
  std::size_t j = 0;
  const double n_q = static_cast<double>(t.electrons.size());
  while (j < t.electrons.size() && x < x_hi) {
    const double x_next = x + step, c_next = cdf_e(x_next);
    while (j < t.electrons.size() && (j + 0.5) / n_q <= c_next) {
      const double q = (j + 0.5) / n_q;
      // linear inside the grid cell (a step for a pure Poisson)
      const double f = (sr > 0.0 && c_next > c_prev) ? (q - c_prev) / (c_next - c_prev) : 1.0;
      t.electrons[j++] = static_cast<float>(x + std::clamp(f, 0.0, 1.0) * step);
    }
    x = x_next;
    c_prev = c_next;
  }
  for (; j < t.electrons.size(); ++j) t.electrons[j] = static_cast<float>(x_hi);
  return t;
}

// Every input's bits: equal keys, equal tables.
using Key = std::array<double, 7>;

Key KeyOf(const CameraRenderer::Params& p, double background_e) {
  return {background_e, p.shot_noise ? 1.0 : 0.0, p.read_noise_e, p.gain_e_per_adu, p.black_level_adu,
          static_cast<double>(p.bit_depth), p.full_well_e};
}

}  // namespace

std::shared_ptr<const BackgroundNoise> SharedBackgroundNoise(const CameraRenderer::Params& p, double background_e) {
  constexpr std::size_t kEntries = 8;  // most recently used first
  static std::mutex mutex;
  static std::list<std::pair<Key, std::shared_ptr<const BackgroundNoise>>> cache;
  const Key key = KeyOf(p, background_e);
  auto same = [&](const Key& k) { return std::memcmp(k.data(), key.data(), sizeof(Key)) == 0; };
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (auto it = cache.begin(); it != cache.end(); ++it) {
      if (same(it->first)) {
        cache.splice(cache.begin(), cache, it);
        return cache.front().second;
      }
    }
  }
  auto tables = std::make_shared<const BackgroundNoise>(Build(p, background_e));
  const std::lock_guard<std::mutex> lock(mutex);
  cache.emplace_front(key, tables);
  if (cache.size() > kEntries) cache.pop_back();
  return tables;
}

}  // namespace beamguide::sim
