// Cramér-Rao lower bound for locating a pixel-integrated symmetric Gaussian
// spot (parameters: centre u, v, signal N, background b per pixel) in a square
// window, with Poisson shot noise and Gaussian read noise.
//
//   mu_k = b + N Ex(k) Ey(k),  Ex = Phi((x+1/2-u)/s) - Phi((x-1/2-u)/s)
//   I(theta) = sum_k J(mu_k) (d mu_k / d theta)(d mu_k / d theta)^T,  CRLB = I^-1
//
// J(mu) is the Fisher information of one pixel about its own mean. kExact
// integrates it for the true Poisson (x) Gaussian convolution,
//   p(x|mu) = sum_n Pois(n; mu) N(x; n, rn^2),  J = int (p(x-1) - p(x))^2 / p(x) dx,
// (dp/dmu = p(x-1) - p(x)); kShiftedPoisson uses 1/(mu + rn^2) (Huang 2013),
// kPoissonOnly 1/mu. Also the closed forms of Mortensen et al. (2010), where
// read noise is folded into the background as b + rn^2.
#pragma once

namespace beamguide::vision {

enum class CrlbNoise { kExact, kShiftedPoisson, kPoissonOnly };

struct CrlbSpot {
  double u_px = 0.0;  // absolute centre: the sub-pixel phase matters
  double v_px = 0.0;
  double sigma_px = 1.5;
  double signal_e = 1000.0;
  double background_e = 10.0;  // per pixel
  double read_noise_e = 2.0;
  int half_window_px = 5;      // window (2h+1)^2 centred on the pixel nearest (u, v)
};

struct CrlbResult {
  double sd_u_px = 0.0;
  double sd_v_px = 0.0;
  double cov_uv_px2 = 0.0;
  double sd_signal_e = 0.0;
  double sd_background_e = 0.0;
};

// Throws ConfigError for non-finite or out-of-range inputs.
CrlbResult PixelGaussianCrlb(const CrlbSpot& spot, CrlbNoise noise = CrlbNoise::kExact);

// Fisher information of one pixel with mean mu_e (electrons) about mu_e.
double PixelFisherInformation(double mean_e, double read_noise_e, CrlbNoise noise = CrlbNoise::kExact);

// Mortensen et al. 2010, eq. 5 (MLE; per axis, pixel pitch a = 1 px):
//   var = s_a^2 / N [1 + int_0^1 ln t / (1 + t / tau) dt]^-1,
//   s_a^2 = s^2 + 1/12,  tau = 2 pi s_a^2 b / N,  b -> b + rn^2.
double MortensenMleSdPx(double sigma_px, double signal_e, double background_e, double read_noise_e);
// Mortensen et al. 2010, eq. 6 (least squares): var = s_a^2 / N (16/9 + 8 pi s_a^2 b / N).
double MortensenLsqSdPx(double sigma_px, double signal_e, double background_e, double read_noise_e);

}  // namespace beamguide::vision
