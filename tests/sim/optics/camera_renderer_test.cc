#include "beamguide/sim/optics/camera_renderer.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "beamguide/common/config_reader.h"

namespace beamguide::sim {
namespace {

// a hit at (x, y) on D arriving at `theta` from the normal, tilted towards azimuth `phi`
BeamHit Hit(double x_m, double y_m, double theta = 0.0, double phi = 0.0) {
  BeamHit h;
  h.beam_on = h.hit = h.on_active_area = true;
  h.x_D_m = x_m;
  h.y_D_m = y_m;
  h.incidence_rad = theta;
  h.direction_D = Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
  return h;
}

struct Moments {
  double sum = 0, u = 0, v = 0, uu = 0, vv = 0, uv = 0;
};
Moments Measure(const cv::Mat& img) {
  Moments m;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double w = img.at<double>(r, c);
      m.sum += w;
      m.u += w * c;
      m.v += w * r;
    }
  }
  m.u /= m.sum;
  m.v /= m.sum;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double w = img.at<double>(r, c) / m.sum;
      m.uu += w * (c - m.u) * (c - m.u);
      m.vv += w * (r - m.v) * (r - m.v);
      m.uv += w * (c - m.u) * (r - m.v);
    }
  }
  return m;
}

TEST(CameraRenderer, NoiseFreeSignalSumsToThePhotoElectronsAndCentresOnTheTruth) {
  CameraRenderer::Params p;
  const CameraRenderer cam(p);
  Rng rng(7);
  struct Case { BeamHit a, b; };
  const Case cases[] = {
      {Hit(0.0, 0.0), Hit(0.0, 0.0)},
      {Hit(0.123e-3, -0.377e-3), Hit(0.123e-3, -0.377e-3)},                   // sub-pixel position
      {Hit(1.0e-3, 0.5e-3, 0.6, 0.7), Hit(1.0e-3, 0.5e-3, 0.6, 0.7)},        // tilted ellipse
      {Hit(-1.0e-3, 0.2e-3, 0.3, 2.0), Hit(0.4e-3, 1.1e-3, 0.3, 2.0)},       // motion blur
  };
  for (const Case& c : cases) {
    const cv::Mat e = cam.ExpectedSignal(c.a, c.b);
    const Moments m = Measure(e);
    const CameraRender r = cam.Render(c.a, c.b, 0, 0.0, rng);
    EXPECT_NEAR(m.sum / cam.signal_e(), 1.0, 1e-6);
    EXPECT_NEAR(r.truth.signal_e, cam.signal_e(), 1e-9 * cam.signal_e());
    EXPECT_NEAR(m.u, r.truth.u_px, 1e-3);
    EXPECT_NEAR(m.v, r.truth.v_px, 1e-3);
    // truth in metres and pixels agree through the camera model
    double u, v;
    cam.model().DetectorToPixel(r.truth.x_m, r.truth.y_m, u, v);
    EXPECT_NEAR(u, r.truth.u_px, 1e-12);
  }
}

TEST(CameraRenderer, EllipseGrowsAsOneOverCosIncidence) {
  CameraRenderer::Params p;
  p.beam_diameter_m = 0.8e-3;
  const CameraRenderer cam(p);
  const double sigma_px = p.beam_diameter_m / 4.0 / cam.model().metres_per_px();
  for (double theta : {0.0, 0.2, 0.4, 0.6, 0.8}) {
    const cv::Mat e = cam.ExpectedSignal(Hit(0.0, 0.0, theta), Hit(0.0, 0.0, theta));
    const Moments m = Measure(e);
    // pixel integration adds the box variance 1/12
    EXPECT_NEAR(std::sqrt(m.uu - 1.0 / 12.0) / sigma_px, 1.0 / std::cos(theta), 1e-3) << theta;
    EXPECT_NEAR(std::sqrt(m.vv - 1.0 / 12.0) / sigma_px, 1.0, 1e-3) << theta;
  }
  // in the plane of incidence whatever its azimuth: the tilted ellipse's covariance
  const double theta = 0.7, phi = 0.9;
  const Moments m = Measure(cam.ExpectedSignal(Hit(0, 0, theta, phi), Hit(0, 0, theta, phi)));
  const double t2 = std::pow(std::tan(theta), 2);
  EXPECT_NEAR(m.uv / (sigma_px * sigma_px), t2 * std::cos(phi) * std::sin(phi), 2e-3);
  EXPECT_NEAR((m.uu - 1.0 / 12) / (sigma_px * sigma_px), 1 + t2 * std::pow(std::cos(phi), 2), 2e-3);
}

TEST(CameraRenderer, MotionBlurSpreadsAlongTheMotion) {
  CameraRenderer::Params p;
  const CameraRenderer cam(p);
  const double mpp = cam.model().metres_per_px();
  const Moments still = Measure(cam.ExpectedSignal(Hit(0, 0), Hit(0, 0)));
  const Moments moving = Measure(cam.ExpectedSignal(Hit(-1e-3, 0), Hit(1e-3, 0)));
  const double travel_px = 2e-3 / mpp;
  // a uniform motion adds travel^2 / 12 (up to the sub-exposure discretisation)
  EXPECT_NEAR(moving.uu - still.uu, travel_px * travel_px / 12.0, 0.01 * travel_px * travel_px / 12.0);
  EXPECT_NEAR(moving.vv, still.vv, 1e-6);
  EXPECT_NEAR(moving.u, still.u, 1e-6);
}

TEST(CameraRenderer, NoiseMatchesShotReadAndBackgroundModel) {
  // statistical test, fixed seed. For every pixel of the spot window and a
  // set of background pixels, the sample mean and variance over N frames are
  // compared with the model: mean_adu = lambda / g + black,
  // var_adu = (lambda + read^2) / g^2 + 1/12 (rounding), lambda = signal +
  // ambient + dark. Tolerances: the RMS of the mean z-scores within [0.8, 1.2],
  // every |z| < 5, and the variance ratios average to 1 within 1 % (each
  // ratio's standard error is sqrt(2 / N) = 4.5 %, their mean's about 0.2 %).
  CameraRenderer::Params p;
  p.hot_pixel_fraction = 0.0;
  p.beam_power_w = 0.5e-3;  // peak well below full well
  const CameraRenderer cam(p);
  Rng rng(2026);
  const BeamHit h = Hit(0.21e-3, -0.13e-3);
  const cv::Mat expected = cam.ExpectedSignal(h, h);
  const int n_frames = 1000;
  const int w = p.camera.width_px, hgt = p.camera.height_px;
  std::vector<double> s1(w * hgt, 0.0), s2(w * hgt, 0.0);
  CameraRender r;
  for (int f = 0; f < n_frames; ++f) {
    cam.RenderInto(h, h, f, 0.0, rng, r);
    for (int i = 0; i < w * hgt; ++i) {
      const double x = r.frame.image.ptr<std::uint16_t>(0)[i];
      s1[i] += x;
      s2[i] += x * x;
    }
  }
  double z2 = 0.0, zmax = 0.0, ratio_sum = 0.0, peak_signal = 0.0;
  int n = 0;
  const double g = p.gain_e_per_adu;
  for (int i = 0; i < w * hgt; ++i) {
    const double sig = expected.ptr<double>(0)[i];
    if (sig < 1.0 && i % 97 != 0) continue;  // all spot pixels, and a sample of background ones
    peak_signal = std::max(peak_signal, sig);
    const double lam = sig + cam.background_e();
    const double mean_model = lam / g + p.black_level_adu;
    const double var_model = (lam + p.read_noise_e * p.read_noise_e) / (g * g) + 1.0 / 12.0;
    const double mean = s1[i] / n_frames;
    const double var = (s2[i] - n_frames * mean * mean) / (n_frames - 1);
    const double z = (mean - mean_model) / std::sqrt(var_model / n_frames);
    z2 += z * z;
    zmax = std::max(zmax, std::fabs(z));
    ratio_sum += var / var_model;
    ++n;
  }
  const double z_rms = std::sqrt(z2 / n), ratio = ratio_sum / n;
  std::printf("noise test: %d pixels (peak %.0f e-), %d frames: mean z rms %.3f, max |z| %.2f, var ratio %.4f\n",
              n, peak_signal, n_frames, z_rms, zmax, ratio);
  EXPECT_GT(n, 300);
  EXPECT_GT(z_rms, 0.8);
  EXPECT_LT(z_rms, 1.2);
  EXPECT_LT(zmax, 5.0);
  EXPECT_NEAR(ratio, 1.0, 0.01);
}

TEST(CameraRenderer, CamerasWithTheSameNoiseShareOneBuildOfTheBackgroundTables) {
  CameraRenderer::Params p;
  const CameraRenderer a(p);
  CameraRenderer::Params moved = p;  // noise unchanged: the beam, the exposure's split, the hot pixels
  moved.beam_power_w = 2.0 * p.beam_power_w;
  moved.hot_pixel_fraction = 0.0;
  const CameraRenderer b(moved);
  EXPECT_EQ(&a.background_table(), &b.background_table());
  // any noise field changes the distribution: its own tables, and they differ
  for (auto change : std::vector<void (*)(CameraRenderer::Params&)>{
           [](CameraRenderer::Params& q) { q.read_noise_e *= 1.5; },
           [](CameraRenderer::Params& q) { q.ambient_e_per_px_per_s *= 3.0; },
           [](CameraRenderer::Params& q) { q.black_level_adu += 7.0; }}) {
    CameraRenderer::Params q = p;
    change(q);
    const CameraRenderer c(q);
    EXPECT_NE(&a.background_table(), &c.background_table());
    EXPECT_NE(a.background_table(), c.background_table());
  }
}

TEST(CameraRenderer, RowNoiseOffsetsWholeRows) {
  // variance of row means = row_noise^2 / g^2 + 1/12 (dither) + pixel variance / width,
  // over 100 frames x 128 rows (standard error of the variance about 1.3 %): within 6 %
  CameraRenderer::Params p;
  p.hot_pixel_fraction = 0.0;
  p.row_noise_e = 10.0;
  const CameraRenderer cam(p);
  Rng rng(8);
  BeamHit off;
  double s1 = 0, s2 = 0;
  int n = 0;
  CameraRender r;
  for (int f = 0; f < 100; ++f) {
    cam.RenderInto(off, off, f, 0, rng, r);
    for (int v = 0; v < r.frame.image.rows; ++v) {
      const double m = cv::mean(r.frame.image.row(v))[0];
      s1 += m;
      s2 += m * m;
      ++n;
    }
  }
  const double var = s2 / n - (s1 / n) * (s1 / n);
  const double g = p.gain_e_per_adu;
  const double pixel_var = (cam.background_e() + p.read_noise_e * p.read_noise_e) / (g * g) + 1.0 / 12.0;
  const double model = std::pow(p.row_noise_e / g, 2) + 1.0 / 12.0 + pixel_var / p.camera.width_px;
  EXPECT_NEAR(var / model, 1.0, 0.06);
}

TEST(CameraRenderer, SaturationClipsAtFullWell) {
  CameraRenderer::Params p;
  p.beam_power_w = 0.1;  // far beyond full well
  p.read_noise_e = 0.0;
  p.gain_e_per_adu = 4.0;  // full well 10000 e- -> 2500 + 64 ADU, inside the 12-bit range
  Rng rng(3);
  {
    const CameraRenderer cam(p);
    const CameraRender r = cam.Render(Hit(0, 0), Hit(0, 0), 0, 0.0, rng);
    double mx = 0;
    cv::minMaxLoc(r.frame.image, nullptr, &mx);
    EXPECT_EQ(mx, std::floor(p.full_well_e / p.gain_e_per_adu + p.black_level_adu + 0.5));
    EXPECT_GT(r.saturated_pixels, 10);
  }
  p.gain_e_per_adu = 2.0;  // full well beyond full scale: the ADC clips
  const CameraRenderer cam(p);
  const CameraRender r = cam.Render(Hit(0, 0), Hit(0, 0), 0, 0.0, rng);
  double mx = 0;
  cv::minMaxLoc(r.frame.image, nullptr, &mx);
  EXPECT_EQ(mx, 4095.0);
  EXPECT_GT(r.saturated_pixels, 10);
}

TEST(CameraRenderer, BeamOffGivesBackgroundOnlyAndHotPixelsStandOut) {
  CameraRenderer::Params p;
  p.hot_pixel_fraction = 5e-4;  // 8 hot pixels
  const CameraRenderer cam(p);
  ASSERT_EQ(cam.hot_pixels().size(), 8u);
  Rng rng(11);
  BeamHit off;
  const CameraRender r = cam.Render(off, off, 5, 0.01, rng);
  EXPECT_FALSE(r.truth.beam_on);
  EXPECT_EQ(r.frame.index, 5);
  EXPECT_EQ(r.frame.bit_depth, 12);
  cv::Mat mask = cv::Mat::ones(r.frame.image.size(), CV_8U);
  for (int i : cam.hot_pixels()) {
    EXPECT_GT(r.frame.image.ptr<std::uint16_t>(0)[i], 300);  // ~1000 e- / 2.4
    mask.ptr<std::uint8_t>(0)[i] = 0;
  }
  double mx = 0;
  cv::minMaxLoc(r.frame.image, nullptr, &mx, nullptr, nullptr, mask);
  // 16384 background pixels stay within 6.5 sigma of the background level
  const double sd_adu = std::sqrt(cam.background_e() + p.read_noise_e * p.read_noise_e) / p.gain_e_per_adu;
  EXPECT_LT(mx, p.black_level_adu + cam.background_e() / p.gain_e_per_adu + 6.5 * sd_adu);
}

TEST(CameraRenderer, ReflectionAddsADimmerSecondSpot) {
  CameraRenderer::Params p;
  p.reflection_relative_intensity = 0.05;
  const CameraRenderer cam(p);
  const cv::Mat e = cam.ExpectedSignal(Hit(0, 0), Hit(0, 0));
  EXPECT_NEAR(cv::sum(e)[0] / cam.signal_e(), 1.05, 1e-6);
  const double du = p.reflection_offset_m[0] / cam.model().metres_per_px();
  const int u0 = static_cast<int>(std::lround(cam.model().u0_px() + du));
  const int v0 = static_cast<int>(std::lround(cam.model().v0_px()));
  // a separate local maximum: a dip between the two spots
  EXPECT_GT(e.at<double>(v0, u0), 2.0 * e.at<double>(v0, u0 - 6));
  EXPECT_GT(e.at<double>(v0, u0), e.at<double>(v0, u0 + 1));
}

TEST(CameraRenderer, SameSeedSameBytes) {
  const CameraRenderer cam(CameraRenderer::Params{});
  Rng a(99), b(99);
  const CameraRender ra = cam.Render(Hit(1e-4, 2e-4), Hit(2e-4, 2e-4), 0, 0, a);
  const CameraRender rb = cam.Render(Hit(1e-4, 2e-4), Hit(2e-4, 2e-4), 0, 0, b);
  EXPECT_EQ(cv::norm(ra.frame.image, rb.frame.image, cv::NORM_INF), 0.0);
}

// The counter generator: a window rendered on its own is byte-identical to the
// same window of the whole frame, for every noise the renderer has (shot,
// read, row noise, hot pixels inside and outside the spot, a reflection, a
// saturated core, a tilted ellipse, motion blur), for windows inside, across
// the edges and on the spot, whatever the buffer held before.
TEST(CameraRenderer, AWindowRenderedAloneIsTheSameBytesAsInTheWholeFrame) {
  struct Case {
    const char* name;
    CameraRenderer::Params p;
    BeamHit a, b;
  };
  std::vector<Case> cases;
  auto add = [&](const char* name, auto edit, BeamHit a, BeamHit b) {
    Case c{name, CameraRenderer::Params{}, a, b};
    edit(c.p);
    cases.push_back(c);
  };
  const BeamHit centre = Hit(0.11e-3, -0.07e-3);
  add("defaults", [](CameraRenderer::Params&) {}, centre, centre);
  add("no shot noise", [](CameraRenderer::Params& p) { p.shot_noise = false; }, centre, centre);
  add("no read noise", [](CameraRenderer::Params& p) { p.read_noise_e = 0.0; }, centre, centre);
  add("row noise", [](CameraRenderer::Params& p) { p.row_noise_e = 6.0; }, centre, centre);
  // 5% hot pixels: many inside the spot window as well as outside
  add("hot pixels", [](CameraRenderer::Params& p) { p.hot_pixel_fraction = 0.05; }, centre, centre);
  add("reflection", [](CameraRenderer::Params& p) { p.reflection_relative_intensity = 0.05; }, centre, centre);
  add("saturated core", [](CameraRenderer::Params& p) { p.beam_power_w = 5e-3; }, centre, centre);
  add("tilted ellipse, blur", [](CameraRenderer::Params&) {}, Hit(-0.3e-3, 0.2e-3, 0.5, 0.6),
      Hit(0.2e-3, 0.25e-3, 0.5, 0.6));
  add("fast blur, all noise", [](CameraRenderer::Params& p) {
        p.row_noise_e = 4.0;
        p.hot_pixel_fraction = 0.01;
        p.reflection_relative_intensity = 0.1;
        p.camera.width_px = 100;  // not a multiple of the 8 pixels of a background block
      }, Hit(-0.5e-3, 0.0), Hit(0.5e-3, 0.1e-3));
  const std::vector<cv::Rect> windows = {cv::Rect(60, 60, 9, 9),  cv::Rect(0, 0, 13, 7), cv::Rect(120, 121, 30, 30),
                                         cv::Rect(57, 59, 25, 25), cv::Rect(64, 63, 1, 1), cv::Rect(3, 70, 122, 2),
                                         cv::Rect(-5, -5, 140, 140)};
  int compared = 0;
  for (const Case& c : cases) {
    const CameraRenderer cam(c.p, Rng(5));
    const Rng stream = Rng(17).Split("frames");
    for (std::int64_t index : {0, 1, 4097}) {
      Rng whole_rng = stream;
      CameraRender whole;
      cam.RenderInto(c.a, c.b, index, 0.0, whole_rng, whole);
      Rng after = stream;
      EXPECT_EQ(whole_rng(), after()) << "the counter generator leaves the stream as it was";
      CameraRender part;
      cam.RenderInto(c.b, c.a, index + 1, 0.0, whole_rng, part);  // a different frame first
      for (const cv::Rect& w : windows) {
        Rng rng = stream;
        cam.RenderInto(c.a, c.b, index, 0.0, rng, part, w);
        const cv::Rect r = w & cv::Rect(0, 0, c.p.camera.width_px, c.p.camera.height_px);
        if (r.empty()) continue;  // beyond a narrower frame
        ++compared;
        EXPECT_EQ(cv::norm(part.frame.image(r), whole.frame.image(r), cv::NORM_INF), 0.0)
            << c.name << ", frame " << index << ", window " << w;
      }
    }
  }
  // every case, frame and window that meets the frame was compared
  EXPECT_GE(compared, 3 * 6 * 10);
}

// The bytes themselves, pinned: FNV-1a of the rendered pixels (and the
// saturated-pixel and sub-step counts) of 8 frames x 13 windows with the
// counter generator and 4 whole frames with the sequential one, for noises,
// spots and sizes that take every path of the per-pixel model. The hashes are
// those of the renderer before its counter path was batched and vectorised;
// they pin the generators' bytes on glibc x86-64 (std::exp, std::log of
// another libm may round differently).
TEST(CameraRenderer, FramesKeepTheirBytes) {
  struct Fnv1a {
    std::uint64_t h = 1469598103934665603ull;
    void Add(const void* p, std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) {
        h ^= static_cast<const unsigned char*>(p)[i];
        h *= 1099511628211ull;
      }
    }
  };
  struct Case {
    const char* name;
    void (*edit)(CameraRenderer::Params&);
    BeamHit a, b;
    std::uint64_t hash;
  };
  const BeamHit centre = Hit(0.11e-3, -0.07e-3);
  const BeamHit loop_a = Hit(0.031e-3, -0.022e-3), loop_b = Hit(0.033e-3, -0.022e-3);
  using P = CameraRenderer::Params;
  const std::vector<Case> cases = {
      {"defaults", [](P&) {}, centre, centre, 0x63ff8f6e6df67bc9ull},
      // the closed loop's spot (bench/optics_bench BM_CameraFrame128Loop)
      {"loop",
       [](P& p) {
         p.beam_diameter_m = 0.6e-3;
         p.beam_power_w = 0.3e-3;
       },
       loop_a, loop_b, 0x2c19db52d92f9b00ull},
      {"loop, row noise",
       [](P& p) {
         p.beam_diameter_m = 0.6e-3;
         p.beam_power_w = 0.3e-3;
         p.row_noise_e = 5.0;
       },
       loop_a, loop_b, 0xf604ad01903cf972ull},
      {"no shot noise", [](P& p) { p.shot_noise = false; }, centre, centre, 0xcbeb8b20e935d9a2ull},
      {"no read noise", [](P& p) { p.read_noise_e = 0.0; }, centre, centre, 0x7e62c91a2529482full},
      {"hot pixels", [](P& p) { p.hot_pixel_fraction = 0.05; }, centre, centre, 0x7cfeef1ca329fdf8ull},
      {"reflection", [](P& p) { p.reflection_relative_intensity = 0.05; }, centre, centre, 0x3068602bbf65024eull},
      {"saturated core", [](P& p) { p.beam_power_w = 5e-3; }, centre, centre, 0x514fdc9c15bd881dull},
      {"full scale before full well",
       [](P& p) {
         p.beam_power_w = 2e-3;
         p.full_well_e = 60000;
         p.gain_e_per_adu = 4.0;
         p.bit_depth = 10;
       },
       centre, centre, 0xb748ddf498dad076ull},
      {"fast blur, all noise",
       [](P& p) {
         p.row_noise_e = 4.0;
         p.hot_pixel_fraction = 0.01;
         p.reflection_relative_intensity = 0.1;
         p.camera.width_px = 100;
       },
       Hit(-0.5e-3, 0.0), Hit(0.5e-3, 0.1e-3), 0x2cb05f0534d2cb37ull},
      {"very fast",
       [](P& p) {
         p.beam_diameter_m = 0.6e-3;
         p.beam_power_w = 0.3e-3;
         p.hot_pixel_fraction = 0.01;
       },
       Hit(-2e-3, -1e-3), Hit(2e-3, 1.5e-3), 0xc6a76932c6bdfa28ull},
      {"at the frame's corner",
       [](P& p) {
         p.row_noise_e = 3.0;
         p.hot_pixel_fraction = 0.01;
       },
       Hit(-6.3e-3, -6.3e-3), Hit(-6.2e-3, -6.3e-3), 0xc2b1c01ed8465f00ull},
      {"odd size",
       [](P& p) {
         p.camera.width_px = 67;
         p.camera.height_px = 53;
         p.camera.field_of_view_x_m = 67 * 0.1e-3;
         p.row_noise_e = 2.0;
         p.hot_pixel_fraction = 0.02;
       },
       centre, Hit(0.3e-3, 0.1e-3), 0x6eaa2e3233dd3f38ull},
      {"threshold 0",
       [](P& p) {
         p.exact_noise_threshold_e = 0.0;
         p.hot_pixel_fraction = 0.01;
       },
       centre, centre, 0xea0703092a73efbcull},
      {"beam off", [](P&) {}, BeamHit{}, BeamHit{}, 0xe4bf4f726c8881e4ull},
  };
  const std::vector<cv::Rect> windows = {cv::Rect(),
                                         cv::Rect(52, 52, 25, 25),
                                         cv::Rect(60, 60, 9, 9),
                                         cv::Rect(0, 0, 13, 7),
                                         cv::Rect(120, 121, 30, 30),
                                         cv::Rect(57, 59, 25, 25),
                                         cv::Rect(64, 63, 1, 1),
                                         cv::Rect(3, 70, 122, 2),
                                         cv::Rect(-5, -5, 140, 140),
                                         cv::Rect(0, 0, 25, 25),
                                         cv::Rect(103, 103, 25, 25),
                                         cv::Rect(7, 9, 17, 30),
                                         cv::Rect(61, 55, 8, 20)};
  for (const Case& c : cases) {
    CameraRenderer::Params p;
    c.edit(p);
    Fnv1a hash;
    const CameraRenderer cam(p, Rng(5));
    const Rng stream = Rng(17).Split("frames");
    const cv::Rect frame(0, 0, p.camera.width_px, p.camera.height_px);
    for (std::int64_t index : std::vector<std::int64_t>{0, 1, 2, 3, 7, 100, 4097, 123456789012}) {
      for (const cv::Rect& w : windows) {
        Rng rng = stream;
        CameraRender out;
        cam.RenderInto(c.a, c.b, index, 0.0, rng, out, w);
        const cv::Rect r = (w.empty() ? frame : w) & frame;
        for (int y = r.y; y < r.y + r.height; ++y) hash.Add(out.frame.image.ptr<std::uint16_t>(y) + r.x, 2 * r.width);
        hash.Add(&out.saturated_pixels, sizeof(int));
        hash.Add(&out.substeps, sizeof(int));
      }
    }
    p.noise_generator = "sequential";
    const CameraRenderer seq(p, Rng(5));
    Rng rng(23);
    for (int k = 0; k < 4; ++k) {
      CameraRender out;
      seq.RenderInto(c.a, c.b, k, 0.0, rng, out);
      hash.Add(out.frame.image.data, out.frame.image.total() * 2);
      hash.Add(&out.saturated_pixels, sizeof(int));
      hash.Add(&out.substeps, sizeof(int));
    }
    EXPECT_EQ(hash.h, c.hash) << c.name << ": 0x" << std::hex << hash.h;
  }
}

TEST(CameraRenderer, CounterFramesDifferByIndexAndSequentialKeepsTheStreamOfBefore) {
  const CameraRenderer cam(CameraRenderer::Params{});
  Rng rng(3);
  const CameraRender a = cam.Render(Hit(0, 0), Hit(0, 0), 0, 0, rng);
  const CameraRender b = cam.Render(Hit(0, 0), Hit(0, 0), 1, 0, rng);
  EXPECT_GT(cv::norm(a.frame.image, b.frame.image, cv::NORM_L1), 1000.0);
  // the sequential generator advances the stream: the same index twice differs
  CameraRenderer::Params p;
  p.noise_generator = "sequential";
  const CameraRenderer seq(p);
  const CameraRender c = seq.Render(Hit(0, 0), Hit(0, 0), 0, 0, rng);
  const CameraRender d = seq.Render(Hit(0, 0), Hit(0, 0), 0, 0, rng);
  EXPECT_GT(cv::norm(c.frame.image, d.frame.image, cv::NORM_L1), 1000.0);
  CameraRender e;
  EXPECT_THROW(seq.RenderInto(Hit(0, 0), Hit(0, 0), 0, 0, rng, e, cv::Rect(0, 0, 8, 8)), std::logic_error);
}

TEST(CameraRenderer, RenderIntoDoesNotOverwriteAFrameSomeoneHolds) {
  const CameraRenderer cam(CameraRenderer::Params{});
  Rng rng(1);
  CameraRender r;
  cam.RenderInto(Hit(0, 0), Hit(0, 0), 0, 0, rng, r);
  const cv::Mat kept = r.frame.image;  // shared
  const cv::Mat copy = kept.clone();
  cam.RenderInto(Hit(1e-3, 0), Hit(1e-3, 0), 1, 0, rng, r);
  EXPECT_EQ(cv::norm(kept, copy, cv::NORM_INF), 0.0);
}

TEST(CameraRenderer, BadConfigurationNamesTheKey) {
  auto expect = [](const char* yaml, const char* key) {
    CameraRenderer::Params p;
    try {
      LoadParams(YAML::Load(yaml), "scn.yaml: camera_renderer", p);
      ADD_FAILURE() << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect("camera: {width_px: 0}", "width_px");
  expect("exposure_s: -1e-3", "exposure_s");
  expect("exposure_s: 2e-3", "exposure_s");
  expect("bit_depth: 20", "bit_depth");
  expect("gain_e_per_adu: 0", "gain_e_per_adu");
  expect("quantum_efficiency: 1.5", "quantum_efficiency");
  expect("exposure: 1e-3", "exposure");
  expect("noise_generator: xoshiro", "noise_generator");
  expect("readout: partial", "readout");
  expect("roi_row_time_s: 0", "roi_row_time_s");
}

}  // namespace
}  // namespace beamguide::sim
