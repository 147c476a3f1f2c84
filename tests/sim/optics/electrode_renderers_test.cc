#include "beamguide/sim/optics/electrode_renderers.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "beamguide/common/config_reader.h"

namespace beamguide::sim {
namespace {

BeamHit Hit(double x_m, double y_m) {
  BeamHit h;
  h.beam_on = h.hit = h.on_active_area = true;
  h.x_D_m = x_m;
  h.y_D_m = y_m;
  return h;
}

TEST(PsdRenderer, StandardFormulaRecoversPositionWithinTheModelledNonlinearity) {
  PsdRenderer::Params p;
  p.diode.noise = false;
  p.diode.dark_current_a = 0.0;
  const PsdRenderer psd(p);
  Rng rng(1);
  const double half = 0.5 * p.active_length_m;
  double worst_excess = 0.0, worst_error = 0.0;
  for (double x = -3.5e-3; x <= 3.5e-3; x += 0.25e-3) {  // 3 sigma inside the edges
    const double y = -0.6 * x + 0.4e-3;
    const ElectrodeRender r = psd.Sample(Hit(x, y), 0, 0.0, rng);
    const Eigen::Vector2d est = PsdRenderer::StandardPosition(r.sample, p.active_length_m);
    const double bound_x = half * p.position_nonlinearity * std::pow(std::fabs(x) / half, 3);
    const double bound_y = half * p.position_nonlinearity * std::pow(std::fabs(y) / half, 3);
    worst_excess = std::max(worst_excess, std::fabs(est.x() - x) - bound_x);
    worst_excess = std::max(worst_excess, std::fabs(est.y() - y) - bound_y);
    worst_error = std::max(worst_error, std::fabs(est.x() - x));
    EXPECT_NEAR(r.truth.x_m, x, 0.0);
    EXPECT_TRUE(r.truth.on_active_area);
  }
  EXPECT_LT(worst_excess, 1e-9);
  EXPECT_GT(worst_error, 1e-6);  // the nonlinearity is there: 2 % of the edge at 3.5 mm
  std::printf("PSD: worst |x - x_true| %.2f um over +-3.5 mm (nonlinearity 2 %% at the edge)\n", worst_error * 1e6);
}

TEST(PsdRenderer, NoiseMatchesTheModel) {
  // 20000 samples, fixed seed: each electrode's standard deviation within 3 %
  // of the modelled sqrt(2 q I B + 4 k T B / R + i_n^2 B) (standard error 0.5 %),
  // and the formula's x scatter within 5 % of the linearised prediction.
  PsdRenderer::Params p;
  const PsdRenderer psd(p);
  Rng rng(42);
  const BeamHit h = Hit(1.2e-3, -0.7e-3);
  const int n = 20000;
  std::array<double, 4> s1{}, s2{};
  double x1 = 0, x2 = 0;
  ElectrodeRender r;
  for (int k = 0; k < n; ++k) {
    r = psd.Sample(h, k, k * p.diode.sample_period_s, rng);
    for (int i = 0; i < 4; ++i) {
      s1[i] += r.sample.current_a[i];
      s2[i] += r.sample.current_a[i] * r.sample.current_a[i];
    }
    const double x = PsdRenderer::StandardPosition(r.sample, p.active_length_m).x();
    x1 += x;
    x2 += x * x;
  }
  PsdRenderer::Params quiet = p;
  quiet.diode.noise = false;
  const ElectrodeRender clean = PsdRenderer(quiet).Sample(h, 0, 0, rng);
  for (int i = 0; i < 4; ++i) {
    const double mean = s1[i] / n, sd = std::sqrt(s2[i] / n - mean * mean);
    EXPECT_NEAR(sd / r.noise_sigma_a[i], 1.0, 0.03) << i;
    EXPECT_NEAR(mean, clean.sample.current_a[i], 4 * r.noise_sigma_a[i] / std::sqrt(n)) << i;
  }
  const auto& c = clean.sample.current_a;
  const double sum = c[0] + c[1];
  const double half = 0.5 * p.active_length_m;
  const double predicted = 2 * half / (sum * sum) *
                           std::sqrt(std::pow(c[0] * r.noise_sigma_a[1], 2) + std::pow(c[1] * r.noise_sigma_a[0], 2));
  const double mean_x = x1 / n, sd_x = std::sqrt(x2 / n - mean_x * mean_x);
  EXPECT_NEAR(sd_x / predicted, 1.0, 0.05);
  std::printf("PSD noise: electrode sd / model = %.4f %.4f %.4f %.4f; x sd %.3f um (model %.3f um)\n",
              std::sqrt(s2[0] / n - std::pow(s1[0] / n, 2)) / r.noise_sigma_a[0],
              std::sqrt(s2[1] / n - std::pow(s1[1] / n, 2)) / r.noise_sigma_a[1],
              std::sqrt(s2[2] / n - std::pow(s1[2] / n, 2)) / r.noise_sigma_a[2],
              std::sqrt(s2[3] / n - std::pow(s1[3] / n, 2)) / r.noise_sigma_a[3], sd_x * 1e6, predicted * 1e6);
}

TEST(PsdRenderer, SpotOffTheEdgeLosesSignalAndSaturatesPosition) {
  PsdRenderer::Params p;
  p.diode.noise = false;
  const PsdRenderer psd(p);
  Rng rng(1);
  const ElectrodeRender in = psd.Sample(Hit(0, 0), 0, 0, rng);
  const ElectrodeRender edge = psd.Sample(Hit(5e-3, 0), 0, 0, rng);
  const ElectrodeRender out = psd.Sample(Hit(8e-3, 0), 0, 0, rng);
  EXPECT_NEAR(edge.photocurrent_a / in.photocurrent_a, 0.5, 1e-6);
  EXPECT_LT(out.photocurrent_a, 1e-9 * in.photocurrent_a);
  EXPECT_FALSE(out.truth.on_active_area);
  EXPECT_LT(PsdRenderer::StandardPosition(edge.sample, p.active_length_m).x(), 5e-3);
}

// the quad cell's ratio by brute-force integration on a fine grid (independent of the erf code)
double BruteForceRatioX(const QuadCellRenderer::Params& p, double x0, double y0, double sigma) {
  const int n = 1200;
  const double half = 0.5 * p.cell_size_m, g = 0.5 * p.gap_m, step = p.cell_size_m / n;
  double right = 0, left = 0;
  for (int i = 0; i < n; ++i) {
    const double x = -half + (i + 0.5) * step;
    if (std::fabs(x) < g) continue;
    for (int j = 0; j < n; ++j) {
      const double y = -half + (j + 0.5) * step;
      if (std::fabs(y) < g) continue;
      const double w = std::exp(-0.5 * ((x - x0) * (x - x0) + (y - y0) * (y - y0)) / (sigma * sigma));
      (x > 0 ? right : left) += w;
    }
  }
  return (right - left) / (right + left);
}

TEST(QuadCellRenderer, StandardFormulaMatchesIntegrationAndInverts) {
  QuadCellRenderer::Params p;
  p.diode.noise = false;
  p.diode.dark_current_a = 0.0;
  const QuadCellRenderer quad(p);
  Rng rng(1);
  const double sigma = 0.25 * p.diode.beam_diameter_m;
  for (double x : {-0.3e-3, 0.0, 0.05e-3, 0.2e-3}) {
    const ElectrodeRender r = quad.Sample(Hit(x, 0.1e-3), 0, 0, rng);
    const Eigen::Vector2d ratio = QuadCellRenderer::StandardRatios(r.sample);
    EXPECT_NEAR(ratio.x(), BruteForceRatioX(p, x, 0.1e-3, sigma), 2e-4) << x;
    EXPECT_NEAR(quad.PositionFromRatio(ratio.x(), sigma), x, 1e-9) << x;
    EXPECT_NEAR(quad.PositionFromRatio(ratio.y(), sigma), 0.1e-3, 1e-9) << x;
  }
  // the small-signal linear formula x = X / slope holds within its nonlinearity:
  // for a gapless cell and a Gaussian, X = erf(x / (sqrt 2 sigma)), so the
  // linear estimate's relative error is below (x/sigma)^2 / 6 (first term of the series)
  p.gap_m = 0.0;
  p.cell_size_m = 20e-3;
  const QuadCellRenderer gapless(p);
  for (double x : {0.02e-3, 0.05e-3, 0.1e-3}) {
    const double X = QuadCellRenderer::StandardRatios(gapless.Sample(Hit(x, 0), 0, 0, rng).sample).x();
    const double linear = X * sigma * std::sqrt(M_PI / 2);
    EXPECT_LE(std::fabs(linear - x), x * std::pow(x / sigma, 2) / 6.0 * 1.01 + 1e-12) << x;
  }
}

TEST(QuadCellRenderer, NoiseMatchesTheModel) {
  QuadCellRenderer::Params p;
  const QuadCellRenderer quad(p);
  Rng rng(5);
  const int n = 20000;
  std::array<double, 4> s1{}, s2{};
  ElectrodeRender r;
  for (int k = 0; k < n; ++k) {
    r = quad.Sample(Hit(0.1e-3, -0.05e-3), k, 0, rng);
    for (int i = 0; i < 4; ++i) {
      s1[i] += r.sample.current_a[i];
      s2[i] += r.sample.current_a[i] * r.sample.current_a[i];
    }
  }
  for (int i = 0; i < 4; ++i) {
    const double mean = s1[i] / n, sd = std::sqrt(s2[i] / n - mean * mean);
    EXPECT_NEAR(sd / r.noise_sigma_a[i], 1.0, 0.03) << i;
  }
}

TEST(ElectrodeRenderers, BadConfigurationNamesTheKey) {
  auto expect_psd = [](const char* yaml, const char* key) {
    PsdRenderer::Params p;
    try {
      LoadParams(YAML::Load(yaml), "scn.yaml: psd", p);
      ADD_FAILURE() << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_psd("active_length_m: 0", "psd.active_length_m");
  expect_psd("sample_period_s: -1", "psd.sample_period_s");
  expect_psd("beam_diameter: 1", "beam_diameter");
  QuadCellRenderer::Params q;
  q.gap_m = 5e-3;
  EXPECT_THROW(QuadCellRenderer{q}, ConfigError);
}

}  // namespace
}  // namespace beamguide::sim
