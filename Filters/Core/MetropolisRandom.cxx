#include "MetropolisRandom.h"

#include "Avx512.h"

#include <cstdlib>
#include <string>

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define METROPOLIS_SPLITMIX_AVX512 1
#endif

namespace metropolis
{

namespace
{
// SplitMix64 spreads a 64-bit seed over the 256-bit state, as the xoshiro authors recommend.
std::uint64_t SplitMix64(std::uint64_t& state)
{
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}

RandomStream::RandomStream(std::uint64_t seed)
{
  std::uint64_t state = seed;
  for (auto& word : this->S)
  {
    word = SplitMix64(state);
  }
}

std::vector<RandomStream> RandomStream::MakeStreams(std::uint64_t seed, std::size_t count)
{
  std::vector<RandomStream> streams;
  streams.reserve(count);
  RandomStream base(seed);
  for (std::size_t i = 0; i < count; ++i)
  {
    streams.push_back(base);
    base.Jump();
  }
  return streams;
}

void RandomStream::Jump()
{
  // The jump polynomial published with xoshiro256++.
  static const std::uint64_t jump[] = {
    0x180ec6d33cfd0abaull, 0xd5a61266f0c9392cull, 0xa9582618e03fc9aaull, 0x39abdc4529b1661cull
  };
  std::uint64_t s[4] = { 0, 0, 0, 0 };
  for (std::uint64_t word : jump)
  {
    for (int b = 0; b < 64; ++b)
    {
      if (word & (std::uint64_t{ 1 } << b))
      {
        for (int k = 0; k < 4; ++k)
        {
          s[k] ^= this->S[k];
        }
      }
      this->Next();
    }
  }
  for (int k = 0; k < 4; ++k)
  {
    this->S[k] = s[k];
  }
}

namespace
{
void SplitMixUniformsScalar(std::uint64_t key, std::uint64_t first, std::size_t count, double* out)
{
  for (std::size_t i = 0; i < count; ++i)
  {
    out[i] = SplitMixUniform(key, first + i);
  }
}

#ifdef METROPOLIS_SPLITMIX_AVX512
// Eight at a time: the same additions, shifts, exclusive ors and products modulo 2^64 as
// SplitMixAt, lane by lane; (z >> 11) < 2^53 converts to double exactly, and the product
// with 2^-53 is exact. No other floating-point operation, so nothing to contract.
// (GCC 12 warns that _mm512_undefined_epi32's deliberately unset value, which the shifts'
// intrinsics pass for lanes they mask off, may be used: none is masked off here.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f,avx512dq"))) void SplitMixUniformsAvx512(std::uint64_t key,
  std::uint64_t first,
  std::size_t count,
  double* out)
{
  constexpr std::uint64_t golden = 0x9e3779b97f4a7c15ULL;
  const __m512i step = _mm512_set1_epi64(static_cast<long long>(8 * golden));
  const __m512i m1 = _mm512_set1_epi64(static_cast<long long>(0xbf58476d1ce4e5b9ULL));
  const __m512i m2 = _mm512_set1_epi64(static_cast<long long>(0x94d049bb133111ebULL));
  const __m512d scale = _mm512_set1_pd(0x1.0p-53);
  // key + (first + 1 + lane) x golden, lane 0..7, then 8 golden more each vector.
  const std::uint64_t base = key + (first + 1) * golden;
  __m512i z0 = _mm512_add_epi64(_mm512_set1_epi64(static_cast<long long>(base)),
    _mm512_mullo_epi64(
      _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0), _mm512_set1_epi64(static_cast<long long>(golden))));
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8)
  {
    __m512i z = z0;
    z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 30)), m1);
    z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 27)), m2);
    z = _mm512_xor_si512(z, _mm512_srli_epi64(z, 31));
    const __m512d u = _mm512_mul_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(z, 11)), scale);
    _mm512_storeu_pd(out + i, u);
    z0 = _mm512_add_epi64(z0, step);
  }
  for (; i < count; ++i)
  {
    out[i] = SplitMixUniform(key, first + i);
  }
}
#pragma GCC diagnostic pop
#endif

using UniformsFunction = void (*)(std::uint64_t, std::uint64_t, std::size_t, double*);

/// AVX-512 where the processor has it, unless METROPOLIS_NO_AVX512 is set (to a value
/// other than 0): the same numbers either way; the variable lets the benchmarks and tests
/// run the other path on the same machine.
UniformsFunction ChooseUniforms()
{
#ifdef METROPOLIS_SPLITMIX_AVX512
  if (UseAvx512())
  {
    return &SplitMixUniformsAvx512;
  }
#endif
  return &SplitMixUniformsScalar;
}

/// Chosen at the first call (not at static initialisation, which another library's
/// initialisers may precede).
UniformsFunction Uniforms()
{
  static const UniformsFunction chosen = ChooseUniforms();
  return chosen;
}
} // namespace

void SplitMixUniforms(std::uint64_t key, std::uint64_t first, std::size_t count, double* out)
{
  Uniforms()(key, first, count, out);
}

bool SplitMixUniformsVectorized()
{
  return Uniforms() != &SplitMixUniformsScalar;
}

} // namespace metropolis
