// Reference "draw one point" functions, one per sampling method, written to be read against
// the paper (Docs: PAPER.md) rather than to be fast: no batching, no prefetching, no layout
// dispatch. The samplers' fast paths are tested against them (Testing/Cxx/TestReference.cxx):
// bit for bit where a fast path draws the same random numbers in the same order (the chain),
// in distribution where it does not (the independent draws, which sort and shuffle theirs).
// Any density of the core serves (ChainKernel.h lists what it provides).
#ifndef MetropolisReferenceSampler_h
#define MetropolisReferenceSampler_h

#include "AliasTable.h"
#include "ChainKernel.h"
#include "DensityField.h"
#include "MetropolisRandom.h"
#include "SamplingTables.h"

#include <glm/glm.hpp>

#include <cstdint>

namespace metropolis
{
namespace reference
{

/// One step of the Metropolis chain from x, where rho is rho.Density > 0. Returns whether
/// the proposal was accepted; x and rho are then the new point, else unchanged: a rejected
/// step repeats x, which is still the chain's next sample. The random numbers are
/// RunChainGroup's, in its order.
template<class Density>
bool ChainStep(const Density& density,
  const SamplingTables& tables,
  const ChainSettings& settings,
  RandomStream& rng,
  typename Density::Cursor& cursor,
  glm::dvec3& x,
  Evaluation& rho)
{
  const bool paper = settings.Rules == ProposalRules::Paper;
  const double jumpRate = settings.JumpInterval > 0 ? 1.0 / settings.JumpInterval : 0.0;
  const bool canJump = jumpRate > 0.0 && !(paper ? tables.Sites.empty() : tables.Cells.empty());
  auto site = [&] { return density.SitePosition(tables.Sites[rng.Below(tables.Sites.size())]); };
  // Rule 3, about once every JumpInterval steps: a non-zero site (Paper) or a point uniform
  // over the non-zero cells (Exact); Rule 1 otherwise: x' = x + lambda (eta_x, eta_y, eta_z),
  // each eta uniform in [-1, 1) (drawn in the compiler's order of the arguments, as
  // ChainKernel.h draws them).
  const bool jump = canJump && rng.Uniform() < jumpRate;
  glm::dvec3 y;
  if (!jump)
  {
    y = x + settings.StepLength * glm::dvec3(rng.Symmetric(), rng.Symmetric(), rng.Symmetric());
  }
  else
  {
    y = paper
          ? site()
          : density.UniformPointInCell(tables.Cells[tables.CellsByVolume.Sample(rng)], rng, cursor);
  }
  Evaluation proposed;
  bool inside = density.Evaluate(y, cursor, proposed);
  if (!inside && !jump && paper && canJump)
  {
    y = site(); // Rule 2: a walk that left the data becomes a jump to a non-zero site
    inside = density.Evaluate(y, cursor, proposed);
  }
  // Steps 3-5: W = rho(x') / rho(x) (0 outside the data); accept if W >= 1, else if W > R
  // for R uniform in [0, 1) (compared as R rho(x) < rho(x'), without the division).
  const double r = rng.Uniform();
  if (!(inside && (proposed.Density >= rho.Density || r * rho.Density < proposed.Density)))
  {
    return false;
  }
  x = y;
  rho = proposed;
  return true;
}

/// One uniform proposal in entry k of tables.Cells, kept with probability rho / bound_k:
/// given that it is kept, its density in the cell is rho(x) / mass_k.
template<class Density>
bool TryInCell(const Density& density,
  const SamplingTables& tables,
  std::size_t k,
  RandomStream& rng,
  typename Density::Cursor& cursor,
  glm::dvec3& x,
  Evaluation& e)
{
  x = density.UniformPointInCell(tables.Cells[k], rng, cursor);
  return density.Evaluate(x, cursor, e) && rng.Uniform() * tables.Bound(k) < e.Density;
}

/// An exact independent draw (section 2.1: under pre-classification a cell's mass is known
/// in closed form): entry k with probability mass_k / TotalMass from byMass (an alias table
/// over the cells' exact masses, aligned with Cells), then a point of that cell with density
/// proportional to rho there (TryInCell until one is kept, the cell kept on a miss). False
/// after a million misses in a row.
template<class Density>
bool DrawByMass(const Density& density,
  const SamplingTables& tables,
  const AliasTable& byMass,
  RandomStream& rng,
  typename Density::Cursor& cursor,
  glm::dvec3& x,
  Evaluation& e)
{
  const std::size_t k = byMass.Sample(rng); // P(k) = mass_k / sum of the masses
  for (int miss = 0; miss < 1000000; ++miss)
  {
    if (TryInCell(density, tables, k, rng, cursor, x, e))
    {
      return true;
    }
  }
  return false;
}

/// The rejection draw from the cells' bounds (any rho, post-classified included, where no
/// mass is known in closed form): entry k with probability volume_k x bound_k from byBound
/// (an alias table over those, aligned with Cells), then TryInCell; a miss draws the cell
/// again, so the kept point's density is rho(x) / TotalMass. False after a million misses.
template<class Density>
bool DrawByBound(const Density& density,
  const SamplingTables& tables,
  const AliasTable& byBound,
  RandomStream& rng,
  typename Density::Cursor& cursor,
  glm::dvec3& x,
  Evaluation& e)
{
  // P(k) = volume_k bound_k / their sum, P(kept | k) = mass_k / (volume_k bound_k).
  for (int miss = 0; miss < 1000000; ++miss)
  {
    if (TryInCell(density, tables, byBound.Sample(rng), rng, cursor, x, e))
    {
      return true;
    }
  }
  return false;
}

} // namespace reference
} // namespace metropolis

#endif
