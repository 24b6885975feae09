// The independent draws by blocks of vtkMetropolisPointSampler (BlockDrawMinimumVertices):
// on a large image volume, SamplingMethod Independent and Automatic draw exact independent
// points from rho by blocks of cells (Core/BlockSampler.h) instead of by each cell's mass,
// so that no cell table is built: the set-up is rho's floats (port 1's Density) and one
// pass over them for the blocks' bounds and exact masses.
#ifndef MetropolisSamplerBlocks_h
#define MetropolisSamplerBlocks_h

#include "Core/DensityField.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

class vtkDataSet;
class vtkImageData;

namespace metropolis
{
struct BlockGrid;
class SupportBricks;
struct SamplingBlocks;
namespace sampler
{

struct LeafRun;
struct PassReport;
struct SamplerExecution;

/// The grid of an image as its RegularGridDensity has it: point counts, first point of the
/// extent, spacing (the preview's and the draws by blocks').
metropolis::BlockGrid BlockGridOf(vtkImageData* image);

/// What of BlockRefusal the execution and its one data set decide before a set-up ("": the
/// leaf will draw by blocks if its set-up allows): the method, one serial data set in one
/// pass, an axis-aligned image on the fast path of at least BlockDrawMinimumVertices
/// vertices, pre-classified, without normals or the paper's rules.
std::string BlockRefusalOf(const SamplerExecution& e, vtkDataSet* data);

/// Why the leaf does not draw by blocks in this execution ("": it does). It does when the
/// method is Independent or Automatic and the leaf is the execution's only one, serial and
/// in one pass, an axis-aligned image of at least BlockDrawMinimumVertices vertices on the
/// image fast path, pre-classified point data with port 1's Density in floats at the
/// vertices (scalars read in place or as float pairs; double scalars keep doubles),
/// without ghost or blanked cells, normals or the paper's rules.
std::string BlockRefusal(const SamplerExecution& e, const LeafRun& leaf);

/// The blocks of a Computed field (rho from its scalars in place, row by row), and from the
/// same rows into `support` the cells where rho > 0, block by block (SupportBricks: port 1's
/// support mask, from which the picture's depth takes one bit a cell instead of computing
/// rho at every vertex again). With `checked`, the same pass
/// finds what DensityField::ClassifyInto would (BuildComputedRhoBlocks): the set-up of a
/// volume that draws by blocks then evaluates the transfer function once a vertex.
std::unique_ptr<metropolis::SamplingBlocks> ComputedBlocks(const metropolis::DensityField& field,
  const metropolis::BlockGrid& grid,
  int threads,
  std::shared_ptr<metropolis::SupportBricks>& support,
  metropolis::DensityField::ClassifiedPass* checked = nullptr);

/// The leaf's blocks: the set-up's (FinishDensityField built them with its check of the
/// scalars), else built from its rho floats on the first call and kept with the set-up.
const metropolis::SamplingBlocks& LeafBlocks(const SamplerExecution& e, const LeafRun& leaf);

/// The leaf's `points` points by blocks from seed into new (or kept) arrays, and what was
/// measured into report (AcceptanceRate the candidates', Independent and ByBlocks set; the
/// caller sets Mass, the leaf's: the blocks' exact mass). False on an abort (progress returned
/// false) or when the points do not fit in memory (with an error).
bool RunBlockPass(const SamplerExecution& e,
  const LeafRun& leaf,
  std::uint64_t points,
  std::uint64_t seed,
  const double bounds[6],
  const std::function<bool(double)>& progress,
  PassReport& report);

} // namespace sampler
} // namespace metropolis

#endif
