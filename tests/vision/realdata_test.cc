// Real camera frames from data/samples/realdata (no sub-pixel truth, DESIGN.md
// section 8): nothing crashes on any file with any detector, default or scaled
// configuration; and the detectors that claim a spot find the same spot, their
// centres agreeing with each other and with an ISO 11146 second-moment centroid.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "beamguide/vision/spot_detector.h"

namespace beamguide::vision {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> AllFiles() {
  std::vector<fs::path> out;
  const fs::path root = fs::path(BEAMGUIDE_SAMPLES_DIR) / "realdata";
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() == ".png") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

ImageFrame Load(const fs::path& p) {
  ImageFrame f;
  f.image = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
  f.bit_depth = 8;
  return f;
}

// ISO 11146 style centroid: background from the median of the outer 5% frame
// margin, first and second moments iterated over a square of +-3 beam radii
// (radius = 2 sigma) around the current centre.
struct IsoCentroid {
  double u = 0.0, v = 0.0, sigma = 0.0, peak_excess = 0.0, background = 0.0;
};

IsoCentroid Iso11146(const cv::Mat& img, double start_u = -1.0, double start_v = -1.0) {
  std::vector<double> border;
  const int mx = std::max(1, img.cols / 20), my = std::max(1, img.rows / 20);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      if (x < mx || y < my || x >= img.cols - mx || y >= img.rows - my) border.push_back(img.at<std::uint8_t>(y, x));
    }
  }
  std::nth_element(border.begin(), border.begin() + long(border.size() / 2), border.end());
  IsoCentroid c;
  c.background = border[border.size() / 2];
  // the peak of a 5x5 box blur; the size from the area above half of it
  // (a Gaussian's half-maximum area is 2 pi ln2 sigma^2)
  cv::Mat blurred;
  cv::blur(img, blurred, cv::Size(5, 5));
  cv::Point at;
  double mxv = 0.0;
  cv::minMaxLoc(blurred, nullptr, &mxv, nullptr, &at);
  c.peak_excess = mxv - c.background;
  const double half_level = c.background + 0.5 * c.peak_excess;
  const double area = cv::countNonZero(blurred > half_level);
  c.sigma = std::max(1.0, std::sqrt(area / (2.0 * M_PI * std::log(2.0))));
  c.u = start_u >= 0.0 ? start_u : at.x;
  c.v = start_v >= 0.0 ? start_v : at.y;
  // ISO 11146: first moments over +-3 beam radii (radius 2 sigma), iterated
  const double half = 6.0 * c.sigma;
  for (int it = 0; it < 10; ++it) {
    double s = 0, su = 0, sv = 0;
    for (int y = std::max(0, int(c.v - half)); y <= std::min(img.rows - 1, int(c.v + half)); ++y) {
      for (int x = std::max(0, int(c.u - half)); x <= std::min(img.cols - 1, int(c.u + half)); ++x) {
        const double a = img.at<std::uint8_t>(y, x) - c.background;
        s += a;
        su += a * x;
        sv += a * y;
      }
    }
    if (!(s > 0)) break;
    c.u = su / s;
    c.v = sv / s;
  }
  return c;
}

// Detector configuration scaled to a spot of sigma s (real beams are 5-60 px).
YAML::Node Scaled(const std::string& name, double s) {
  YAML::Node n;
  n["window_half_px"] = std::clamp(int(std::ceil(2.5 * s)), 3, 200);
  if (name == "gauss-mle") {
    n["sigma_px"] = std::min(s, 50.0);
    n["fit_sigma"] = true;
  }
  if (name == "correlation") {
    n["template_sigma_px"] = std::min(s, 50.0);
    n["search_half_px"] = std::min(50, int(std::ceil(0.5 * s)) + 3);
  }
  if (name == "iwcog") n["weight_sigma_px"] = s;
  return n;
}

TEST(RealData, NothingCrashes) {
  const auto files = AllFiles();
  ASSERT_GE(files.size(), 50u) << "realdata missing under " << BEAMGUIDE_SAMPLES_DIR;
  const CameraModel camera{CameraModel::Params{}};
  for (const fs::path& p : files) {
    const ImageFrame f = Load(p);
    ASSERT_FALSE(f.image.empty()) << p;
    for (const auto& name : SpotDetectorNames()) {
      auto det = MakeSpotDetector(name, camera);
      EXPECT_NO_THROW(det->Detect(f)) << name << " " << p;
      // the 8-bit frame as a 16-bit one (x 16: a 12-bit camera) must not crash either
      ImageFrame f16 = f;
      f.image.convertTo(f16.image, CV_16U, 16.0);
      f16.bit_depth = 12;
      EXPECT_NO_THROW(det->Detect(f16)) << name << " " << p;
    }
  }
}

TEST(RealData, DetectorsAgree) {
  const CameraModel camera{CameraModel::Params{}};
  int frames_with_claims = 0, claims = 0, iso_agree = 0;
  double worst = 0.0, worst_iso = 0.0;
  std::string worst_what;
  for (const fs::path& p : AllFiles()) {
    const ImageFrame f = Load(p);
    const IsoCentroid iso = Iso11146(f.image);
    std::vector<std::pair<std::string, SpotMeasurement>> found;
    std::string line;
    for (const auto& name : SpotDetectorNames()) {
      if (name == "iso11146") continue;  // scales itself; the test below holds it to the reference
      auto det = MakeSpotDetector(name, Scaled(name, iso.sigma), camera);
      const SpotMeasurement m = det->Detect(f);
      char buf[96];
      std::snprintf(buf, sizeof buf, " %s:%s(%.1f,%.1f)", name.c_str(), ToString(m.status), m.u_px, m.v_px);
      line += buf;
      if (m.found()) found.emplace_back(name, m);
    }
    std::printf("%s/%s iso (%.1f,%.1f) sigma %.1f:%s\n", p.parent_path().filename().c_str(), p.filename().c_str(),
                iso.u, iso.v, iso.sigma, line.c_str());
    if (found.empty()) continue;
    ++frames_with_claims;
    claims += int(found.size());
    // the reference: the per-axis median of the claimed centres
    std::vector<double> us, vs;
    for (const auto& [n, m] : found) {
      us.push_back(m.u_px);
      vs.push_back(m.v_px);
    }
    std::nth_element(us.begin(), us.begin() + long(us.size() / 2), us.end());
    std::nth_element(vs.begin(), vs.begin() + long(vs.size() / 2), vs.end());
    const double mu = us[us.size() / 2], mv = vs[vs.size() / 2];
    // Tolerance: these beams are not Gaussian (rings, flat tops, fringes, a
    // tilted background), so the estimators weight the profile differently:
    // binary moments and vpDot2 see only the part above their threshold.
    // Allowed: 0.2 sigma + 2 px (the worst distance / tolerance is printed below).
    const double tol = 0.2 * iso.sigma + 2.0;
    for (const auto& [n, m] : found) {
      const double d = std::hypot(m.u_px - mu, m.v_px - mv);
      EXPECT_LE(d, tol) << n << " on " << p << ": (" << m.u_px << ", " << m.v_px << ") vs median (" << mu << ", "
                        << mv << "), sigma " << iso.sigma;
      if (d / tol > worst) {
        worst = d / tol;
        worst_what = n + " on " + p.parent_path().filename().string() + "/" + p.filename().string();
      }
    }
    // the ISO 11146 centroid started from the median (from the blurred peak it
    // can lock onto fixed-pattern structure in a dim frame)
    const IsoCentroid ref = Iso11146(f.image, mu, mv);
    const double di = std::hypot(mu - ref.u, mv - ref.v);
    if (di <= tol) ++iso_agree;
    else std::printf("  ISO 11146 centroid (%.1f, %.1f) off the median by %.1f px\n", ref.u, ref.v, di);
    worst_iso = std::max(worst_iso, di / tol);
  }
  std::printf("frames with claims %d, claims %d; worst distance / tolerance %.2f (%s); median vs ISO 11146 "
              "centroid at most %.2f of the tolerance\n",
              frames_with_claims, claims, worst, worst_what.c_str(), worst_iso);
  EXPECT_GE(frames_with_claims, 50);
  // the ISO centroid integrates +-6 sigma of background: a few dim frames with
  // fixed-pattern structure pull it away; the rest must agree
  std::printf("ISO 11146 agrees on %d of %d frames\n", iso_agree, frames_with_claims);
  EXPECT_GE(iso_agree, frames_with_claims - 4);
}

// An independent ISO 11146 reference (not vision/beam_moments.h), after
// ISO 11146-3's approximation method as beam profilers apply it: background
// mean and noise from the frame's outer 5% margin, pixels counted above mean
// + 3 noise, centre and second moments over +-1.5 D4sigma (three diameters
// wide) iterated from the brightest 9x9-blurred pixel.
struct IsoReference {
  double u = 0.0, v = 0.0, d4sigma = 0.0;
};

IsoReference IndependentIso(const cv::Mat& img) {
  double s0 = 0, s1 = 0, s2 = 0;
  const int mx = std::max(1, img.cols / 20), my = std::max(1, img.rows / 20);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      if (x < mx || y < my || x >= img.cols - mx || y >= img.rows - my) {
        const double a = img.at<std::uint8_t>(y, x);
        s0 += 1;
        s1 += a;
        s2 += a * a;
      }
    }
  }
  const double mean = s1 / s0, sd = std::sqrt(std::max(0.0, s2 / s0 - mean * mean));
  const double floor = mean + 3.0 * sd;
  cv::Mat blurred;
  cv::blur(img, blurred, cv::Size(9, 9));
  cv::Point at;
  cv::minMaxLoc(blurred, nullptr, nullptr, nullptr, &at);
  IsoReference r{double(at.x), double(at.y), 0.0};
  double du = std::min(img.cols, img.rows) / 3.0, dv = du;  // start: the area is the frame
  for (int it = 0; it < 50; ++it) {
    const int x0 = std::max(0, int(r.u - 1.5 * du)), x1 = std::min(img.cols - 1, int(r.u + 1.5 * du));
    const int y0 = std::max(0, int(r.v - 1.5 * dv)), y1 = std::min(img.rows - 1, int(r.v + 1.5 * dv));
    double s = 0, su = 0, sv = 0, suu = 0, svv = 0;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double a = std::max(0.0, img.at<std::uint8_t>(y, x) - floor);
        s += a;
        su += a * x;
        sv += a * y;
        suu += a * x * x;
        svv += a * y * y;
      }
    }
    if (!(s > 0)) break;
    r.u = su / s;
    r.v = sv / s;
    du = 4.0 * std::sqrt(std::max(0.25, suu / s - r.u * r.u));
    dv = 4.0 * std::sqrt(std::max(0.25, svv / s - r.v * r.v));
  }
  r.d4sigma = std::sqrt(du * dv);
  return r;
}

// With default parameters, each of cog, gauss-mle, blob, vpdot2 and iso11146
// finds the spot in at least 95% of the real frames and agrees with the
// independent ISO 11146 centroid within max(1 px, 5% of its D4sigma diameter)
// on every frame where it reports one.
TEST(RealData, DefaultsFindTheSpotAndAgreeWithIso11146) {
  const CameraModel camera{CameraModel::Params{}};
  const auto files = AllFiles();
  ASSERT_GE(files.size(), 50u);
  for (const std::string name : {"cog", "gauss-mle", "blob", "vpdot2", "iso11146"}) {
    int found = 0;
    double worst = 0.0;
    for (const fs::path& p : files) {
      const ImageFrame f = Load(p);
      const IsoReference ref = IndependentIso(f.image);
      auto det = MakeSpotDetector(name, camera);  // a new detector: every frame is an acquisition
      const SpotMeasurement m = det->Detect(f);
      const std::string what = name + " on " + p.parent_path().filename().string() + "/" + p.filename().string();
      if (!m.found()) {
        std::printf("  %s: %s\n", what.c_str(), ToString(m.status));
        continue;
      }
      ++found;
      const double tol = std::max(1.0, 0.05 * ref.d4sigma);
      const double d = std::hypot(m.u_px - ref.u, m.v_px - ref.v);
      EXPECT_LE(d, tol) << what << ": (" << m.u_px << ", " << m.v_px << ") vs ISO (" << ref.u << ", " << ref.v
                        << "), D4sigma " << ref.d4sigma;
      worst = std::max(worst, d / tol);
    }
    std::printf("%s: found in %d of %zu frames; worst distance to ISO 11146 %.2f of the tolerance\n", name.c_str(),
                found, files.size(), worst);
    EXPECT_GE(found, static_cast<int>(std::ceil(0.95 * double(files.size())))) << name;
  }
}

}  // namespace
}  // namespace beamguide::vision
