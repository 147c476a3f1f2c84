#include "beamguide/common/philox.h"

#include <algorithm>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace beamguide {

// Philox4x32::Blocks: the blocks of a batch side by side, one 64-bit vector
// lane per block and one vector per counter word (each word zero-extended),
// so that a round's two 32 x 32 -> 64-bit products are one pmuludq for all
// the lanes. SSE2 (2 lanes a register) runs on any x86-64, AVX2 (4 lanes)
// where the CPU has it. Both give the bits of Philox4x32::Block.
#if defined(__x86_64__)
namespace {

using P = Philox4x32;

// a batch's output, word by word, on its way back to blocks
template <std::size_t N>
struct Words {
  alignas(32) std::uint64_t w[4][N];

  void Store(P::Counter* out) const {
    for (std::size_t i = 0; i < N; ++i) {
      for (int j = 0; j < 4; ++j) out[i][j] = static_cast<std::uint32_t>(w[j][i]);
    }
  }
};

// 4 blocks: 2 registers a word (independent chains hide the products' latency)
constexpr std::size_t kSse2Lanes = 4;
void BatchSse2(const P::Counter* in, P::Counter* out, P::Key k) {
  __m128i c[4][2];
  for (int j = 0; j < 4; ++j) {
    for (int h = 0; h < 2; ++h) c[j][h] = _mm_set_epi64x(in[2 * h + 1][j], in[2 * h][j]);
  }
  const __m128i m0 = _mm_set1_epi64x(P::kM0), m1 = _mm_set1_epi64x(P::kM1), lo = _mm_set1_epi64x(0xffffffff);
  for (int r = 0; r < 10; ++r) {
    const __m128i k0 = _mm_set1_epi64x(k[0]), k1 = _mm_set1_epi64x(k[1]);
    for (int h = 0; h < 2; ++h) {
      const __m128i p0 = _mm_mul_epu32(c[0][h], m0), p1 = _mm_mul_epu32(c[2][h], m1);
      c[0][h] = _mm_xor_si128(_mm_xor_si128(_mm_srli_epi64(p1, 32), c[1][h]), k0);
      c[2][h] = _mm_xor_si128(_mm_xor_si128(_mm_srli_epi64(p0, 32), c[3][h]), k1);
      c[1][h] = _mm_and_si128(p1, lo);
      c[3][h] = _mm_and_si128(p0, lo);
    }
    k[0] += P::kW0;
    k[1] += P::kW1;
  }
  Words<kSse2Lanes> x;
  for (int j = 0; j < 4; ++j) {
    for (int h = 0; h < 2; ++h) _mm_store_si128(reinterpret_cast<__m128i*>(&x.w[j][2 * h]), c[j][h]);
  }
  x.Store(out);
}

// 16 blocks: 4 registers a word
constexpr std::size_t kAvx2Lanes = 16;
__attribute__((target("avx2"))) void BatchAvx2(const P::Counter* in, P::Counter* out, P::Key k) {
  __m256i c[4][4];
  for (int j = 0; j < 4; ++j) {
    for (int h = 0; h < 4; ++h) {
      const P::Counter* b = in + 4 * h;
      c[j][h] = _mm256_set_epi64x(b[3][j], b[2][j], b[1][j], b[0][j]);
    }
  }
  const __m256i m0 = _mm256_set1_epi64x(P::kM0), m1 = _mm256_set1_epi64x(P::kM1), lo = _mm256_set1_epi64x(0xffffffff);
  for (int r = 0; r < 10; ++r) {
    const __m256i k0 = _mm256_set1_epi64x(k[0]), k1 = _mm256_set1_epi64x(k[1]);
    for (int h = 0; h < 4; ++h) {
      const __m256i p0 = _mm256_mul_epu32(c[0][h], m0), p1 = _mm256_mul_epu32(c[2][h], m1);
      c[0][h] = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p1, 32), c[1][h]), k0);
      c[2][h] = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p0, 32), c[3][h]), k1);
      c[1][h] = _mm256_and_si256(p1, lo);
      c[3][h] = _mm256_and_si256(p0, lo);
    }
    k[0] += P::kW0;
    k[1] += P::kW1;
  }
  Words<kAvx2Lanes> x;
  for (int j = 0; j < 4; ++j) {
    for (int h = 0; h < 4; ++h) _mm256_store_si256(reinterpret_cast<__m256i*>(&x.w[j][4 * h]), c[j][h]);
  }
  x.Store(out);
}

template <std::size_t N, class Batch>
void AllBlocks(const P::Counter* in, P::Counter* out, std::size_t n, const P::Key& k, Batch batch) {
  std::size_t base = 0;
  for (; base + N <= n; base += N) batch(in + base, out + base, k);
  if (base == n) return;
  // a short last batch: its other lanes repeat its last counter
  P::Counter pad_in[N], pad_out[N];
  for (std::size_t i = 0; i < N; ++i) pad_in[i] = in[std::min(base + i, n - 1)];
  batch(pad_in, pad_out, k);
  std::copy(pad_out, pad_out + (n - base), out + base);
}

}  // namespace

void Philox4x32::Blocks(const Counter* in, Counter* out, std::size_t n, const Key& k) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    AllBlocks<kAvx2Lanes>(in, out, n, k, BatchAvx2);
  } else {
    AllBlocks<kSse2Lanes>(in, out, n, k, BatchSse2);
  }
}
#else
void Philox4x32::Blocks(const Counter* in, Counter* out, std::size_t n, const Key& k) {
  for (std::size_t i = 0; i < n; ++i) out[i] = Block(in[i], k);
}
#endif

}  // namespace beamguide
