// How a point budget is shared over the parts of one volume: MPI ranks, the leaves of a
// composite data set, or both (ranks first, then each rank's leaves). Part i gets
// N m_i / M points, rounded down, and the points left over go one each to the parts with
// the largest fractional parts (largest remainder), ties to the lower index. Pure and
// deterministic: every rank computes the same counts from the same masses.
#ifndef MetropolisPointShare_h
#define MetropolisPointShare_h

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace metropolis
{

/// Counts summing to `points` (if any mass is positive; all zero otherwise). Masses that
/// are negative, NaN or infinite count as zero: such a part gets no points.
inline std::vector<std::uint64_t> ShareByMass(const std::vector<double>& masses,
  std::uint64_t points)
{
  const std::size_t parts = masses.size();
  std::vector<std::uint64_t> counts(parts, 0);
  auto usable = [](double m) { return std::isfinite(m) && m > 0.0 ? m : 0.0; };
  double total = 0.0;
  for (double m : masses)
  {
    total += usable(m);
  }
  if (!(total > 0.0) || !std::isfinite(total) || points == 0)
  {
    return counts;
  }
  std::vector<std::pair<double, std::size_t>> remainders;
  remainders.reserve(parts);
  std::uint64_t given = 0;
  for (std::size_t i = 0; i < parts; ++i)
  {
    const double exact = static_cast<double>(points) * (usable(masses[i]) / total);
    const double whole = std::floor(exact);
    counts[i] = std::min<std::uint64_t>(static_cast<std::uint64_t>(whole), points - given);
    given += counts[i];
    if (usable(masses[i]) > 0.0)
    {
      remainders.emplace_back(exact - whole, i);
    }
  }
  // Largest fraction first; equal fractions to the lower index (stable order).
  std::stable_sort(remainders.begin(),
    remainders.end(),
    [](const std::pair<double, std::size_t>& a, const std::pair<double, std::size_t>& b)
    { return a.first > b.first; });
  for (std::size_t k = 0; given < points && !remainders.empty(); k = (k + 1) % remainders.size())
  {
    ++counts[remainders[k].second];
    ++given;
  }
  return counts;
}

/// The seed of part `part` (0-based) derived from a base seed: distinct, deterministic
/// streams per part (SplitMix64 finaliser of the pair).
inline std::uint64_t PartSeed(std::uint64_t seed, std::uint64_t part)
{
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (part + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

} // namespace metropolis

#endif
