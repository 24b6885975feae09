// Exact independent draws from rho (each cell by its exact mass and a point from rho itself
// where rho is trilinear, else rejection from the cell tables' bounds), in sweeps sorted by
// cell: the statistical limit the chains are measured against, with the same passes and
// output layout.
#ifndef MetropolisIndependentSampler_h
#define MetropolisIndependentSampler_h

#include "ChainKernel.h"
#include "PrefetchLine.h"
#include "SamplerPasses.h"
#include "Threads.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

/// Densities that place a point in a cell from three uniform numbers (PointInCell) get
/// their candidates from three uniform numbers; the others (VTK's general cells) from a
/// stream of their own.
template<class Density, class = void>
struct HasPointInCell : std::false_type
{
};
template<class Density>
struct HasPointInCell<Density,
  std::void_t<decltype(std::declval<const Density&>().PointInCell(std::int64_t(), nullptr))>>
  : std::true_type
{
};

/// Densities that locate a point by search may take the cell a point is known to lie in
/// (HintCell, with PrefetchCellData for its vertices).
template<class Density, class = void>
struct HasCellHint : std::false_type
{
};
template<class Density>
struct HasCellHint<Density,
  std::void_t<decltype(std::declval<const Density&>()
                         .HintCell(std::declval<typename Density::Cursor&>(), std::int64_t()))>>
  : std::true_type
{
};

/// Densities that evaluate a candidate for its acceptance test (EvaluateIf: the scalars only
/// for accepted ones).
template<class Density, class = void>
struct HasEvaluateIf : std::false_type
{
};
template<class Density>
struct HasEvaluateIf<Density,
  std::void_t<decltype(std::declval<const Density&>().EvaluateIf(std::declval<const glm::dvec3&>(),
    std::declval<typename Density::Cursor&>(),
    0.0,
    std::declval<Evaluation&>()))>> : std::true_type
{
};

/// Densities that can pick a cell by its exact mass and a point in it from rho itself
/// (RegularGridDensity::DrawsCellsByMass), where they say so at run time.
template<class Density, class = void>
struct HasCellMass : std::false_type
{
};
template<class Density>
struct HasCellMass<Density,
  std::void_t<decltype(std::declval<const Density&>().PointInCellByDensity(std::int64_t(),
    nullptr))>> : std::true_type
{
};
template<class Density>
bool DrawsByMass(const Density& density)
{
  if constexpr (HasCellMass<Density>::value)
  {
    return density.DrawsCellsByMass();
  }
  return false;
}
/// The independent draws' block prefix sums for this density: by exact mass or by volume x
/// bound (built on `threads` threads where not yet built).
template<class Density>
const LargeVector<double>& IndependentPrefixFor(const SamplingTables& tables,
  const Density& density,
  int threads)
{
  if constexpr (HasCellMass<Density>::value)
  {
    if (density.DrawsCellsByMass())
    {
      return tables.IndependentPrefix(tables.ByMass(density), true, threads);
    }
  }
  return tables.IndependentPrefix(threads);
}

namespace detail
{
/// A chain's sweep: at most this many candidates, sorted by cell (from 2^20 over all chains,
/// between 2^12 and 2^16 a chain), so that the sweeps of all chains together pass through
/// memory in order instead of landing anywhere.
inline std::uint64_t IndependentSweepSize(std::uint64_t chains)
{
  const std::uint64_t share = (std::uint64_t(1) << 20) / std::max<std::uint64_t>(1, chains);
  return std::min<std::uint64_t>(std::uint64_t(1) << 16, std::max<std::uint64_t>(4096, share));
}
/// The sweeps of a round are cut into this many slices of the cells (equal shares of the
/// total weight), each a task for one thread that runs every chain's candidates there in
/// turn while the slice's part of the volume stays in cache (fewer, larger slices outgrow
/// the cache; more, smaller ones gain nothing).
constexpr std::size_t IndependentSlices = 256;
/// How far ahead of the candidate being evaluated a slice finds its block (twice this) and
/// its cell and point (this), loading what the next stage reads.
constexpr std::uint64_t IndependentLookAhead = 16;

/// How many blocks past the last one BlockAt looks at without a branch (95% of the
/// sorted targets at 256^3 move on by fewer: Docs/PERFORMANCE.md, "The default draws at
/// the loop's speed").
constexpr std::size_t BlockWindow = 16;
/// The block b' >= b with prefix[b'] <= t < prefix[b' + 1], for prefix[b] <= t <
/// prefix[blocks]: the sums at or below t among the next BlockWindow counted (compares and
/// adds, no branch on each: the distance is random to a predictor), and past them a
/// galloping search (sorted targets move on by a few blocks each, so this costs
/// O(log distance), not O(log blocks)).
inline std::size_t BlockAt(const double* prefix, std::size_t blocks, std::size_t b, double t)
{
  std::size_t lo = b + 1; // below, past the two returns: prefix[lo] <= t
  if (b + BlockWindow <= blocks)
  {
    std::size_t below = 0;
    for (std::size_t n = 1; n <= BlockWindow; ++n)
    {
      below += prefix[b + n] <= t ? 1 : 0;
    }
    if (below < BlockWindow)
    {
      return b + below;
    }
    lo = b + BlockWindow; // all of the window's sums are at or below t
  }
  else if (t < prefix[b + 1])
  {
    return b;
  }
  std::size_t step = 1;
  std::size_t hi = lo + 1;
  while (hi < blocks && prefix[hi] <= t)
  {
    lo = hi;
    step *= 2;
    hi = lo + step;
  }
  hi = std::min(hi, blocks); // prefix[hi] > t
  return static_cast<std::size_t>(std::upper_bound(prefix + lo + 1, prefix + hi + 1, t) - prefix) -
         1;
}

/// One chain's sweep of M candidates. Its random numbers:
///   1. from the chain's stream, M + 1 exponential numbers E = -log(1 - U): their partial
///      sums over the total of all M + 1, times the total weight, are the M order statistics
///      of M uniform targets on [0, total) (sorted without a sort; each falls in one block
///      of the prefix sums); then a key;
///   2. per candidate j, from the key (SplitMixAt, so any order), numbers 8j..8j+7: v =
///      number 8j (its cell in the block, IndependentCellIn); its point in the cell from
///      8j+1..8j+3 (PointInCell; densities that draw their own take a stream seeded with
///      number 8j+1), and u = number 8j+7: it is accepted when u x bound < rho. By mass
///      (DrawsByMass): v picks the cell by its stored mass (IndependentCellByMass), the
///      cell is kept when v's excess in it is below its exact mass (InCellByMass: rejected
///      at most 2^-23 of the time), its point from rho from 8j+1..8j+7
///      (PointInCellByDensity);
///   3. from the chain's stream, the accepted ones shuffled (Fisher-Yates: for q = a-1 down
///      to 1, swap q with Below(q + 1)), so that the chain's output is in no spatial order.
/// Given how many fall in each block, the candidates there are independent draws from its
/// cells by volume x bound: the accepted points are independent draws from rho, and in
/// random order any run of them is too.
struct ChainSweep
{
  ChainSweep(std::vector<double>& sums, HeldPoints& accepted)
    : Sums(sums)
    , Accepted(accepted)
  {
  }
  std::uint64_t M = 0;
  double Scale = 0.0;
  double Cap = 0.0; ///< the largest double below the total weight
  std::uint64_t Key = 0;
  std::vector<double>& Sums;
  HeldPoints& Accepted;             ///< slice s's accepted from Points[Begin[s]] (then compacted)
  std::vector<std::uint64_t> Begin; ///< candidates of slice s: [Begin[s], Begin[s + 1])
  std::vector<std::uint64_t> Count; ///< accepted in slice s

  /// Step 1 and the slices' candidate ranges. (The chains' streams lie side by side, two
  /// to a cache line: each sweep draws from a copy of its own, so that threads drawing for
  /// neighbouring chains do not write to one line at every number.)
  void Draw(RandomStream& stream, std::uint64_t m, double total)
  {
    RandomStream rng = stream;
    this->M = m;
    this->Sums.resize(m);
    double s = 0.0;
    for (std::uint64_t j = 0; j < m; ++j)
    {
      s -= std::log(1.0 - rng.Uniform()); // 1 - U in (0, 1], exactly
      this->Sums[j] = s;
    }
    s -= std::log(1.0 - rng.Uniform());
    this->Scale = total / s;
    this->Cap = std::nextafter(total, 0.0);
    this->Key = rng.Next();
    stream = rng;
    this->Begin.assign(IndependentSlices + 1, m);
    this->Begin[0] = 0;
    std::uint64_t j = 0;
    for (std::size_t q = 1; q < IndependentSlices; ++q)
    {
      const double edge = total * static_cast<double>(q) / static_cast<double>(IndependentSlices);
      while (j < m && this->Target(j) < edge)
      {
        ++j;
      }
      this->Begin[q] = j;
    }
    this->Count.assign(IndependentSlices, 0);
    if (this->Accepted.Points.size() < m)
    {
      this->Accepted.Points.resize(m);
    }
    this->Accepted.clear();
  }
  /// Candidate j's target in [0, total).
  double Target(std::uint64_t j) const { return std::min(this->Sums[j] * this->Scale, this->Cap); }
  /// Step 3: slices' accepted points together, in candidate order, then shuffled; their
  /// number.
  std::size_t Finish(RandomStream& stream)
  {
    RandomStream rng = stream; // a copy, as in Draw
    std::size_t a = 0;
    DrawnPoint* points = this->Accepted.Points.data();
    for (std::size_t q = 0; q < IndependentSlices; ++q)
    {
      if (a == this->Begin[q]) // no gap before this slice (nothing rejected so far): in place
      {
        a += this->Count[q];
        continue;
      }
      for (std::uint64_t i = 0; i < this->Count[q]; ++i)
      {
        points[a++] = points[this->Begin[q] + i];
      }
    }
    this->Accepted.Begin = 0;
    this->Accepted.End = a;
    // The shuffle permutes the points' indices (a few hundred KB, in cache) rather than the
    // points themselves: the same swaps, and WriteHeld reads Points[Order[i]].
    std::vector<std::uint32_t>& order = this->Accepted.Order;
    if (order.size() < a)
    {
      order.resize(a);
    }
    for (std::size_t i = 0; i < a; ++i)
    {
      order[i] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t q = a; q-- > 1;)
    {
      std::swap(order[q], order[rng.Below(q + 1)]);
    }
    stream = rng;
    return a;
  }
};

/// The look-ahead of a slice's candidates [first, end): stage 1 (the block of candidate j's
/// target, found by galloping from the last) runs 2 x IndependentLookAhead candidates ahead
/// of the last stage, stage 2 IndependentLookAhead ahead, each loading what the next reads;
/// Ring slots hold what a stage leaves for the next.
struct SlicePipeline
{
  static constexpr std::uint64_t D = IndependentLookAhead;
  static constexpr std::uint64_t Ring = 4 * D; // a power of two above 2 D
  const double* Prefix;
  std::size_t Blocks;
  std::size_t Block;
  std::size_t BlockOf[Ring];

  SlicePipeline(const LargeVector<double>& prefix, const ChainSweep& sweep, std::uint64_t first)
    : Prefix(prefix.data())
    , Blocks(prefix.size() - 1)
  {
    const double* lowest =
      std::upper_bound(this->Prefix, this->Prefix + this->Blocks, sweep.Target(first));
    this->Block = static_cast<std::size_t>(lowest - this->Prefix) - 1;
  }
  /// Stage 1 for candidate j: its block into BlockOf, that block's tables loaded.
#if defined(__GNUC__)
  __attribute__((always_inline)) // inlined into the sweeps (see SweepSliceByMass)
#endif
  void
  FindBlock(const ChainSweep& sweep, const SamplingTables& tables, std::uint64_t j)
  {
    this->Block = BlockAt(this->Prefix, this->Blocks, this->Block, sweep.Target(j));
    this->BlockOf[j % Ring] = this->Block;
    tables.PrefetchIndependentBlock(this->Block);
  }
  /// Runs the stages over [first, end).
  template<class Second, class Last>
  void Run(const ChainSweep& sweep,
    const SamplingTables& tables,
    std::uint64_t first,
    std::uint64_t end,
    Second&& second,
    Last&& last)
  {
    for (std::uint64_t j = first; j < std::min(end, first + 2 * D); ++j)
    {
      this->FindBlock(sweep, tables, j);
    }
    for (std::uint64_t j = first; j < std::min(end, first + D); ++j)
    {
      second(j);
    }
    for (std::uint64_t j = first; j < end; ++j)
    {
      if (j + 2 * D < end)
      {
        this->FindBlock(sweep, tables, j + 2 * D);
      }
      if (j + D < end)
      {
        second(j + D);
      }
      last(j);
    }
  }
};

/// Step 2 for the candidates of slice q of one chain's sweep (at least one), as a pipeline:
/// candidate j's block is found 2 x IndependentLookAhead candidates ahead of its evaluation,
/// its cell and point IndependentLookAhead ahead, each stage loading what the next one reads.
template<class Density>
void SweepSlice(const Density& density,
  const SamplingTables& tables,
  ChainSweep& sweep,
  std::size_t q,
  typename Density::Cursor& cursor)
{
  const std::uint64_t first = sweep.Begin[q], end = sweep.Begin[q + 1];
  const std::uint64_t key = sweep.Key;
  DrawnPoint* accepted = sweep.Accepted.Points.data() + first;
  std::uint64_t count = 0;
  SlicePipeline pipeline(tables.BuiltIndependentPrefix(), sweep, first);
  constexpr std::uint64_t Ring = SlicePipeline::Ring;
  std::size_t entryOf[Ring];
  glm::dvec3 pointOf[Ring];
  auto placePoint = [&](std::uint64_t j)
  {
    const double v = SplitMixUniform(key, 8 * j);
    const std::size_t k = tables.IndependentCellIn(pipeline.BlockOf[j % Ring], v);
    glm::dvec3 x;
    if constexpr (HasPointInCell<Density>::value)
    {
      double r[3];
      for (int n = 0; n < 3; ++n)
      {
        r[n] = SplitMixUniform(key, 8 * j + 1 + n);
      }
      x = density.PointInCell(tables.Cells[k], r);
    }
    else
    {
      RandomStream own(SplitMixAt(key, 8 * j + 1));
      x = density.UniformPointInCell(tables.Cells[k], own, cursor);
    }
    entryOf[j % Ring] = k;
    pointOf[j % Ring] = x;
    if constexpr (HasCellHint<Density>::value)
    {
      density.PrefetchCellData(tables.Cells[k]);
    }
    else if constexpr (HasPrefetch<Density>::value)
    {
      density.Prefetch(x);
    }
  };
  pipeline.Run(sweep,
    tables,
    first,
    end,
    placePoint,
    [&](std::uint64_t j)
    {
      const std::size_t k = entryOf[j % Ring];
      if constexpr (HasCellHint<Density>::value)
      {
        density.HintCell(cursor, tables.Cells[k]); // the point lies in it: no search
      }
      Evaluation e;
      const glm::dvec3& x = pointOf[j % Ring];
      bool accept = false;
      const double t = SplitMixUniform(key, 8 * j + 7) * tables.Bound(k);
      if constexpr (HasEvaluateIf<Density>::value)
      {
        accept = density.EvaluateIf(x, cursor, t, e); // the scalars only when accepted
      }
      else
      {
        accept = density.Evaluate(x, cursor, e) && e.Density > 0.0 && t < e.Density;
      }
      if (accept)
      {
        accepted[count++] = DrawnPoint{ x, e };
      }
    });
  sweep.Count[q] = count;
}

/// Candidate j's eight numbers, SplitMixUniform(key, 8 j + n), for the pipeline of a
/// slice's candidates [First, End). Batched, they are made Chunk candidates at a time when
/// stage 2 reaches the first of them (SplitMixUniforms: eight an instruction with
/// AVX-512), into Made[(j - First) % Ring], and the last stage reads them D candidates
/// later (18.0 against 16.5 M points/s at 256^3). Else each stage makes its own inline:
/// made one at a time through the buffer they ran at 15.8, and with the choice a branch in
/// one compiled sweep at 15.5. The same numbers either way.
template<bool Batched>
struct CandidateNumbers
{
  static constexpr std::uint64_t Ring = SlicePipeline::Ring;
  static constexpr std::uint64_t Chunk = SlicePipeline::D;
  static_assert(Ring % Chunk == 0 && Ring >= 2 * Chunk + SlicePipeline::D, "ring too small");
  std::uint64_t Key, First, End;
  double Made[Ring][8]; ///< batched: written by Cell before Point reads it

  CandidateNumbers(std::uint64_t key, std::uint64_t first, std::uint64_t end)
    : Key(key)
    , First(first)
    , End(end)
  {
  }

  /// Stage 2's: number 0, which picks the cell in its block.
  double Cell(std::uint64_t j)
  {
    if constexpr (Batched)
    {
      const std::uint64_t slot = (j - this->First) % Ring;
      if ((j - this->First) % Chunk == 0)
      {
        SplitMixUniforms(this->Key,
          8 * j,
          8 * static_cast<std::size_t>(std::min(Chunk, this->End - j)),
          this->Made[slot]);
      }
      return this->Made[slot][0];
    }
    else
    {
      return SplitMixUniform(this->Key, 8 * j);
    }
  }
  /// The last stage's: numbers 1 to 7, the point in the cell (own: room for them).
  const double* Point(std::uint64_t j, double own[7]) const
  {
    if constexpr (Batched)
    {
      return this->Made[(j - this->First) % Ring] + 1;
    }
    else
    {
      for (int n = 0; n < 7; ++n)
      {
        own[n] = SplitMixUniform(this->Key, 8 * j + 1 + n);
      }
      return own;
    }
  }
};

/// SweepSlice for densities that draw by mass (DrawsByMass): candidate j's block is found
/// 2 x IndependentLookAhead candidates ahead of its evaluation (loading its stored masses
/// and cell ids), its cell IndependentLookAhead ahead (loading the cell's corners), then
/// its point from rho in that cell and its evaluation there (InCellByMass), with the
/// layout's readers dispatched once for the slice. Batched: CandidateNumbers'.
template<bool Batched, class Density>
void SweepSliceByMassWith(const Density& density,
  const SamplingTables& tables,
  ChainSweep& sweep,
  std::size_t q)
{
  const std::uint64_t first = sweep.Begin[q], end = sweep.Begin[q + 1];
  DrawnPoint* accepted = sweep.Accepted.Points.data() + first;
  const double scale = tables.MassScale();
  SlicePipeline pipeline(tables.BuiltIndependentPrefix(), sweep, first);
  constexpr std::uint64_t Ring = SlicePipeline::Ring;
  std::int64_t cellOf[Ring][3]; // the cell's indices
  double excessOf[Ring];
  CandidateNumbers<Batched> numbers(sweep.Key, first, end);
  auto findCell = [&](std::uint64_t j)
  {
    const std::size_t k =
      tables.IndependentCellByMass(pipeline.BlockOf[j % Ring], numbers.Cell(j), excessOf[j % Ring]);
    density.PrefetchCellValues(tables.Cells[k], cellOf[j % Ring]);
  };
  sweep.Count[q] = density.WithReaders(
    [&](auto rhoAt, auto scalarAt)
    {
      std::uint64_t count = 0;
      pipeline.Run(sweep,
        tables,
        first,
        end,
        findCell,
        [&](std::uint64_t j)
        {
          double own[7];
          const double* r = numbers.Point(j, own);
          DrawnPoint& p = accepted[count];
          if (density.InCellByMass(
                cellOf[j % Ring], excessOf[j % Ring], scale, r, rhoAt, scalarAt, p.X, p.E) &&
              p.E.Density > 0.0)
          {
            ++count;
          }
        });
      return count;
    });
}
/// SweepSliceByMassWith, batched where SplitMixUniforms makes eight numbers an instruction.
template<class Density>
void SweepSliceByMass(const Density& density,
  const SamplingTables& tables,
  ChainSweep& sweep,
  std::size_t q)
{
  if (SplitMixUniformsVectorized())
  {
    SweepSliceByMassWith<true>(density, tables, sweep, q);
  }
  else
  {
    SweepSliceByMassWith<false>(density, tables, sweep, q);
  }
}
/// Step 1 of a pass's loop: each chain writes what it holds (points carried over, or its
/// last sweep's) into its output range from at[c], as far as the range goes.
template<class Density, class Out>
void WriteHeld(SamplerState<Density>& state,
  const std::vector<std::uint64_t>& offsets,
  std::vector<std::uint64_t>& at,
  Out& out,
  int threads)
{
  const std::int64_t chains = static_cast<std::int64_t>(state.Carry.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < chains; ++c)
  {
    HeldPoints& held = state.Carry[c];
    const std::uint64_t n = std::min<std::uint64_t>(held.size(), offsets[c + 1] - at[c]);
    const DrawnPoint* points = held.Points.data();
    const std::uint32_t* order = held.Order.data() + held.Begin;
    // The shuffled points lie anywhere in the sweep's buffer (MBs): loaded 128 points ahead
    // (16 ahead wrote 3-4% fewer points a second at 256^3; 256 no more than 128).
    constexpr std::uint64_t ahead = 128;
    for (std::uint64_t i = 0; i < n; ++i)
    {
      if (i + ahead < n)
      {
        const DrawnPoint* next = points + order[i + ahead];
        PrefetchLine(next);
        PrefetchLine(reinterpret_cast<const char*>(next + 1) - 1);
      }
      const DrawnPoint& p = points[order[i]];
      out(at[c] + i, p.X, p.E);
    }
    at[c] += n;
    held.Begin += n;
  }
}

/// Step 2: one sweep for each active chain, on all threads: their targets (per chain), the
/// slices (all chains' candidates in each), then each chain's accepted points gathered and
/// shuffled into what it holds, its statistics and its run of misses.
template<class Density>
void SweepRound(const Density& density,
  const SamplingTables& tables,
  SamplerState<Density>& state,
  std::vector<ChainSweep>& sweeps,
  const std::vector<std::int64_t>& active,
  std::uint64_t sweepSize,
  std::vector<std::uint64_t>& misses,
  int threads)
{
  const double total = IndependentPrefixFor(tables, density, threads).back();
  const bool byMass = DrawsByMass(density);
  const std::int64_t count = static_cast<std::int64_t>(active.size());
#pragma omp parallel num_threads(threads)
  {
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t a = 0; a < count; ++a)
    {
      const std::int64_t c = active[a];
      const std::uint64_t points = state.ChainOffsets[c + 1] - state.ChainOffsets[c];
      sweeps[c].Draw(state.Streams[c], std::min(sweepSize, points - state.Drawn[c]), total);
    }
    auto cursor = density.NewCursor();
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t q = 0; q < static_cast<std::int64_t>(IndependentSlices); ++q)
    {
      for (std::int64_t c : active)
      {
        const std::size_t slice = static_cast<std::size_t>(q);
        if (sweeps[c].Begin[slice] == sweeps[c].Begin[slice + 1])
        {
          sweeps[c].Count[slice] = 0; // no candidate of this chain here
          continue;
        }
        if constexpr (HasCellMass<Density>::value)
        {
          if (byMass)
          {
            SweepSliceByMass(density, tables, sweeps[c], slice);
            continue;
          }
        }
        SweepSlice(density, tables, sweeps[c], slice, cursor);
      }
    }
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t a = 0; a < count; ++a)
    {
      const std::int64_t c = active[a];
      ChainSweep& sweep = sweeps[c];
      const std::size_t accepted = sweep.Finish(state.Streams[c]);
      ChainStatistics& stats = state.Chains[c].Statistics;
      stats.Steps += sweep.M;
      stats.Accepted += accepted;
      state.Drawn[c] += accepted;
      misses[c] = accepted == 0 ? misses[c] + sweep.M : 0;
    }
  }
}
} // namespace detail

/// Exact independent draws (the statistical limit, tau = 1): a cell with probability
/// proportional to volume x bound (the prefix sums of blocks of cells, then the cell in its
/// block), a point uniform in it, accepted with probability rho / bound. Chain c draws its
/// candidates in sweeps of min(IndependentSweepSize(chains), its points not yet drawn),
/// sorted by cell (detail::ChainSweep), and writes each sweep's accepted points in random
/// order, keeping those past the end of a pass for the next. The sweeps of all chains run
/// together, slice by slice of the cells, on all threads. Points are written in chain order
/// like RunSampler's, chain c drawing from stream c: the output depends on neither the
/// thread count nor the number of passes. The statistics count each candidate as a step
/// and each accepted draw as accepted. Passes work as for RunSamplerPass.
template<class Density, class Out>
SamplerResult RunIndependentSamplerPass(const Density& density,
  const SamplingTables& tables,
  const SamplerSettings& settings,
  SamplerState<Density>& state,
  std::uint64_t pass,
  std::uint64_t passes,
  Out&& out,
  const std::function<bool(double)>& progress)
{
  SamplerResult result;
  const std::uint64_t chains = std::max<std::uint64_t>(1, settings.NumberOfChains);
  if (!state.Started)
  {
    state.ChainOffsets = ChainOffsets(settings.NumberOfPoints, chains);
    state.Streams = RandomStream::MakeStreams(settings.Seed, chains + 1);
    state.Chains.assign(chains, ChainState<Density>());
    state.Carry.resize(chains);
    for (HeldPoints& held : state.Carry)
    {
      held.clear();
    }
    state.Drawn.assign(chains, 0);
    state.SweepSums.resize(chains);
    if (IndependentPrefixFor(tables, density, settings.NumberOfThreads).empty())
    {
      result.StartFailed = true;
      return result;
    }
    state.Started = true;
    state.NextPass = 0;
  }
  result.ChainOffsets = PassOffsets(state.ChainOffsets, pass, passes);
  const int threads = ResolveThreads(settings.NumberOfThreads);
  const std::uint64_t sweepSize = detail::IndependentSweepSize(chains);
  ProgressPoll poll(progress, static_cast<double>(result.ChainOffsets.back()));
  std::vector<std::uint64_t> at(result.ChainOffsets.begin(), result.ChainOffsets.end() - 1);
  std::vector<std::uint64_t> misses(chains, 0);
  std::vector<detail::ChainSweep> sweeps;
  sweeps.reserve(chains);
  for (std::uint64_t c = 0; c < chains; ++c)
  {
    // A chain sweeps only once it has written all it held: its sweep fills the same buffer.
    sweeps.emplace_back(state.SweepSums[c], state.Carry[c]);
  }
  std::vector<std::int64_t> active;
  bool failed = false;
  for (;;)
  {
    // Each chain writes what it holds: points carried over, or its last sweep's.
    detail::WriteHeld(state, result.ChainOffsets, at, out, threads);
    active.clear();
    for (std::uint64_t c = 0; c < chains; ++c)
    {
      if (at[c] < result.ChainOffsets[c + 1])
      {
        active.push_back(static_cast<std::int64_t>(c));
      }
    }
    if (active.empty() || poll.Stopped())
    {
      break;
    }
    detail::SweepRound(density, tables, state, sweeps, active, sweepSize, misses, threads);
    std::uint64_t drawn = 0;
    for (std::int64_t c : active)
    {
      drawn += state.Carry[c].size();
      failed = failed || misses[c] > 1000000; // rho is numerically zero on the candidates
    }
    if (failed || !poll.Add(drawn))
    {
      break;
    }
  }
  for (const ChainState<Density>& chain : state.Chains)
  {
    result.Statistics.Add(chain.Statistics);
  }
  result.StartFailed = failed;
  result.Completed = !poll.Stopped() && !failed;
  state.NextPass = pass + 1;
  return result;
}

/// All independent draws in one pass.
template<class Density, class Out>
SamplerResult RunIndependentSampler(const Density& density,
  const SamplingTables& tables,
  const SamplerSettings& settings,
  Out&& out,
  const std::function<bool(double)>& progress)
{
  SamplerState<Density> state;
  return RunIndependentSamplerPass(density, tables, settings, state, 0, 1, out, progress);
}

} // namespace metropolis

#endif
