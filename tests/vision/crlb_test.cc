// The Cramér-Rao bound: per-pixel Fisher information limits, the exact bound
// against the shifted-Poisson approximation and against Mortensen et al. 2010.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include "beamguide/common/errors.h"
#include "beamguide/vision/crlb.h"

namespace beamguide::vision {
namespace {

TEST(Crlb, PixelInformationLimits) {
  // no read noise: Poisson, 1/mu; a large mean: Gaussian, 1/(mu + rn^2)
  EXPECT_DOUBLE_EQ(PixelFisherInformation(10.0, 0.0), 0.1);
  EXPECT_NEAR(PixelFisherInformation(3000.0, 2.0) * 3004.0, 1.0, 2e-3);
  // in between, read noise removes information: 1/(mu + rn^2) <= J <= 1/mu
  for (double mu : {0.5, 2.0, 10.0, 40.0, 200.0}) {
    const double j = PixelFisherInformation(mu, 2.0);
    EXPECT_LE(j, 1.0 / mu * (1 + 1e-6)) << mu;
    EXPECT_GE(j, 1.0 / (mu + 4.0) * (1 - 1e-3)) << mu;
  }
  // a tiny read noise next to the exact Poisson value (convergence of the integral)
  EXPECT_NEAR(PixelFisherInformation(10.0, 0.35) * 10.0, 1.0, 0.02);
}

TEST(Crlb, TabulatedBoundMatchesDirect) {
  // the bound interpolates a table of the exact J(mu); compare with a direct sum
  CrlbSpot s;
  s.u_px = 30.37;
  s.v_px = 30.81;
  const double tab = PixelGaussianCrlb(s).sd_u_px;
  const int cu = 30, cv = 31;
  Eigen::Matrix4d f = Eigen::Matrix4d::Zero();
  const double k = 1.0 / (std::sqrt(2.0) * s.sigma_px), pdf = 1.0 / (std::sqrt(2.0 * M_PI) * s.sigma_px);
  for (int y = cv - 5; y <= cv + 5; ++y) {
    for (int x = cu - 5; x <= cu + 5; ++x) {
      auto e = [&](double c, double m) { return 0.5 * (std::erf((c + 0.5 - m) * k) - std::erf((c - 0.5 - m) * k)); };
      auto d = [&](double c, double m) {
        return -pdf * (std::exp(-(c + 0.5 - m) * (c + 0.5 - m) * k * k) - std::exp(-(c - 0.5 - m) * (c - 0.5 - m) * k * k));
      };
      const double ex = e(x, s.u_px), ey = e(y, s.v_px);
      const Eigen::Vector4d g(s.signal_e * d(x, s.u_px) * ey, s.signal_e * ex * d(y, s.v_px), ex * ey, 1.0);
      f += PixelFisherInformation(s.background_e + s.signal_e * ex * ey, s.read_noise_e) * g * g.transpose();
    }
  }
  EXPECT_NEAR(tab / std::sqrt(f.inverse()(0, 0)), 1.0, 1e-4);
}

TEST(Crlb, StandardCaseAgainstApproximations) {
  CrlbSpot s;  // sigma 1.5 px, 1000 e-, 10 e-/px, 2 e-
  s.u_px = 64.0;
  s.v_px = 64.0;
  const double exact = PixelGaussianCrlb(s).sd_u_px;
  const double shifted = PixelGaussianCrlb(s, CrlbNoise::kShiftedPoisson).sd_u_px;
  const double poisson = PixelGaussianCrlb(s, CrlbNoise::kPoissonOnly).sd_u_px;
  const double mortensen = MortensenMleSdPx(1.5, 1000.0, 10.0, 2.0);
  const double lsq = MortensenLsqSdPx(1.5, 1000.0, 10.0, 2.0);
  std::printf("crlb sd_u: exact %.5f shifted %.5f poisson-only %.5f mortensen-mle %.5f mortensen-lsq %.5f px\n",
              exact, shifted, poisson, mortensen, lsq);
  EXPECT_NEAR(exact, 0.0724, 0.001);
  EXPECT_NEAR(shifted / exact, 1.0, 0.01);   // the shifted Poisson is a close approximation
  EXPECT_LT(poisson, exact);                 // ignoring read noise flatters the bound
  // Mortensen's closed form (infinite window, read noise folded into b)
  EXPECT_NEAR(mortensen / exact, 1.0, 0.02);  // both printed above
  EXPECT_GT(lsq, mortensen);                 // least squares is less efficient than MLE
}

TEST(Crlb, MortensenAcrossFluxAndBackground) {
  // the closed form tracks the exact bound over two decades of flux; the
  // window (+-4 sigma here) truncates little
  for (double n : {200.0, 1000.0, 5000.0, 20000.0}) {
    for (double b : {0.0, 10.0, 50.0}) {
      CrlbSpot s;
      s.u_px = 40.3;
      s.v_px = 40.6;
      s.signal_e = n;
      s.background_e = b;
      s.read_noise_e = 1.0;
      s.half_window_px = 6;
      const double exact = PixelGaussianCrlb(s).sd_u_px;
      const double m = MortensenMleSdPx(1.5, n, b, 1.0);
      EXPECT_NEAR(m / exact, 1.0, 0.12) << "N " << n << " b " << b;
    }
  }
  // no background, no read noise: sigma_a / sqrt(N)
  EXPECT_NEAR(MortensenMleSdPx(1.5, 1000.0, 0.0, 0.0), std::sqrt((2.25 + 1.0 / 12) / 1000.0), 1e-9);
}

TEST(Crlb, BadInput) {
  CrlbSpot s;
  s.sigma_px = std::nan("");
  EXPECT_THROW(PixelGaussianCrlb(s), ConfigError);
  s = CrlbSpot{};
  s.signal_e = -1.0;
  EXPECT_THROW(PixelGaussianCrlb(s), ConfigError);
}

}  // namespace
}  // namespace beamguide::vision
