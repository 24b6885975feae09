// SamplingMethod = Automatic: which of the chains and the exact independent draws reaches a
// given image error sooner on the scene at hand, from short pilot runs of both.
//
// An image's relative error at N points is sqrt(tau / N) times that of exact iid draws
// (tau = 1 for the independent draws), and its time is N times the cost of a point; the
// method with the smaller tau x cost reaches any error sooner. The pilots measure:
//  - the chains' tau on pixel-like statistics: the indicators of a coarse grid of spatial
//    bins, by batch means inside each chain about the pooled mean (ImageTau);
//  - the independent draws' acceptance rate a: a point costs 1/a candidates.
// The cost of a candidate against a chain step is a per-grid constant measured by the
// benchmarks (CandidateCost), not a clock: the choice depends only on the data, the
// settings and the pilots' fixed seed, so it is deterministic. The whole policy is here;
// the VTK layer only calls ChooseMethod.
#ifndef MetropolisMethodChoice_h
#define MetropolisMethodChoice_h

#include "IndependentSampler.h"
#include "MetropolisSampler.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace metropolis
{

/// The pilots' size (points per method, or fewer when the run asks for fewer) and seed.
constexpr std::uint64_t PilotPoints = 100000;
constexpr std::uint64_t PilotSeed = 0x5eed0fa7ULL;
/// Spatial bins per axis of ImageTau.
constexpr int PilotBins = 16;

/// The chains' tau on the indicators of PilotBins^3 bins over the points' bounding box:
/// per bin tau_b = b Var(batch means) / (p (1 - p)) with batches of b = floor(sqrt(n_c))
/// consecutive points in each chain; the result averages tau_b with weights 1 / p_b over
/// the bins holding at least a quarter of the mean count (the pixels an RMS relative error
/// counts, weighted as their relative variance tau_b (1 - p_b) / (N p_b) is). 1 when the
/// pilot is too short to tell.
template<class PointAt>
double ImageTau(const std::vector<std::uint64_t>& offsets, PointAt&& pointAt)
{
  const std::uint64_t n = offsets.back();
  if (n < 2)
  {
    return 1.0;
  }
  glm::dvec3 lo(pointAt(0)), hi(lo);
  for (std::uint64_t i = 1; i < n; ++i)
  {
    lo = glm::min(lo, pointAt(i));
    hi = glm::max(hi, pointAt(i));
  }
  const glm::dvec3 scale = double(PilotBins) / glm::max(hi - lo, glm::dvec3(1e-300));
  auto binOf = [&](const glm::dvec3& x)
  {
    const glm::ivec3 b =
      glm::clamp(glm::ivec3((x - lo) * scale), glm::ivec3(0), glm::ivec3(PilotBins - 1));
    return static_cast<std::size_t>(b.x + PilotBins * (b.y + PilotBins * b.z));
  };
  const std::size_t bins = static_cast<std::size_t>(PilotBins) * PilotBins * PilotBins;
  // Per bin: its count in complete batches, the sum over batches of count^2 / b.
  std::vector<double> count(bins, 0.0), squares(bins, 0.0), inBatch(bins, 0.0);
  std::vector<std::size_t> touched;
  double batched = 0.0, batches = 0.0;
  for (std::size_t c = 0; c + 1 < offsets.size(); ++c)
  {
    const std::uint64_t m = offsets[c + 1] - offsets[c];
    const std::uint64_t b = static_cast<std::uint64_t>(std::sqrt(static_cast<double>(m)));
    if (b < 2)
    {
      continue;
    }
    for (std::uint64_t s = offsets[c]; s + b <= offsets[c + 1]; s += b)
    {
      touched.clear();
      for (std::uint64_t i = s; i < s + b; ++i)
      {
        const std::size_t k = binOf(pointAt(i));
        if (inBatch[k] == 0.0)
        {
          touched.push_back(k);
        }
        inBatch[k] += 1.0;
      }
      for (std::size_t k : touched)
      {
        count[k] += inBatch[k];
        squares[k] += inBatch[k] * inBatch[k] / static_cast<double>(b);
        inBatch[k] = 0.0;
      }
      batched += static_cast<double>(b);
      batches += 1.0;
    }
  }
  if (batches < 8.0)
  {
    return 1.0;
  }
  const double b = batched / batches;
  double occupied = 0.0, total = 0.0;
  for (double v : count)
  {
    occupied += v > 0.0 ? 1.0 : 0.0;
    total += v;
  }
  const double floor = 0.25 * total / occupied;
  double weighted = 0.0, weights = 0.0;
  for (std::size_t k = 0; k < bins; ++k)
  {
    if (count[k] < floor || count[k] <= 0.0)
    {
      continue;
    }
    const double p = count[k] / batched;
    // Sum over batches of (count / b - p)^2, times b: sum count^2 / b - 2 p sum count +
    // batches b p^2.
    const double spread = squares[k] - 2.0 * p * count[k] + batches * b * p * p;
    const double tau = std::max(1e-3, spread / batches / (p * (1.0 - p)));
    weighted += tau / p;
    weights += 1.0 / p;
  }
  return weights > 0.0 ? weighted / weights : 1.0;
}

/// The choice and the figures behind it (recorded in the output's field data).
struct MethodChoice
{
  double ChainTau = 1.0;              ///< ImageTau of the chains' pilot
  double IndependentAcceptance = 1.0; ///< accepted / candidates in the independent pilot
  double CandidateCost = 1.0;         ///< a candidate's cost / a chain step's
  bool Independent = false;
  /// Relative time to a given image error: chains tau x 1, independent 1 x cost / a.
  double ChainEffort() const { return this->ChainTau; }
  double IndependentEffort() const
  {
    return this->IndependentAcceptance > 0.0 ? this->CandidateCost / this->IndependentAcceptance
                                             : 1e300;
  }
  void Decide() { this->Independent = this->IndependentEffort() < this->ChainEffort(); }
};

class TetrahedralMeshDensity;

/// A candidate's cost against a chain step, per kind of grid, measured with the benchmark
/// MetropolisMethodTime (Docs/PERFORMANCE.md, "Real volumes and the automatic choice"): on
/// image data the two cost about the same, drawn by mass or by bound; on tetrahedra a
/// candidate costs a fraction of a step (a chain step searches for its cell, a candidate
/// knows it).
template<class Density>
constexpr double CandidateCost()
{
  return std::is_same_v<Density, TetrahedralMeshDensity> ? 0.25 : 1.0;
}

/// Automatic under the paper's rules draws with the paper's chains, without pilots: the
/// independent draws have no such rules.
inline bool UsesPilots(const ChainSettings& chain)
{
  return chain.Rules != ProposalRules::Paper;
}

/// The pilots' settings: the run's chains and rules, PilotPoints (fewer if the run asks
/// for fewer) and the fixed PilotSeed, so that the choice depends on the data and the
/// chain settings only.
inline SamplerSettings PilotSettings(SamplerSettings settings)
{
  settings.NumberOfPoints = std::min<std::uint64_t>(settings.NumberOfPoints, PilotPoints);
  settings.Seed = PilotSeed;
  return settings;
}

/// A chains' pilot and an independent pilot (PilotSettings); their points are discarded.
template<class Density>
MethodChoice RunPilots(const Density& density,
  const SamplingTables& tables,
  const SamplerSettings& settings)
{
  MethodChoice choice;
  choice.CandidateCost = CandidateCost<Density>();
  const SamplerSettings pilot = PilotSettings(settings);
  std::vector<glm::dvec3> points(static_cast<std::size_t>(pilot.NumberOfPoints));
  SamplerState<Density> chains;
  const SamplerResult walked = RunSamplerPass(
    density,
    tables,
    pilot,
    chains,
    0,
    1,
    [&points](std::uint64_t i, const glm::dvec3& x, const Evaluation&) { points[i] = x; },
    nullptr);
  SamplerState<Density> draws;
  const SamplerResult drawn = RunIndependentSamplerPass(
    density,
    tables,
    pilot,
    draws,
    0,
    1,
    [](std::uint64_t, const glm::dvec3&, const Evaluation&) {},
    nullptr);
  if (!walked.Completed || !drawn.Completed)
  {
    return choice; // the chains, which report what failed
  }
  choice.ChainTau = ImageTau(walked.ChainOffsets, [&points](std::uint64_t i) { return points[i]; });
  choice.IndependentAcceptance = drawn.Statistics.AcceptanceRate();
  choice.Decide();
  return choice;
}

/// The pilots' verdict for a leaf, kept while the settings the pilots use are the same
/// (not the Seed, not the number of points beyond the pilots').
class KeptChoice
{
public:
  template<class Density>
  const MethodChoice& For(const Density& density,
    const SamplingTables& tables,
    const SamplerSettings& settings)
  {
    const ChainSettings& c = settings.Chain;
    const std::vector<double> key = { static_cast<double>(std::min<std::uint64_t>(
                                        settings.NumberOfPoints, PilotPoints)),
      static_cast<double>(settings.NumberOfChains),
      c.StepLength,
      static_cast<double>(c.JumpInterval),
      static_cast<double>(c.BurnIn),
      static_cast<double>(c.Rules),
      c.RepeatRejected ? 1.0 : 0.0 };
    if (this->Key != key)
    {
      this->Choice = RunPilots(density, tables, settings);
      this->Key = key;
    }
    return this->Choice;
  }

private:
  std::vector<double> Key;
  MethodChoice Choice;
};

} // namespace metropolis

#endif
