// Test helper: a pixel-integrated Gaussian spot with Poisson shot noise and
// Gaussian read noise (common/rng.h), rendered into a 16-bit frame in ADU.
// Deliberately small and independent of sim/optics.
#pragma once

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "beamguide/common/rng.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::vision::testing {

struct SpotSpec {
  double u_px = 63.3;
  double v_px = 64.7;
  double sigma_px = 1.5;
  double signal_e = 1000.0;  // 0: beam off
};

struct FrameSpec {
  int width = 128;
  int height = 128;
  double background_e = 10.0;
  double read_noise_e = 2.0;
  double gain_e_per_adu = 1.0;
  double offset_adu = 100.0;
  int bit_depth = 16;  // 8 renders a CV_8UC1 frame
};

// Expected electrons per pixel (no noise): background + sum of the spots.
inline cv::Mat ExpectedElectrons(const FrameSpec& f, const std::vector<SpotSpec>& spots) {
  cv::Mat mu(f.height, f.width, CV_64F, cv::Scalar(f.background_e));
  for (const SpotSpec& s : spots) {
    if (!(s.signal_e > 0.0)) continue;
    const double k = 1.0 / (std::sqrt(2.0) * s.sigma_px);
    std::vector<double> ex(static_cast<size_t>(f.width)), ey(static_cast<size_t>(f.height));
    for (int x = 0; x < f.width; ++x) ex[size_t(x)] = 0.5 * (std::erf((x + 0.5 - s.u_px) * k) - std::erf((x - 0.5 - s.u_px) * k));
    for (int y = 0; y < f.height; ++y) ey[size_t(y)] = 0.5 * (std::erf((y + 0.5 - s.v_px) * k) - std::erf((y - 0.5 - s.v_px) * k));
    for (int y = 0; y < f.height; ++y) {
      double* row = mu.ptr<double>(y);
      for (int x = 0; x < f.width; ++x) row[x] += s.signal_e * ex[size_t(x)] * ey[size_t(y)];
    }
  }
  return mu;
}

// One noisy frame (ADU = electrons / gain + offset, rounded and clipped).
inline ImageFrame RenderFrame(const FrameSpec& f, const std::vector<SpotSpec>& spots, Rng& rng) {
  const cv::Mat mu = ExpectedElectrons(f, spots);
  ImageFrame frame;
  frame.bit_depth = f.bit_depth;
  const double full = std::ldexp(1.0, f.bit_depth) - 1.0;
  frame.image.create(f.height, f.width, f.bit_depth <= 8 ? CV_8U : CV_16U);
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const double e = static_cast<double>(rng.Poisson(mu.at<double>(y, x))) + rng.Normal(0.0, f.read_noise_e);
      const double adu = std::clamp(std::round(e / f.gain_e_per_adu + f.offset_adu), 0.0, full);
      if (f.bit_depth <= 8) frame.image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(adu);
      else frame.image.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(adu);
    }
  }
  return frame;
}

}  // namespace beamguide::vision::testing
