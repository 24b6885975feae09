// Random number streams for the Metropolis chains.
//
// Every chain owns one xoshiro256++ stream. Streams are cut from one base
// sequence with the generator's jump function (2^128 draws apart), so they
// never overlap, and stream i depends only on (seed, i): the sampler's output
// depends on Seed and NumberOfChains, never on the number of threads.
#ifndef MetropolisRandom_h
#define MetropolisRandom_h

#include <cstddef>
#include <cstdint>
#include <vector>

namespace metropolis
{

class RandomStream
{
public:
  explicit RandomStream(std::uint64_t seed = 0);

  /// Streams 0..count-1 for a seed; stream i is the base stream jumped i times.
  static std::vector<RandomStream> MakeStreams(std::uint64_t seed, std::size_t count);

  std::uint64_t Next()
  {
    const std::uint64_t result = Rotl(this->S[0] + this->S[3], 23) + this->S[0];
    const std::uint64_t t = this->S[1] << 17;
    this->S[2] ^= this->S[0];
    this->S[3] ^= this->S[1];
    this->S[1] ^= this->S[2];
    this->S[0] ^= this->S[3];
    this->S[2] ^= t;
    this->S[3] = Rotl(this->S[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(this->Next() >> 11) * 0x1.0p-53; }

  /// Uniform in [-1, 1).
  double Symmetric() { return 2.0 * this->Uniform() - 1.0; }

  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below n / 2^64).
  std::uint64_t Below(std::uint64_t n)
  {
    return static_cast<std::uint64_t>(
      (static_cast<unsigned __int128>(this->Next()) * static_cast<unsigned __int128>(n)) >> 64);
  }

  /// Advance by 2^128 draws: the start of the next non-overlapping stream.
  void Jump();

private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t S[4];
};

/// Counter-based numbers: output `index` of the SplitMix64 sequence started at `key`
/// (Steele, Lea and Flood 2014), computed directly, so that a sweep of candidates can draw
/// any candidate's numbers in any order.
inline std::uint64_t SplitMixAt(std::uint64_t key, std::uint64_t index)
{
  std::uint64_t z = key + (index + 1) * 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Uniform in [0, 1) with 53 bits from SplitMixAt.
inline double SplitMixUniform(std::uint64_t key, std::uint64_t index)
{
  return static_cast<double>(SplitMixAt(key, index) >> 11) * 0x1.0p-53;
}

/// out[i] = SplitMixUniform(key, first + i) for i < count, bit for bit, several at a time
/// where the processor has AVX-512 (F and DQ: eight 64-bit products an instruction; chosen
/// once, at run time; the environment variable METROPOLIS_NO_AVX512=1 turns it off), else
/// one at a time. The independent draws take a candidate's eight numbers so
/// (IndependentSampler.h).
void SplitMixUniforms(std::uint64_t key, std::uint64_t first, std::size_t count, double* out);

/// Whether SplitMixUniforms uses AVX-512 on this processor (a diagnostic).
bool SplitMixUniformsVectorized();

} // namespace metropolis

#endif
