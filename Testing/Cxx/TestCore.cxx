// Unit tests of the sampling core, without a pipeline: the uniform-in-cell kernels, exact
// draws, the chain's invariance under each proposal kernel, and the ESS estimator (random
// streams, cell indices and the alias table: TestRandomAndTables; the transfer function:
// TestTransferFunction).
#include "Core/AliasTable.h"
#include "Core/BuildSamplingTables.h"
#include "Core/CellQuadrature.h"
#include "Core/IndependentSampler.h"
#include "Core/MethodChoice.h"
#include "Core/MetropolisChain.h"
#include "Core/MetropolisRandom.h"
#include "Core/RegularGridDensity.h"
#include "Core/SamplingTables.h"
#include "Core/TetrahedralMeshDensity.h"
#include "Core/TransferFunction.h"
#include "CoreTestFields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace metropolis;
using namespace coretest;

// Uniform in a tetrahedron: each barycentric coordinate exceeds 1/2 with probability
// (1/2)^3 = 1/8 (the four corner tetrahedra), the rest has 1/2; chi-square at 1e-5.
TEST(Kernels, UniformInTetrahedron)
{
  const glm::dvec3 p[4] = { { 0, 0, 0 }, { 2, 0, 0 }, { 0.3, 1, 0 }, { 0.2, 0.4, 3 } };
  RandomStream rng(5);
  const int n = 400000;
  std::vector<double> counts(5, 0.0);
  const glm::dmat3 m(p[1] - p[0], p[2] - p[0], p[3] - p[0]);
  const glm::dmat3 inv = glm::inverse(m);
  for (int i = 0; i < n; ++i)
  {
    const glm::dvec3 x = UniformInTetrahedron(p[0], p[1], p[2], p[3], rng);
    const glm::dvec3 b = inv * (x - p[0]);
    const double l[4] = { 1.0 - b.x - b.y - b.z, b.x, b.y, b.z };
    int which = 4;
    for (int k = 0; k < 4; ++k)
    {
      ASSERT_GE(l[k], -1e-12);
      if (l[k] > 0.5)
      {
        which = k;
      }
    }
    counts[which] += 1;
  }
  EXPECT_LT(ChiSquare(counts, { 0.125, 0.125, 0.125, 0.125, 0.5 }, n), ChiSquareBound(4));
}

// Gauss quadrature on the cube integrates degree-5 polynomials per variable exactly.
TEST(Kernels, CubeQuadrature)
{
  const double v = IntegrateOverUnitCube(
    [](const glm::dvec3& r) { return std::pow(r.x, 5) * r.y * r.y * (1 - r.z) + 3.0; });
  EXPECT_NEAR(v, 1.0 / 6 * 1.0 / 3 * 0.5 + 3.0, 1e-14);
}

namespace
{
// Run the sampler and return (cell of each point, chain offsets).
std::vector<std::int64_t> SampleCells(const SmallGrid& grid,
  const SamplingTables& tables,
  ChainSettings chain,
  std::uint64_t n,
  std::uint64_t chains)
{
  SamplerSettings settings;
  settings.NumberOfPoints = n;
  settings.NumberOfChains = chains;
  settings.Seed = 1234;
  settings.NumberOfThreads = 2;
  settings.Chain = chain;
  std::vector<std::int64_t> cells(n);
  const SamplerResult result = RunSampler(
    grid.Density,
    tables,
    settings,
    [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { cells[i] = grid.CellOf(x); },
    nullptr);
  EXPECT_TRUE(result.Completed);
  return cells;
}

// Standardised deviation of each cell's count, variance p(1-p) tau / N with tau measured
// by batch means (batches of sqrt(n) points inside a chain).
double MaxAbsZ(const std::vector<std::int64_t>& cells,
  const std::vector<double>& p,
  std::uint64_t chains)
{
  const std::uint64_t n = cells.size();
  const auto offsets = ChainOffsets(n, chains);
  double worst = 0.0;
  for (std::size_t c = 0; c < p.size(); ++c)
  {
    double observed = 0.0;
    for (std::int64_t k : cells)
    {
      observed += k == static_cast<std::int64_t>(c) ? 1.0 : 0.0;
    }
    observed /= n;
    double num = 0.0;
    double den = 0.0;
    for (std::uint64_t ch = 0; ch < chains; ++ch)
    {
      const std::uint64_t m = offsets[ch + 1] - offsets[ch];
      const std::uint64_t b = static_cast<std::uint64_t>(std::sqrt(double(m)));
      for (std::uint64_t s = offsets[ch]; s + b <= offsets[ch + 1]; s += b)
      {
        double sum = 0.0;
        for (std::uint64_t i = s; i < s + b; ++i)
        {
          const double v = cells[i] == static_cast<std::int64_t>(c) ? 1.0 : 0.0;
          sum += v;
          den += (v - observed) * (v - observed);
        }
        num += double(b) * double(b) * (sum / b - observed) * (sum / b - observed);
      }
    }
    const double tau = den > 0 ? std::max(1.0, num / den) : 1.0;
    if (p[c] <= 0.0)
    {
      EXPECT_EQ(observed, 0.0) << "points in a zero-mass cell " << c;
      continue;
    }
    const double z = (observed - p[c]) / std::sqrt(p[c] * (1 - p[c]) * tau / n);
    worst = std::max(worst, std::abs(z));
  }
  return worst;
}
}

// Exact independent draws: cell frequencies match the exact masses (chi-square at 1e-5;
// the draws are independent, so no autocorrelation enters).
TEST(Sampling, ExactDrawsFollowTheMasses)
{
  SmallGrid grid;
  const SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  const std::vector<double> p = grid.CellProbabilities(tables);
  RandomStream rng(77);
  std::vector<glm::dvec3> x;
  std::vector<Evaluation> e;
  const std::size_t n = 200000;
  ASSERT_TRUE(DrawExact(grid.Density, tables, rng, n, x, e));
  std::vector<double> counts(p.size(), 0.0);
  for (const auto& point : x)
  {
    counts[grid.CellOf(point)] += 1;
  }
  int dof = -1;
  for (double q : p)
  {
    dof += q > 0 ? 1 : 0;
  }
  EXPECT_LT(ChiSquare(counts, p, n), ChiSquareBound(dof));
}

// Each proposal kernel alone, and their mixture, leaves rho invariant: with the Exact
// rules the cell frequencies match the masses within 4.5 standard deviations (tau
// included) for walks only, jumps only, and the default mixture.
TEST(Sampling, EveryExactKernelIsInvariant)
{
  SmallGrid grid;
  const SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  const std::vector<double> p = grid.CellProbabilities(tables);
  struct Case
  {
    const char* Name;
    int JumpInterval;
    double Step;
  };
  for (const Case& c : { Case{ "walk only", 0, 1.5 },
         Case{ "jump only", 1, 1.5 },
         Case{ "mixture", 30, 1.5 },
         Case{ "long walk", 10, 8.0 } })
  {
    ChainSettings chain;
    chain.JumpInterval = c.JumpInterval;
    chain.StepLength = c.Step;
    chain.Rules = ProposalRules::Exact;
    const auto cells = SampleCells(grid, tables, chain, 400000, 8);
    EXPECT_LT(MaxAbsZ(cells, p, 8), 4.5) << c.Name;
  }
}

// The same check fails for a chain that keeps only accepted moves (the bug the paper's
// step 5 warns against): its deviations exceed 10 standard deviations.
TEST(Sampling, DroppingRejectedStepsIsCaught)
{
  SmallGrid grid;
  const SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  const std::vector<double> p = grid.CellProbabilities(tables);
  ChainSettings chain;
  chain.StepLength = 1.5;
  chain.RepeatRejected = false;
  const auto cells = SampleCells(grid, tables, chain, 400000, 8);
  EXPECT_GT(MaxAbsZ(cells, p, 8), 10.0);
}

// The batch-means ESS is about N for independent points and about N (1 - phi) / (1 + phi)
// for an AR(1) sequence with coefficient phi (within 25%: batch means with ~sqrt(n)
// batches per chain estimate tau to a few per cent, minus a small downward bias).
TEST(Sampling, EffectiveSampleSize)
{
  const std::uint64_t chains = 4;
  const std::uint64_t n = 400000;
  const auto offsets = ChainOffsets(n, chains);
  for (double phi : { 0.0, 0.9 })
  {
    std::vector<double> v(n);
    RandomStream rng(3);
    for (std::uint64_t c = 0; c < chains; ++c)
    {
      double x = 0.0;
      for (std::uint64_t i = offsets[c]; i < offsets[c + 1]; ++i)
      {
        // Sum of 12 uniforms: close to a normal.
        double g = -6.0;
        for (int k = 0; k < 12; ++k)
        {
          g += rng.Uniform();
        }
        x = (i == offsets[c] ? g / std::sqrt(1 - phi * phi) : phi * x + g);
        v[i] = x;
      }
    }
    const double ess = EffectiveSampleSize(
      offsets,
      [&](std::uint64_t i) { return glm::dvec3(v[i], 0.0, 0.0); },
      [&](std::uint64_t) { return 1.0; });
    const double expected = n * (1 - phi) / (1 + phi);
    EXPECT_NEAR(ess / expected, 1.0, 0.25) << "phi " << phi;
  }
}

// The tables keep each non-zero cell's bound as a float relative to the largest, rounded
// up: never below the cell's supremum (what exact rejection needs), within two float steps
// of it when it is a normal float, for bounds from 1e-300 to 1; the cell means written for
// port 1 are mass / volume in float, positive where the mass is.
TEST(Sampling, TablesBoundEveryCellFromAboveInFloats)
{
  const int dims[3] = { 9, 8, 7 };
  DensityField field;
  field.Function = TransferFunction({ { 0.0, 0.0, 0.5, 0.0 }, { 1.0, 1.0, 0.5, 0.0 } }, true);
  RandomStream values(5);
  const std::int64_t n = 9 * 8 * 7;
  for (std::int64_t i = 0; i < n; ++i)
  {
    // rho = 10^-(300 u) for most vertices, 0 for some.
    const double u = values.Uniform();
    field.Scalar.push_back(i % 7 == 3 ? 0.0 : std::pow(10.0, -300.0 * u * u));
  }
  field.PreClassify();
  const RegularGridDensity grid(dims, glm::dvec3(0.0), glm::dvec3(1.0, 0.5, 2.0), field);
  std::vector<float> means(static_cast<std::size_t>(grid.NumberOfCells()), -1.0f);
  std::fill(means.begin(), means.end(), 0.0f);
  const SamplingTables tables = BuildSamplingTables(grid, 2, means.data());
  ASSERT_FALSE(tables.Cells.empty());
  EXPECT_TRUE(tables.CellVolume.empty()); // equal voxels: one volume
  EXPECT_EQ(tables.UniformCellVolume, 1.0);
  auto cursor = grid.NewCursor();
  std::size_t k = 0;
  double tightest = 0.0;
  for (std::int64_t c = 0; c < grid.NumberOfCells(); ++c)
  {
    const CellSummary s = grid.Summarize(c, cursor);
    if (!(s.Bound > 0.0))
    {
      EXPECT_EQ(means[static_cast<std::size_t>(c)], 0.0f) << c;
      continue;
    }
    ASSERT_LT(k, tables.Cells.size());
    ASSERT_EQ(tables.Cells[k], c);
    ASSERT_GE(tables.Bound(k), s.Bound) << "cell " << c;
    if (s.Bound / tables.BoundScale > 1e-37)
    {
      // Two float steps of at most 2^-23 relative each.
      EXPECT_LE(tables.Bound(k), s.Bound * (1.0 + 0x1.0p-22 + 1e-15)) << "cell " << c;
      tightest = std::max(tightest, tables.Bound(k) / s.Bound - 1.0);
    }
    EXPECT_GT(means[static_cast<std::size_t>(c)], 0.0f);
    EXPECT_EQ(means[static_cast<std::size_t>(c)],
      std::max(static_cast<float>(s.Mass / s.Volume), std::numeric_limits<float>::denorm_min()));
    ++k;
  }
  EXPECT_EQ(k, tables.Cells.size());
  EXPECT_GT(tightest, 0.0);
  for (std::uint32_t v : { 1u, 7u, 1000000u })
  {
    EXPECT_GE(static_cast<double>(RelativeBoundUp(v * 1e-300, 1.0)), v * 1e-300);
  }
}

// 8- and 16-bit scalars read in place give the evaluations of a float array of the same
// values, bit for bit, and report their own width for prefetching.
// Tables built into adopted buffers (SamplingTables::AdoptBuffers, issue 28) are the tables
// built afresh, entry for entry, whether the old tables were larger or smaller; buffers
// more than twice the new size are let go (FitCapacity), so that smaller data does not keep
// the larger one's memory.
TEST(Sampling, TablesInAdoptedBuffersAreFreshTables)
{
  auto gridOf = [](int d, double cut, DensityField& field)
  {
    field = DensityField();
    field.Function = TransferFunction({ { cut, 0.0, 0.5, 0.0 }, { 1.0, 1.0, 0.5, 0.0 } }, true);
    RandomStream values(9);
    for (std::int64_t i = 0; i < std::int64_t(d) * d * d; ++i)
    {
      field.Scalar.push_back(values.Uniform());
    }
    field.PreClassify();
    const int dims[3] = { d, d, d };
    return RegularGridDensity(dims, glm::dvec3(0.0), glm::dvec3(1.0), field);
  };
  auto same = [](const SamplingTables& a, const SamplingTables& b)
  {
    bool equal = a.Cells.size() == b.Cells.size() && a.CellBound == b.CellBound &&
                 a.TotalMass == b.TotalMass && a.SupportVolume == b.SupportVolume &&
                 a.BoundScale == b.BoundScale && a.CellMassUp == b.CellMassUp &&
                 a.IndependentBlockSums == b.IndependentBlockSums;
    for (std::size_t c = 0; equal && c < a.Cells.size(); ++c)
    {
      equal = a.Cells[c] == b.Cells[c];
    }
    return equal;
  };
  // Large then small (a tenth of the cells), small then large, and the same size again.
  const int sizes[4][2] = { { 48, 0 }, { 20, 0 }, { 48, 0 }, { 48, 1 } };
  DensityField oldField, newField;
  RegularGridDensity previous = gridOf(sizes[0][0], 0.3, oldField);
  SamplingTables old = BuildSamplingTables(previous, 2);
  old.IndependentPrefix(old.ByMass(previous), true, 2);
  for (int k = 1; k < 4; ++k)
  {
    const double cut = sizes[k][1] ? 0.6 : 0.3;
    DensityField field;
    const RegularGridDensity grid = gridOf(sizes[k][0], cut, field);
    SamplingTables recycled = std::move(old);
    SamplingTables built = BuildSamplingTables(grid, 2, nullptr, &recycled);
    built.IndependentPrefix(built.ByMass(grid), true, 2);
    SamplingTables fresh = BuildSamplingTables(grid, 2);
    fresh.IndependentPrefix(fresh.ByMass(grid), true, 2);
    EXPECT_TRUE(same(built, fresh)) << "step " << k;
    EXPECT_LE(built.CellBound.capacity(), 2 * built.CellBound.size() + 4096) << "step " << k;
    EXPECT_LE(built.CellMassUp.capacity(), 2 * built.CellMassUp.size() + 4096) << "step " << k;
    oldField = std::move(field); // the tables refer to no field: only their buffers move on
    old = std::move(built);
  }
}

// FloatAbove (the tables' rounding up) is std::nextafter(f, +infinity) for every float:
// zeros, subnormals, normals, the largest finite, infinities, NaN, negatives.
TEST(Sampling, FloatAboveIsNextAfterTowardsInfinity)
{
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> values = { 0.0f,
    -0.0f,
    std::numeric_limits<float>::denorm_min(),
    std::numeric_limits<float>::min(),
    std::nextafter(std::numeric_limits<float>::min(), 0.0f),
    1.0f,
    -1.0f,
    std::numeric_limits<float>::max(),
    -std::numeric_limits<float>::max(),
    inf,
    -inf,
    -std::numeric_limits<float>::denorm_min() };
  RandomStream rng(7);
  for (int i = 0; i < 100000; ++i)
  {
    std::uint32_t bits = static_cast<std::uint32_t>(rng.Next());
    float f;
    std::memcpy(&f, &bits, sizeof f);
    values.push_back(f);
  }
  for (const float f : values)
  {
    const float want = std::nextafter(f, inf);
    const float got = FloatAbove(f);
    if (std::isnan(f))
    {
      EXPECT_TRUE(std::isnan(got));
      continue;
    }
    std::uint32_t a, b;
    std::memcpy(&a, &want, sizeof a);
    std::memcpy(&b, &got, sizeof b);
    ASSERT_EQ(a, b) << f;
  }
}

// The pre-classification's own check of scalars read in place (CheckFinite, which replaces
// the range pass before it when a transfer function is given): finite floats give the
// unchecked floats of rho bit for bit and their exact least and largest; one NaN or inf
// leaves nothing in place and counts them (the caller copies); integers need no check.
TEST(Sampling, InPlaceScalarsCheckedWhileClassified)
{
  const std::int64_t n = 1000;
  const TransferFunction function({ { 0.2, 0.0, 0.5, 0.0 }, { 0.7, 1.0, 0.5, 0.0 } }, true);
  std::vector<float> scalars(static_cast<std::size_t>(n));
  RandomStream values(31);
  for (float& v : scalars)
  {
    v = static_cast<float>(2.0 * values.Uniform() - 0.5);
  }
  const auto [low, high] = std::minmax_element(scalars.begin(), scalars.end());
  for (int threads : { 1, 3 })
  {
    DensityField checked, unchecked;
    checked.Function = unchecked.Function = function;
    checked.ScalarInPlace = unchecked.ScalarInPlace = scalars.data();
    checked.CheckFinite = true;
    ASSERT_TRUE(checked.PreClassifyScalarsInPlace(n, threads));
    ASSERT_TRUE(unchecked.PreClassifyScalarsInPlace(n, threads));
    ASSERT_TRUE(checked.ScalarRangeFound);
    EXPECT_FALSE(unchecked.ScalarRangeFound);
    EXPECT_EQ(checked.ScalarRange[0], static_cast<double>(*low));
    EXPECT_EQ(checked.ScalarRange[1], static_cast<double>(*high));
    EXPECT_EQ(std::memcmp(checked.RhoData(), unchecked.RhoData(), sizeof(float) * n), 0);
    EXPECT_EQ(checked.ScalarInPlace, scalars.data());
    std::vector<float> bad = scalars;
    bad[17] = std::numeric_limits<float>::quiet_NaN();
    bad[999] = -std::numeric_limits<float>::infinity();
    DensityField refused;
    refused.Function = function;
    refused.ScalarInPlace = bad.data();
    refused.CheckFinite = true;
    EXPECT_FALSE(refused.PreClassifyScalarsInPlace(n, threads));
    EXPECT_EQ(refused.NonFiniteInPlace, 2);
    EXPECT_EQ(refused.ScalarInPlace, nullptr);
    EXPECT_TRUE(refused.RhoFloat.empty() && refused.Interleaved.empty() && refused.Compact.empty());
  }
}

TEST(Sampling, IntegerScalarsInPlaceEqualTheirFloatValues)
{
  const int dims[3] = { 6, 5, 4 };
  const std::int64_t n = 6 * 5 * 4;
  const TransferFunction function({ { 10.0, 0.0, 0.5, 0.0 }, { 200.0, 1.0, 0.5, 0.0 } }, true);
  std::vector<float> asFloat(static_cast<std::size_t>(n));
  std::vector<unsigned char> bytes(static_cast<std::size_t>(n));
  std::vector<std::int16_t> shorts(static_cast<std::size_t>(n));
  RandomStream values(11);
  for (std::size_t i = 0; i < asFloat.size(); ++i)
  {
    bytes[i] = static_cast<unsigned char>(255.0 * values.Uniform());
    shorts[i] = static_cast<std::int16_t>(bytes[i]);
    asFloat[i] = static_cast<float>(bytes[i]);
  }
  DensityField a, b, c;
  a.Function = b.Function = c.Function = function;
  ASSERT_TRUE(a.PreClassifyInPlace(asFloat.data(), n));
  ASSERT_TRUE(b.PreClassifyInPlace(bytes.data(), n));
  ASSERT_TRUE(c.PreClassifyInPlace(shorts.data(), n));
  EXPECT_EQ(a.InPlaceWidth(), 4);
  EXPECT_EQ(b.InPlaceWidth(), 1);
  EXPECT_EQ(c.InPlaceWidth(), 2);
  const RegularGridDensity ga(dims, glm::dvec3(0.0), glm::dvec3(1.0), a);
  const RegularGridDensity gb(dims, glm::dvec3(0.0), glm::dvec3(1.0), b);
  const RegularGridDensity gc(dims, glm::dvec3(0.0), glm::dvec3(1.0), c);
  auto ca = ga.NewCursor();
  auto cb = gb.NewCursor();
  auto cc = gc.NewCursor();
  RandomStream rng(12);
  for (int t = 0; t < 5000; ++t)
  {
    const glm::dvec3 x(5.0 * rng.Uniform(), 4.0 * rng.Uniform(), 3.0 * rng.Uniform());
    Evaluation ea, eb, ec;
    ASSERT_TRUE(ga.Evaluate(x, ca, ea) && gb.Evaluate(x, cb, eb) && gc.Evaluate(x, cc, ec));
    gb.Prefetch(x);
    ASSERT_EQ(ea.Density, eb.Density);
    ASSERT_EQ(ea.Scalar, eb.Scalar);
    ASSERT_EQ(ea.Density, ec.Density);
    ASSERT_EQ(ea.Scalar, ec.Scalar);
  }
}

/// q's evaluations at 20,000 random positions inside the layout tests' 7 x 6 x 5 grid (origin
/// 0.5, spacing (1, 2, 0.5)), bit for bit p's.
void ExpectSameEvaluations(const RegularGridDensity& p,
  const RegularGridDensity& q,
  RandomStream& rng)
{
  auto cp = p.NewCursor();
  auto cq = q.NewCursor();
  for (int t = 0; t < 20000; ++t)
  {
    const glm::dvec3 x(
      0.5 + 6.2 * rng.Uniform(), 0.5 + 10.2 * rng.Uniform(), 0.5 + 2.2 * rng.Uniform());
    Evaluation ep, eq;
    ASSERT_EQ(p.Evaluate(x, cp, ep), q.Evaluate(x, cq, eq));
    ASSERT_EQ(ep.Density, eq.Density);
    ASSERT_EQ(ep.Scalar, eq.Scalar);
  }
}

// The compact layout (PreClassifyCompact: rho and the scalar as two floats, for scalars
// that are exactly floats) holds the values of two separate double arrays with the scalars
// and float-rounded rho: every evaluation, cell summary and chain point is bit for bit
// the same, and rho differs from the transfer function by a float's rounding only. A field
// with a non-zero rho below the smallest normal float falls back to double pairs with the
// exact values.
TEST(Sampling, CompactLayoutIsTheFloatRoundedField)
{
  for (bool cells : { false, true })
  {
    const int dims[3] = { 7, 6, 5 };
    const std::int64_t n = cells ? 6 * 5 * 4 : 7 * 6 * 5;
    const TransferFunction function({ { 1.0, 0.0, 0.5, 0.0 },
                                      { 1.4, 0.0, 0.5, 0.0 },
                                      { 2.2, 0.7, 0.5, 0.3 },
                                      { 3.0, 1.0, 0.5, 0.0 } },
      true);
    DensityField separate;
    DensityField compact;
    separate.CellCentred = compact.CellCentred = cells;
    separate.Function = compact.Function = function;
    compact.Compact.resize(2 * static_cast<std::size_t>(n));
    RandomStream values(3);
    for (std::int64_t i = 0; i < n; ++i)
    {
      const float s = i == 5
                        ? std::nanf("")
                        : (i == 9 ? INFINITY : static_cast<float>(1.0 + 2.0 * values.Uniform()));
      compact.Compact[2 * static_cast<std::size_t>(i) + 1] = s;
      const bool finite = std::isfinite(s);
      separate.Scalar.push_back(finite ? s : 0.0);
      separate.Density.push_back(finite ? static_cast<float>(function(s)) : 0.0);
      if (finite)
      {
        EXPECT_LE(std::abs(separate.Density.back() - function(s)), 0x1.0p-24 * function(s));
      }
    }
    ASSERT_TRUE(compact.PreClassifyCompact());
    ASSERT_TRUE(compact.Interleaved.empty());
    EXPECT_EQ(compact.DensityAt(5), 0.0);
    EXPECT_EQ(compact.ScalarAt(9), 0.0);
    const RegularGridDensity a(dims, glm::dvec3(0.5), glm::dvec3(1.0, 2.0, 0.5), separate);
    const RegularGridDensity b(dims, glm::dvec3(0.5), glm::dvec3(1.0, 2.0, 0.5), compact);
    auto ca = a.NewCursor();
    auto cb = b.NewCursor();
    RandomStream rng(4);
    ExpectSameEvaluations(a, b, rng);
    for (std::int64_t c = 0; c < a.NumberOfCells(); ++c)
    {
      const CellSummary sa = a.Summarize(c, ca);
      const CellSummary sb = b.Summarize(c, cb);
      ASSERT_EQ(sa.Mass, sb.Mass);
      ASSERT_EQ(sa.Bound, sb.Bound);
    }
    const SamplingTables ta = BuildSamplingTables(a, 1);
    const SamplingTables tb = BuildSamplingTables(b, 1);
    SamplerSettings settings;
    settings.NumberOfPoints = 5000;
    settings.NumberOfChains = 3;
    settings.Seed = 9;
    settings.Chain.StepLength = 1.5;
    std::vector<glm::dvec3> pa(5000), pb(5000);
    RunSampler(
      a,
      ta,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { pa[i] = x; },
      nullptr);
    RunSampler(
      b,
      tb,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { pb[i] = x; },
      nullptr);
    EXPECT_TRUE(pa == pb) << (cells ? "cell data" : "point data");

    // The split layout (a finite float array read in place, rho as floats): the compact
    // layout's values, bit for bit.
    std::vector<float> inPlace(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i)
    {
      inPlace[static_cast<std::size_t>(i)] = static_cast<float>(compact.ScalarAt(i));
    }
    DensityField split;
    split.CellCentred = cells;
    split.Function = function;
    ASSERT_TRUE(split.PreClassifyInPlace(inPlace.data(), n));
    ASSERT_EQ(split.ScalarInPlace, inPlace.data());
    ASSERT_EQ(split.RhoFloat.size(), static_cast<std::size_t>(n));
    const RegularGridDensity c(dims, glm::dvec3(0.5), glm::dvec3(1.0, 2.0, 0.5), split);
    // q's points (its tables built on 2 threads).
    auto pointsOf = [&](const RegularGridDensity& q, const SamplingTables& tq)
    {
      std::vector<glm::dvec3> points(5000);
      RunSampler(
        q,
        tq,
        settings,
        [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { points[i] = x; },
        nullptr);
      return points;
    };
    ExpectSameEvaluations(b, c, rng);
    const SamplingTables tc = BuildSamplingTables(c, 2);
    const std::vector<glm::dvec3> pc = pointsOf(c, tc);
    EXPECT_TRUE(pb == pc) << (cells ? "cell data" : "point data") << ": in place";
    // The Computed layout (no floats stored: rho from the scalars where read): the split
    // layout's values, evaluations, tables and points, bit for bit.
    DensityField computed;
    computed.CellCentred = cells;
    computed.Function = function;
    ASSERT_TRUE(computed.PreClassifyInPlace(inPlace.data(), n, 2, nullptr, true));
    ASSERT_TRUE(computed.RhoComputed);
    EXPECT_TRUE(computed.RhoFloat.empty());
    EXPECT_STREQ(computed.StorageName(), "Computed");
    EXPECT_EQ(computed.RhoRange[0], split.RhoRange[0]);
    EXPECT_EQ(computed.RhoRange[1], split.RhoRange[1]);
    for (std::int64_t i = 0; i < n; ++i)
    {
      ASSERT_EQ(computed.DensityAt(i), split.DensityAt(i)) << i;
      ASSERT_EQ(computed.ScalarAt(i), split.ScalarAt(i)) << i;
    }
    const RegularGridDensity d(dims, glm::dvec3(0.5), glm::dvec3(1.0, 2.0, 0.5), computed);
    ExpectSameEvaluations(c, d, rng);
    const SamplingTables td = BuildSamplingTables(d, 2);
    EXPECT_EQ(td.TotalMass, tc.TotalMass);
    EXPECT_TRUE(pointsOf(d, td) == pc) << (cells ? "cell data" : "point data") << ": computed";
    // Out of a float's range: nothing is used in place.
    DensityField wide;
    wide.Function = TransferFunction({ { 0.0, 1e-300, 0.5, 0.0 }, { 9.0, 1.0, 0.5, 0.0 } }, true);
    EXPECT_FALSE(wide.PreClassifyInPlace(inPlace.data(), n));
    EXPECT_EQ(wide.ScalarInPlace, nullptr);
    EXPECT_TRUE(wide.RhoFloat.empty());
    EXPECT_FALSE(wide.PreClassifyInPlace(inPlace.data(), n, 2, nullptr, true));
    EXPECT_EQ(wide.ScalarInPlace, nullptr);
    EXPECT_FALSE(wide.RhoComputed);

    // rho down to 1e-300 (the extremes tests' range): not a float; the exact double pairs.
    DensityField tiny;
    tiny.CellCentred = cells;
    tiny.Function = TransferFunction({ { 1.0, 1e-300, 0.5, 0.0 }, { 3.0, 1.0, 0.5, 0.0 } }, true);
    tiny.Compact = compact.Compact;
    for (std::int64_t i = 0; i < n; ++i)
    {
      tiny.Compact[2 * static_cast<std::size_t>(i) + 1] =
        i == 0 ? 1.0f : static_cast<float>(2.0 + i % 2);
    }
    EXPECT_FALSE(tiny.PreClassifyCompact());
    ASSERT_TRUE(tiny.Compact.empty());
    ASSERT_EQ(tiny.Interleaved.size(), 2 * static_cast<std::size_t>(n));
    EXPECT_EQ(tiny.DensityAt(0), 1e-300);
    EXPECT_EQ(tiny.DensityAt(1), tiny.Function(3.0));
    EXPECT_EQ(tiny.ScalarAt(1), 3.0);
  }
}

// The sampler's pre-classification (PreClassify: rho and the scalar interleaved) holds the
// values of two separate arrays classified one by one (non-finite scalars: rho 0, scalar
// 0): every evaluation, cell summary and chain point is bit for bit the same, for vertex
// and cell data.
TEST(Sampling, InterleavedLayoutChangesNothing)
{
  for (bool cells : { false, true })
  {
    const int dims[3] = { 7, 6, 5 };
    const std::int64_t n = cells ? 6 * 5 * 4 : 7 * 6 * 5;
    const TransferFunction function({ { 1.0, 0.0, 0.5, 0.0 },
                                      { 1.4, 0.0, 0.5, 0.0 },
                                      { 2.2, 0.7, 0.5, 0.0 },
                                      { 3.0, 1.0, 0.5, 0.0 } },
      true);
    DensityField separate;
    DensityField interleaved;
    separate.CellCentred = interleaved.CellCentred = cells;
    separate.Function = interleaved.Function = function;
    RandomStream values(3);
    for (std::int64_t i = 0; i < n; ++i)
    {
      const double s = i == 5 ? std::nan("") : (i == 9 ? INFINITY : 1.0 + 2.0 * values.Uniform());
      interleaved.Scalar.push_back(s);
      separate.Scalar.push_back(std::isfinite(s) ? s : 0.0);
      separate.Density.push_back(std::isfinite(s) ? function(s) : 0.0);
    }
    interleaved.PreClassify();
    ASSERT_TRUE(interleaved.Density.empty());
    ASSERT_TRUE(interleaved.Scalar.empty());
    ASSERT_EQ(interleaved.Interleaved.size(), static_cast<std::size_t>(2 * n));
    EXPECT_EQ(interleaved.DensityAt(5), 0.0);
    EXPECT_EQ(interleaved.ScalarAt(9), 0.0);
    const RegularGridDensity a(dims, glm::dvec3(0.5), glm::dvec3(1.0, 2.0, 0.5), separate);
    const RegularGridDensity b(dims, glm::dvec3(0.5), glm::dvec3(1.0, 2.0, 0.5), interleaved);
    auto ca = a.NewCursor();
    auto cb = b.NewCursor();
    RandomStream rng(4);
    ExpectSameEvaluations(a, b, rng);
    for (std::int64_t c = 0; c < a.NumberOfCells(); ++c)
    {
      const CellSummary sa = a.Summarize(c, ca);
      const CellSummary sb = b.Summarize(c, cb);
      ASSERT_EQ(sa.Mass, sb.Mass);
      ASSERT_EQ(sa.Bound, sb.Bound);
    }
    for (std::int64_t s = 0; s < a.NumberOfSites(); ++s)
    {
      ASSERT_EQ(a.SiteDensity(s), b.SiteDensity(s));
    }
    const SamplingTables ta = BuildSamplingTables(a, 1);
    const SamplingTables tb = BuildSamplingTables(b, 1);
    SamplerSettings settings;
    settings.NumberOfPoints = 5000;
    settings.NumberOfChains = 3;
    settings.Seed = 9;
    settings.Chain.StepLength = 1.5;
    std::vector<glm::dvec3> pa(5000), pb(5000);
    RunSampler(
      a,
      ta,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { pa[i] = x; },
      nullptr);
    RunSampler(
      b,
      tb,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { pb[i] = x; },
      nullptr);
    EXPECT_TRUE(pa == pb) << (cells ? "cell data" : "point data");
  }
}

namespace
{
// The documented independent draws, one chain and one candidate at a time: sweeps of
// m = min(2^16, max(4096, 2^20 / chains), points still to draw) candidates; per sweep m + 1
// exponential numbers from the chain's stream (their partial sums over the total, times
// the total weight, are the sorted targets; each falls in one block of 8 cells by its sum
// of cell weights: volume x bound, or the exact mass where rho is trilinear), a key, and
// per candidate j SplitMix numbers 8j (its cell in the block), 8j+1..8j+3 (its point in the
// cell, uniform), 8j+7 (u, against the bound); by mass, 8j picks the cell by its mass rounded
// up to a float (relative to MassScale) and the cell is kept when 8j's excess in it is below
// its exact mass, and 8j+1..8j+7 draw its point from rho itself; the accepted ones shuffled
// with the chain's stream. Blocks found by binary search, not the sampler's galloping from a
// slice.
// The reference's cells: a cell's weight (volume x bound, or its exact mass rounded up to a
// float where rho is trilinear in it), the blocks' prefix sums, the block of a target (by
// binary search) and the cell of v in a block with v's excess in it.
template<class Density>
struct ReferenceCells
{
  const Density& Field;
  const SamplingTables& Tables;
  const bool ByMass;
  std::vector<double> Prefix;

  ReferenceCells(const Density& density, const SamplingTables& tables)
    : Field(density)
    , Tables(tables)
    , ByMass(DrawsByMass(density))
  {
    const std::size_t blocks = (tables.Cells.size() + Block - 1) / Block;
    this->Prefix.assign(blocks + 1, 0.0);
    for (std::size_t b = 0; b < blocks; ++b)
    {
      double w = 0.0;
      for (std::size_t c = b * Block; c < this->End(b); ++c)
      {
        w += this->Weight(c);
      }
      this->Prefix[b + 1] = this->Prefix[b] + w;
    }
  }
  static constexpr std::size_t Block = SamplingTables::IndependentBlock;
  std::size_t End(std::size_t b) const
  {
    return std::min(this->Tables.Cells.size(), (b + 1) * Block);
  }
  double Total() const { return this->Prefix.back(); }
  /// Entry c's exact mass relative to MassScale (by mass only).
  double Exact(std::size_t c) const
  {
    if constexpr (HasCellMass<Density>::value)
    {
      return this->Field.CellMass(this->Tables.Cells[c]) * this->Tables.MassScale();
    }
    return 0.0;
  }
  double Weight(std::size_t c) const
  {
    if (this->ByMass)
    {
      const double exact = this->Exact(c);
      float up = static_cast<float>(exact);
      if (static_cast<double>(up) < exact)
      {
        up = std::nextafter(up, 1e30f);
      }
      EXPECT_GE(static_cast<double>(up), exact);
      return static_cast<double>(up);
    }
    return this->Tables.Volume(c) * this->Tables.Bound(c);
  }
  std::size_t BlockOf(double t) const
  {
    return static_cast<std::size_t>(
      std::upper_bound(this->Prefix.begin(), this->Prefix.end() - 1, t) - this->Prefix.begin() - 1);
  }
  std::pair<std::size_t, double> CellIn(std::size_t b, double v) const
  {
    double sum = 0.0;
    for (std::size_t c = b * Block; c < this->End(b); ++c)
    {
      sum += this->Weight(c);
    }
    double at = 0.0;
    for (std::size_t c = b * Block; c < this->End(b); ++c)
    {
      const double before = at;
      at += this->Weight(c);
      if (v * sum < at)
      {
        return { c, v * sum - before };
      }
    }
    ADD_FAILURE() << "v at the block's edge";
    return { this->End(b) - 1, 0.0 };
  }
};

// Candidate j of a sweep of key `key` at target t: its point into x, and whether it is
// accepted (by mass: its cell kept, with probability exact / stored mass).
template<class Density>
bool ReferenceCandidate(const ReferenceCells<Density>& cells,
  std::uint64_t key,
  std::uint64_t j,
  double t,
  typename Density::Cursor& cursor,
  glm::dvec3& x)
{
  const Density& density = cells.Field;
  const SamplingTables& tables = cells.Tables;
  const auto [k, excess] = cells.CellIn(cells.BlockOf(t), SplitMixUniform(key, 8 * j));
  double r[7];
  for (int n = 0; n < 7; ++n)
  {
    r[n] = SplitMixUniform(key, 8 * j + 1 + n);
  }
  x = density.PointInCell(tables.Cells[k], r);
  if constexpr (HasCellMass<Density>::value)
  {
    if (cells.ByMass)
    {
      x = density.PointInCellByDensity(tables.Cells[k], r);
    }
  }
  Evaluation e;
  if (!(density.Evaluate(x, cursor, e) && e.Density > 0.0))
  {
    return false;
  }
  return cells.ByMass ? excess < cells.Exact(k)
                      : SplitMixUniform(key, 8 * j + 7) * tables.Bound(k) < e.Density;
}

template<class Density>
std::vector<glm::dvec3> SequentialIndependentDraws(const Density& density,
  const SamplingTables& tables,
  std::uint64_t seed,
  std::uint64_t n,
  std::uint64_t chains)
{
  const ReferenceCells<Density> cells(density, tables);
  const double total = cells.Total();
  const std::uint64_t sweep =
    std::min<std::uint64_t>(65536, std::max<std::uint64_t>(4096, (1u << 20) / chains));
  std::vector<RandomStream> streams = RandomStream::MakeStreams(seed, chains + 1);
  const std::vector<std::uint64_t> offsets = ChainOffsets(n, chains);
  std::vector<glm::dvec3> points(n);
  for (std::uint64_t ch = 0; ch < chains; ++ch)
  {
    RandomStream& rng = streams[ch];
    auto cursor = density.NewCursor();
    std::uint64_t i = offsets[ch];
    while (i < offsets[ch + 1])
    {
      const std::uint64_t m = std::min(sweep, offsets[ch + 1] - i);
      std::vector<double> sums(m);
      double s = 0.0;
      for (std::uint64_t j = 0; j < m; ++j)
      {
        s -= std::log(1.0 - rng.Uniform());
        sums[j] = s;
      }
      s -= std::log(1.0 - rng.Uniform());
      const std::uint64_t key = rng.Next();
      std::vector<glm::dvec3> accepted;
      for (std::uint64_t j = 0; j < m; ++j)
      {
        const double t = std::min(sums[j] * (total / s), std::nextafter(total, 0.0));
        glm::dvec3 x;
        if (ReferenceCandidate(cells, key, j, t, cursor, x))
        {
          accepted.push_back(x);
        }
      }
      for (std::size_t q = accepted.size(); q-- > 1;)
      {
        std::swap(accepted[q], accepted[rng.Below(q + 1)]);
      }
      for (const glm::dvec3& x : accepted)
      {
        points[i++] = x;
      }
    }
  }
  return points;
}

// The sampler's points, pass by pass, put back in one-pass order (chain c's points
// of each pass follow its points of the passes before).
template<class Density>
std::vector<glm::dvec3> BatchedIndependentDraws(const Density& density,
  const SamplingTables& tables,
  std::uint64_t seed,
  std::uint64_t n,
  std::uint64_t chains,
  int threads,
  int passes)
{
  SamplerSettings settings;
  settings.NumberOfPoints = n;
  settings.NumberOfChains = chains;
  settings.Seed = seed;
  settings.NumberOfThreads = threads;
  SamplerState<Density> state;
  const std::vector<std::uint64_t> whole = ChainOffsets(n, chains);
  std::vector<std::uint64_t> next(whole.begin(), whole.end() - 1);
  std::vector<glm::dvec3> points(n, glm::dvec3(-1.0));
  for (int pass = 0; pass < passes; ++pass)
  {
    const std::vector<std::uint64_t> offsets = PassOffsets(whole, pass, passes);
    std::vector<glm::dvec3> got(offsets.back());
    const SamplerResult result = RunIndependentSamplerPass(
      density,
      tables,
      settings,
      state,
      pass,
      passes,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { got[i] = x; },
      nullptr);
    EXPECT_TRUE(result.Completed);
    for (std::uint64_t ch = 0; ch < chains; ++ch)
    {
      for (std::uint64_t i = offsets[ch]; i < offsets[ch + 1]; ++i)
      {
        points[next[ch]++] = got[i];
      }
    }
  }
  return points;
}
} // namespace

// The independent sampler runs all chains' sweeps together, slice by slice of the cells on
// all threads, as a pipeline of lookups (and, on tetrahedra, evaluates each candidate in
// the cell it was drawn in): its points are the documented ones of one chain and one
// candidate at a time, for 1 and 2 threads, in 1 or 3 passes (a sweep that straddles a
// pass is carried over), with sweeps of 65,536 (5 chains) and of 4,096 (300 chains).
TEST(Sampling, SweptIndependentDrawsAreTheSequentialOnes)
{
  const SmallGrid grid;
  const SmallTetrahedra tets;
  const SamplingTables gridTables = BuildSamplingTables(grid.Density, 2);
  const SamplingTables tetTables = tets.Tables();
  const std::uint64_t seed = 77;
  // n: more than a sweep a chain, and not a multiple of it.
  for (const auto& [n, chains] : { std::pair<std::uint64_t, std::uint64_t>{ 400011, 5 },
         std::pair<std::uint64_t, std::uint64_t>{ 1500007, 300 } })
  {
    const auto gridExpected = SequentialIndependentDraws(grid.Density, gridTables, seed, n, chains);
    const auto tetExpected = SequentialIndependentDraws(*tets.Density, tetTables, seed, n, chains);
    for (int threads : { 1, 2 })
    {
      for (int passes : { 1, 3 })
      {
        EXPECT_TRUE(gridExpected == BatchedIndependentDraws(
                                      grid.Density, gridTables, seed, n, chains, threads, passes))
          << "grid, " << chains << " chains, " << threads << " threads, " << passes << " passes";
        EXPECT_TRUE(tetExpected == BatchedIndependentDraws(
                                     *tets.Density, tetTables, seed, n, chains, threads, passes))
          << "tetrahedra, " << chains << " chains, " << threads << " threads, " << passes
          << " passes";
      }
    }
  }
}

// By mass, a cell is drawn by its stored float mass (at or above the exact one, within a
// float step) and kept with probability exact / stored, so the stored masses only propose:
// with them inflated 1x, 3x and 5x in turn (far
// beyond the float rounding they absorb), the cells still come by their exact masses
// (chi-square at 1e-5) and the share kept is sum exact / sum stored within 5 sd. Keeping
// every drawn cell would shift a 5x cell's share by a factor near 5 / 3.
TEST(Sampling, StoredMassesOnlyProposeCells)
{
  SmallGrid grid;
  {
    // As built: each stored mass at or above the exact one, within a float step.
    const SamplingTables built = BuildSamplingTables(grid.Density, 1);
    ASSERT_FALSE(IndependentPrefixFor(built, grid.Density, 1).empty());
    ASSERT_EQ(built.CellMassUp.size(), built.Cells.size());
    for (std::size_t c = 0; c < built.Cells.size(); ++c)
    {
      const double exact = grid.Density.CellMass(built.Cells[c]) * built.MassScale();
      const double stored = static_cast<double>(built.CellMassUp[c]);
      EXPECT_GE(stored, exact) << "cell entry " << c;
      EXPECT_LE(stored, exact * (1.0 + 0x1.0p-23)) << "cell entry " << c;
    }
  }
  const SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  struct Inflated
  {
    const SamplingTables* Tables;
    const RegularGridDensity* Density;
    void operator()(std::size_t first, std::size_t end, double* w) const
    {
      this->Tables->ByMass (*this->Density)(first, end, w);
      for (std::size_t c = first; c < end; ++c)
      {
        w[c - first] *= 1.0 + 2.0 * static_cast<double>(c % 3);
      }
    }
  };
  ASSERT_FALSE(tables.IndependentPrefix(Inflated{ &tables, &grid.Density }, true, 1).empty());
  double exact = 0.0, stored = 0.0;
  for (std::size_t c = 0; c < tables.Cells.size(); ++c)
  {
    exact += grid.Density.CellMass(tables.Cells[c]) * tables.MassScale();
    stored += static_cast<double>(tables.CellMassUp[c]);
  }
  const std::vector<double> p = grid.CellProbabilities(tables);
  SamplerSettings settings;
  settings.NumberOfPoints = 300000;
  settings.NumberOfChains = 4;
  settings.NumberOfThreads = 2;
  settings.Seed = 5;
  std::vector<std::int64_t> cellOf(settings.NumberOfPoints, -1); // written from all threads
  const SamplerResult result = RunIndependentSampler(
    grid.Density,
    tables,
    settings,
    [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { cellOf[i] = grid.CellOf(x); },
    nullptr);
  ASSERT_TRUE(result.Completed);
  std::vector<double> counts(p.size(), 0.0);
  for (std::int64_t c : cellOf)
  {
    ASSERT_GE(c, 0);
    counts[static_cast<std::size_t>(c)] += 1;
  }
  ASSERT_TRUE(tables.IndependentByMass); // the inflated table was used, not rebuilt
  int dof = -1;
  for (double q : p)
  {
    dof += q > 0 ? 1 : 0;
  }
  const double n = static_cast<double>(settings.NumberOfPoints);
  EXPECT_LT(ChiSquare(counts, p, n), ChiSquareBound(dof));
  const double a = exact / stored;
  const double steps = static_cast<double>(result.Statistics.Steps);
  const double kept = static_cast<double>(result.Statistics.Accepted) / steps;
  EXPECT_NEAR(kept, a, 5.0 * std::sqrt(a * (1.0 - a) / steps))
    << "kept " << kept << ", expected " << a;
  std::cout << "stored masses inflated 1x/3x/5x: kept " << kept << " of the cells drawn (expected "
            << a << "), chi-square " << ChiSquare(counts, p, n) << " (bound " << ChiSquareBound(dof)
            << ")\n";
}

// PointInCellByDensity draws from the trilinear rho inside a cell (a corner by its value,
// then per axis the max or min of two uniform numbers): over 4 x 4 x 4 sub-cubes of one
// anisotropic voxel with corners 0, 0.5, 2, 0, 1, 3, 0.25, 0 (two zero corners, and at
// 1e-300 times those), the counts of 400,000 draws give a chi-square against the exact
// sub-cube integrals (the trilinear weights integrate axis by axis) below the 1 - 1e-6
// quantile for 63 degrees of freedom (Wilson-Hilferty). A 5% bias in a sub-cube's share
// would add about 0.05^2 N / 64 ~ 16 per such sub-cube; a max and a min swapped, or the
// corners in the wrong order, move shares by far more.
TEST(Sampling, PointsInACellFollowTheTrilinearDensity)
{
  const int dims[3] = { 2, 2, 2 };
  const double corners[8] = { 0.0, 0.5, 2.0, 0.0, 1.0, 3.0, 0.25, 0.0 }; // vtkVoxel order
  const glm::dvec3 origin(1.0, -2.0, 0.5), spacing(0.5, 2.0, 1.25);
  for (double scale : { 1.0, 1e-300 })
  {
    DensityField field;
    for (double c : corners)
    {
      field.Density.push_back(c * scale);
      field.Scalar.push_back(c);
    }
    const RegularGridDensity density(dims, origin, spacing, field);
    ASSERT_TRUE(density.DrawsCellsByMass());
    double mean = 0.0;
    for (double c : corners)
    {
      mean += c / 8.0;
    }
    EXPECT_NEAR(density.CellMass(0) / scale, mean * spacing.x * spacing.y * spacing.z, 1e-14);
    constexpr int n = 4;
    const std::uint64_t draws = 400000;
    std::vector<double> count(n * n * n, 0.0);
    RandomStream rng(99);
    for (std::uint64_t i = 0; i < draws; ++i)
    {
      double r[7];
      for (double& v : r)
      {
        v = rng.Uniform();
      }
      const glm::dvec3 f = (density.PointInCellByDensity(0, r) - origin) / spacing;
      ASSERT_TRUE(f.x >= 0.0 && f.x <= 1.0 && f.y >= 0.0 && f.y <= 1.0 && f.z >= 0.0 && f.z <= 1.0);
      const int ix = std::min(n - 1, static_cast<int>(f.x * n));
      const int iy = std::min(n - 1, static_cast<int>(f.y * n));
      const int iz = std::min(n - 1, static_cast<int>(f.z * n));
      count[ix + n * (iy + n * iz)] += 1.0;
    }
    // The integral of t (weight of the upper corner) and of 1 - t over [lo, hi].
    auto upper = [](double lo, double hi) { return (hi * hi - lo * lo) / 2.0; };
    auto lower = [](double lo, double hi) { return (hi - lo) - (hi * hi - lo * lo) / 2.0; };
    double chi2 = 0.0, total = 0.0;
    for (int iz = 0; iz < n; ++iz)
    {
      for (int iy = 0; iy < n; ++iy)
      {
        for (int ix = 0; ix < n; ++ix)
        {
          const double lo[3] = { double(ix) / n, double(iy) / n, double(iz) / n };
          double mass = 0.0;
          for (int c = 0; c < 8; ++c)
          {
            double w = corners[c];
            for (int a = 0; a < 3; ++a)
            {
              w *= ((c >> a) & 1) ? upper(lo[a], lo[a] + 1.0 / n) : lower(lo[a], lo[a] + 1.0 / n);
            }
            mass += w;
          }
          const double expected = mass / mean * draws; // mean = the unit cube's integral
          total += expected;
          const double d = count[ix + n * (iy + n * iz)] - expected;
          chi2 += d * d / expected;
        }
      }
    }
    EXPECT_NEAR(total, double(draws), 1e-6 * draws);
    const double dof = n * n * n - 1, z = 4.753; // the 1 - 1e-6 normal quantile
    const double h = 2.0 / (9.0 * dof);
    const double limit = dof * std::pow(1.0 - h + z * std::sqrt(h), 3.0);
    EXPECT_LT(chi2, limit) << "scale " << scale << ": chi-square " << chi2 << " on " << dof
                           << " degrees of freedom";
    std::cout << "trilinear draws in one cell, scale " << scale << ": chi-square " << chi2
              << " (limit " << limit << ")\n";
  }
}

// ImageTau, the Automatic method's measure of the chains: 1 for independent points, and the
// exact integrated autocorrelation time of an AR(1)-like walk where each point repeats the
// previous one with probability r (tau = (1 + r) / (1 - r)).
TEST(Sampling, ImageTauOfIndependentAndRepeatedPoints)
{
  const std::uint64_t n = 200000, chains = 16;
  const std::vector<std::uint64_t> offsets = ChainOffsets(n, chains);
  for (double r : { 0.0, 0.5 })
  {
    RandomStream rng(11);
    std::vector<glm::dvec3> points(n);
    for (std::uint64_t c = 0; c < chains; ++c)
    {
      for (std::uint64_t i = offsets[c]; i < offsets[c + 1]; ++i)
      {
        const bool repeat = i > offsets[c] && rng.Uniform() < r;
        points[i] =
          repeat ? points[i - 1] : glm::dvec3(rng.Uniform(), rng.Uniform(), rng.Uniform());
      }
    }
    const double tau = ImageTau(offsets, [&](std::uint64_t i) { return points[i]; });
    const double exact = (1.0 + r) / (1.0 - r);
    // Batch means over ~1,800 batches: a relative sd of sqrt(2 / 1800) = 3% a bin, less
    // averaged over the bins.
    EXPECT_NEAR(tau, exact, 0.1 * exact) << "repeat probability " << r;
  }
}

namespace
{
// A grid density that records the largest OpenMP team any of its calls ran in: the calls the
// tables (Summarize, SiteDensity), the independent draws' prefix sums (CellMasses) and the
// chains (Evaluate) make of every density, so that each parallel loop over them is seen.
struct TeamRecordingGrid : RegularGridDensity
{
  using RegularGridDensity::RegularGridDensity;
  mutable std::atomic<int> LargestTeam{ 0 };
  void Record() const
  {
#ifdef _OPENMP
    const int team = omp_get_num_threads();
    int seen = this->LargestTeam.load();
    while (team > seen && !this->LargestTeam.compare_exchange_weak(seen, team))
    {
    }
#endif
  }
  CellSummary Summarize(std::int64_t cell, Cursor& cursor) const
  {
    this->Record();
    return this->RegularGridDensity::Summarize(cell, cursor);
  }
  double SiteDensity(std::int64_t site) const
  {
    this->Record();
    return this->RegularGridDensity::SiteDensity(site);
  }
  bool Evaluate(const glm::dvec3& x, Cursor& cursor, Evaluation& e) const
  {
    this->Record();
    return this->RegularGridDensity::Evaluate(x, cursor, e);
  }
  template<class Ids>
  void CellMasses(const Ids& cells, std::size_t first, std::size_t end, double* masses) const
  {
    this->Record();
    this->RegularGridDensity::CellMasses(cells, first, end, masses);
  }
};
} // namespace

// Threads.h: every parallel loop honours the requested thread count. With OpenMP offering 4
// threads, a run asked for 1 (or 2) builds its tables, sites and independent draws' prefix
// sums and runs both samplers in teams of at most that many (0 asks for all: 4, which shows
// the recording sees the teams); and the tables, the prefix sums and the points are the same
// whatever the count.
TEST(Threads, EveryLoopHonoursTheRequestedCount)
{
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  const int offered = omp_get_max_threads();
  omp_set_num_threads(4);
  DensityField field;
  const int dims[3] = { 5, 4, 3 };
  const TeamRecordingGrid density(
    dims, glm::dvec3(0.0), glm::dvec3(1.0, 2.0, 0.5), SmallGrid::Fill(field, dims));
  ASSERT_TRUE(density.DrawsCellsByMass());
  std::vector<double> firstPrefix;
  std::vector<glm::dvec3> firstPoints;
  for (int threads : { 1, 2, 0 })
  {
    density.LargestTeam = 0;
    SamplingTables tables = BuildSamplingTables(density, threads);
    BuildSites(density, tables, threads);
    SamplerSettings settings;
    settings.NumberOfPoints = 20000;
    settings.NumberOfChains = 8;
    settings.NumberOfThreads = threads;
    settings.Seed = 3;
    std::vector<glm::dvec3> points(2 * settings.NumberOfPoints);
    ASSERT_TRUE(RunIndependentSampler(
      density,
      tables,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { points[i] = x; },
      nullptr)
                  .Completed);
    ASSERT_TRUE(tables.IndependentByMass);
    ASSERT_TRUE(RunSampler(
      density,
      tables,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const Evaluation&)
      { points[settings.NumberOfPoints + i] = x; },
      nullptr)
                  .Completed);
    EXPECT_EQ(density.LargestTeam.load(), threads > 0 ? threads : 4)
      << threads << " thread(s) requested";
    const std::vector<double> prefix(
      tables.IndependentBlockSums.begin(), tables.IndependentBlockSums.end());
    if (firstPrefix.empty())
    {
      firstPrefix = prefix;
      firstPoints = points;
    }
    EXPECT_TRUE(prefix == firstPrefix) << threads << " thread(s) requested";
    EXPECT_TRUE(points == firstPoints) << threads << " thread(s) requested";
  }
  omp_set_num_threads(offered);
#endif
}
