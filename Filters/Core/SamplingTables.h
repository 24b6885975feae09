// Tables built once per execution from a density (any grid type): the non-zero
// cells with their volumes (Rule 3 "Exact" jumps, O(1) through an alias table),
// the non-zero sites (Rules 2 and 3 as the paper writes them), the total mass,
// and exact independent draws used to start the chains in the stationary law.
#ifndef SamplingTables_h
#define SamplingTables_h

#include "AliasTable.h"
#include "DensityField.h"
#include "MetropolisRandom.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

struct SamplingTables
{
  LargeVector<std::int64_t> Cells;  ///< cells where rho is not identically zero
  /// Aligned with Cells; empty when every cell has the same volume (an image's voxels),
  /// which is then UniformCellVolume: use Volume(c).
  LargeVector<double> CellVolume;
  double UniformCellVolume = 0.0;
  LargeVector<double> CellBound;    ///< aligned with Cells: sup of rho over the cell
  LargeVector<double> CellMass;     ///< aligned with Cells: the integral of rho over the cell
  AliasTable CellsByVolume;         ///< draws an index into Cells with probability ~ volume
  /// Sites (vertices or cell centres) with rho > 0, for the paper's Rules 2 and 3 only:
  /// built by BuildSites when a run uses them (8 bytes a site; the exact rules never do).
  std::vector<std::int64_t> Sites;
  bool HaveSites = false;
  double TotalMass = 0.0;           ///< integral of rho over the data set
  double SupportVolume = 0.0;       ///< total volume of Cells
  std::int64_t DegenerateCells = 0; ///< cells skipped for zero or non-finite volume

  double Volume(std::size_t c) const
  {
    return this->CellVolume.empty() ? this->UniformCellVolume : this->CellVolume[c];
  }

  /// The characteristic cell size h: cube root of the mean volume of the non-zero cells.
  double CharacteristicCellSize() const
  {
    return this->Cells.empty()
             ? 0.0
             : std::cbrt(this->SupportVolume / static_cast<double>(this->Cells.size()));
  }
};

/// Build the tables. Deterministic (block order) whatever the number of threads.
template<class Density>
SamplingTables BuildSamplingTables(const Density& density, int threads)
{
  SamplingTables tables;
  const std::int64_t n = density.NumberOfCells();
  const std::int64_t blockSize = 1 << 16;
  const std::int64_t blocks = (n + blockSize - 1) / blockSize;
  struct Block
  {
    std::vector<std::int64_t> Cells;
    std::vector<double> Volume;
    std::vector<double> Bound;
    std::vector<double> CellMass;
    double Mass = 0.0;
    std::int64_t Degenerate = 0;
  };
  std::vector<Block> parts(static_cast<std::size_t>(blocks));
#pragma omp parallel num_threads(threads)
  {
    auto cursor = density.NewCursor();
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < blocks; ++b)
    {
      Block& part = parts[static_cast<std::size_t>(b)];
      const std::int64_t end = std::min(n, (b + 1) * blockSize);
      for (std::int64_t c = b * blockSize; c < end; ++c)
      {
        const CellSummary s = density.Summarize(c, cursor);
        if (!s.ThreeDimensional)
        {
          continue;
        }
        if (!(s.Volume > 0.0) || !std::isfinite(s.Volume))
        {
          ++part.Degenerate;
          continue;
        }
        if (s.Bound > 0.0)
        {
          part.Cells.push_back(c);
          part.Volume.push_back(s.Volume);
          part.Bound.push_back(s.Bound);
          part.CellMass.push_back(s.Mass);
          part.Mass += s.Mass;
        }
      }
    }
  }
  std::size_t total = 0;
  for (const Block& part : parts)
  {
    total += part.Cells.size();
  }
  tables.Cells.reserve(total);
  tables.CellVolume.reserve(total);
  tables.CellBound.reserve(total);
  tables.CellMass.reserve(total);
  for (Block& part : parts)
  {
    tables.Cells.insert(tables.Cells.end(), part.Cells.begin(), part.Cells.end());
    tables.CellVolume.insert(tables.CellVolume.end(), part.Volume.begin(), part.Volume.end());
    tables.CellBound.insert(tables.CellBound.end(), part.Bound.begin(), part.Bound.end());
    tables.CellMass.insert(tables.CellMass.end(), part.CellMass.begin(), part.CellMass.end());
    tables.TotalMass += part.Mass;
    tables.DegenerateCells += part.Degenerate;
    part = Block();
  }
  for (double v : tables.CellVolume)
  {
    tables.SupportVolume += v;
  }
  tables.CellsByVolume.Build(tables.CellVolume.data(), tables.CellVolume.size());
  if (tables.CellsByVolume.Uniform())
  {
    // Equal volumes (an image's voxels): one value for all (8 bytes a cell less).
    tables.UniformCellVolume = tables.CellVolume.front();
    LargeVector<double>().swap(tables.CellVolume);
  }
  return tables;
}

/// The sites with rho > 0 (paper Rules 2 and 3), in increasing order whatever the number of
/// threads; once per set-up.
template<class Density>
void BuildSites(const Density& density, SamplingTables& tables, int threads)
{
  if (tables.HaveSites)
  {
    return;
  }
  const std::int64_t n = density.NumberOfSites();
  const std::int64_t blockSize = 1 << 18;
  const std::int64_t blocks = (n + blockSize - 1) / blockSize;
  std::vector<std::vector<std::int64_t>> parts(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t b = 0; b < blocks; ++b)
  {
    std::vector<std::int64_t>& part = parts[static_cast<std::size_t>(b)];
    for (std::int64_t s = b * blockSize; s < std::min(n, (b + 1) * blockSize); ++s)
    {
      if (density.SiteDensity(s) > 0.0)
      {
        part.push_back(s);
      }
    }
  }
  std::size_t total = 0;
  for (const auto& part : parts)
  {
    total += part.size();
  }
  tables.Sites.reserve(total);
  for (auto& part : parts)
  {
    tables.Sites.insert(tables.Sites.end(), part.begin(), part.end());
    std::vector<std::int64_t>().swap(part);
  }
  tables.HaveSites = true;
}

/// Exact independent draws from rho: a cell with probability ~ volume x bound, a point
/// uniform in it, accepted with probability rho / bound. Each accepted point is
/// distributed as rho / TotalMass exactly. Returns false if the draws do not finish.
template<class Density>
bool DrawExact(const Density& density,
  const SamplingTables& tables,
  RandomStream& rng,
  std::size_t count,
  std::vector<glm::dvec3>& points,
  std::vector<Evaluation>& values)
{
  points.assign(count, glm::dvec3(0.0));
  values.assign(count, Evaluation());
  if (count == 0)
  {
    return true;
  }
  if (tables.Cells.empty())
  {
    return false;
  }
  std::vector<double> cumulative(tables.Cells.size());
  double running = 0.0;
  for (std::size_t c = 0; c < tables.Cells.size(); ++c)
  {
    running += tables.Volume(c) * tables.CellBound[c];
    cumulative[c] = running;
  }
  auto cursor = density.NewCursor();
  std::vector<std::size_t> pending(count);
  std::iota(pending.begin(), pending.end(), std::size_t{ 0 });
  // The acceptance rate is TotalMass / sum(volume x bound); 10^4 rounds of misses
  // in a row means rho is (numerically) zero on the candidates.
  for (int round = 0; round < 10000 && !pending.empty(); ++round)
  {
    std::vector<std::size_t> missed;
    for (std::size_t which : pending)
    {
      const double u = rng.Uniform() * running;
      std::size_t c = static_cast<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
      c = std::min(c, cumulative.size() - 1);
      const glm::dvec3 x = density.UniformPointInCell(tables.Cells[c], rng, cursor);
      Evaluation e;
      const double r = rng.Uniform();
      if (density.Evaluate(x, cursor, e) && e.Density > 0.0 && r * tables.CellBound[c] < e.Density)
      {
        points[which] = x;
        values[which] = e;
      }
      else
      {
        missed.push_back(which);
      }
    }
    pending.swap(missed);
  }
  return pending.empty();
}

} // namespace metropolis

#endif
