// vtkParticleImageAccumulator's EMISSION_ABSORPTION model over the pipeline's points
// (Core/EmissionAbsorption.h has the estimator and its derivation): each execution's points,
// all leaves together, composited front to back with the optical depth each stands for;
// the passes of a streamed run averaged; the ranks' pictures composited in visibility order.
#ifndef ParticleImageEmission_h
#define ParticleImageEmission_h

#include "Core/EmissionAbsorption.h"
#include "ParticleImageInputs.h"
#include "ParticleImageReduction.h"

namespace metropolis
{

/// Delta = M / (N A) for this execution's points: under MPI, each rank's own piece (its
/// PieceMass over its points: its points were drawn from its piece alone, in whatever
/// number, an interactive subset included); otherwise TotalMass over all the points of the
/// execution (serial, or the pieces gathered onto one process). Points without a PieceMass
/// under MPI use TotalMass over the points of all ranks (a collective).
double EmissionShare(const ParticleImageExecution& e);

/// The picture of this execution's points (every leaf; colours where `colored`, white
/// otherwise), each absorbing PointAbsorption(delta); points behind the occluder left out.
/// scratch: the working memory, kept between executions.
EmissionAbsorptionImage CompositeExecution(const ParticleImageExecution& e,
  bool colored,
  double delta,
  const std::vector<double>& occluder,
  CompositeScratch& scratch);

/// The ranks' pictures composited per pixel in the order of their nearest points (every
/// rank then holds the whole picture), and their tallies added.
void CompositeOverRanks(vtkMultiProcessController* controller, EmissionAbsorptionImage& image);

} // namespace metropolis

#endif
