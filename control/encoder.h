// Incremental joint encoder with a finite number of counts per revolution.
//
// The paper's joint 2 had 512 counts per revolution (0.70 deg a count); joint 1
// had none in endpoint mode. Count(angle) floors the angle onto the count grid,
// as a real quadrature counter does; Angle(count) returns the centre of that
// count's interval, which halves the worst-case quantisation error (to
// pi / counts_per_rev).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "beamguide/common/errors.h"

namespace beamguide::control {

class Encoder {
 public:
  struct Params {
    int counts_per_rev = 512;
    double zero_offset_rad = 0.0;  // reading of the true zero (mounting error)

    template <class V>
    void VisitFields(V& v) {
      v("counts_per_rev", counts_per_rev);
      v.Angle("zero_offset_deg", zero_offset_rad);
    }
    void Validate() const {
      if (counts_per_rev < 4) {
        throw ConfigError("encoder.counts_per_rev must be >= 4 (got " + std::to_string(counts_per_rev) + ")");
      }
      RequireFinite(zero_offset_rad, "encoder.zero_offset_deg");
    }
  };

  explicit Encoder(const Params& params) : params_(params) {
    params_.Validate();
    rad_per_count_ = 2.0 * 3.14159265358979323846 / params_.counts_per_rev;
  }

  std::int64_t Count(double angle_rad) const {
    return static_cast<std::int64_t>(std::floor((angle_rad + params_.zero_offset_rad) / rad_per_count_));
  }
  double Angle(std::int64_t count) const { return (static_cast<double>(count) + 0.5) * rad_per_count_; }
  // The reading at the lower edge of a count's interval.
  double LowerEdge(std::int64_t count) const { return static_cast<double>(count) * rad_per_count_; }
  double rad_per_count() const { return rad_per_count_; }
  int counts_per_rev() const { return params_.counts_per_rev; }

 private:
  Params params_;
  double rad_per_count_;
};

// A coarse encoder read between its edges. The angle is known exactly at the
// moment the count changes (the shaft is on the edge between the two counts);
// between edges it is dead-reckoned with the joint speed (the speed reference
// where there is no tachometer) and kept inside the current count's interval.
// The error is then a fraction of a count instead of up to half a count (the
// paper's 512 counts: 0.35 deg, 4.6 mm at the tip of the 0.75 m link).
class EncoderInterpolator {
 public:
  explicit EncoderInterpolator(const Encoder& encoder) : encoder_(encoder) {}

  // Starts at the centre of `count` (nothing better is known yet).
  void Reset(std::int64_t count) {
    count_ = count;
    angle_rad_ = encoder_.Angle(count);
  }
  // speed_rad_s: the joint speed over the last dt_s.
  double Update(std::int64_t count, double speed_rad_s, double dt_s) {
    if (count != count_) {
      // crossed into `count` (after a skip: from the side it came from)
      angle_rad_ = count > count_ ? encoder_.LowerEdge(count) : encoder_.LowerEdge(count + 1);
      count_ = count;
    } else {
      angle_rad_ += speed_rad_s * dt_s;
    }
    angle_rad_ = std::clamp(angle_rad_, encoder_.LowerEdge(count_), encoder_.LowerEdge(count_ + 1));
    return angle_rad_;
  }
  double angle_rad() const { return angle_rad_; }

 private:
  Encoder encoder_;
  std::int64_t count_ = 0;
  double angle_rad_ = 0.0;
};

}  // namespace beamguide::control
