#include "beamguide/control/self_test.h"

#include <cmath>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::control {

void SelfTest::Params::Validate() const {
  const std::string k = "controller.self_test.";
  RequireNonNegative(start_s, k + "start_s");
  RequireFinite(speed_m_per_s, k + "speed_m_per_s");
  RequirePositive(duration_s, k + "duration_s");
  RequirePositive(check_window_s, k + "check_window_s");
  if (!(window_s >= check_window_s)) {
    throw ConfigError(k + "window_s must be at least check_window_s (got " + FormatValue(window_s) + " and " +
                      FormatValue(check_window_s) + ")");
  }
  if (box_ticks < 1) throw ConfigError(k + "box_ticks must be >= 1 (got " + std::to_string(box_ticks) + ")");
  RequireNonNegative(min_swing_m, k + "min_swing_m");
  RequireInRange(max_damping, 0.0, 1.0, k + "max_damping");
  RequireNonNegative(max_disagreement, k + "max_disagreement");
  RequirePositive(min_hz, k + "min_hz");
  if (!(max_hz > min_hz)) throw ConfigError(k + "max_hz must be above min_hz");
  RequireFinite(map_a, k + "map_a");
  RequirePositive(map_b, k + "map_b");
  RequireFinite(map_c, k + "map_c");
}

SelfTest::SelfTest(const Params& params, double period_s)
    : p_((params.Validate(), params)),
      box_s_(params.box_ticks * period_s),
      window_start_s_(params.start_s + 2.0 * params.duration_s),
      end_s_(window_start_s_ + params.window_s) {
  RequirePositive(period_s, "control period_s");
}

bool SelfTest::Tick(double time_s, bool valid, const Eigen::Vector2d& offset_T_m, double theta2_rad) {
  if (!p_.enabled || over_ || time_s < window_start_s_) return false;
  if (!valid) cut_ = true;  // the free ringing was not seen whole
  box_sum_ += offset_T_m;
  if (++in_box_ == p_.box_ticks) {
    const Eigen::Vector2d mean = box_sum_ / static_cast<double>(in_box_);
    in_box_ = 0;
    box_sum_.setZero();
    const double z = mean.y();
    if (boxes_ == 0) {
      cos_theta2_ = std::cos(theta2_rad);
      y_min_ = y_max_ = z;
      x_min_ = x_max_ = mean.x();
    } else {
      y_min_ = std::fmin(y_min_, z);
      y_max_ = std::fmax(y_max_, z);
      x_min_ = std::fmin(x_min_, mean.x());
      x_max_ = std::fmax(x_max_, mean.x());
    }
    if (boxes_ >= 2) fit_sums_.Add(z, z1_, z2_);
    z2_ = z1_;
    z1_ = z;
    ++boxes_;
    constexpr double kRounding = 1e-9;
    if (!check_done_ && time_s - window_start_s_ >= p_.check_window_s - kRounding) {
      check_done_ = true;
      check_ok_ = fit_sums_.Solve(box_s_, &check_ring_hz_, &check_damping_);
    }
  }
  if (time_s < end_s_) return false;
  Finish(time_s);
  return true;
}

void SelfTest::Finish(double time_s) {
  over_ = true;
  ResonanceEstimator::Fit f;
  f.at_s = time_s;
  double ring_hz = 0.0, damping = 0.0;
  const bool ok = fit_sums_.Solve(box_s_, &ring_hz, &damping);
  if (ok) {
    f.ring_hz = ring_hz;
    f.damping = damping;
    f.resonance_hz = std::exp(p_.map_a + p_.map_b * std::log(ring_hz) + p_.map_c * cos_theta2_);
  }
  if (check_ok_) f.check_damping = check_damping_;
  const double swing_y = y_max_ - y_min_, swing_x = x_max_ - x_min_;
  f.accepted = ok && !cut_ && check_ok_ && swing_y >= p_.min_swing_m && swing_y >= swing_x && damping > 0.0 &&
               damping < p_.max_damping && std::fabs(ring_hz / check_ring_hz_ - 1.0) <= p_.max_disagreement &&
               f.resonance_hz >= p_.min_hz && f.resonance_hz <= p_.max_hz;
  fit_ = f;
}

}  // namespace beamguide::control
