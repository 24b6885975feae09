#include "MetropolisRandom.h"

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

} // namespace metropolis
