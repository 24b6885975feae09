// The multi-chain Metropolis sampler: NumberOfChains chains over the threads, in groups
// that overlap their memory latency, pass by pass, with progress and abort.
#ifndef MetropolisSampler_h
#define MetropolisSampler_h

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

/// Run NumberOfChains independent chains over the threads and write the points in chain
/// order: out(i, x, e) for i in [0, NumberOfPoints). Chains start at exact draws from rho
/// (stream C), chain c uses stream c, so the output does not depend on the thread count.
/// progress(fraction) is called from the calling thread only; a false return aborts.
///
/// With a state, pass `pass` of `passes` (state.NextPass, starting at 0) writes only that
/// pass's points, i in [0, offsets.back()) of the result's ChainOffsets. An aborted pass
/// leaves the state unusable.
template<class Density, class Out>
SamplerResult RunSamplerPass(const Density& density,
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
    std::vector<glm::dvec3> starts;
    std::vector<Evaluation> startValues;
    if (!DrawExact(density, tables, state.Streams[chains], chains, starts, startValues))
    {
      result.StartFailed = true;
      return result;
    }
    state.Chains.assign(chains, ChainState<Density>());
    for (std::uint64_t c = 0; c < chains; ++c)
    {
      ChainState<Density>& chain = state.Chains[c];
      chain.Rng = &state.Streams[c];
      chain.Cursor = density.NewCursor();
      chain.X = starts[c];
      chain.Current = startValues[c];
    }
    state.Started = true;
    state.NextPass = 0;
  }
  result.ChainOffsets = PassOffsets(state.ChainOffsets, pass, passes);
  const int threads = ResolveThreads(settings.NumberOfThreads);
  ProgressPoll poll(progress,
    static_cast<double>(
      result.ChainOffsets.back() + (pass == 0 ? chains * settings.Chain.BurnIn : 0)));
  // Chains run in groups of up to GroupSize in lockstep on one thread (to overlap their
  // memory accesses); groups are spread over the threads. Neither changes any chain.
  const std::uint64_t groupSize = std::max<std::uint64_t>(
    1, std::min<std::uint64_t>(MaximumGroupSize, (chains + threads - 1) / std::max(1, threads)));
  const std::int64_t groups = static_cast<std::int64_t>((chains + groupSize - 1) / groupSize);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t g = 0; g < groups; ++g)
  {
    if (poll.Stopped())
    {
      continue;
    }
    const std::uint64_t first = static_cast<std::uint64_t>(g) * groupSize;
    const std::uint64_t k = std::min(groupSize, chains - first);
    // The group's chains and streams are copied to this thread while they run (they are
    // written at every step; neighbours in the shared state belong to other threads).
    std::vector<ChainState<Density>> group(
      state.Chains.begin() + static_cast<std::ptrdiff_t>(first),
      state.Chains.begin() + static_cast<std::ptrdiff_t>(first + k));
    std::vector<RandomStream> rngs(state.Streams.begin() + static_cast<std::ptrdiff_t>(first),
      state.Streams.begin() + static_cast<std::ptrdiff_t>(first + k));
    std::uint64_t begin[MaximumGroupSize];
    for (std::uint64_t c = 0; c < k; ++c)
    {
      const std::uint64_t n = state.ChainOffsets[first + c + 1] - state.ChainOffsets[first + c];
      begin[c] = PassBegin(n, pass, passes);
      group[c].Rng = &rngs[c];
      group[c].Recorded = begin[c];
      group[c].Count = PassBegin(n, pass + 1, passes);
    }
    RunChainGroup(
      density,
      tables,
      settings.Chain,
      group.data(),
      k,
      [&](std::size_t c, std::uint64_t i, const glm::dvec3& x, const Evaluation& e)
      { out(result.ChainOffsets[first + c] + (i - begin[c]), x, e); },
      [&poll](std::uint64_t steps) { return poll.Add(steps); });
    for (std::uint64_t c = 0; c < k; ++c)
    {
      state.Streams[first + c] = rngs[c];
      group[c].Rng = &state.Streams[first + c];
      state.Chains[first + c] = group[c];
    }
  }
  for (const ChainState<Density>& chain : state.Chains)
  {
    result.Statistics.Add(chain.Statistics);
  }
  result.Completed = !poll.Stopped();
  state.NextPass = pass + 1;
  return result;
}

/// All points in one pass.
template<class Density, class Out>
SamplerResult RunSampler(const Density& density,
  const SamplingTables& tables,
  const SamplerSettings& settings,
  Out&& out,
  const std::function<bool(double)>& progress)
{
  SamplerState<Density> state;
  return RunSamplerPass(density, tables, settings, state, 0, 1, out, progress);
}

} // namespace metropolis

#endif
