#include "beamguide/control/resonance_estimator.h"

#include <cmath>

#include "beamguide/common/errors.h"

namespace beamguide::control {

void ResonanceEstimator::Params::Validate() const {
  const std::string k = "resonance_estimate.";
  if (box_ticks < 1) throw ConfigError(k + "box_ticks must be >= 1 (got " + std::to_string(box_ticks) + ")");
  RequirePositive(trigger_m, k + "trigger_m");
  RequirePositive(baseline_time_s, k + "baseline_time_s");
  RequireNonNegative(quiet_s, k + "quiet_s");
  RequirePositive(first_window_s, k + "first_window_s");
  if (!(second_window_s >= first_window_s)) {
    throw ConfigError(k + "second_window_s must be at least first_window_s (got " + FormatValue(second_window_s) +
                      " and " + FormatValue(first_window_s) + ")");
  }
  Gates().Validate(k);
  RequirePositive(map_k0, k + "map_k0");
  RequireFinite(map_k1, k + "map_k1");
  RequireInRange(schedule_ratio, 0.0, 1.0, k + "schedule_ratio");
  RequireInRange(feedforward_ratio, 0.0, 2.0, k + "feedforward_ratio");
  RequirePositive(law_min_hz, k + "law_min_hz");
  if (!(law_max_hz >= law_min_hz)) throw ConfigError(k + "law_max_hz must be at least law_min_hz");
}

ResonanceEstimator::ResonanceEstimator(const Params& params, double period_s)
    : p_((params.Validate(), params)),
      box_s_(params.box_ticks * period_s),
      baseline_follow_(box_s_ / params.baseline_time_s) {
  RequirePositive(period_s, "control period_s");
}

void ResonanceEstimator::Restart() {
  in_box_ = 0;
  box_sum_.setZero();
  box_theta2_sum_ = 0.0;
  boxes_ = 0;
  state_ = State::kIdle;
}

void ResonanceEstimator::Tick(double time_s, bool valid, const Eigen::Vector2d& offset_T_m, double theta2_rad) {
  if (!p_.enabled) return;
  if (!valid) {
    Restart();
    return;
  }
  box_sum_ += offset_T_m;
  box_theta2_sum_ += theta2_rad;
  if (++in_box_ < p_.box_ticks) return;
  const double n = static_cast<double>(in_box_);
  Box(time_s, box_sum_ / n, box_theta2_sum_ / n);
  in_box_ = 0;
  box_sum_.setZero();
  box_theta2_sum_ = 0.0;
}

void ResonanceEstimator::Box(double time_s, const Eigen::Vector2d& mean_m, double theta2_rad) {
  const double z = mean_m.y();
  switch (state_) {
    case State::kQuiet:
      baseline_ = boxes_ == 0 ? z : baseline_ + (z - baseline_) * baseline_follow_;
      if (std::fabs(z - baseline_) >= 0.5 * p_.trigger_m) quiet_since_s_ = time_s;
      if (time_s - quiet_since_s_ >= p_.quiet_s) state_ = State::kIdle;
      break;
    case State::kIdle:
      if (boxes_ >= 3 && std::fabs(z - baseline_) > p_.trigger_m) {
        state_ = State::kWindow;
        window_start_s_ = time_s;
        window_cos_theta2_ = std::cos(theta2_rad);
        fit_.Reset();
        swing_ = Swing();
        swing_.Add({mean_m.x(), z});
        first_done_ = false;
      } else {
        baseline_ = boxes_ == 0 ? z : baseline_ + (z - baseline_) * baseline_follow_;
      }
      break;
    case State::kWindow: {
      fit_.Add(z, z1_, z2_);
      swing_.Add({mean_m.x(), z});
      const double elapsed_s = time_s - window_start_s_;
      constexpr double kRounding = 1e-9;
      if (!first_done_ && elapsed_s >= p_.first_window_s - kRounding) {
        first_done_ = true;
        first_ok_ = fit_.Solve(box_s_, &first_ring_hz_, &first_damping_);
        first_swing_m_ = swing_.PeakToPeak();
      }
      if (first_done_ && elapsed_s >= p_.second_window_s - kRounding) {
        double ring2_hz = 0.0, damping2 = 0.0;
        const bool second_ok = fit_.Solve(box_s_, &ring2_hz, &damping2);
        Fit f;
        f.at_s = time_s;
        if (first_ok_) {
          f.ring_hz = first_ring_hz_;
          f.damping = first_damping_;
          if (second_ok) f.check_damping = damping2;
          f.resonance_hz = first_ring_hz_ * (p_.map_k0 + p_.map_k1 * window_cos_theta2_);
        }
        // the confidence: a clear, decaying, consistent oscillation of the flexible axis
        f.accepted = first_ok_ && second_ok &&
                     p_.Gates().Believable(first_swing_m_, first_damping_, first_ring_hz_, ring2_hz, f.resonance_hz);
        Count(f);
        state_ = State::kQuiet;
        quiet_since_s_ = time_s;
        baseline_ = z;
      }
      break;
    }
  }
  z2_ = z1_;
  z1_ = z;
  ++boxes_;
}

void ResonanceEstimator::Record(const Fit& fit) {
  Count(fit);
  Restart();
  state_ = State::kQuiet;
  quiet_since_s_ = fit.at_s;
}

void ResonanceEstimator::Count(const Fit& fit) {
  last_fit_ = fit;
  if (fit.accepted) {
    estimate_hz_ = fit.resonance_hz;
    ++accepted_;
  } else {
    ++rejected_;
  }
}

}  // namespace beamguide::control
