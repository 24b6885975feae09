// Unit tests of the core's random numbers and tables, without a pipeline: the random
// streams and the counter-based SplitMix numbers, the cell indices of a regular grid, and
// the alias table (its probabilities, its draws, and its columns against the reference
// construction). Split out of TestCore, which keeps the kernels, the draws and the chains.
#include "Core/AliasTable.h"
#include "Core/IndependentSampler.h"
#include "Core/MetropolisRandom.h"
#include "Core/NarrowDivision.h"
#include "Core/RegularGridDensity.h"
#include "CoreTestFields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

using namespace metropolis;
using namespace coretest;

// The same seed and stream index reproduce the sequence; different streams differ.
TEST(RandomStream, ReproducibleAndDistinctStreams)
{
  auto a = RandomStream::MakeStreams(42, 4);
  auto b = RandomStream::MakeStreams(42, 4);
  for (int i = 0; i < 1000; ++i)
  {
    for (int s = 0; s < 4; ++s)
    {
      ASSERT_EQ(a[s].Next(), b[s].Next());
    }
  }
  auto c = RandomStream::MakeStreams(42, 2);
  EXPECT_NE(c[0].Next(), c[1].Next());
  RandomStream other(43);
  RandomStream same(42);
  EXPECT_NE(other.Next(), same.Next());
}

// Uniform() on [0,1): 100 equiprobable bins pass a chi-square test at 1e-5; the mean is
// within 5 standard errors (sd of U is 1/sqrt(12)).
TEST(RandomStream, UniformIsUniform)
{
  RandomStream rng(7);
  const int n = 1000000;
  std::vector<double> bins(100, 0.0);
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    bins[static_cast<int>(u * 100)] += 1;
    sum += u;
  }
  EXPECT_LT(ChiSquare(bins, std::vector<double>(100, 0.01), n), ChiSquareBound(99));
  EXPECT_NEAR(sum / n, 0.5, 5.0 / std::sqrt(12.0 * n));
}

// Below(n) is uniform over 0..n-1 for an n that is not a power of two.
TEST(RandomStream, BelowIsUniform)
{
  RandomStream rng(9);
  const int n = 600000;
  std::vector<double> bins(7, 0.0);
  for (int i = 0; i < n; ++i)
  {
    bins[rng.Below(7)] += 1;
  }
  EXPECT_LT(ChiSquare(bins, std::vector<double>(7, 1.0 / 7), n), ChiSquareBound(6));
}

// Streams cut by Jump are uncorrelated: the sample correlation of two streams' uniforms
// is within 5 / sqrt(n) of zero.
TEST(RandomStream, StreamsAreUncorrelated)
{
  auto s = RandomStream::MakeStreams(1, 3);
  const int n = 200000;
  for (int pair = 0; pair < 2; ++pair)
  {
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; ++i)
    {
      const double x = s[pair].Uniform();
      const double y = s[pair + 1].Uniform();
      sxy += x * y;
      sx += x;
      sy += y;
      sxx += x * x;
      syy += y * y;
    }
    const double cov = sxy / n - sx / n * sy / n;
    const double r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::abs(r), 5.0 / std::sqrt(double(n)));
  }
}

// CellIndices replaces three 64-bit divisions by multiplications with reciprocals and a
// correction: it must give the divisions' quotients exactly, at every id of a small grid
// and at ids up to 2^50 (grids far beyond 1024^3), where the product rounds most.
TEST(RegularGrid, CellIndicesAreTheDivisions)
{
  const int dims[3] = { 7, 5, 4 };
  DensityField field;
  field.Scalar.assign(7 * 5 * 4, 1.0);
  field.Density.assign(7 * 5 * 4, 1.0);
  const RegularGridDensity density(dims, glm::dvec3(0.0), glm::dvec3(1.0), field);
  for (std::int64_t cell = 0; cell < 6 * 4 * 3; ++cell)
  {
    std::int64_t i = -1, j = -1, k = -1;
    density.CellIndices(cell, i, j, k);
    ASSERT_EQ(i, cell % 6);
    ASSERT_EQ(j, (cell / 6) % 4);
    ASSERT_EQ(k, cell / 24);
  }
  RandomStream rng(5);
  for (int n = 0; n < 200000; ++n)
  {
    const std::int64_t d = 1 + static_cast<std::int64_t>(rng.Below(n % 2 ? 5000 : (1u << 20)));
    const std::int64_t id = static_cast<std::int64_t>(rng.Next() >> (14 + n % 40));
    const std::int64_t q = RegularGridDensity::Quotient(id, d, 1.0 / static_cast<double>(d));
    ASSERT_EQ(q, id / d) << id << " / " << d;
    // the ids next to a multiple of d, where a rounded product lands on the wrong side
    const std::int64_t edge = (id / d) * d;
    for (std::int64_t e : { edge - 1, edge, edge + 1 })
    {
      if (e >= 0)
      {
        ASSERT_EQ(RegularGridDensity::Quotient(e, d, 1.0 / static_cast<double>(d)), e / d);
      }
    }
  }
}

// NarrowDivider's one multiplication is the division for every numerator below 2^32:
// divisors 1 (no 64-bit multiplier: n itself), small ones, powers of two and their
// neighbours up to 2^32, random ones; numerators at 0, at the multiples of d and one either
// side (where a multiplier rounded the wrong way first fails: floor instead of ceil fails at
// n = d for every d that is not a power of two), at 2^32 - 1, and at random.
TEST(RegularGrid, NarrowDividerIsTheDivision)
{
  std::vector<std::uint64_t> divisors = { 1, 2, 3, 5, 6, 7, 255, 256, 257, 1023, 1024, 1025 };
  for (int b = 11; b <= 32; ++b)
  {
    for (std::int64_t off : { -1, 0, 1 })
    {
      const std::int64_t d = (std::int64_t(1) << b) + off;
      if (d <= (std::int64_t(1) << 32))
      {
        divisors.push_back(static_cast<std::uint64_t>(d));
      }
    }
  }
  RandomStream rng(11);
  for (int n = 0; n < 300; ++n)
  {
    divisors.push_back(1 + (rng.Next() >> (32 + n % 32)));
  }
  const std::uint64_t top = (std::uint64_t(1) << 32) - 1;
  for (const std::uint64_t d : divisors)
  {
    const NarrowDivider divider(d);
    auto check = [&](std::uint64_t n)
    {
      if (n <= top)
      {
        ASSERT_EQ(divider.Quotient(n), n / d) << n << " / " << d;
      }
    };
    for (std::uint64_t n : { std::uint64_t(0), std::uint64_t(1), d - 1, d, d + 1, top - 1, top })
    {
      check(n);
    }
    const std::uint64_t last = top / d; // the largest quotient
    for (std::uint64_t q : { std::uint64_t(1), std::uint64_t(2), last / 2, last - 1, last })
    {
      check(q * d - 1);
      check(q * d);
      check(q * d + 1);
    }
    for (int n = 0; n < 2000; ++n)
    {
      const std::uint64_t q = rng.Next() % (last + 1);
      check(q * d + rng.Next() % d);
      check(rng.Next() >> 32);
    }
  }
}

// Grids of fewer than 2^32 cells find the indices by NarrowDivider, larger ones by
// Quotient: both give the divisions at ids up to their last cell, on either side of 2^32
// cells and with one-cell rows and slabs (divisor 1).
TEST(RegularGrid, CellIndicesOnEitherSideOf2To32Cells)
{
  DensityField field;                           // CellIndices reads the dimensions only
  const int grids[][3] = { { 65537, 257, 257 }, // 65536 x 256 x 256 = 2^32 cells: Quotient
    { 65536, 257, 257 },                        // 2^32 - 2^16 cells: NarrowDivider
    { 70001, 301, 301 },                        // 6.3e9 cells
    { 2, 2, 1000001 },                          // rows and slabs of one cell
    { 2, 70001, 3 } };
  RandomStream rng(12);
  for (const auto& dims : grids)
  {
    const RegularGridDensity density(dims, glm::dvec3(0.0), glm::dvec3(1.0), field);
    const std::int64_t nx = dims[0] - 1, ny = dims[1] - 1;
    const std::int64_t cells = nx * ny * (dims[2] - 1);
    std::vector<std::int64_t> ids = {
      0, 1, nx - 1, nx, nx * ny - 1, nx * ny, cells - 1, cells - 2
    };
    for (int n = 0; n < 100000; ++n)
    {
      ids.push_back(static_cast<std::int64_t>(rng.Next() % static_cast<std::uint64_t>(cells)));
    }
    for (const std::int64_t cell : ids)
    {
      if (cell < 0 || cell >= cells)
      {
        continue;
      }
      std::int64_t i = -1, j = -1, k = -1;
      density.CellIndices(cell, i, j, k);
      ASSERT_EQ(i, cell % nx) << cell;
      ASSERT_EQ(j, (cell / nx) % ny) << cell;
      ASSERT_EQ(k, cell / (nx * ny)) << cell;
    }
  }
}

// The independent draws' block search (detail::BlockAt: a count over the next
// detail::BlockWindow sums, else galloping) finds the block std::upper_bound gives, from
// any block at or below the target: targets a few blocks on, past the window, at its
// edge, near the last block (where the window does not fit) and between equal sums (empty
// blocks, which no target may land in).
TEST(IndependentDraws, BlockAtIsTheUpperBound)
{
  RandomStream rng(13);
  for (const std::size_t blocks : { std::size_t(1),
         std::size_t(5),
         std::size_t(16),
         std::size_t(17),
         std::size_t(40),
         std::size_t(3000) })
  {
    std::vector<double> prefix(blocks + 1, 0.0);
    for (std::size_t b = 0; b < blocks; ++b)
    {
      const double w = b % 7 == 3 ? 0.0 : (b % 5 == 1 ? 1e-9 : rng.Uniform()); // some empty
      prefix[b + 1] = prefix[b] + w;
    }
    const double total = prefix.back();
    auto reference = [&](double t)
    {
      return static_cast<std::size_t>(
               std::upper_bound(prefix.begin(), prefix.end(), t) - prefix.begin()) -
             1;
    };
    for (int n = 0; n < 20000; ++n)
    {
      double t = rng.Uniform() * total;
      if (n % 4 == 0) // exactly at a block's first sum
      {
        t = prefix[rng.Below(blocks)];
      }
      t = std::min(t, std::nextafter(total, 0.0)); // the sweeps' Cap: targets below the total
      const std::size_t want = reference(t);
      ASSERT_LT(want, blocks);
      // start anywhere from 40 blocks below it (galloping past the window) to the block itself
      const std::size_t back = std::min<std::size_t>(want, rng.Below(41));
      std::size_t start = want - back;
      while (start > 0 && prefix[start] > t)
      {
        --start;
      }
      ASSERT_EQ(detail::BlockAt(prefix.data(), blocks, start, t), want)
        << "blocks " << blocks << ", from " << start << ", t " << t;
      const std::size_t edge = want >= detail::BlockWindow ? want - detail::BlockWindow : 0;
      if (prefix[edge] <= t) // the window's last sum, and the first past it
      {
        ASSERT_EQ(detail::BlockAt(prefix.data(), blocks, edge, t), want);
      }
    }
  }
}

// The table reproduces weight / sum exactly (up to rounding), never returns a zero
// weight, and its draws pass a chi-square test.
TEST(AliasTable, ExactProbabilitiesAndDraws)
{
  std::vector<double> w = { 0.0, 1.0, 2.5, 0.0, 10.0, 0.25, 3.0, 7.0, 0.0, 1e-3 };
  AliasTable table;
  ASSERT_TRUE(table.Build(w));
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  const std::vector<double> p = table.Probabilities();
  std::vector<double> expected;
  for (std::size_t i = 0; i < w.size(); ++i)
  {
    expected.push_back(w[i] / total);
    EXPECT_NEAR(p[i], w[i] / total, 1e-14);
  }
  RandomStream rng(3);
  const int n = 1000000;
  std::vector<double> counts(w.size(), 0.0);
  for (int i = 0; i < n; ++i)
  {
    const std::size_t k = table.Sample(rng);
    ASSERT_GT(w[k], 0.0) << "drew a zero weight";
    counts[k] += 1;
  }
  EXPECT_LT(ChiSquare(counts, expected, n), ChiSquareBound(6));
}

// Vose's construction as written before its buffers were shared (two stacks, a copy of
// the scaled weights): the table the draws' documented number assignment is made of.
void ReferenceVose(const std::vector<double>& w,
  std::vector<double>& threshold,
  std::vector<std::uint32_t>& alias)
{
  const std::size_t n = w.size();
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  threshold.assign(n, 1.0);
  alias.resize(n);
  std::vector<double> scaled(n);
  std::vector<std::uint32_t> small, large;
  for (std::size_t i = 0; i < n; ++i)
  {
    scaled[i] = w[i] * static_cast<double>(n) / total;
    alias[i] = static_cast<std::uint32_t>(i);
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
  }
  while (!small.empty() && !large.empty())
  {
    const std::uint32_t s = small.back();
    small.pop_back();
    const std::uint32_t l = large.back();
    threshold[s] = scaled[s];
    alias[s] = l;
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0)
    {
      large.pop_back();
      small.push_back(l);
    }
  }
}

// The table is the reference construction's, column for column: each column resolves to
// itself for a coin just below its threshold and to its alias at the threshold (so both
// are checked exactly), for weights with zeros, ties, wide ranges and sizes from 1 to 10^5;
// built from a copy (Build) or in place (BuildInPlace, its stacks in the caller's doubles
// or its own).
TEST(AliasTable, SameTableAsTheReferenceConstruction)
{
  RandomStream rng(11);
  for (std::size_t n : { 1, 2, 3, 7, 64, 1000, 100000 })
  {
    for (int kind = 0; kind < 3; ++kind)
    {
      std::vector<double> w(n);
      for (double& v : w)
      {
        const double u = rng.Uniform();
        v = kind == 0 ? u : kind == 1 ? (u < 0.3 ? 0.0 : std::floor(4 * u)) : std::exp(40 * u - 20);
      }
      w[n / 2] += 1.0; // a positive weight
      std::vector<double> threshold;
      std::vector<std::uint32_t> alias;
      ReferenceVose(w, threshold, alias);
      const double total = std::accumulate(w.begin(), w.end(), 0.0);
      AliasTable copied, inPlace, ownStacks;
      ASSERT_TRUE(copied.Build(w));
      std::copy(w.begin(), w.end(), inPlace.WeightsFor(n));
      std::vector<double> scratch(n, -1.0);
      ASSERT_TRUE(inPlace.BuildInPlace(scratch.data()));
      std::copy(w.begin(), w.end(), ownStacks.WeightsFor(n));
      ASSERT_TRUE(ownStacks.BuildInPlace());
      for (const AliasTable* table : { &copied, &inPlace, &ownStacks })
      {
        ASSERT_EQ(table->Size(), n);
        ASSERT_EQ(table->TotalWeight(), total);
        for (std::size_t c = 0; c < n; ++c)
        {
          const double t = threshold[c];
          if (t > 0.0)
          {
            ASSERT_EQ(table->Resolve(c, std::nextafter(t, -1.0)), c) << n << " " << kind;
          }
          if (t < 1.0)
          {
            ASSERT_EQ(table->Resolve(c, t), alias[c]) << n << " " << kind;
          }
          else
          {
            ASSERT_EQ(table->Resolve(c, std::nextafter(1.0, 0.0)), c) << n << " " << kind;
          }
        }
      }
    }
  }
}

TEST(AliasTable, EqualWeightsAndInvalidInput)
{
  AliasTable table;
  ASSERT_TRUE(table.Build(std::vector<double>(5, 2.0)));
  for (double p : table.Probabilities())
  {
    EXPECT_DOUBLE_EQ(p, 0.2);
  }
  EXPECT_FALSE(table.Build({}));
  EXPECT_FALSE(table.Build({ 0.0, 0.0 }));
  EXPECT_FALSE(table.Build({ 1.0, -1.0 }));
  EXPECT_FALSE(table.Build({ 1.0, std::nan("") }));
  EXPECT_TRUE(table.Empty());
  // In place: the same verdicts, and an empty table after a refusal.
  const std::vector<std::vector<double>> refused = {
    {}, { 0.0, 0.0 }, { 1.0, -1.0 }, { 1.0, std::nan("") }, { 1.0, INFINITY }
  };
  for (const std::vector<double>& w : refused)
  {
    std::copy(w.begin(), w.end(), table.WeightsFor(w.size()));
    EXPECT_FALSE(table.BuildInPlace()) << w.size();
    EXPECT_TRUE(table.Empty());
  }
  std::fill_n(table.WeightsFor(5), 5, 2.0);
  ASSERT_TRUE(table.BuildInPlace());
  EXPECT_TRUE(table.Uniform());
  EXPECT_EQ(table.TotalWeight(), 10.0);
  for (double p : table.Probabilities())
  {
    EXPECT_DOUBLE_EQ(p, 0.2);
  }
}

// SplitMixAt(key, i) is output i of the SplitMix64 generator seeded with key (Steele, Lea and
// Flood 2014: state += 0x9e3779b97f4a7c15, then the mix), and SplitMixUniform its top 53 bits.
TEST(Random, SplitMixAtIsTheSequence)
{
  for (std::uint64_t key : { std::uint64_t(0), std::uint64_t(1234567), ~std::uint64_t(0) })
  {
    std::uint64_t state = key;
    for (std::uint64_t i = 0; i < 1000; ++i)
    {
      state += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = state;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      z ^= z >> 31;
      ASSERT_EQ(SplitMixAt(key, i), z) << key << " " << i;
      ASSERT_EQ(SplitMixUniform(key, i), static_cast<double>(z >> 11) * 0x1.0p-53);
    }
  }
  // The first output of seed 0 (the reference implementation's published value).
  EXPECT_EQ(SplitMixAt(0, 0), 0xe220a8397b1dcdafULL);
}

// SplitMixUniforms is SplitMixUniform bit for bit, from any first index and for any count
// (whole vectors of eight and the rest), and keys whose sums wrap modulo 2^64; on a
// processor with AVX-512 (this VM and CI's) the vector path, else the plain one.
TEST(Random, SplitMixUniformsAreSplitMixUniform)
{
  std::printf("SplitMixUniforms: %s\n",
    SplitMixUniformsVectorized() ? "AVX-512, eight at a time" : "one at a time");
  const char* off = std::getenv("METROPOLIS_NO_AVX512");
  if (off && std::string(off) == "1")
  {
    EXPECT_FALSE(SplitMixUniformsVectorized()); // TestRandomAndTablesPlain: the plain path
  }
  std::vector<double> out(200 + 1);
  for (std::uint64_t key : { std::uint64_t(0),
         std::uint64_t(0x9e3779b97f4a7c15ULL),
         ~std::uint64_t(0),
         std::uint64_t(1) << 63 })
  {
    for (std::uint64_t first : { std::uint64_t(0),
           std::uint64_t(1),
           std::uint64_t(7),
           std::uint64_t(8 * 123456789ULL),
           ~std::uint64_t(0) - 300 })
    {
      for (std::size_t count : { std::size_t(0),
             std::size_t(1),
             std::size_t(7),
             std::size_t(8),
             std::size_t(9),
             std::size_t(16),
             std::size_t(128),
             std::size_t(200) })
      {
        out.assign(out.size(), -1.0);
        SplitMixUniforms(key, first, count, out.data());
        for (std::size_t i = 0; i < count; ++i)
        {
          ASSERT_EQ(out[i], SplitMixUniform(key, first + i))
            << key << " " << first << " " << count << " " << i;
        }
        EXPECT_EQ(out[count], -1.0) << "wrote past count " << count; // nothing beyond
      }
    }
  }
}
