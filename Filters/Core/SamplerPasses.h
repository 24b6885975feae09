// The settings and results of a sampling run over many chains, and its arithmetic: how
// the points are split over the chains and, streamed, over passes; where the chains
// stand between passes.
#ifndef MetropolisSamplerPasses_h
#define MetropolisSamplerPasses_h

#include "ChainKernel.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

/// A point drawn and evaluated, kept until it is written.
struct DrawnPoint
{
  glm::dvec3 X{ 0.0 };
  Evaluation E;
};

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

/// The points a chain of the independent draws holds and has not yet written: for i in
/// [Begin, End), Points[Order[i]] (its sweep's points in the order of cells, and their
/// shuffled order). The buffers only grow (each sweep fills them from the start), so that
/// no sweep pays for fresh or zeroed memory.
struct HeldPoints
{
  std::vector<DrawnPoint> Points;
  std::vector<std::uint32_t> Order;
  std::size_t Begin = 0;
  std::size_t End = 0;
  std::size_t size() const { return this->End - this->Begin; }
  void clear() { this->Begin = this->End = 0; }
};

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
  /// Independent draws: points chain c accepted and has not yet written (its sorted sweep
  /// that straddled the end of the last pass; also the buffer its next sweep fills), and
  /// how many it has accepted in all.
  std::vector<HeldPoints> Carry;
  std::vector<std::uint64_t> Drawn;
  /// Independent draws: each chain's sorted targets. These and Carry are kept from run to
  /// run (Restart) because fresh pages cost more than filling them on virtual machines.
  std::vector<std::vector<double>> SweepSums;

  /// A new run (pass 0 next) that keeps the buffers.
  void Restart()
  {
    SamplerState fresh;
    fresh.SweepSums.swap(this->SweepSums);
    fresh.Carry.swap(this->Carry);
    for (HeldPoints& held : fresh.Carry)
    {
      held.clear();
    }
    *this = std::move(fresh);
  }
};

/// Progress and abort for the threads of one pass: any thread adds the steps it took; the
/// calling thread (OpenMP thread 0) reports the fraction done, at most every 50 ms, and a
/// false return of progress stops every thread (Stopped()).
class ProgressPoll
{
public:
  ProgressPoll(const std::function<bool(double)>& progress, double expectedSteps)
    : Progress(progress)
    , Expected(std::max(1.0, expectedSteps))
  {
#ifdef _OPENMP
    this->LastReport = omp_get_wtime();
#endif
  }

  /// Count `steps` more; false once the run is stopped.
  bool Add(std::uint64_t steps)
  {
    const std::uint64_t done = this->Done.fetch_add(steps, std::memory_order_relaxed) + steps;
    if (this->Progress)
    {
#ifdef _OPENMP
      if (omp_get_thread_num() == 0)
      {
        const double now = omp_get_wtime();
        if (now - this->LastReport > 0.05)
        {
          this->LastReport = now;
          this->Report(done);
        }
      }
#else
      this->Report(done);
#endif
    }
    return !this->Stopped();
  }

  bool Stopped() const
  {
    return this->Stop.load(std::memory_order_relaxed);
  }

private:
  void Report(std::uint64_t done)
  {
    if (!this->Progress(std::min(1.0, static_cast<double>(done) / this->Expected)))
    {
      this->Stop.store(true);
    }
  }

  const std::function<bool(double)>& Progress;
  const double Expected;
  std::atomic<std::uint64_t> Done{ 0 };
  std::atomic<bool> Stop{ false };
  double LastReport = 0.0;
};

} // namespace metropolis

#endif
