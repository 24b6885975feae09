// vtkMetropolisPointSampler over MPI ranks: every rank samples the piece it holds and the
// points are shared by mass. The collectives of an execution: the default ramp's range
// (without a transfer function) and the share. Every rank makes each exactly once, failed
// or not, so that no rank waits forever.
#ifndef MetropolisSamplerDistribution_h
#define MetropolisSamplerDistribution_h

#include <cstdint>

namespace metropolis
{
namespace sampler
{

struct SamplerExecution;

/// This piece's share of the points, its streams' seed, and what all pieces share.
struct RankShare
{
  bool Ok = false;
  std::uint64_t Points = 0;
  std::uint64_t Seed = 0;
  double GlobalMass = 0.0;
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
};

/// The share over the ranks (distributed runs) of this piece's mass; failed: this rank
/// failed before and only takes part. Not Ok (with an error) when any rank failed or
/// nothing has density.
RankShare ShareOverRanks(const SamplerExecution& e, double mass, bool failed);

/// The serial run's "share": all the points, the filter's seed; an error if nothing has
/// density.
RankShare SerialShare(const SamplerExecution& e, double mass);

/// The default ramp's range over all ranks.
struct RampRange
{
  bool Ok = false; ///< false: a rank failed
  double Low = 0.0;
  double High = 0.0;
};

/// The range [lo, hi] of this piece widened to all pieces' (the collective every rank
/// makes once per execution without a transfer function, before the share).
RampRange RangeOverRanks(const SamplerExecution& e, double lo, double hi, bool failed);

/// Takes part in the collectives this execution has not made yet, as a failed rank: on
/// every way out of RequestData (metropolis::OnExit).
class PendingCollectives
{
public:
  explicit PendingCollectives(const SamplerExecution& e)
    : Execution(e)
  {
  }
  ~PendingCollectives();
  PendingCollectives(const PendingCollectives&) = delete;
  PendingCollectives& operator=(const PendingCollectives&) = delete;

  bool Ranged = false; ///< RangeOverRanks was made
  bool Shared = false; ///< ShareOverRanks was made

private:
  const SamplerExecution& Execution;
};

} // namespace sampler
} // namespace metropolis

#endif
