// The plain Metropolis loops' pieces (no VTK): xoshiro256+ and trilinear rho on a float
// grid in cell units. Shared by MetropolisScale's reference loop and MetropolisDefaultDraws'
// plain loop (Docs/PERFORMANCE.md).
#ifndef MetropolisPlainLoop_h
#define MetropolisPlainLoop_h

#include <algorithm>
#include <cstdint>

namespace plain_loop
{

struct Xoshiro
{
  std::uint64_t s[4];
  explicit Xoshiro(std::uint64_t seed)
  {
    for (auto& w : s)
    {
      seed += 0x9e3779b97f4a7c15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      w = z ^ (z >> 31);
    }
  }
  double Uniform()
  {
    const std::uint64_t r = s[0] + s[3], t = s[1] << 17;
    s[2] ^= s[0], s[3] ^= s[1], s[1] ^= s[2], s[0] ^= s[3], s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return static_cast<double>(r >> 11) * 0x1.0p-53;
  }
};

inline double Trilinear(const float* rho, long d, double x, double y, double z)
{
  const long i = std::min(static_cast<long>(x), d - 2), j = std::min(static_cast<long>(y), d - 2),
             k = std::min(static_cast<long>(z), d - 2);
  const double fx = x - i, fy = y - j, fz = z - k;
  const float* c = rho + i + d * (j + d * k);
  const long sy = d, sz = d * d;
  const double r00 = c[0] + fx * (c[1] - c[0]), r10 = c[sy] + fx * (c[sy + 1] - c[sy]);
  const double r01 = c[sz] + fx * (c[sz + 1] - c[sz]);
  const double r11 = c[sy + sz] + fx * (c[sy + sz + 1] - c[sy + sz]);
  return (r00 + fy * (r10 - r00)) + fz * ((r01 + fy * (r11 - r01)) - (r00 + fy * (r10 - r00)));
}

} // namespace plain_loop

#endif
