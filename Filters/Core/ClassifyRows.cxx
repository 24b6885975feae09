#include "ClassifyRows.h"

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
__attribute__((target("avx512f,avx512dq"))) void FoldRhoRowAvx512(const float* v,
  std::int64_t n,
  double w,
  float* max,
  double* sum)
{
  const __m512d weight = _mm512_set1_pd(w);
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8)
  {
    const __m256 value = _mm256_loadu_ps(v + i);
    _mm256_storeu_ps(max + i, _mm256_max_ps(value, _mm256_loadu_ps(max + i)));
    _mm512_storeu_pd(sum + i,
      _mm512_add_pd(_mm512_loadu_pd(sum + i), _mm512_mul_pd(weight, _mm512_cvtps_pd(value))));
  }
  for (; i < n; ++i)
  {
    max[i] = std::max(max[i], v[i]);
    sum[i] += w * static_cast<double>(v[i]);
  }
}
#pragma GCC diagnostic pop
#else
void FoldRhoRowAvx512(const float*, std::int64_t, double, float*, double*)
{
  // Not built without AVX-512 (UseAvx512 is false there).
}
#endif
} // namespace detail
} // namespace metropolis
