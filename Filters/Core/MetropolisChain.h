// The Metropolis chain of the paper (section 2.2, steps 1-5) with its proposal
// rules, over any density that provides:
//   Cursor NewCursor() const;                                  per-chain scratch
//   bool Evaluate(const glm::dvec3&, Cursor&, Evaluation&) const;  false outside
//   glm::dvec3 UniformPointInCell(std::int64_t, RandomStream&, Cursor&) const;
//   glm::dvec3 SitePosition(std::int64_t) const;
// Grid-specific code lives only in those functions.
#ifndef MetropolisChain_h
#define MetropolisChain_h

#include "DensityField.h"
#include "MetropolisRandom.h"
#include "SamplingTables.h"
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

enum class ProposalRules
{
  /// Rules 2 and 3 as the paper writes them: a walk that leaves the data is replaced by a
  /// jump, and jumps go to a random non-zero site. Heuristic: not exactly invariant.
  Paper,
  /// Every kernel leaves rho invariant: a walk outside the data or to zero density is a
  /// rejection; a jump proposes a point uniform over the union of the non-zero cells.
  Exact
};

struct ChainSettings
{
  double StepLength = 1.0;  ///< lambda, world units: x' = x + lambda (eta_x, eta_y, eta_z)
  int JumpInterval = 30;    ///< a jump with probability 1/JumpInterval per step; 0: none
  std::uint64_t BurnIn = 0; ///< steps discarded at the start of each chain
  ProposalRules Rules = ProposalRules::Exact;
  /// A rejected step records the current point again (step 5). Turning this off reproduces
  /// samplers that keep only accepted moves, which draw from the wrong distribution; it
  /// exists so that tests can show their checks catch that bug.
  bool RepeatRejected = true;
};

struct ChainStatistics
{
  std::uint64_t Steps = 0;
  std::uint64_t Accepted = 0;
  std::uint64_t Jumps = 0;
  std::uint64_t JumpsAccepted = 0;
  std::uint64_t LeftData = 0; ///< walk proposals outside the data set

  void Add(const ChainStatistics& o)
  {
    this->Steps += o.Steps;
    this->Accepted += o.Accepted;
    this->Jumps += o.Jumps;
    this->JumpsAccepted += o.JumpsAccepted;
    this->LeftData += o.LeftData;
  }
  double AcceptanceRate() const
  {
    return this->Steps ? static_cast<double>(this->Accepted) / static_cast<double>(this->Steps)
                       : 0.0;
  }
};

/// Densities may offer Prefetch(x) to start loading what Evaluate(x) will read; the
/// chains below call it when available.
template<class Density, class = void>
struct HasPrefetch : std::false_type
{
};
template<class Density>
struct HasPrefetch<Density,
  std::void_t<decltype(std::declval<const Density&>().Prefetch(glm::dvec3()))>> : std::true_type
{
};

/// One chain's state between steps.
template<class Density>
struct ChainState
{
  RandomStream* Rng = nullptr;
  typename Density::Cursor Cursor;
  glm::dvec3 X{ 0.0 };
  Evaluation Current;
  std::uint64_t Count = 0;    ///< points to record
  std::uint64_t Recorded = 0; ///< points recorded so far
  ChainStatistics Statistics;
  // The pending proposal of this step.
  glm::dvec3 Proposal{ 0.0 };
  bool Jump = false;
};

/// Run a group of chains in lockstep: each round proposes a step for every chain (and
/// prefetches the density there), then evaluates and accepts them. A chain's random
/// numbers are drawn in the same order as alone, so its points do not depend on the
/// group; interleaving only overlaps the memory latency of the chains' density lookups.
/// record(c, i, x, e) is called for chain c of the group, i = 0..Count-1; poll(steps)
/// every few thousand steps, and a false return stops all chains.
template<class Density, class Record, class Poll>
void RunChainGroup(const Density& density,
  const SamplingTables& tables,
  const ChainSettings& settings,
  ChainState<Density>* chains,
  std::size_t k,
  Record&& record,
  Poll&& poll)
{
  const double jumpProbability = settings.JumpInterval > 0 ? 1.0 / settings.JumpInterval : 0.0;
  const bool paper = settings.Rules == ProposalRules::Paper;
  const bool canJump =
    (paper ? !tables.Sites.empty() : !tables.Cells.empty()) && jumpProbability > 0.0;
  auto randomSite = [&](RandomStream& rng)
  { return density.SitePosition(tables.Sites[rng.Below(tables.Sites.size())]); };
  std::uint64_t sincePoll = 0;
  for (;;)
  {
    std::size_t active = 0;
    // Steps 1-2: propose (Rule 1 walk, or a Rule 3 jump).
    for (std::size_t c = 0; c < k; ++c)
    {
      ChainState<Density>& chain = chains[c];
      if (chain.Recorded >= chain.Count)
      {
        continue;
      }
      ++active;
      RandomStream& rng = *chain.Rng;
      chain.Jump = canJump && rng.Uniform() < jumpProbability;
      if (chain.Jump)
      {
        chain.Proposal = paper
                           ? randomSite(rng)
                           : density.UniformPointInCell(
                               tables.Cells[tables.CellsByVolume.Sample(rng)], rng, chain.Cursor);
      }
      else
      {
        chain.Proposal = chain.X + settings.StepLength *
                                     glm::dvec3(rng.Symmetric(), rng.Symmetric(), rng.Symmetric());
      }
      if constexpr (HasPrefetch<Density>::value)
      {
        density.Prefetch(chain.Proposal);
      }
    }
    if (active == 0)
    {
      break;
    }
    // Steps 3-5: evaluate, accept with probability min(1, rho(x') / rho(x)), record.
    for (std::size_t c = 0; c < k; ++c)
    {
      ChainState<Density>& chain = chains[c];
      if (chain.Recorded >= chain.Count)
      {
        continue;
      }
      RandomStream& rng = *chain.Rng;
      ChainStatistics& stats = chain.Statistics;
      Evaluation candidate;
      bool inside = density.Evaluate(chain.Proposal, chain.Cursor, candidate);
      if (chain.Jump)
      {
        ++stats.Jumps;
      }
      else if (!inside)
      {
        ++stats.LeftData;
        if (paper && canJump)
        {
          // Rule 2: abandon the walk and propose a random non-zero site instead.
          chain.Proposal = randomSite(rng);
          inside = density.Evaluate(chain.Proposal, chain.Cursor, candidate);
        }
      }
      const double u = rng.Uniform();
      const bool accept = inside && candidate.Density > 0.0 &&
                          (candidate.Density >= chain.Current.Density ||
                            u * chain.Current.Density < candidate.Density);
      ++stats.Steps;
      if (accept)
      {
        ++stats.Accepted;
        stats.JumpsAccepted += chain.Jump ? 1 : 0;
        chain.X = chain.Proposal;
        chain.Current = candidate;
      }
      if (stats.Steps > settings.BurnIn && (accept || settings.RepeatRejected))
      {
        record(c, chain.Recorded, chain.X, chain.Current);
        ++chain.Recorded;
      }
    }
    sincePoll += active;
    if (sincePoll >= 4096)
    {
      if (!poll(sincePoll))
      {
        return;
      }
      sincePoll = 0;
    }
  }
  poll(sincePoll);
}

/// Run one chain from (x, current), which must have positive density. record(i, x, e) is
/// called for i = 0..count-1; poll(steps) every few thousand steps, and a false return
/// stops the chain. Returns the statistics of the steps taken.
template<class Density, class Record, class Poll>
ChainStatistics RunChain(const Density& density,
  const SamplingTables& tables,
  const ChainSettings& settings,
  RandomStream& rng,
  glm::dvec3 x,
  Evaluation current,
  std::uint64_t count,
  Record&& record,
  Poll&& poll)
{
  ChainState<Density> chain;
  chain.Rng = &rng;
  chain.Cursor = density.NewCursor();
  chain.X = x;
  chain.Current = current;
  chain.Count = count;
  RunChainGroup(
    density,
    tables,
    settings,
    &chain,
    1,
    [&](std::size_t, std::uint64_t i, const glm::dvec3& p, const Evaluation& e)
    { record(i, p, e); },
    poll);
  return chain.Statistics;
}

struct SamplerSettings
{
  std::uint64_t NumberOfPoints = 0;
  std::uint64_t NumberOfChains = 1;
  std::uint64_t Seed = 0;
  int NumberOfThreads = 0; ///< 0: all cores
  ChainSettings Chain;
};

struct SamplerResult
{
  ChainStatistics Statistics;
  std::vector<std::uint64_t> ChainOffsets; ///< chain c wrote points [offsets[c], offsets[c+1])
  bool Completed = false;                  ///< false if aborted or the start draws failed
  bool StartFailed = false;
};

/// Points of chain c: N / C each, the first N % C chains one more.
inline std::vector<std::uint64_t> ChainOffsets(std::uint64_t points, std::uint64_t chains)
{
  std::vector<std::uint64_t> offsets(chains + 1, 0);
  for (std::uint64_t c = 0; c < chains; ++c)
  {
    offsets[c + 1] = offsets[c] + points / chains + (c < points % chains ? 1 : 0);
  }
  return offsets;
}

/// Chains interleaved on one thread at most (enough to overlap the cache misses of the
/// density lookups; more only adds state).
constexpr std::uint64_t MaximumGroupSize = 8;


/// Passes (streamed sampling). One execution's points can be drawn in K passes that hold
/// 1/K of them each: pass k records, in every chain c, the points
/// [PassBegin(n_c, k, K), PassBegin(n_c, k + 1, K)) of the n_c that chain draws in one
/// pass, and the chains carry on between passes where they stopped. The union of the K
/// passes is therefore exactly the one-pass sample, point for point.
inline std::uint64_t PassBegin(std::uint64_t n, std::uint64_t pass, std::uint64_t passes)
{
  return static_cast<std::uint64_t>(
    (static_cast<unsigned __int128>(n) * pass) / std::max<std::uint64_t>(1, passes));
}

/// Output offsets of one pass: chain c writes [offsets[c], offsets[c + 1]).
inline std::vector<std::uint64_t> PassOffsets(const std::vector<std::uint64_t>& chainOffsets,
  std::uint64_t pass,
  std::uint64_t passes)
{
  const std::size_t chains = chainOffsets.size() - 1;
  std::vector<std::uint64_t> offsets(chains + 1, 0);
  for (std::size_t c = 0; c < chains; ++c)
  {
    const std::uint64_t n = chainOffsets[c + 1] - chainOffsets[c];
    offsets[c + 1] = offsets[c] + PassBegin(n, pass + 1, passes) - PassBegin(n, pass, passes);
  }
  return offsets;
}

/// Where the chains of one run stand between its passes (RunSampler and
/// RunIndependentSampler create it at pass 0 and advance it one pass at a time).
template<class Density>
struct SamplerState
{
  bool Started = false;
  std::uint64_t NextPass = 0;
  std::vector<std::uint64_t> ChainOffsets; ///< the one-pass layout: n_c per chain
  std::vector<RandomStream> Streams;       ///< chain c uses stream c; the starts, the last
  std::vector<ChainState<Density>> Chains; ///< Metropolis: state after the last pass
  AliasTable IndependentCells;             ///< Independent: cells by volume x bound
};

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
  std::atomic<bool> aborted(false);
  std::atomic<std::uint64_t> stepsDone(0);
  const double expectedSteps = static_cast<double>(
    result.ChainOffsets.back() + (pass == 0 ? chains * settings.Chain.BurnIn : 0));
#ifdef _OPENMP
  double lastReport = omp_get_wtime();
#endif
  // Chains run in groups of up to GroupSize in lockstep on one thread (to overlap their
  // memory accesses); groups are spread over the threads. Neither changes any chain.
  const std::uint64_t groupSize = std::max<std::uint64_t>(
    1, std::min<std::uint64_t>(MaximumGroupSize, (chains + threads - 1) / std::max(1, threads)));
  const std::int64_t groups = static_cast<std::int64_t>((chains + groupSize - 1) / groupSize);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t g = 0; g < groups; ++g)
  {
    if (aborted.load(std::memory_order_relaxed))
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
    auto poll = [&](std::uint64_t steps)
    {
      const std::uint64_t done = stepsDone.fetch_add(steps, std::memory_order_relaxed) + steps;
#ifdef _OPENMP
      if (omp_get_thread_num() == 0 && progress)
      {
        const double now = omp_get_wtime();
        if (now - lastReport > 0.05)
        {
          lastReport = now;
          if (!progress(std::min(1.0, static_cast<double>(done) / std::max(1.0, expectedSteps))))
          {
            aborted.store(true);
          }
        }
      }
#else
      if (progress && !progress(static_cast<double>(done) / std::max(1.0, expectedSteps)))
      {
        aborted.store(true);
      }
#endif
      return !aborted.load(std::memory_order_relaxed);
    };
    RunChainGroup(
      density,
      tables,
      settings.Chain,
      group.data(),
      k,
      [&](std::size_t c, std::uint64_t i, const glm::dvec3& x, const Evaluation& e)
      { out(result.ChainOffsets[first + c] + (i - begin[c]), x, e); },
      poll);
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
  result.Completed = !aborted.load();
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
      weights[c] = tables.CellVolume[c] * tables.CellBound[c];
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
  std::atomic<bool> aborted(false);
  std::atomic<bool> failed(false);
  std::atomic<std::uint64_t> done(0);
  const double expected = std::max<double>(1.0, static_cast<double>(result.ChainOffsets.back()));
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
        if (aborted.load(std::memory_order_relaxed) || failed.load(std::memory_order_relaxed))
        {
          break;
        }
        const std::size_t k = cells.Sample(rng);
        const glm::dvec3 x = density.UniformPointInCell(tables.Cells[k], rng, cursor);
        Evaluation e;
        const double u = rng.Uniform();
        ++stats.Steps;
        if (density.Evaluate(x, cursor, e) && e.Density > 0.0 &&
            u * tables.CellBound[k] < e.Density)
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
        const std::uint64_t total = done.fetch_add(4096, std::memory_order_relaxed) + 4096;
#ifdef _OPENMP
        if (omp_get_thread_num() == 0 && progress &&
            !progress(static_cast<double>(total) / expected))
        {
          aborted.store(true);
        }
#else
        if (progress && !progress(static_cast<double>(total) / expected))
        {
          aborted.store(true);
        }
#endif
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
  result.Completed = !aborted.load() && !failed.load();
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

/// Effective sample size by batch means. For each of x, y, z and rho, the integrated
/// autocorrelation time is tau = b Var(batch means) / Var(samples), with batches of
/// b = floor(sqrt(n_c)) consecutive points inside each chain and deviations taken from the
/// pooled mean, so chains stuck in different regions raise tau. ESS = N / max tau.
template<class PointAt, class DensityAt>
double EffectiveSampleSize(const std::vector<std::uint64_t>& offsets,
  PointAt&& pointAt,
  DensityAt&& densityAt,
  int numberOfThreads = 0)
{
  const int threads = ResolveThreads(numberOfThreads);
  const std::uint64_t total = offsets.back();
  if (total < 2)
  {
    return static_cast<double>(total);
  }
  auto statistic = [&](std::uint64_t i, double v[4])
  {
    const glm::dvec3 p = pointAt(i);
    v[0] = p.x;
    v[1] = p.y;
    v[2] = p.z;
    v[3] = densityAt(i);
  };
  // Per-chain partial sums in parallel, combined in chain order: the result does not
  // depend on the number of threads.
  const std::int64_t chains = static_cast<std::int64_t>(offsets.size()) - 1;
  struct Partial
  {
    double Sum[4] = { 0, 0, 0, 0 };
    double Variance[4] = { 0, 0, 0, 0 };
    double BatchVariance[4] = { 0, 0, 0, 0 };
    std::uint64_t Batches = 0;
  };
  std::vector<Partial> partial(static_cast<std::size_t>(chains));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < chains; ++c)
  {
    for (std::uint64_t i = offsets[c]; i < offsets[c + 1]; ++i)
    {
      double v[4];
      statistic(i, v);
      for (int s = 0; s < 4; ++s)
      {
        partial[c].Sum[s] += v[s];
      }
    }
  }
  double mean[4] = { 0, 0, 0, 0 };
  for (const Partial& p : partial)
  {
    for (int s = 0; s < 4; ++s)
    {
      mean[s] += p.Sum[s];
    }
  }
  for (double& m : mean)
  {
    m /= static_cast<double>(total);
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < chains; ++c)
  {
    Partial& part = partial[c];
    const std::uint64_t n = offsets[c + 1] - offsets[c];
    const std::uint64_t b =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::sqrt(static_cast<double>(n))));
    for (std::uint64_t start = offsets[c]; start + b <= offsets[c + 1]; start += b)
    {
      double sum[4] = { 0, 0, 0, 0 };
      for (std::uint64_t i = start; i < start + b; ++i)
      {
        double v[4];
        statistic(i, v);
        for (int s = 0; s < 4; ++s)
        {
          sum[s] += v[s];
          part.Variance[s] += (v[s] - mean[s]) * (v[s] - mean[s]);
        }
      }
      for (int s = 0; s < 4; ++s)
      {
        const double d = sum[s] / static_cast<double>(b) - mean[s];
        part.BatchVariance[s] += static_cast<double>(b) * static_cast<double>(b) * d * d;
      }
      ++part.Batches;
    }
  }
  double variance[4] = { 0, 0, 0, 0 };
  double batchVariance[4] = { 0, 0, 0, 0 };
  std::uint64_t batches = 0;
  for (const Partial& p : partial)
  {
    for (int s = 0; s < 4; ++s)
    {
      variance[s] += p.Variance[s];
      batchVariance[s] += p.BatchVariance[s];
    }
    batches += p.Batches;
  }
  if (batches == 0)
  {
    return static_cast<double>(total);
  }
  // tau = b Var(batch means) / Var(x) = sum_j b^2 d_j^2 / sum_i (x_i - mean)^2; at least 1.
  double tau = 1.0;
  for (int s = 0; s < 4; ++s)
  {
    if (variance[s] > 0.0)
    {
      tau = std::max(tau, batchVariance[s] / variance[s]);
    }
  }
  return static_cast<double>(total) / tau;
}

} // namespace metropolis

#endif
