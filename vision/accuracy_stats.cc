#include "beamguide/vision/accuracy_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "beamguide/common/errors.h"

namespace beamguide::vision {

AccuracyStats::AccuracyStats(double gross_error_px) : gross_error_px_(gross_error_px) {
  RequirePositive(gross_error_px, "accuracy_stats.gross_error_px");
}

void AccuracyStats::Add(const SpotMeasurement& m, const SpotTruth& truth, double elapsed_us,
                        double crlb_sd_u_px, double crlb_sd_v_px) {
  ++frames_;
  sum_us_ += elapsed_us;
  max_us_ = std::max(max_us_, elapsed_us);
  const bool has_spot = truth.beam_on && truth.on_active_area;
  if (has_spot) ++with_spot_;
  if (!m.found()) return;
  if (!has_spot) {
    ++false_;
    return;
  }
  const double du = m.u_px - truth.u_px, dv = m.v_px - truth.v_px;
  if (!(std::hypot(du, dv) <= gross_error_px_)) {
    ++false_;
    ++wrong_;
    return;
  }
  ++detected_;
  su_ += du;
  sv_ += dv;
  suu_ += du * du;
  svv_ += dv * dv;
  if (crlb_sd_u_px > 0.0 && crlb_sd_v_px > 0.0) {
    crlb_uu_ += crlb_sd_u_px * crlb_sd_u_px;
    crlb_vv_ += crlb_sd_v_px * crlb_sd_v_px;
    ++crlb_n_;
  }
}

AccuracyStats::Summary AccuracyStats::summary() const {
  Summary s;
  s.frames = frames_;
  s.with_spot = with_spot_;
  s.detected = detected_;
  s.false_detections = false_;
  s.wrong_spot = wrong_;
  s.detection_rate = with_spot_ > 0 ? double(detected_) / double(with_spot_) : 0.0;
  if (detected_ > 0) {
    const double n = double(detected_);
    s.bias_u_px = su_ / n;
    s.bias_v_px = sv_ / n;
    s.rmse_u_px = std::sqrt(suu_ / n);
    s.rmse_v_px = std::sqrt(svv_ / n);
    s.rmse_px = std::sqrt(0.5 * (suu_ + svv_) / n);
  }
  if (crlb_n_ > 0) {
    s.crlb_u_px = std::sqrt(crlb_uu_ / double(crlb_n_));
    s.crlb_v_px = std::sqrt(crlb_vv_ / double(crlb_n_));
    const double c = std::sqrt(0.5 * (crlb_uu_ + crlb_vv_) / double(crlb_n_));
    s.rmse_over_crlb = c > 0.0 ? s.rmse_px / c : 0.0;
  }
  s.mean_us = frames_ > 0 ? sum_us_ / double(frames_) : 0.0;
  s.max_us = max_us_;
  return s;
}

std::string AccuracyStats::Summary::ToString() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "frames %lld, with spot %lld, detected %lld (%.3f), false %lld (wrong spot %lld), "
                "bias (%.4f, %.4f) px, rmse %.4f px (u %.4f, v %.4f), crlb %.4f px, rmse/crlb %.3f, "
                "%.2f us/frame (max %.2f)",
                static_cast<long long>(frames), static_cast<long long>(with_spot),
                static_cast<long long>(detected), detection_rate, static_cast<long long>(false_detections),
                static_cast<long long>(wrong_spot), bias_u_px, bias_v_px, rmse_px, rmse_u_px, rmse_v_px,
                std::sqrt(0.5 * (crlb_u_px * crlb_u_px + crlb_v_px * crlb_v_px)), rmse_over_crlb, mean_us,
                max_us);
  return buf;
}

}  // namespace beamguide::vision
