// Exact independent draws from rho (rejection from the cell tables): the statistical
// limit the chains are measured against, with the same passes and output order.
#ifndef MetropolisIndependentSampler_h
#define MetropolisIndependentSampler_h

#include "ChainKernel.h"
#include "SamplerPasses.h"
#include "Threads.h"

#include <glm/glm.hpp>

#include <atomic>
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
/// their independent draws in batches; the others one candidate at a time.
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
  std::void_t<decltype(std::declval<const Density&>().HintCell(
    std::declval<typename Density::Cursor&>(), std::int64_t()))>> : std::true_type
{
};

namespace detail
{
/// Candidates drawn at once, so that their memory reads (the alias table, the cell's id
/// and bound, its geometry, the density) are in flight together.
constexpr int IndependentBatch = 32;

/// One candidate of a batch: its random numbers, drawn in the order of one candidate at a
/// time, and the stream after them (to stop exactly after the last one used).
struct IndependentCandidate
{
  std::size_t Column = 0;
  double Coin = 0.0;
  double V = 0.0; ///< the cell in the drawn block
  double R[3] = { 0.0, 0.0, 0.0 };
  double U = 0.0;
  std::size_t K = 0;
  std::int64_t Cell = 0;
  glm::dvec3 X{ 0.0 };
  RandomStream After;
};

/// Chain c's points [begin, end): each candidate draws, in this order, the alias
/// column and its coin (a block of cells), v (the cell in the block), three uniform
/// numbers for the point in the cell, and u; it is accepted when u x bound < rho. Batched: all draws of a batch first, then the table
/// reads, the points, their evaluation in order. The points and the stream afterwards
/// are those of drawing one candidate at a time.
template<class Density, class Out, class Stop>
void IndependentChain(const Density& density, const SamplingTables& tables,
  const AliasTable& cells, RandomStream& rng, ChainStatistics& stats, std::uint64_t begin,
  std::uint64_t end, Out& out, Stop&& stop, bool& failed, ProgressPoll& poll)
{
  auto cursor = density.NewCursor();
  std::uint64_t misses = 0;
  std::uint64_t i = begin;
  IndependentCandidate batch[IndependentBatch];
  while (i < end && !stop())
  {
    for (IndependentCandidate& c : batch)
    {
      c.Column = cells.Column(rng, c.Coin);
      c.V = rng.Uniform();
      c.R[0] = rng.Uniform();
      c.R[1] = rng.Uniform();
      c.R[2] = rng.Uniform();
      c.U = rng.Uniform();
      c.After = rng;
      cells.Prefetch(c.Column);
    }
    for (IndependentCandidate& c : batch)
    {
      c.K = cells.Resolve(c.Column, c.Coin); // the block, for now
      tables.PrefetchIndependentBlock(c.K);
    }
    for (IndependentCandidate& c : batch)
    {
      c.K = tables.IndependentCellIn(c.K, c.V);
      c.Cell = tables.Cells[c.K];
      density.PrefetchCellGeometry(c.Cell);
    }
    if constexpr (HasCellHint<Density>::value)
    {
      for (const IndependentCandidate& c : batch)
      {
        density.PrefetchCellData(c.Cell);
      }
    }
    for (IndependentCandidate& c : batch)
    {
      c.X = density.PointInCell(c.Cell, c.R);
      if constexpr (HasPrefetch<Density>::value && !HasCellHint<Density>::value)
      {
        density.Prefetch(c.X);
      }
    }
    for (const IndependentCandidate& c : batch)
    {
      Evaluation e;
      ++stats.Steps;
      if constexpr (HasCellHint<Density>::value)
      {
        density.HintCell(cursor, c.Cell); // the point lies in it: no search
      }
      if (density.Evaluate(c.X, cursor, e) && e.Density > 0.0 && c.U * tables.Bound(c.K) < e.Density)
      {
        ++stats.Accepted;
        out(i, c.X, e);
        misses = 0;
        if ((i & 4095) == 4095)
        {
          poll.Add(4096);
        }
        if (++i == end)
        {
          rng = c.After; // the candidates after this one were never drawn
          break;
        }
      }
      else if (++misses > 1000000)
      {
        failed = true; // rho is numerically zero on the candidates
        return;
      }
    }
  }
}
/// The same draws one candidate at a time, for densities whose point in a cell takes a
/// varying number of random numbers (UniformPointInCell: VTK's general cells).
template<class Density, class Out, class Stop>
void IndependentChainOneByOne(const Density& density, const SamplingTables& tables,
  const AliasTable& cells, RandomStream& rng, ChainStatistics& stats, std::uint64_t begin,
  std::uint64_t end, Out& out, Stop&& stop, bool& failed, ProgressPoll& poll)
{
  auto cursor = density.NewCursor();
  std::uint64_t misses = 0;
  for (std::uint64_t i = begin; i < end && !stop(); ++i)
  {
    for (;;)
    {
      const std::size_t block = cells.Sample(rng);
      const std::size_t k = tables.IndependentCellIn(block, rng.Uniform());
      const glm::dvec3 x = density.UniformPointInCell(tables.Cells[k], rng, cursor);
      Evaluation e;
      const double u = rng.Uniform();
      ++stats.Steps;
      if (density.Evaluate(x, cursor, e) && e.Density > 0.0 && u * tables.Bound(k) < e.Density)
      {
        ++stats.Accepted;
        out(i, x, e);
        misses = 0;
        break;
      }
      if (++misses > 1000000)
      {
        failed = true; // rho is numerically zero on the candidates
        return;
      }
    }
    if ((i & 4095) == 4095)
    {
      poll.Add(4096);
    }
  }
}
} // namespace detail

/// Exact independent draws (the statistical limit, tau = 1): a cell with probability
/// proportional to volume x bound (an alias table of blocks of cells, then the cell in
/// its block), a point uniform in it, accepted with
/// probability rho / bound. Points are written in chain order like RunSampler's, chain c
/// drawing from stream c, so the output does not depend on the thread count. The
/// statistics count each proposal as a step and each accepted draw as accepted. Passes
/// work as for RunSamplerPass.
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
    if (tables.IndependentCells().Empty())
    {
      result.StartFailed = true;
      return result;
    }
    state.Started = true;
    state.NextPass = 0;
  }
  const AliasTable& cells = tables.IndependentCells();
  result.ChainOffsets = PassOffsets(state.ChainOffsets, pass, passes);
  const int threads = ResolveThreads(settings.NumberOfThreads);
  std::atomic<bool> failed(false);
  ProgressPoll poll(progress, static_cast<double>(result.ChainOffsets.back()));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < static_cast<std::int64_t>(chains); ++c)
  {
    // Thread-local copies while drawing (neighbouring chains run on other threads).
    RandomStream rng = state.Streams[c];
    ChainStatistics stats = state.Chains[c].Statistics;
    const std::uint64_t begin = result.ChainOffsets[c], end = result.ChainOffsets[c + 1];
    bool chainFailed = false;
    auto stop = [&] { return poll.Stopped() || failed.load(std::memory_order_relaxed); };
    if constexpr (HasPointInCell<Density>::value)
    {
      detail::IndependentChain(
        density, tables, cells, rng, stats, begin, end, out, stop, chainFailed, poll);
    }
    else
    {
      detail::IndependentChainOneByOne(
        density, tables, cells, rng, stats, begin, end, out, stop, chainFailed, poll);
    }
    if (chainFailed)
    {
      failed.store(true);
    }
    state.Streams[c] = rng;
    state.Chains[c].Statistics = stats;
  }
  for (const ChainState<Density>& chain : state.Chains)
  {
    result.Statistics.Add(chain.Statistics);
  }
  result.StartFailed = failed.load();
  result.Completed = !poll.Stopped() && !failed.load();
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
