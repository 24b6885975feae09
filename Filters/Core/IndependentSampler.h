// Exact independent draws from rho (rejection from the cell tables): the statistical
// limit the chains are measured against, with the same passes and output order.
#ifndef MetropolisIndependentSampler_h
#define MetropolisIndependentSampler_h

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

/// Exact independent draws (the statistical limit, tau = 1): a cell with probability
/// proportional to volume x bound (alias table), a point uniform in it, accepted with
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
    LargeVector<double> weights(tables.Cells.size());
    for (std::size_t c = 0; c < weights.size(); ++c)
    {
      weights[c] = tables.Volume(c) * tables.Bound(c);
    }
    if (!state.IndependentCells.Build(weights.data(), weights.size()))
    {
      result.StartFailed = true;
      return result;
    }
    state.Started = true;
    state.NextPass = 0;
  }
  const AliasTable& cells = state.IndependentCells;
  result.ChainOffsets = PassOffsets(state.ChainOffsets, pass, passes);
  const int threads = ResolveThreads(settings.NumberOfThreads);
  std::atomic<bool> failed(false);
  ProgressPoll poll(progress, static_cast<double>(result.ChainOffsets.back()));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < static_cast<std::int64_t>(chains); ++c)
  {
    // Thread-local copies while drawing (neighbouring chains run on other threads).
    RandomStream rng = state.Streams[c];
    auto cursor = density.NewCursor();
    ChainStatistics stats = state.Chains[c].Statistics;
    std::uint64_t misses = 0;
    for (std::uint64_t i = result.ChainOffsets[c]; i < result.ChainOffsets[c + 1]; ++i)
    {
      for (;;)
      {
        if (poll.Stopped() || failed.load(std::memory_order_relaxed))
        {
          break;
        }
        const std::size_t k = cells.Sample(rng);
        const glm::dvec3 x = density.UniformPointInCell(tables.Cells[k], rng, cursor);
        Evaluation e;
        const double u = rng.Uniform();
        ++stats.Steps;
        if (density.Evaluate(x, cursor, e) && e.Density > 0.0 &&
            u * tables.Bound(k) < e.Density)
        {
          ++stats.Accepted;
          out(i, x, e);
          misses = 0;
          break;
        }
        if (++misses > 1000000)
        {
          failed.store(true); // rho is numerically zero on the candidates
        }
      }
      if ((i & 4095) == 4095)
      {
        poll.Add(4096);
      }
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
