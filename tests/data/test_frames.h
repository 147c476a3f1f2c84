// A tiny synthetic frame maker for the data tests (not the project's renderer):
// a Gaussian spot with Poisson-like noise from the seeded Rng.
#pragma once

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "beamguide/common/rng.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::data::testing {

inline vision::ImageFrame MakeSpotFrame(int w, int h, double u, double v, double sigma, double peak,
                                        std::int64_t index, Rng& rng, vision::SpotTruth* truth = nullptr) {
  vision::ImageFrame f;
  f.image = cv::Mat(h, w, CV_16UC1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double d2 = (c - u) * (c - u) + (r - v) * (r - v);
      const double mean = 50.0 + peak * std::exp(-0.5 * d2 / (sigma * sigma));
      const double x = mean + std::sqrt(mean) * rng.Normal();
      f.image.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(std::clamp(x, 0.0, 65535.0));
    }
  }
  f.index = index;
  f.time_s = 0.0008 * static_cast<double>(index);
  f.bit_depth = 16;
  if (truth) {
    truth->beam_on = true;
    truth->on_active_area = true;
    truth->u_px = u;
    truth->v_px = v;
    truth->x_m = (u - 0.5 * (w - 1)) * 1e-4;
    truth->y_m = (v - 0.5 * (h - 1)) * 1e-4;
    truth->signal_e = 2.0 * M_PI * sigma * sigma * peak;
    truth->sigma_u_px = sigma;
    truth->sigma_v_px = sigma;
    truth->incidence_rad = 0.1 + 1e-3 * index;
  }
  return f;
}

// A whole file as bytes ("" when it cannot be read), and a file written from bytes.
inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// A fresh empty folder under the test temp dir.
inline std::string FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("beamguide_data_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace beamguide::data::testing
