// The Metropolis chain of the paper (section 2.2, steps 1-5) with its proposal
// rules, over any density that provides:
//   Cursor NewCursor() const;                                  per-chain scratch
//   bool Evaluate(const glm::dvec3&, Cursor&, Evaluation&) const;  false outside
//   glm::dvec3 UniformPointInCell(std::int64_t, RandomStream&, Cursor&) const;
//   glm::dvec3 SitePosition(std::int64_t) const;
// Grid-specific code lives only in those functions.
#ifndef MetropolisChainKernel_h
#define MetropolisChainKernel_h

#include "DensityField.h"
#include "MetropolisRandom.h"
#include "SamplingTables.h"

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

} // namespace metropolis

#endif
