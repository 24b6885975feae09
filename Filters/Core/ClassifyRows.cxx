#include "ClassifyRows.h"
#include "PairBits.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define METROPOLIS_FOLD_AVX512 1
#endif

namespace metropolis
{
namespace detail
{
#ifdef METROPOLIS_FOLD_AVX512
// (GCC 12 warns that _mm512_undefined_*'s deliberately unset value, which the intrinsics
// pass for lanes that no mask leaves unset, may be used: none is.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// vmaxps(v, max) is v > max ? v : max, std::max(max, v); the product and the sum are
// separate (no contraction: -ffp-contract=off).
__attribute__((target("avx512f,avx512dq"), always_inline)) inline void FoldEight(const float* v,
  __m512d weight,
  float* max,
  double* sum)
{
  const __m256 value = _mm256_loadu_ps(v);
  _mm256_storeu_ps(max, _mm256_max_ps(value, _mm256_loadu_ps(max)));
  _mm512_storeu_pd(
    sum, _mm512_add_pd(_mm512_loadu_pd(sum), _mm512_mul_pd(weight, _mm512_cvtps_pd(value))));
}

__attribute__((target("avx512f,avx512dq"))) void FoldRhoRowAvx512(const float* v,
  std::int64_t n,
  double w,
  float* max,
  double* sum)
{
  const __m512d weight = _mm512_set1_pd(w);
  std::int64_t i = 0;
  // Sixteen +0 (the background) change nothing: max and sum start at +0 and only grow
  // (a sum of non-negative products is never -0), so max(+0, max) and sum + w x +0 are
  // max and sum.
  for (; i + 16 <= n; i += 16)
  {
    const __m512i bits = _mm512_loadu_si512(v + i);
    if (_mm512_test_epi32_mask(bits, bits) != 0)
    {
      FoldEight(v + i, weight, max + i, sum + i);
      FoldEight(v + i + 8, weight, max + i + 8, sum + i + 8);
    }
  }
  for (; i + 8 <= n; i += 8)
  {
    FoldEight(v + i, weight, max + i, sum + i);
  }
  for (; i < n; ++i)
  {
    max[i] = std::max(max[i], v[i]);
    sum[i] += w * static_cast<double>(v[i]);
  }
}

/// Bits b of v[0 .. n) > 0, n <= 64 (the lanes from n on not loaded, unset).
__attribute__((target("avx512f,avx512dq"), always_inline)) inline std::uint64_t Positive64(
  const float* v,
  std::int64_t n)
{
  const __m512 zero = _mm512_setzero_ps();
  std::uint64_t bits = 0;
  for (std::int64_t q = 0; 16 * q < n; ++q)
  {
    const std::int64_t left = n - 16 * q;
    const __mmask16 lanes =
      left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1);
    const __m512 x = _mm512_maskz_loadu_ps(lanes, v + 16 * q);
    bits |= static_cast<std::uint64_t>(_mm512_mask_cmp_ps_mask(lanes, x, zero, _CMP_GT_OQ))
            << (16 * q);
  }
  return bits;
}

__attribute__((target("avx512f,avx512dq"))) void RowPairBitsAvx512(const float* v,
  std::int64_t nx,
  std::uint64_t* bits)
{
  // Each word's vertices' bits, then each cell's: its vertex's or the next one's (the
  // next word's first for the last lane).
  const std::int64_t words = (nx + 63) / 64;
  if (words == 0)
  {
    return;
  }
  for (std::int64_t w = 0; w < words; ++w)
  {
    bits[w] = Positive64(v + 64 * w, std::min<std::int64_t>(64, nx - 64 * w));
  }
  for (std::int64_t w = 0; w + 1 < words; ++w)
  {
    bits[w] |= (bits[w] >> 1) | (bits[w + 1] << 63);
  }
  bits[words - 1] |= bits[words - 1] >> 1;
}
#pragma GCC diagnostic pop
#else
void FoldRhoRowAvx512(const float*, std::int64_t, double, float*, double*)
{
  // Not built without AVX-512 (UseAvx512 is false there).
}
void RowPairBitsAvx512(const float*, std::int64_t, std::uint64_t*)
{
  // Not built without AVX-512 (UseAvx512 is false there).
}
#endif
} // namespace detail
} // namespace metropolis
