// Tables built once per execution from a density (any grid type): the non-zero
// cells with their volumes (Rule 3 "Exact" jumps, O(1) through an alias table),
// the non-zero sites (Rules 2 and 3 as the paper writes them), the total mass,
// and exact independent draws used to start the chains in the stationary law.
#ifndef SamplingTables_h
#define SamplingTables_h

#include "AliasTable.h"
#include "DensityField.h"
#include "MetropolisRandom.h"
#include "PrefetchLine.h"
#include "Threads.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

/// The ids of the cells where rho is not identically zero, 4 bytes each when every id of
/// the data set fits (fewer than 2^32 cells), else 8.
/// Lets go of v's memory where it holds more than twice what `needed` elements take (a
/// buffer adopted from larger tables, SamplingTables::AdoptBuffers), so that tables
/// rebuilt for smaller data do not keep the larger one's memory.
template<class Vector>
void FitCapacity(Vector& v, std::size_t needed)
{
  if (v.capacity() > 2 * needed + 4096)
  {
    Vector().swap(v);
  }
}

/// The next float above f: std::nextafter(f, +infinity), by one step of its bits where f
/// is finite and not negative (the tables round millions of values up, and the library
/// call costs more than the rest of the rounding).
inline float FloatAbove(float f)
{
  if (std::isfinite(f) && !std::signbit(f))
  {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    ++bits; // the largest finite float goes to +infinity, as nextafter does
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  return std::nextafter(f, std::numeric_limits<float>::infinity());
}

class CellIdList
{
public:
  std::size_t size() const { return this->Wide ? this->WideIds.size() : this->NarrowIds.size(); }
  bool empty() const { return this->size() == 0; }
  std::int64_t operator[](std::size_t i) const
  {
    return this->Wide ? this->WideIds[i] : static_cast<std::int64_t>(this->NarrowIds[i]);
  }
  /// Start loading id i.
  void Prefetch(std::size_t i) const
  {
    if (this->Wide)
    {
      PrefetchLine(this->WideIds.data() + i);
    }
    else
    {
      PrefetchLine(this->NarrowIds.data() + i);
    }
  }
  bool operator==(const CellIdList& o) const
  {
    if (this->size() != o.size())
    {
      return false;
    }
    for (std::size_t i = 0; i < this->size(); ++i)
    {
      if ((*this)[i] != o[i])
      {
        return false;
      }
    }
    return true;
  }
  /// Takes old's buffers, emptied but with their memory, to be filled again.
  void AdoptBuffers(CellIdList&& old)
  {
    this->NarrowIds = std::move(old.NarrowIds);
    this->WideIds = std::move(old.WideIds);
    this->NarrowIds.clear();
    this->WideIds.clear();
  }
  /// Room for `count` ids of a data set of `cells` cells (their width chosen from it); an
  /// adopted buffer more than twice as large is let go (FitCapacity).
  void Reserve(std::int64_t cells, std::size_t count)
  {
    this->Wide = cells > static_cast<std::int64_t>(UINT32_MAX);
    FitCapacity(this->NarrowIds, this->Wide ? 0 : count);
    FitCapacity(this->WideIds, this->Wide ? count : 0);
    this->NarrowIds.clear();
    this->WideIds.clear();
    if (this->Wide)
    {
      this->WideIds.reserve(count);
    }
    else
    {
      this->NarrowIds.reserve(count);
    }
  }
  void Append(std::int64_t id)
  {
    if (this->Wide)
    {
      this->WideIds.push_back(id);
    }
    else
    {
      this->NarrowIds.push_back(static_cast<std::uint32_t>(id));
    }
  }
  /// `count` ids after Reserve, to be written with Set (any order, any thread).
  void Resize(std::size_t count)
  {
    if (this->Wide)
    {
      this->WideIds.resize(count);
    }
    else
    {
      this->NarrowIds.resize(count);
    }
  }
  void Set(std::size_t i, std::int64_t id)
  {
    if (this->Wide)
    {
      this->WideIds[i] = id;
    }
    else
    {
      this->NarrowIds[i] = static_cast<std::uint32_t>(id);
    }
  }

private:
  bool Wide = false;
  LargeVector<std::uint32_t> NarrowIds;
  LargeVector<std::int64_t> WideIds;
};

struct SamplingTables
{
  CellIdList Cells; ///< cells where rho is not identically zero
  /// Aligned with Cells; empty when every cell has the same volume (an image's voxels),
  /// which is then UniformCellVolume: use Volume(c).
  LargeVector<double> CellVolume;
  double UniformCellVolume = 0.0;
  /// Aligned with Cells: an upper bound of rho over the cell, as a float relative to
  /// BoundScale (the largest bound), rounded up: use Bound(c), which is >= the cell's
  /// supremum (4 bytes a cell; a bound only has to bound).
  LargeVector<float> CellBound;
  double BoundScale = 0.0;
  AliasTable CellsByVolume; ///< draws an index into Cells with probability ~ volume
  /// Sites (vertices or cell centres) with rho > 0, for the paper's Rules 2 and 3 only:
  /// built by BuildSites when a run uses them (8 bytes a site; the exact rules never do).
  std::vector<std::int64_t> Sites;
  bool HaveSites = false;
  /// The independent draws' blocks of IndependentBlock consecutive entries of Cells, by
  /// their sum of volume x bound, as prefix sums in the order of Cells (IndependentPrefix:
  /// entry b is the sum over the blocks before b, the last the total): built on first
  /// use, then kept with the tables (it depends on nothing else; 8 bytes a block, 1 byte a
  /// cell): longer blocks cost each draw a longer scan inside its block, shorter ones more
  /// memory a cell.
  static constexpr std::size_t IndependentBlock = 8;
  mutable LargeVector<double> IndependentBlockSums;
  /// Aligned with Cells, for the independent draws by mass (built with their prefix sums,
  /// which sum these): each cell's exact mass times MassScale(), rounded up to a float (4
  /// bytes a cell). A cell drawn by it is kept with probability exact / stored (at least
  /// 1 - 2^-23; RegularGridDensity::InCellByMass), so cells come by their exact masses
  /// without computing the block's masses again for every draw. Empty otherwise.
  mutable LargeVector<float> CellMassUp;
  mutable bool HaveIndependentCells = false;
  mutable bool IndependentByMass = false; ///< the sums are of exact cell masses
  double TotalMass = 0.0;                 ///< integral of rho over the data set
  double SupportVolume = 0.0;             ///< total volume of Cells
  std::int64_t DegenerateCells = 0;       ///< cells skipped for zero or non-finite volume

  /// Takes the large buffers of old tables (cell ids, volumes, bounds, the independent
  /// draws' masses and block sums), emptied but with their memory, so that tables built
  /// again (a set-up rebuilt after an edit of the transfer function, or for a time step of
  /// the same size) write into pages already touched instead of fresh ones the kernel must
  /// zero; a table that outgrows its old buffer gets a new one.
  void AdoptBuffers(SamplingTables&& old)
  {
    this->Cells.AdoptBuffers(std::move(old.Cells));
    auto take = [](auto& mine, auto& theirs)
    {
      mine = std::move(theirs);
      mine.clear();
    };
    take(this->CellVolume, old.CellVolume);
    take(this->CellBound, old.CellBound);
    take(this->IndependentBlockSums, old.IndependentBlockSums);
    take(this->CellMassUp, old.CellMassUp);
  }

  double Volume(std::size_t c) const
  {
    return this->CellVolume.empty() ? this->UniformCellVolume : this->CellVolume[c];
  }
  double Bound(std::size_t c) const
  {
    return static_cast<double>(this->CellBound[c]) * this->BoundScale;
  }
  /// Start loading what Cells[c] and Bound(c) read.
  void Prefetch(std::size_t c) const
  {
    this->Cells.Prefetch(c);
    PrefetchLine(this->CellBound.data() + c);
  }

  /// The weights of entries [first, end) of Cells in the independent draws, into w:
  /// volume x bound (a rejection step follows), or the cells' exact masses where the
  /// density gives them (RegularGridDensity::DrawsCellsByMass; stored rounded up as floats,
  /// CellMassUp), relative to MassScale() (so that rho near 1e-300 stays in the normal
  /// numbers).
  struct BoundWeights
  {
    const SamplingTables* Tables;
    void operator()(std::size_t first, std::size_t end, double* w) const
    {
      for (std::size_t c = first; c < end; ++c)
      {
        w[c - first] = this->Tables->Volume(c) * this->Tables->Bound(c);
      }
    }
  };
  template<class Density>
  struct MassWeights
  {
    const SamplingTables* Tables;
    const Density* Field;
    double Scale;
    void operator()(std::size_t first, std::size_t end, double* w) const
    {
      this->Field->CellMasses(this->Tables->Cells, first, end, w);
      for (std::size_t c = first; c < end; ++c)
      {
        w[c - first] *= this->Scale;
      }
    }
  };
  BoundWeights ByBound() const { return BoundWeights{ this }; }
  template<class Density>
  MassWeights<Density> ByMass(const Density& density) const
  {
    return MassWeights<Density>{ this, &density, this->MassScale() };
  }
  /// The cells' masses are stored relative to BoundScale x their mean volume (a cell of
  /// mean volume at the largest bound weighs 1), so that their floats stay normal for any
  /// spacing and any scale of rho.
  double MassScale() const
  {
    const double unit = this->Cells.empty() ? 0.0
                                            : this->BoundScale * this->SupportVolume /
                                                static_cast<double>(this->Cells.size());
    return unit > 0.0 && std::isfinite(unit) ? 1.0 / unit : 1.0;
  }
  /// m as a float no smaller than it (0 stays 0; NaN and overflow pass through to the
  /// prefix sums, which then refuse the total).
  static float MassUp(double m)
  {
    float f = static_cast<float>(m);
    if (static_cast<double>(f) < m)
    {
      f = FloatAbove(f);
    }
    return f;
  }

  /// The independent draws' prefix sums of block weights, by volume x bound (built once, on
  /// `threads` threads as ResolveThreads reads it; call before any parallel use): blocks + 1
  /// entries, from 0 to the total. Empty when no cell has a positive weight or the total is
  /// not finite.
  const LargeVector<double>& IndependentPrefix(int threads) const
  {
    return this->IndependentPrefix(this->ByBound(), false, threads);
  }
  /// The same by the weights w, which are the cells' masses (byMass) or not: the tables
  /// keep one of the two, for the density they were built from.
  template<class Weights>
  const LargeVector<double>& IndependentPrefix(const Weights& w, bool byMass, int threads) const
  {
    if (!this->HaveIndependentCells || this->IndependentByMass != byMass)
    {
      const std::size_t n = this->Cells.size();
      const std::size_t blocks = (n + IndependentBlock - 1) / IndependentBlock;
      LargeVector<double>& prefix = this->IndependentBlockSums;
      FitCapacity(prefix, blocks + 1);
      FitCapacity(this->CellMassUp, byMass ? n : 0);
      prefix.resize(blocks + 1);
      prefix[0] = 0.0;
      LargeVector<float>& stored = this->CellMassUp;
      if (byMass)
      {
        stored.resize(n);
      }
      else
      {
        LargeVector<float>().swap(stored);
      }
      // The blocks' sums on the requested threads (first touch of the pages included), each
      // block alone, then one scan in block order: the same sums whatever the count.
#pragma omp parallel for schedule(static) num_threads(ResolveThreads(threads))
      for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks); ++b)
      {
        const std::size_t first = static_cast<std::size_t>(b) * IndependentBlock;
        const std::size_t end = std::min(n, first + IndependentBlock);
        double weights[IndependentBlock];
        w(first, end, weights);
        for (std::size_t c = first; byMass && c < end; ++c)
        {
          stored[c] = MassUp(weights[c - first]);
          weights[c - first] = static_cast<double>(stored[c]);
        }
        double sum = 0.0; // the sum IndependentCellIn (IndependentCellByMass) forms, in its order
        for (std::size_t c = first; c < end; ++c)
        {
          sum += weights[c - first];
        }
        prefix[b + 1] = sum;
      }
      for (std::size_t b = 0; b < blocks; ++b)
      {
        prefix[b + 1] += prefix[b];
      }
      if (!(prefix.back() > 0.0 && std::isfinite(prefix.back())))
      {
        prefix.clear();
      }
      this->HaveIndependentCells = true;
      this->IndependentByMass = byMass;
    }
    return this->IndependentBlockSums;
  }
  /// The prefix sums as IndependentPrefix last built them: a read, for the draws' parallel
  /// loops (their run built them first).
  const LargeVector<double>& BuiltIndependentPrefix() const
  {
    return this->IndependentBlockSums;
  }
  /// The entry of w[0, n) (n <= IndependentBlock, weights >= 0) where v in [0, 1) falls
  /// among their running sums: the first whose sum passes v x the total (the number of sums
  /// at or below it: they never fall), else, where v x total reached the upper edge by
  /// rounding, the last non-zero one; without branches. Into `excess`: v x total less the
  /// weights before the entry (uniform on [0, w) given the entry, but at that edge).
  ///
  /// The running sums come first (the last is the total: the same sum in the same order),
  /// then how many of them the target passes; with N a block's length the loops are
  /// unrolled (every block but the last). w may be floats (converted to double exactly).
  template<std::size_t N = 0, class T>
  static std::size_t ChooseInBlock(const T* w, std::size_t length, double v, double& excess)
  {
    const std::size_t n = N > 0 ? N : length;
    double sums[IndependentBlock + 1];
    sums[0] = 0.0;
    std::size_t last = 0;
    for (std::size_t c = 0; c < n; ++c)
    {
      const double weight = static_cast<double>(w[c]);
      sums[c + 1] = sums[c] + weight;
      last = weight > 0.0 ? c : last;
    }
    const double target = v * sums[n];
    std::size_t below = 0;
    for (std::size_t c = 1; c <= n; ++c)
    {
      below += sums[c] <= target ? 1 : 0;
    }
    const std::size_t chosen = below < n ? below : last;
    excess = target - sums[chosen];
    return chosen;
  }
  /// The cell of block b where v in [0, 1) falls among its cells' weights w
  /// (ChooseInBlock): with the block drawn by its sum, each entry c of Cells is drawn with
  /// probability w(c) / the total, exactly (the same sums in the same order as the block's
  /// weight).
  template<class Weights>
  std::size_t IndependentCellIn(std::size_t b, double v, const Weights& w) const
  {
    const std::size_t first = b * IndependentBlock;
    const std::size_t end = std::min(this->Cells.size(), first + IndependentBlock);
    double weights[IndependentBlock];
    w(first, end, weights);
    double excess;
    return first + ChooseInBlock(weights, end - first, v, excess);
  }
  std::size_t IndependentCellIn(std::size_t b, double v) const
  {
    return this->IndependentCellIn(b, v, this->ByBound());
  }
  /// The same by the stored masses (CellMassUp, after IndependentPrefix by mass), with
  /// ChooseInBlock's `excess` in the cell's stored mass.
  std::size_t IndependentCellByMass(std::size_t b, double v, double& excess) const
  {
    const std::size_t first = b * IndependentBlock;
    const std::size_t end = std::min(this->Cells.size(), first + IndependentBlock);
    const float* weights = this->CellMassUp.data() + first;
    return first + (end - first == IndependentBlock
                       ? ChooseInBlock<IndependentBlock>(weights, IndependentBlock, v, excess)
                       : ChooseInBlock(weights, end - first, v, excess));
  }
  /// Start loading block b's bounds, volumes and cell ids (IndependentCellIn, Cells[]).
  void PrefetchIndependentBlock(std::size_t b) const
  {
    const std::size_t first = b * IndependentBlock;
    PrefetchLine(
      this->CellMassUp.empty() ? this->CellBound.data() + first : this->CellMassUp.data() + first);
    this->Cells.Prefetch(first);
    if (!this->CellVolume.empty())
    {
      PrefetchLine(this->CellVolume.data() + first);
      PrefetchLine(this->CellVolume.data() + first + IndependentBlock - 1);
    }
  }

  /// The characteristic cell size h: cube root of the mean volume of the non-zero cells.
  double CharacteristicCellSize() const
  {
    return this->Cells.empty()
             ? 0.0
             : std::cbrt(this->SupportVolume / static_cast<double>(this->Cells.size()));
  }
};

/// b / scale as a float no smaller than it: rounded up, then one float step more, so that
/// float x scale, in double, stays >= b whatever the roundings (b > 0, 0 < b <= scale).
inline float RelativeBoundUp(double b, double scale)
{
  const double r = b / scale;
  float f = static_cast<float>(r);
  if (static_cast<double>(f) < r)
  {
    f = FloatAbove(f);
  }
  return FloatAbove(f);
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
  // Cumulative weights (volume x bound) per run of 4096 cells, and a scan inside the run:
  // 2 bytes a cell instead of 8 (a full cumulative array would rival the density itself on
  // the largest grids), for the few draws (one per chain) this serves.
  const std::size_t cells = tables.Cells.size();
  const std::size_t run = 4096;
  std::vector<double> cumulative((cells + run - 1) / run);
  double running = 0.0;
  for (std::size_t r = 0; r < cumulative.size(); ++r)
  {
    double sum = 0.0;
    for (std::size_t c = r * run; c < std::min(cells, (r + 1) * run); ++c)
    {
      sum += tables.Volume(c) * tables.Bound(c);
    }
    running += sum;
    cumulative[r] = running;
  }
  auto drawCell = [&](double u)
  {
    std::size_t r = static_cast<std::size_t>(
      std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    r = std::min(r, cumulative.size() - 1);
    double at = r > 0 ? cumulative[r - 1] : 0.0;
    const std::size_t end = std::min(cells, (r + 1) * run);
    for (std::size_t c = r * run; c < end; ++c)
    {
      at += tables.Volume(c) * tables.Bound(c);
      if (u < at)
      {
        return c;
      }
    }
    return end - 1; // u at the run's upper edge by rounding
  };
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
      const std::size_t c = drawCell(rng.Uniform() * running);
      const glm::dvec3 x = density.UniformPointInCell(tables.Cells[c], rng, cursor);
      Evaluation e;
      const double r = rng.Uniform();
      if (density.Evaluate(x, cursor, e) && e.Density > 0.0 && r * tables.Bound(c) < e.Density)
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
