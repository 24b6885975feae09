// Exact division of 32-bit numbers by a divisor fixed in advance, by one multiplication:
// the independent draws find a cell's indices from its id for every candidate, and the
// quotients' latency (two of them, one after the other) sits in each candidate's chain of
// dependent instructions.
#ifndef MetropolisNarrowDivision_h
#define MetropolisNarrowDivision_h

#include <cstdint>
#include <limits>

namespace metropolis
{

/// n / d for 0 <= n < 2^32 and a fixed 1 <= d <= 2^32, as the high 64 bits of n x c with
/// c = ceil(2^64 / d) (Lemire, Kaser and Kurz, "Faster remainder by direct computation",
/// 2019: exact for every n below 2^N when 2^64 >= 2^N x d, here N = 32); d = 1, whose c
/// does not fit in 64 bits, gives n itself.
class NarrowDivider
{
public:
  NarrowDivider() = default;
  explicit NarrowDivider(std::uint64_t d)
    : Magic(d > 1 ? std::numeric_limits<std::uint64_t>::max() / d + 1 : 0)
  {
  }
  std::uint64_t Quotient(std::uint64_t n) const
  {
    const std::uint64_t high =
      static_cast<std::uint64_t>((static_cast<unsigned __int128>(n) * this->Magic) >> 64);
    return this->Magic == 0 ? n : high;
  }

private:
  std::uint64_t Magic = 0;
};

} // namespace metropolis

#endif
