#include "beamguide/control/self_test.h"

#include <cmath>
#include <string>

#include "beamguide/common/errors.h"

namespace beamguide::control {

namespace {
constexpr double kRounding = 1e-9;  // a window's end reached to the rounding of the tick times
constexpr int kFitBoxes = 5;        // the AR(2) fit's three unknowns need two lags and three equations
}  // namespace

void SelfTest::Params::Validate() const {
  const std::string k = "controller.self_test.";
  RequireNonNegative(start_s, k + "start_s");
  RequireFinite(speed_m_s, k + "speed_m_s");
  if (speed_m_s == 0.0) throw ConfigError(k + "speed_m_s must not be 0 (the test would excite nothing)");
  RequirePositive(duration_s, k + "duration_s");
  RequirePositive(check_window_s, k + "check_window_s");
  if (!(window_s >= check_window_s)) {
    throw ConfigError(k + "window_s must be at least check_window_s (got " + FormatValue(window_s) + " and " +
                      FormatValue(check_window_s) + ")");
  }
  if (box_ticks < 1) throw ConfigError(k + "box_ticks must be >= 1 (got " + std::to_string(box_ticks) + ")");
  Gates().Validate(k);
  RequireFinite(map_a, k + "map_a");
  RequirePositive(map_b, k + "map_b");
  RequireFinite(map_c, k + "map_c");
}

SelfTest::SelfTest(const Params& params, double period_s)
    : p_((params.Validate(), params)),
      box_s_(params.box_ticks * period_s),
      state_(params.enabled ? State::kWaiting : State::kDone) {
  RequirePositive(period_s, "control period_s");
  if (p_.check_window_s < kFitBoxes * box_s_ - kRounding) {
    throw ConfigError("controller.self_test.check_window_s (" + FormatValue(p_.check_window_s) + " s) must hold at least " +
                      std::to_string(kFitBoxes) + " boxes of box_ticks ticks (" + FormatValue(kFitBoxes * box_s_) +
                      " s)");
  }
}

bool SelfTest::Tick(double time_s, bool tracked, const Eigen::Vector2d& offset_T_m, double theta2_rad) {
  switch (state_) {
    case State::kDone:
      return false;
    case State::kWaiting:
      // the test starts on a beam that is tracked
      if (time_s < p_.start_s - kRounding || !tracked) return false;
      state_ = State::kDoublet;
      doublet_start_s_ = time_s;
      return false;
    case State::kDoublet:
      if (!tracked) break;
      if (time_s < doublet_start_s_ + 2.0 * p_.duration_s - kRounding) return false;
      state_ = State::kWindow;
      window_start_s_ = time_s;
      [[fallthrough]];
    case State::kWindow:
      if (!tracked) break;
      box_sum_ += offset_T_m;
      if (++in_box_ == p_.box_ticks) {
        AddBox(box_sum_ / static_cast<double>(in_box_), theta2_rad);
        in_box_ = 0;
        box_sum_.setZero();
        if (!check_done_ && time_s - window_start_s_ >= p_.check_window_s - kRounding) {
          check_done_ = true;
          check_ok_ = fit_sums_.Solve(box_s_, &check_ring_hz_, &check_damping_);
        }
      }
      if (time_s - window_start_s_ < p_.window_s - kRounding) return false;
      Finish(time_s, true);
      return true;
  }
  Finish(time_s, false);  // a tick without a tracked measurement: the test ends now
  return true;
}

void SelfTest::AddBox(const Eigen::Vector2d& mean_m, double theta2_rad) {
  const double z = mean_m.y();
  if (boxes_ == 0) cos_theta2_ = std::cos(theta2_rad);
  swing_.Add(mean_m);
  if (boxes_ >= 2) fit_sums_.Add(z, z1_, z2_);
  z2_ = z1_;
  z1_ = z;
  ++boxes_;
}

void SelfTest::Finish(double time_s, bool whole) {
  state_ = State::kDone;
  ResonanceEstimator::Fit f;
  f.at_s = time_s;
  double ring_hz = 0.0, damping = 0.0;
  const bool ok = whole && fit_sums_.Solve(box_s_, &ring_hz, &damping);
  if (ok) {
    f.ring_hz = ring_hz;
    f.damping = damping;
    f.resonance_hz = std::exp(p_.map_a + p_.map_b * std::log(ring_hz) + p_.map_c * cos_theta2_);
  }
  if (check_ok_) f.check_damping = check_damping_;
  f.accepted = ok && check_ok_ && p_.Gates().Believable(swing_.PeakToPeak(), damping, ring_hz, check_ring_hz_, f.resonance_hz);
  fit_ = f;
}

}  // namespace beamguide::control
