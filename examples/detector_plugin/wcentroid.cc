// "wcentroid": a thresholded, background-subtracted weighted centroid, as a
// researcher might write one outside beamguide and load it as a plugin.
//
// 1. Background and noise from the frame's outer ring of `border_px` pixels:
//    their median, and 1.4826 x their median absolute deviation (a spot that
//    reaches the border is reported on the border anyway).
// 2. The peak: the largest 3x3 sum less its two brightest pixels (a hot pixel
//    or a hot pair does not make a spot). No spot unless the mean of the other
//    seven stands `detect_snr` noise levels above background (only pixels
//    half as far above it are tried as centres).
// 3. The centre: pixels of a (2 window_half_px + 1)^2 window around the peak,
//    weighted by how far they stand above background + threshold_sigma noise
//    levels (a symmetric spot stays unbiased; the noise floor adds nothing);
//    a pixel whose four neighbours all stay below that level is a hot pixel
//    and weighs nothing. Twice, the second window centred on the first estimate.
// 4. Covariance by propagating each pixel's shot and read noise through the
//    centroid; signal in photo-electrons through gain_e_per_adu.
#include <beamguide/common/config_reader.h>
#include <beamguide/common/errors.h>
#include <beamguide/vision/detector_plugin.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace {

using beamguide::vision::CameraModel;
using beamguide::vision::ImageFrame;
using beamguide::vision::SpotMeasurement;
using beamguide::vision::SpotStatus;

struct Params {
  int window_half_px = 6;
  int border_px = 2;
  double threshold_sigma = 2.0;
  double detect_snr = 6.0;
  // the host's camera calibration (bench and the closed loop pass these)
  double gain_e_per_adu = 1.0;
  double offset_adu = 0.0;
  double read_noise_e = 0.0;

  template <class V>
  void VisitFields(V& v) {
    v("window_half_px", window_half_px);
    v("border_px", border_px);
    v("threshold_sigma", threshold_sigma);
    v("detect_snr", detect_snr);
    v("gain_e_per_adu", gain_e_per_adu);
    v("offset_adu", offset_adu);
    v("read_noise_e", read_noise_e);
  }
  void Validate() const {
    if (window_half_px < 1 || window_half_px > 64) throw beamguide::ConfigError("window_half_px must be in [1, 64]");
    if (border_px < 1 || border_px > 16) throw beamguide::ConfigError("border_px must be in [1, 16]");
    beamguide::RequireNonNegative(threshold_sigma, "threshold_sigma");
    beamguide::RequirePositive(detect_snr, "detect_snr");
    beamguide::RequirePositive(gain_e_per_adu, "gain_e_per_adu");
    beamguide::RequireNonNegative(read_noise_e, "read_noise_e");
  }
};

double Median(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// true when none of the pixel's four neighbours (inside the image) exceeds `level`
bool Isolated(const cv::Mat& img, int u, int v, double level) {
  const int w = img.cols, h = img.rows;
  return !((u > 0 && img.at<double>(v, u - 1) > level) || (u + 1 < w && img.at<double>(v, u + 1) > level) ||
           (v > 0 && img.at<double>(v - 1, u) > level) || (v + 1 < h && img.at<double>(v + 1, u) > level));
}

class WeightedCentroid final : public beamguide::vision::SpotDetector {
 public:
  WeightedCentroid(const Params& params, const CameraModel& camera) : p_(params), camera_(camera) {}

  SpotMeasurement Detect(const ImageFrame& frame) override {
    const cv::Mat& raw = frame.image;
    if (raw.empty() || raw.channels() != 1 || (raw.depth() != CV_8U && raw.depth() != CV_16U)) {
      throw beamguide::InputError("wcentroid: expected a non-empty CV_8UC1 or CV_16UC1 frame");
    }
    cv::Mat img;
    raw.convertTo(img, CV_64F);
    SpotMeasurement m;
    const int w = img.cols, h = img.rows, b = p_.border_px;
    if (w < 2 * b + 3 || h < 2 * b + 3) return m;

    // 1. background and noise from the outer ring
    std::vector<double> ring;
    for (int v = 0; v < h; ++v) {
      const double* row = img.ptr<double>(v);
      for (int u = 0; u < w; ++u) {
        if (v < b || v >= h - b || u < b || u >= w - b) ring.push_back(row[u]);
      }
    }
    const double bg = Median(ring);
    for (double& x : ring) x = std::fabs(x - bg);
    const double read_adu = p_.read_noise_e / p_.gain_e_per_adu;
    const double noise = std::max({1.4826 * Median(ring), read_adu, 0.5});

    // 2. the peak: the largest 3x3 sum without its two brightest pixels
    double best = -1.0;
    int pu = 0, pv = 0;
    const double candidate_adu = bg + 0.5 * p_.detect_snr * noise;
    for (int v = 1; v + 1 < h; ++v) {
      const double* centre = img.ptr<double>(v);
      for (int u = 1; u + 1 < w; ++u) {
        if (centre[u] <= candidate_adu) continue;  // only bright pixels can centre a spot
        double s = 0.0, top1 = -1e300, top2 = -1e300;
        for (int dv = -1; dv <= 1; ++dv) {
          const double* row = img.ptr<double>(v + dv);
          for (int du = -1; du <= 1; ++du) {
            const double x = row[u + du];
            s += x;
            if (x > top1) {
              top2 = top1;
              top1 = x;
            } else if (x > top2) {
              top2 = x;
            }
          }
        }
        s -= top1 + top2;
        if (s > best) {
          best = s;
          pu = u;
          pv = v;
        }
      }
    }
    if (best / 7.0 - bg < p_.detect_snr * noise) return m;

    // 3. two passes of the thresholded weighted centroid
    const double floor_adu = bg + p_.threshold_sigma * noise;
    double cu = pu, cv_ = pv;
    bool clipped = false, saturated = false;
    double sum_w = 0, su = 0, sv = 0, excess = 0;
    const double full_scale = std::ldexp(1.0, frame.bit_depth) - 1.0;
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    for (int pass = 0; pass < 2; ++pass) {
      const int ou = static_cast<int>(std::lround(cu)), ov = static_cast<int>(std::lround(cv_));
      x0 = ou - p_.window_half_px, x1 = ou + p_.window_half_px;
      y0 = ov - p_.window_half_px, y1 = ov + p_.window_half_px;
      clipped = x0 < 0 || y0 < 0 || x1 >= w || y1 >= h;
      x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, w - 1), y1 = std::min(y1, h - 1);
      sum_w = su = sv = excess = 0;
      saturated = false;
      for (int v = y0; v <= y1; ++v) {
        const double* row = img.ptr<double>(v);
        for (int u = x0; u <= x1; ++u) {
          saturated |= row[u] >= full_scale;
          excess += row[u] - bg;
          const double wt = row[u] - floor_adu;
          if (wt <= 0.0 || Isolated(img, u, v, floor_adu)) continue;
          sum_w += wt, su += wt * u, sv += wt * v;
        }
      }
      if (!(sum_w > 0.0)) return m;
      cu = su / sum_w, cv_ = sv / sum_w;
    }

    // 4. covariance, size and signal
    double var_uu = 0, var_uv = 0, var_vv = 0, m2 = 0, var_sum = 0;
    for (int v = y0; v <= y1; ++v) {
      const double* row = img.ptr<double>(v);
      for (int u = x0; u <= x1; ++u) {
        const double var = std::max(row[u] - bg, 0.0) / p_.gain_e_per_adu + noise * noise;
        var_sum += var;
        if (row[u] - floor_adu <= 0.0 || Isolated(img, u, v, floor_adu)) continue;
        const double du = u - cu, dv = v - cv_;
        var_uu += du * du * var, var_uv += du * dv * var, var_vv += dv * dv * var;
        m2 += (row[u] - floor_adu) * (du * du + dv * dv);
      }
    }
    m.status = clipped ? SpotStatus::kOnBorder : saturated ? SpotStatus::kSaturated : SpotStatus::kFound;
    m.u_px = cu;
    m.v_px = cv_;
    m.cov_uu_px2 = var_uu / (sum_w * sum_w);
    m.cov_uv_px2 = var_uv / (sum_w * sum_w);
    m.cov_vv_px2 = var_vv / (sum_w * sum_w);
    m.signal = excess * p_.gain_e_per_adu;
    m.sigma_px = std::sqrt(0.5 * m2 / sum_w);
    m.snr = excess / std::sqrt(std::max(var_sum, 1e-12));
    camera_.PixelToDetector(m.u_px, m.v_px, m.x_m, m.y_m);
    const double mpp = camera_.metres_per_px();
    m.cov_xx_m2 = m.cov_uu_px2 * mpp * mpp;
    m.cov_xy_m2 = m.cov_uv_px2 * mpp * mpp;
    m.cov_yy_m2 = m.cov_vv_px2 * mpp * mpp;
    return m;
  }
  void Reset() override {}  // no tracking state
  std::string name() const override { return "wcentroid"; }

 private:
  Params p_;
  CameraModel camera_;
};

void RegisterDetectors(beamguide::vision::DetectorRegistrar& registrar) {
  registrar.Add("wcentroid", [](const YAML::Node& config, const CameraModel& camera) {
    Params params;
    beamguide::LoadParams(config, "detector 'wcentroid'", params);  // an unknown key is a ConfigError
    return std::make_unique<WeightedCentroid>(params, camera);
  });
}

}  // namespace

BEAMGUIDE_DETECTOR_PLUGIN(RegisterDetectors)
