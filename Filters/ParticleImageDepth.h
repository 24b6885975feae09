// z_max of the attenuated model (paper, eqs. 6-7) for vtkParticleImageAccumulator: from
// the grid (the Source's support, MetropolisSupportDepth) where a pixel's line meets it,
// else from the pixel's points (their largest depth), and how the two are merged.
#ifndef ParticleImageDepth_h
#define ParticleImageDepth_h

#include "MetropolisSupportDepth.h"
#include "ParticleImageInputs.h"

#include <cstdint>
#include <string>
#include <vector>

namespace metropolis
{

/// z_max from the grid: per pixel the largest over the Source's leaves (-inf where the
/// line misses the support), the support's cells (-1: no Source) and how it was found.
struct GridDepth
{
  std::vector<double> ZMax;
  std::int64_t SupportCells = -1;
  const char* From = "Points"; ///< field data ZMaxSource
  bool Failed = false;         ///< a Source leaf has no usable density: Error says why
  std::string Error;
  /// Source leaves left out: image data with a direction matrix (their pixels take z_max
  /// from the points; VTK's voxels cannot be intersected there).
  int ObliqueLeaves = 0;
};

/// z_max from the Source's leaves of e (none: every pixel waits for the points), in
/// `buffer`'s memory; masks keeps each leaf's support cells between executions.
GridDepth DepthFromGrid(const ParticleImageExecution& e,
  bool fastPaths,
  std::vector<SupportMaskCache>& masks,
  std::vector<double> buffer);

/// Raise depth to the largest depth of the part's points in front of the occluder (null:
/// none), pixel by pixel; scratch holds the part's own.
void DeepestPoints(const ParticleImageExecution& e,
  const PointLeaf& part,
  const double* occluder,
  std::vector<double>& scratch,
  std::vector<double>& depth);

/// The first sweep's z_max: the grid's where the line meets the support, NaN elsewhere
/// (those pixels wait for the points' z_max).
void FirstSweepZMax(const std::vector<double>& fromGrid, std::vector<double>& zmax);

/// The second sweep's z_max: the points' for the pixels with points but no z_max from
/// the grid, NaN for the others (weighted already). True if any pixel waits.
bool SecondSweepZMax(const std::vector<double>& fromPoints, std::vector<double>& zmax);

/// Each pixel's final z_max: the grid's, else the points' (edge pixels), else 0 (empty).
void FinalZMax(const std::vector<double>& fromGrid,
  const std::vector<double>& fromPoints,
  std::vector<double>& zmax);

} // namespace metropolis

#endif
