// Incremental joint encoder with a finite number of counts per revolution.
//
// The paper's joint 2 had 512 counts per revolution (0.70 deg a count); joint 1
// had none in endpoint mode. Count(angle) floors the angle onto the count grid,
// as a real quadrature counter does; Angle(count) returns the centre of that
// count's interval, which halves the worst-case quantisation error (to
// pi / counts_per_rev).
#pragma once

#include <cmath>
#include <cstdint>

#include "common/errors.h"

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
  double rad_per_count() const { return rad_per_count_; }
  int counts_per_rev() const { return params_.counts_per_rev; }

 private:
  Params params_;
  double rad_per_count_;
};

}  // namespace beamguide::control
