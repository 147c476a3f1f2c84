// Sine/cosine look-up table indexed by encoder count, as the paper's LSI-11
// controller used in place of trigonometric functions ("fairly small look-up
// tables", section 3).
//
// Entry k holds sin and cos of the centre of count k's interval,
// (k + 0.5) * 2 pi / N. Against the true joint angle the table therefore errs by
// at most sin(pi / N) (0.0061 for N = 512): the encoder's quantisation, not the
// table, sets the accuracy, and the end-effector sensor corrects the rest.
#pragma once

#include <cstdint>
#include <vector>

namespace beamguide::control {

class TrigTable {
 public:
  explicit TrigTable(int counts_per_rev);

  // Any count (negative or beyond one turn) is folded onto one revolution.
  double Sin(std::int64_t count) const { return sin_[Index(count)]; }
  double Cos(std::int64_t count) const { return cos_[Index(count)]; }
  int size() const { return static_cast<int>(sin_.size()); }

 private:
  std::size_t Index(std::int64_t count) const {
    // a power of two (the usual encoder) folds with a mask, not a division
    if (mask_ >= 0) return static_cast<std::size_t>(count & mask_);
    const std::int64_t n = static_cast<std::int64_t>(sin_.size());
    std::int64_t k = count % n;
    return static_cast<std::size_t>(k < 0 ? k + n : k);
  }

  std::int64_t mask_ = -1;  // counts_per_rev - 1 for a power of two, else -1

  std::vector<double> sin_;
  std::vector<double> cos_;
};

}  // namespace beamguide::control
