// Counter-based random numbers: Philox4x32-10 (Salmon, Moraes, Dror, Shaw,
// "Parallel random numbers: as easy as 1, 2, 3", SC 2011). The output block
// is a pure function of a 128-bit counter and a 64-bit key, so a value can be
// drawn for any (frame, pixel, draw) without drawing anything before it: a
// window of a frame rendered alone gets the same numbers as the same window
// of the whole frame. Our own code (no Random123 dependency); the published
// known-answer vectors are in tests/common/philox_test.cc.
//
// CounterStream walks the draws of one element (one pixel, one row): block j
// of its counter base (word 3 = base word 3 + j), with the same samplers as
// Rng (uniform from 53 bits, Marsaglia polar normal) and an inversion Poisson
// for the small means the renderers need.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "beamguide/common/polar_normal.h"
#include "beamguide/common/rng.h"

namespace beamguide {

struct Philox4x32 {
  using Counter = std::array<std::uint32_t, 4>;
  using Key = std::array<std::uint32_t, 2>;
  static constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;  // the round's multipliers
  static constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;  // the key schedule's steps

  static constexpr Counter Block(const Counter& c, const Key& k) {
    // locals, not the arrays, keep the rounds in registers
    std::uint32_t c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3], k0 = k[0], k1 = k[1];
    for (int r = 0; r < 10; ++r) {
      const std::uint64_t p0 = std::uint64_t{kM0} * c0;
      const std::uint64_t p1 = std::uint64_t{kM1} * c2;
      const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1 ^ k0;
      const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3 ^ k1;
      c1 = static_cast<std::uint32_t>(p1);
      c3 = static_cast<std::uint32_t>(p0);
      c0 = n0;
      c2 = n2;
      k0 += kW0;  // the key schedule: a Weyl sequence
      k1 += kW1;
    }
    return {c0, c1, c2, c3};
  }

  // out[i] = Block(in[i], k) for i < n: many independent blocks at a time, in
  // vector registers where the CPU has them (philox.cc); the same bits as Block.
  static void Blocks(const Counter* in, Counter* out, std::size_t n, const Key& k);
  // The same without AVX2 whatever the CPU (SSE2 on x86-64): the path a CPU
  // without AVX2 takes, callable on one with it (the tests check both).
  static void BlocksWithoutAvx2(const Counter* in, Counter* out, std::size_t n, const Key& k);

  // A key from a named stream: its next 64 bits, the stream itself not advanced.
  static Key KeyOf(const Rng& stream) {
    Rng copy = stream;
    const std::uint64_t x = copy();
    return {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(x >> 32)};
  }
};

class CounterStream {
 public:
  CounterStream(const Philox4x32::Key& key, const Philox4x32::Counter& base) : key_(key), base_(base) {}
  // The same stream, its first block already computed (Philox4x32::Block(base, key)).
  CounterStream(const Philox4x32::Key& key, const Philox4x32::Counter& base, const Philox4x32::Counter& first)
      : key_(key), base_(base), block_(first), draws_(1), next_(0) {}

  // 64 random bits.
  std::uint64_t operator()() {
    if (next_ == 2) Refill();
    return Bits(block_, next_++);
  }
  // Uniform in [0, 1).
  double Uniform() { return UniformOf((*this)()); }
  // Standard normal (Marsaglia polar method, cached pair).
  double Normal() {
    return PolarNormal([this] { return Uniform(); }, has_spare_, spare_);
  }
  // Poisson(mean) by inversion of its CDF from one uniform: exact for the
  // small means it is for (mean <= kMaxPoissonMean; larger means are clamped).
  static constexpr double kMaxPoissonMean = 64.0;
  std::int64_t Poisson(double mean) {
    if (!(mean > 0.0)) return 0;
    mean = std::min(mean, kMaxPoissonMean);  // std::fmin's NaN care is a call; mean > 0 here
    const double u = Uniform();
    return PoissonInversion(u, mean, std::exp(-mean));
  }

  // The pieces of the draws, for code that computes a stream's first block
  // itself: draw i (0 or 1) of a block, a uniform from 64 bits, and Poisson's
  // inversion from its uniform u given exp(-mean) (0 < mean <= kMaxPoissonMean).
  static std::uint64_t Bits(const Philox4x32::Counter& block, int i) {
    return (std::uint64_t{block[2 * i + 1]} << 32) | block[2 * i];
  }
  static double UniformOf(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }
  static std::int64_t PoissonInversion(double u, double mean, double exp_minus_mean) {
    // k = the first j with u < cdf_j, at most cap. cdf_j never decreases, so
    // this is the number of j < cap with u >= cdf_j: counted four terms at a
    // time without a branch (whose exit the CPU could not predict), until
    // the next term is beyond u or the cap. The terms past k are not used.
    // The cap only guards the rounding of cdf near 1 (P(k > cap) < 1e-16).
    const std::int64_t cap = static_cast<std::int64_t>(mean + 12.0 * std::sqrt(mean) + 40.0);
    double p = exp_minus_mean, cdf = p;
    std::int64_t k = 0, j = 0;  // cdf = cdf_j
    do {
      // the four ratios mean / (j + 1 + t): independent divisions, two at a time
      using Pair = double __attribute__((vector_size(16)));
      const double dj = static_cast<double>(j);
      const Pair m = {mean, mean};
      const Pair r01 = m / Pair{dj + 1.0, dj + 2.0}, r23 = m / Pair{dj + 3.0, dj + 4.0};
      const double ratio[4] = {r01[0], r01[1], r23[0], r23[1]};
      for (int t = 0; t < 4; ++t) {
        k += (u >= cdf) & (j < cap);
        ++j;
        p *= ratio[t];
        cdf += p;
      }
    } while (u >= cdf && j < cap);
    return k;
  }

 private:
  void Refill() {
    Philox4x32::Counter c = base_;
    c[3] += draws_++;
    block_ = Philox4x32::Block(c, key_);
    next_ = 0;
  }

  Philox4x32::Key key_;
  Philox4x32::Counter base_;
  Philox4x32::Counter block_{};
  std::uint32_t draws_ = 0;
  int next_ = 2;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace beamguide
