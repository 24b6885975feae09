// The samplers' fast paths against the reference "draw one point" functions of
// ReferenceSampler.h: the chain bit for bit (it draws the same numbers in the same order), the
// independent draws in distribution (they sort and shuffle theirs): cells against their exact
// masses, and finer bins against the reference's own draws, each by a chi-square test at a
// false-alarm rate of 1e-5 (CoreTestFields.h's ChiSquareBound). Seeds are fixed.
#include "Core/AliasTable.h"
#include "Core/BuildSamplingTables.h"
#include "Core/IndependentSampler.h"
#include "Core/MetropolisChain.h"
#include "Core/ReferenceSampler.h"
#include "Core/TransferFunction.h"
#include "CoreTestFields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

using namespace metropolis;
using namespace coretest;

namespace
{
SamplerSettings Settings(std::uint64_t points, std::uint64_t chains, std::uint64_t seed)
{
  SamplerSettings settings;
  settings.NumberOfPoints = points;
  settings.NumberOfChains = chains;
  settings.NumberOfThreads = 2;
  settings.Seed = seed;
  return settings;
}

// The chains of RunSampler, one at a time from reference::ChainStep: chain c from stream c,
// starting at the exact draws of stream C (DrawExact, as RunSamplerPass starts them), its
// steps after the burn-in recorded, a rejected step repeating its point.
template<class Density>
std::vector<glm::dvec3> ReferenceChains(const Density& density,
  const SamplingTables& tables,
  const SamplerSettings& settings)
{
  const std::uint64_t chains = settings.NumberOfChains;
  std::vector<RandomStream> streams = RandomStream::MakeStreams(settings.Seed, chains + 1);
  std::vector<glm::dvec3> starts;
  std::vector<Evaluation> values;
  EXPECT_TRUE(DrawExact(density, tables, streams[chains], chains, starts, values));
  const std::vector<std::uint64_t> offsets = ChainOffsets(settings.NumberOfPoints, chains);
  std::vector<glm::dvec3> points(settings.NumberOfPoints);
  for (std::uint64_t c = 0; c < chains; ++c)
  {
    auto cursor = density.NewCursor();
    glm::dvec3 x = starts[c];
    Evaluation rho = values[c];
    for (std::uint64_t i = offsets[c], steps = 0; i < offsets[c + 1];)
    {
      reference::ChainStep(density, tables, settings.Chain, streams[c], cursor, x, rho);
      if (++steps > settings.Chain.BurnIn)
      {
        points[i++] = x;
      }
    }
  }
  return points;
}

template<class Density>
std::vector<glm::dvec3> SamplerPoints(const Density& density,
  const SamplingTables& tables,
  const SamplerSettings& settings,
  bool independent)
{
  std::vector<glm::dvec3> points(settings.NumberOfPoints, glm::dvec3(-1.0));
  auto out = [&](std::uint64_t i, const glm::dvec3& x, const Evaluation& e)
  {
    points[i] = x;
    Evaluation again; // the value written is rho at the point
    auto cursor = density.NewCursor();
    EXPECT_TRUE(density.Evaluate(x, cursor, again));
    EXPECT_NEAR(e.Density, again.Density, 1e-12 * (1.0 + again.Density)) << "point " << i;
  };
  const SamplerResult result = independent
                                 ? RunIndependentSampler(density, tables, settings, out, nullptr)
                                 : RunSampler(density, tables, settings, out, nullptr);
  EXPECT_TRUE(result.Completed);
  return points;
}

// n reference draws: draw(rng, cursor, x, e) is one of ReferenceSampler.h's.
template<class Density, class Draw>
std::vector<glm::dvec3> ReferenceDraws(const Density& density, std::uint64_t n, Draw&& draw)
{
  RandomStream rng(2007);
  auto cursor = density.NewCursor();
  std::vector<glm::dvec3> points(n);
  for (glm::dvec3& x : points)
  {
    Evaluation e;
    EXPECT_TRUE(draw(rng, cursor, x, e));
  }
  return points;
}

// The points' counts in bins (bin(x) in [0, bins)).
std::vector<double> Counts(const std::vector<glm::dvec3>& points,
  std::size_t bins,
  const std::function<std::size_t(const glm::dvec3&)>& bin)
{
  std::vector<double> counts(bins, 0.0);
  for (const glm::dvec3& x : points)
  {
    const std::size_t b = bin(x);
    EXPECT_LT(b, bins);
    counts[std::min(b, bins - 1)] += 1.0;
  }
  return counts;
}

// Pearson's chi-square of counts against probabilities p is below its 1 - 1e-5 quantile.
void ExpectMasses(const std::vector<double>& counts, const std::vector<double>& p, const char* what)
{
  double n = 0.0;
  int dof = -1;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    n += counts[i];
    dof += p[i] > 0.0 ? 1 : 0;
    if (p[i] <= 0.0)
    {
      EXPECT_EQ(counts[i], 0.0) << what << ": points in a bin of zero mass " << i;
    }
  }
  const double chi2 = ChiSquare(counts, p, n);
  EXPECT_LT(chi2, ChiSquareBound(dof)) << what << " against the exact masses, " << dof << " dof";
  std::cout << what << " against the exact masses: chi-square " << chi2 << " (bound "
            << ChiSquareBound(dof) << ", " << dof << " dof)\n";
}

// The two-sample chi-square of equal-size samples a and b, sum (a - b)^2 / (a + b) over the
// bins either reaches, is below the 1 - 1e-5 quantile for (bins - 1) degrees of freedom.
void ExpectSameDistribution(const std::vector<double>& a,
  const std::vector<double>& b,
  const char* what)
{
  double chi2 = 0.0;
  int dof = -1;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (a[i] + b[i] > 0.0)
    {
      chi2 += (a[i] - b[i]) * (a[i] - b[i]) / (a[i] + b[i]);
      ++dof;
    }
  }
  EXPECT_LT(chi2, ChiSquareBound(dof)) << what << " against the reference, " << dof << " dof";
  std::cout << what << " against the reference: chi-square " << chi2 << " (bound "
            << ChiSquareBound(dof) << ", " << dof << " dof)\n";
}

// SmallGrid's bins: its 4 x 3 x 2 cells, or each cut into 4 x 4 x 4 sub-cells.
std::size_t GridBin(const glm::dvec3& x, int sub)
{
  const glm::dvec3 spacing(1.0, 2.0, 0.5);
  const int n[3] = { 4 * sub, 3 * sub, 2 * sub };
  int i[3];
  for (int a = 0; a < 3; ++a)
  {
    i[a] = std::clamp(static_cast<int>(std::floor(x[a] / spacing[a] * sub)), 0, n[a] - 1);
  }
  return static_cast<std::size_t>(i[0] + n[0] * (i[1] + n[1] * i[2]));
}

// SmallTetrahedra's bins: its 3 x 3 x 3 cubes (each six tetrahedra), or each cut into 4^3.
std::size_t TetraBin(const glm::dvec3& x, int sub)
{
  const int n = 3 * sub;
  int i[3];
  for (int a = 0; a < 3; ++a)
  {
    const double unit = a == 2 ? 1.5 : 1.0;
    i[a] = std::clamp(static_cast<int>(std::floor(x[a] / unit * sub)), 0, n - 1);
  }
  return static_cast<std::size_t>(i[0] + n * (i[1] + n * i[2]));
}

// The exact masses of SmallTetrahedra's cubes (volume x the mean of the 4 vertex values of
// each tetrahedron), as probabilities; and an alias table over its cells' volume x bound.
std::vector<double> CubeProbabilities(const SmallTetrahedra& tets)
{
  std::vector<double> p(27, 0.0);
  double total = 0.0;
  for (std::size_t c = 0; c < tets.Ids.size() / 4; ++c)
  {
    glm::dvec3 v[4];
    double mean = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      const std::int64_t id = tets.Ids[4 * c + k];
      v[k] = glm::dvec3(tets.Points[3 * id], tets.Points[3 * id + 1], tets.Points[3 * id + 2]);
      mean += tets.Field.Density[static_cast<std::size_t>(id)] / 4.0;
    }
    const double m = TetrahedronVolume(v[0], v[1], v[2], v[3]) * mean;
    p[c / 6] += m; // Ids hold the six tetrahedra of each cube in turn
    total += m;
  }
  for (double& q : p)
  {
    q /= total;
  }
  return p;
}

AliasTable ByVolumeTimesBound(const SamplingTables& tables)
{
  std::vector<double> w(tables.Cells.size());
  for (std::size_t k = 0; k < w.size(); ++k)
  {
    w[k] = tables.Volume(k) * tables.Bound(k);
  }
  AliasTable table;
  EXPECT_TRUE(table.Build(w));
  return table;
}
} // namespace

// The sampler's chains are reference::ChainStep's, bit for bit, for the Exact rules (walks
// and jumps, with a burn-in), walks only, and the paper's rules (a walk that leaves the grid
// becomes a jump to a site), on the grid with 5 chains over 2 threads, and walks on the
// tetrahedra. A chain that drops its rejected steps (RepeatRejected off, the bug of step 5)
// is not: the check sees it.
TEST(Reference, ChainStepIsTheSampler)
{
  const SmallGrid grid;
  SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  BuildSites(grid.Density, tables, 1);
  struct Case
  {
    const char* Name;
    ProposalRules Rules;
    int JumpInterval;
    double Step;
    std::uint64_t BurnIn;
  };
  for (const Case& c : { Case{ "exact mixture", ProposalRules::Exact, 3, 1.5, 7 },
         Case{ "walks only", ProposalRules::Exact, 0, 0.7, 0 },
         Case{ "paper rules", ProposalRules::Paper, 5, 2.5, 0 } })
  {
    SamplerSettings settings = Settings(30011, 5, 1234);
    settings.Chain.Rules = c.Rules;
    settings.Chain.JumpInterval = c.JumpInterval;
    settings.Chain.StepLength = c.Step;
    settings.Chain.BurnIn = c.BurnIn;
    const std::vector<glm::dvec3> expected = ReferenceChains(grid.Density, tables, settings);
    EXPECT_TRUE(expected == SamplerPoints(grid.Density, tables, settings, false)) << c.Name;
    settings.Chain.RepeatRejected = false;
    EXPECT_FALSE(expected == SamplerPoints(grid.Density, tables, settings, false))
      << c.Name << ": dropping rejected steps went unseen";
  }
  const SmallTetrahedra tets;
  const SamplingTables tetTables = tets.Tables();
  SamplerSettings settings = Settings(20000, 3, 99);
  settings.Chain.JumpInterval = 0;
  settings.Chain.StepLength = 0.8;
  EXPECT_TRUE(ReferenceChains(*tets.Density, tetTables, settings) ==
              SamplerPoints(*tets.Density, tetTables, settings, false))
    << "tetrahedra, walks only";
}

// The references themselves against the paper: reference::DrawByMass (cells by their exact
// masses, a point by rho in the cell) and reference::DrawByBound (cells by volume x bound,
// kept with probability rho / bound) give the cells their exact masses, on the grid and on
// the tetrahedra (their cubes).
TEST(Reference, DrawsFollowTheExactMasses)
{
  const SmallGrid grid;
  const SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  std::vector<double> masses(tables.Cells.size());
  for (std::size_t k = 0; k < masses.size(); ++k)
  {
    masses[k] = grid.Density.CellMass(tables.Cells[k]);
  }
  AliasTable byMass;
  ASSERT_TRUE(byMass.Build(masses));
  const AliasTable byBound = ByVolumeTimesBound(tables);
  const std::vector<double> p = grid.CellProbabilities(tables);
  auto cell = [](const glm::dvec3& x) { return GridBin(x, 1); };
  const std::uint64_t n = 200000;
  for (const bool drawByMass : { true, false })
  {
    const std::vector<glm::dvec3> points = ReferenceDraws(grid.Density,
      n,
      [&](RandomStream& rng, auto& cursor, glm::dvec3& x, Evaluation& e)
      {
        return drawByMass
                 ? reference::DrawByMass(grid.Density, tables, byMass, rng, cursor, x, e)
                 : reference::DrawByBound(grid.Density, tables, byBound, rng, cursor, x, e);
      });
    ExpectMasses(Counts(points, p.size(), cell),
      p,
      drawByMass ? "grid, reference by mass" : "grid, reference by bound");
  }
  const SmallTetrahedra tets;
  const SamplingTables tetTables = tets.Tables();
  const AliasTable tetByBound = ByVolumeTimesBound(tetTables);
  ExpectMasses(Counts(ReferenceDraws(*tets.Density,
                        n,
                        [&](RandomStream& rng, auto& cursor, glm::dvec3& x, Evaluation& e) {
                          return reference::DrawByBound(
                            *tets.Density, tetTables, tetByBound, rng, cursor, x, e);
                        }),
                 27,
                 [](const glm::dvec3& x) { return TetraBin(x, 1); }),
    CubeProbabilities(tets),
    "tetrahedra, reference by bound");
}

// The independent sampler by mass (the grid's pre-classified trilinear rho: a cell by its
// stored mass, a point from rho by FractionsFromCorners) gives the cells their exact masses,
// and its points fall in 4 x 4 x 4 sub-cells of each cell as reference::DrawByMass's do.
TEST(Reference, IndependentDrawsByMassAreTheReference)
{
  const SmallGrid grid;
  const SamplingTables tables = BuildSamplingTables(grid.Density, 1);
  ASSERT_TRUE(DrawsByMass(grid.Density));
  std::vector<double> masses(tables.Cells.size());
  for (std::size_t k = 0; k < masses.size(); ++k)
  {
    masses[k] = grid.Density.CellMass(tables.Cells[k]);
  }
  AliasTable byMass;
  ASSERT_TRUE(byMass.Build(masses));
  const std::uint64_t n = 300000;
  const std::vector<glm::dvec3> fast = SamplerPoints(grid.Density, tables, Settings(n, 4, 5), true);
  const std::vector<glm::dvec3> slow = ReferenceDraws(grid.Density,
    n,
    [&](RandomStream& rng, auto& cursor, glm::dvec3& x, Evaluation& e)
    { return reference::DrawByMass(grid.Density, tables, byMass, rng, cursor, x, e); });
  const std::vector<double> p = grid.CellProbabilities(tables);
  ExpectMasses(
    Counts(fast, p.size(), [](const glm::dvec3& x) { return GridBin(x, 1); }), p, "grid, by mass");
  auto sub = [](const glm::dvec3& x) { return GridBin(x, 4); };
  ExpectSameDistribution(Counts(fast, 24 * 64, sub), Counts(slow, 24 * 64, sub), "grid, by mass");
}

// The independent sampler by bound (tetrahedra; and the grid's post-classified rho, which is
// not trilinear: no closed-form mass) against reference::DrawByBound: the tetrahedra's cubes
// by their exact masses, and 4^3 sub-cubes (sub-cells on the grid) as the reference's draws.
TEST(Reference, IndependentDrawsByBoundAreTheReference)
{
  const std::uint64_t n = 300000;
  {
    const SmallTetrahedra tets;
    const SamplingTables tables = tets.Tables();
    const AliasTable byBound = ByVolumeTimesBound(tables);
    const std::vector<glm::dvec3> fast =
      SamplerPoints(*tets.Density, tables, Settings(n, 4, 6), true);
    const std::vector<glm::dvec3> slow = ReferenceDraws(*tets.Density,
      n,
      [&](RandomStream& rng, auto& cursor, glm::dvec3& x, Evaluation& e)
      { return reference::DrawByBound(*tets.Density, tables, byBound, rng, cursor, x, e); });
    ExpectMasses(Counts(fast, 27, [](const glm::dvec3& x) { return TetraBin(x, 1); }),
      CubeProbabilities(tets),
      "tetrahedra, by bound");
    auto sub = [](const glm::dvec3& x) { return TetraBin(x, 4); };
    ExpectSameDistribution(
      Counts(fast, 1728, sub), Counts(slow, 1728, sub), "tetrahedra, by bound");
  }
  DensityField field;
  const int dims[3] = { 5, 4, 3 };
  SmallGrid::Fill(field, dims);
  field.Mode = Classification::Post;
  field.Function = TransferFunction({ { 0.0, 0.0, 0.5, 0.0 },
                                      { 0.3, 0.0, 0.5, 0.0 },
                                      { 0.6, 1.0, 0.3, 0.4 },
                                      { 1.0, 0.2, 0.5, 0.0 } },
    true);
  LargeVector<double>().swap(field.Density);
  const RegularGridDensity post(dims, glm::dvec3(0.0), glm::dvec3(1.0, 2.0, 0.5), field);
  ASSERT_FALSE(DrawsByMass(post));
  const SamplingTables tables = BuildSamplingTables(post, 1);
  const AliasTable byBound = ByVolumeTimesBound(tables);
  const std::vector<glm::dvec3> fast = SamplerPoints(post, tables, Settings(n, 4, 7), true);
  const std::vector<glm::dvec3> slow = ReferenceDraws(post,
    n,
    [&](RandomStream& rng, auto& cursor, glm::dvec3& x, Evaluation& e)
    { return reference::DrawByBound(post, tables, byBound, rng, cursor, x, e); });
  auto sub = [](const glm::dvec3& x) { return GridBin(x, 4); };
  ExpectSameDistribution(
    Counts(fast, 24 * 64, sub), Counts(slow, 24 * 64, sub), "post-classified grid, by bound");
}
