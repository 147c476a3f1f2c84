// Philox4x32-10 against the published known-answer vectors (Random123's
// kat_vectors), and the samplers of CounterStream against their moments.
#include "beamguide/common/philox.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace beamguide {
namespace {

TEST(Philox4x32, MatchesThePublishedKnownAnswerVectors) {
  using C = Philox4x32::Counter;
  EXPECT_EQ(Philox4x32::Block(C{0, 0, 0, 0}, {0, 0}), (C{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  EXPECT_EQ(Philox4x32::Block(C{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}),
            (C{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  EXPECT_EQ(Philox4x32::Block(C{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}),
            (C{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

TEST(Philox4x32, KeyOfAStreamIsFixedAndDoesNotAdvanceIt) {
  const Rng a = Rng(7).Split("frames");
  Rng b = a;
  EXPECT_EQ(Philox4x32::KeyOf(a), Philox4x32::KeyOf(b));
  EXPECT_NE(Philox4x32::KeyOf(a), Philox4x32::KeyOf(Rng(7).Split("other")));
  Rng c = a;
  EXPECT_EQ(b(), c());  // KeyOf(b) left b where it was
}

TEST(CounterStream, IsAPureFunctionOfKeyAndCounter) {
  const Philox4x32::Key key{1, 2};
  CounterStream a(key, {5, 0, 9, 0}), b(key, {5, 0, 9, 0}), other(key, {5, 0, 10, 0});
  for (int i = 0; i < 20; ++i) {
    const std::uint64_t x = a();
    EXPECT_EQ(x, b());
    EXPECT_NE(x, other());
  }
  // block j is Philox of counter word 3 + j
  CounterStream c(key, {5, 0, 9, 100});
  const auto blk = Philox4x32::Block({5, 0, 9, 101}, key);
  c();
  c();
  EXPECT_EQ(c(), (std::uint64_t{blk[1]} << 32) | blk[0]);
}

// Blocks (vector lanes, a short last batch padded) gives Block's bits for any
// count, on this CPU's path and on the one without AVX2; a stream started from
// its first block continues with the same draws.
TEST(Philox4x32, BlocksAreTheBlocksOneByOne) {
  const Philox4x32::Key key{0x9e3779b9u, 0x12345678u};
  for (std::size_t n = 0; n <= 41; ++n) {
    std::vector<Philox4x32::Counter> in(n), out(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = static_cast<std::uint32_t>(i);
      in[i] = {0xffffffffu - x, x * 0x01000193u, 7u + x, 0x10000000u ^ (x << 3)};
    }
    Philox4x32::Blocks(in.data(), out.data(), n, key);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(out[i], Philox4x32::Block(in[i], key)) << n << " " << i;
    std::vector<Philox4x32::Counter> portable(n);
    Philox4x32::BlocksWithoutAvx2(in.data(), portable.data(), n, key);
    EXPECT_EQ(portable, out) << n;
  }
  const Philox4x32::Counter base{3, 1, 4, 1};
  CounterStream plain(key, base), started(key, base, Philox4x32::Block(base, key));
  for (int i = 0; i < 9; ++i) EXPECT_EQ(plain(), started());
  EXPECT_EQ(plain.Normal(), started.Normal());
  EXPECT_EQ(plain.Poisson(3.5), started.Poisson(3.5));
}

// moments over n draws, each from its own element (as pixels draw them)
TEST(CounterStream, UniformNormalAndPoissonHaveTheirMoments) {
  const Philox4x32::Key key{0xabc, 0xdef};
  constexpr int n = 200000;
  double su = 0, suu = 0, sn = 0, snn = 0, sn4 = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    CounterStream s(key, {0, 0, i, 0});
    const double u = s.Uniform(), z = s.Normal();
    su += u;
    suu += u * u;
    sn += z;
    snn += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 4.0 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(suu / n - (su / n) * (su / n), 1.0 / 12, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(snn / n, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sn4 / n, 3.0, 0.06);  // a normal's kurtosis
  for (double mean : {0.02, 0.7, 5.0, 29.0}) {
    double s1 = 0, s2 = 0, zeros = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      CounterStream s(key, {1, 0, i, 0});
      const double k = static_cast<double>(s.Poisson(mean));
      s1 += k;
      s2 += k * k;
      zeros += k == 0;
    }
    const double m = s1 / n, var = s2 / n - m * m;
    EXPECT_NEAR(m, mean, 4.0 * std::sqrt(mean / n)) << mean;
    EXPECT_NEAR(var, mean, 5.0 * mean * std::sqrt(2.0 / n) + 4.0 * std::sqrt(mean / n)) << mean;
    EXPECT_NEAR(zeros / n, std::exp(-mean), 4.0 * std::sqrt(std::exp(-mean) / n) + 1e-4) << mean;
  }
}

}  // namespace
}  // namespace beamguide
