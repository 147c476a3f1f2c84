// Maximum-likelihood fit of a pixel-integrated, symmetric 2-D Gaussian spot
//   mu_k = b + N * Ex(k) * Ey(k),  Ex = Phi((x+1/2-u)/s) - Phi((x-1/2-u)/s)
// to a window of pixels in electrons, under Poisson noise plus Gaussian read
// noise (shifted-Poisson likelihood: d + rn^2 ~ Poisson(mu + rn^2), Huang et al.
// 2013), by Fisher-scoring Newton steps. The covariance is the inverse Fisher
// information at the estimate. Used by GaussMleDetector; exposed for benchmarks.
#pragma once

#include <limits>
#include <vector>

namespace beamguide::vision {

struct GaussFitProblem {
  const double* data_e = nullptr;  // row-major, width * height pixels, electrons
  int width = 0;
  int height = 0;
  int x0 = 0;  // pixel coordinates of data_e[0]
  int y0 = 0;
  double read_noise_e = 2.0;
  // pixels at or above this (electrons) are left out of the likelihood: a
  // saturated pixel only bounds its value from below
  double saturation_e = std::numeric_limits<double>::infinity();
  bool fit_sigma = false;
  int max_iterations = 20;
  double tolerance_px = 1e-4;
  // start values
  double u_px = 0.0;
  double v_px = 0.0;
  double signal_e = 0.0;
  double background_e = 0.0;
  double sigma_px = 1.5;
};

struct GaussFitResult {
  bool converged = false;
  int iterations = 0;
  double u_px = 0.0;
  double v_px = 0.0;
  double signal_e = 0.0;
  double background_e = 0.0;
  double sigma_px = 0.0;
  double cov_uu = 0.0;  // px^2
  double cov_uv = 0.0;
  double cov_vv = 0.0;
  double sd_signal_e = 0.0;
  double sd_background_e = 0.0;
  double sd_sigma_px = 0.0;
};

GaussFitResult FitPixelGaussian(const GaussFitProblem& problem);

}  // namespace beamguide::vision
