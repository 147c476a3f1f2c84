// The distribution of a camera's background pixel, as the renderer draws it:
// the exact ADU distribution (Poisson charge clipped at full well, Gaussian
// read noise, gain, black level, rounding, clipping) as a quantile table that
// 16 random bits index, and the same background in electrons before
// quantisation as an interpolated quantile table (for the pixels with a faint
// signal, whose own Poisson draw is added to it). Building them takes a few
// milliseconds (some 10^5 erfc); they depend on the noise parameters alone,
// so the cameras of a process (a campaign's runs, a benchmark's loop) share
// one build per distinct set.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "beamguide/sim/optics/camera_renderer.h"

namespace beamguide::sim {

struct BackgroundNoise {
  static constexpr int kAduTableBits = 16;
  static constexpr int kElectronTableBits = 12;  // 16 KB: stays in L1 (interpolated between entries)
  std::vector<std::uint16_t> adu;  // 2^16 quantiles of the ADU
  std::vector<float> electrons;    // 2^12 + 1 quantiles of Poisson(background) + read noise, e-
};

// The tables for background_e electrons per pixel and the noise fields of p
// (shot_noise, read_noise_e, gain_e_per_adu, black_level_adu, bit_depth,
// full_well_e); built once per distinct set.
std::shared_ptr<const BackgroundNoise> SharedBackgroundNoise(const CameraRenderer::Params& p, double background_e);

}  // namespace beamguide::sim
