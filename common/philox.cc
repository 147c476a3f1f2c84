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

// The lanes hold a word each in their low 32 bits. Their high 32 bits need
// not be clear: pmuludq reads only the low halves, the shifts bring in
// zeros, and the words are masked on the way out. So a round is two
// products, two shifts, four xors.

// Two blocks (b, b + 1) to the lanes of their words and back: a block's
// 64-bit halves are (word 0, word 1) and (word 2, word 3).
inline void Sse2Load(const P::Counter* b, __m128i (&w)[4]) {
  const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b[0].data()));
  const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b[1].data()));
  const __m128i lo = _mm_unpacklo_epi64(x, y), hi = _mm_unpackhi_epi64(x, y);
  w[0] = lo;
  w[1] = _mm_srli_epi64(lo, 32);
  w[2] = hi;
  w[3] = _mm_srli_epi64(hi, 32);
}
inline void Sse2Store(const __m128i (&w)[4], P::Counter* b) {
  const __m128i low32 = _mm_set1_epi64x(0xffffffff);
  const __m128i lo = _mm_or_si128(_mm_and_si128(w[0], low32), _mm_slli_epi64(w[1], 32));
  const __m128i hi = _mm_or_si128(_mm_and_si128(w[2], low32), _mm_slli_epi64(w[3], 32));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(b[0].data()), _mm_unpacklo_epi64(lo, hi));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(b[1].data()), _mm_unpackhi_epi64(lo, hi));
}
// (c0, c1, c2, c3) <- (hi(M1 c2) ^ c1 ^ k0, lo(M1 c2), hi(M0 c0) ^ c3 ^ k1, lo(M0 c0))
inline void Sse2Round(__m128i (&c)[4], __m128i k0, __m128i k1) {
  const __m128i p0 = _mm_mul_epu32(c[0], _mm_set1_epi64x(P::kM0));
  const __m128i p1 = _mm_mul_epu32(c[2], _mm_set1_epi64x(P::kM1));
  c[0] = _mm_xor_si128(_mm_srli_epi64(p1, 32), _mm_xor_si128(c[1], k0));
  c[2] = _mm_xor_si128(_mm_srli_epi64(p0, 32), _mm_xor_si128(c[3], k1));
  c[1] = p1;
  c[3] = p0;
}

// batches of 4 blocks: two independent pairs hide the products' latency
constexpr std::size_t kSse2Lanes = 4;
void BatchesSse2(const P::Counter* in, P::Counter* out, std::size_t n_batches, P::Key k) {
  __m128i keys[10][2];
  for (int r = 0; r < 10; ++r, k[0] += P::kW0, k[1] += P::kW1) {
    keys[r][0] = _mm_set1_epi64x(k[0]);
    keys[r][1] = _mm_set1_epi64x(k[1]);
  }
  for (std::size_t i = 0; i < n_batches; ++i, in += kSse2Lanes, out += kSse2Lanes) {
    __m128i a[4], b[4];
    Sse2Load(in, a);
    Sse2Load(in + 2, b);
    for (int r = 0; r < 10; ++r) {
      Sse2Round(a, keys[r][0], keys[r][1]);
      Sse2Round(b, keys[r][0], keys[r][1]);
    }
    Sse2Store(a, out);
    Sse2Store(b, out + 2);
  }
}

// The same with AVX2, four blocks (b .. b + 3) a register.
__attribute__((target("avx2"))) inline void Avx2Load(const P::Counter* b, __m256i (&w)[4]) {
  const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b[0].data()));  // blocks 0, 1
  const __m256i y = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b[2].data()));  // blocks 2, 3
  const __m256i even = _mm256_permute2x128_si256(x, y, 0x20), odd = _mm256_permute2x128_si256(x, y, 0x31);
  const __m256i lo = _mm256_unpacklo_epi64(even, odd), hi = _mm256_unpackhi_epi64(even, odd);
  w[0] = lo;
  w[1] = _mm256_srli_epi64(lo, 32);
  w[2] = hi;
  w[3] = _mm256_srli_epi64(hi, 32);
}
__attribute__((target("avx2"))) inline void Avx2Store(const __m256i (&w)[4], P::Counter* b) {
  const __m256i low32 = _mm256_set1_epi64x(0xffffffff);
  const __m256i lo = _mm256_or_si256(_mm256_and_si256(w[0], low32), _mm256_slli_epi64(w[1], 32));
  const __m256i hi = _mm256_or_si256(_mm256_and_si256(w[2], low32), _mm256_slli_epi64(w[3], 32));
  const __m256i even = _mm256_unpacklo_epi64(lo, hi), odd = _mm256_unpackhi_epi64(lo, hi);  // blocks 0, 2 and 1, 3
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b[0].data()), _mm256_permute2x128_si256(even, odd, 0x20));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b[2].data()), _mm256_permute2x128_si256(even, odd, 0x31));
}
__attribute__((target("avx2"))) inline void Avx2Round(__m256i (&c)[4], __m256i k0, __m256i k1) {
  const __m256i p0 = _mm256_mul_epu32(c[0], _mm256_set1_epi64x(P::kM0));
  const __m256i p1 = _mm256_mul_epu32(c[2], _mm256_set1_epi64x(P::kM1));
  c[0] = _mm256_xor_si256(_mm256_srli_epi64(p1, 32), _mm256_xor_si256(c[1], k0));
  c[2] = _mm256_xor_si256(_mm256_srli_epi64(p0, 32), _mm256_xor_si256(c[3], k1));
  c[1] = p1;
  c[3] = p0;
}

// batches of 8 blocks: two independent groups of four (more would spill registers)
constexpr std::size_t kAvx2Lanes = 8;
__attribute__((target("avx2"))) void BatchesAvx2(const P::Counter* in, P::Counter* out, std::size_t n_batches,
                                                 P::Key k) {
  __m256i keys[10][2];
  for (int r = 0; r < 10; ++r, k[0] += P::kW0, k[1] += P::kW1) {
    keys[r][0] = _mm256_set1_epi64x(k[0]);
    keys[r][1] = _mm256_set1_epi64x(k[1]);
  }
  for (std::size_t i = 0; i < n_batches; ++i, in += kAvx2Lanes, out += kAvx2Lanes) {
    __m256i c[2][4];
    for (int h = 0; h < 2; ++h) Avx2Load(in + 4 * h, c[h]);
    for (int r = 0; r < 10; ++r) {
      for (int h = 0; h < 2; ++h) Avx2Round(c[h], keys[r][0], keys[r][1]);
    }
    for (int h = 0; h < 2; ++h) Avx2Store(c[h], out + 4 * h);
  }
}

// n blocks by batches of N; a short last batch's other lanes repeat its last counter
template <std::size_t N, class Batches>
void AllBlocks(const P::Counter* in, P::Counter* out, std::size_t n, const P::Key& k, Batches batches) {
  const std::size_t whole = n / N, base = whole * N;
  batches(in, out, whole, k);
  if (base == n) return;
  P::Counter pad_in[N], pad_out[N];
  for (std::size_t i = 0; i < N; ++i) pad_in[i] = in[std::min(base + i, n - 1)];
  batches(pad_in, pad_out, 1, k);
  std::copy(pad_out, pad_out + (n - base), out + base);
}

}  // namespace

void Philox4x32::Blocks(const Counter* in, Counter* out, std::size_t n, const Key& k) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    AllBlocks<kAvx2Lanes>(in, out, n, k, BatchesAvx2);
  } else {
    AllBlocks<kSse2Lanes>(in, out, n, k, BatchesSse2);
  }
}

void Philox4x32::BlocksWithoutAvx2(const Counter* in, Counter* out, std::size_t n, const Key& k) {
  AllBlocks<kSse2Lanes>(in, out, n, k, BatchesSse2);
}
#else
void Philox4x32::Blocks(const Counter* in, Counter* out, std::size_t n, const Key& k) {
  for (std::size_t i = 0; i < n; ++i) out[i] = Block(in[i], k);
}

void Philox4x32::BlocksWithoutAvx2(const Counter* in, Counter* out, std::size_t n, const Key& k) {
  Blocks(in, out, n, k);
}
#endif

}  // namespace beamguide
