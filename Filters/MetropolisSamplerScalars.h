// The scalar adapter of vtkMetropolisPointSampler: a leaf's VTK array (any type, a
// component or the magnitude, point or cell data) becomes the core's density field
// (metropolis::DensityField): the scalars read in place or copied into the layout the
// classification wants, the transfer function, the cells that carry no density.
#ifndef MetropolisSamplerScalars_h
#define MetropolisSamplerScalars_h

#include "Core/DensityField.h"

#include <vtkSmartPointer.h>

#include <memory>
#include <utility>
#include <vector>

class vtkDataArray;

namespace metropolis
{
class SupportBricks;
struct SamplingBlocks;
namespace sampler
{

struct Leaf;
struct SamplerExecution;

/// Every leaf's scalars, each leaf's finite range and the whole range [Low, High].
struct ScalarFields
{
  std::vector<metropolis::DensityField> Fields;
  std::vector<std::pair<double, double>> Ranges;
  double Low = 0.0;
  double High = 0.0;
};

/// The scalars of the execution's leaves (one warning for all non-finite values).
ScalarFields ExtractAllScalars(const SamplerExecution& e);

/// The blocks of a leaf that draws by blocks in the Computed layout, built by
/// FinishDensityField, and port 1's support from the same pass (for LeafSetUp::Blocks and
/// ComputedDensityArray::SetSupportBricks).
struct ComputedLeafBlocks
{
  std::unique_ptr<metropolis::SamplingBlocks> Blocks;
  std::shared_ptr<metropolis::SupportBricks> Support;
};

/// The density of a leaf from its scalars: the transfer function (or the ramp over
/// [lo, hi], the whole input's range), the classification, the cells that carry no
/// density (ghosts owned by another piece, cells hidden by a finer AMR level). Returns
/// rho as port 1 shows it when pre-classified (LeafSetUp::FieldDensity), else null.
/// `recycled` (may be null): the replaced set-up's port-1 floats, written again instead of
/// new ones when they are the only reference left to them and of the same size. `blocks`
/// (may be null): where the leaf will draw by blocks with rho computed from its scalars in
/// place, its blocks, built in the same pass as the check of those scalars.
vtkSmartPointer<vtkDataArray> FinishDensityField(const SamplerExecution& e,
  const Leaf& leaf,
  metropolis::DensityField& field,
  double lo,
  double hi,
  vtkSmartPointer<vtkDataArray>* recycled = nullptr,
  ComputedLeafBlocks* blocks = nullptr);

} // namespace sampler
} // namespace metropolis

#endif
