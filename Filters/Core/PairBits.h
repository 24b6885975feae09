// A row of vertex values as the bits of the cells between them: bit i set where the value
// at vertex i or at vertex i + 1 is > 0 (the two vertices cell i has along the row). A cell
// of an image is in rho's support when one of its four rows of two corners has its bit
// (the support mask, and the cells the draws by blocks' set-up finds).
#ifndef MetropolisPairBits_h
#define MetropolisPairBits_h

#include "Avx512.h"

#include <algorithm>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace metropolis
{

/// Bit b set where v[b] > 0 (NaN is not), b < n <= 64; the bits from n on unset.
template<class T>
std::uint64_t PositiveBits(const T* v, std::int64_t n)
{
  std::uint64_t bits = 0;
  for (std::int64_t b = 0; b < n; ++b)
  {
    bits |= static_cast<std::uint64_t>(v[b] > 0) << b;
  }
  return bits;
}

#if defined(__SSE2__)
template<>
inline std::uint64_t PositiveBits<float>(const float* v, std::int64_t n)
{
  std::uint64_t bits = 0;
  std::int64_t b = 0;
  const __m128 zero = _mm_setzero_ps();
  for (; b + 4 <= n; b += 4)
  {
    const int four = _mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(v + b), zero));
    bits |= static_cast<std::uint64_t>(four) << b;
  }
  for (; b < n; ++b)
  {
    bits |= static_cast<std::uint64_t>(v[b] > 0.0f) << b;
  }
  return bits;
}
#endif

/// A row of nx vertex values as the bits of its cells along x, (nx + 63) / 64 words: bit i
/// set where the value at i or at i + 1 is > 0 (NaN is not).
template<class T>
void RowPairBits(const T* v, std::int64_t nx, std::uint64_t* bits)
{
  const std::int64_t words = (nx + 63) / 64;
  std::uint64_t next = PositiveBits(v, std::min<std::int64_t>(64, nx));
  for (std::int64_t w = 0; w < words; ++w)
  {
    const std::uint64_t here = next;
    const std::int64_t start = 64 * (w + 1);
    next = start < nx ? PositiveBits(v + start, std::min<std::int64_t>(64, nx - start)) : 0;
    bits[w] = here | (here >> 1) | (next << 63);
  }
}

namespace detail
{
/// RowPairBits of floats sixteen comparisons at a time (AVX-512; only where UseAvx512()).
/// The same bits: a lane is set where v > 0 (an ordered comparison: NaN is not).
void RowPairBitsAvx512(const float* v, std::int64_t nx, std::uint64_t* bits);
}

/// RowPairBits of floats: AVX-512 where the processor has it (the blocks' set-up takes
/// every vertex row's, 10% of its pass with four comparisons at a time).
inline void RowPairBits(const float* v, std::int64_t nx, std::uint64_t* bits)
{
  if (UseAvx512())
  {
    detail::RowPairBitsAvx512(v, nx, bits);
    return;
  }
  RowPairBits<float>(v, nx, bits);
}

} // namespace metropolis

#endif
