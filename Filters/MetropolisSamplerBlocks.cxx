#include "MetropolisSamplerBlocks.h"

#include "Core/BlockSampler.h"
#include "Core/EffectiveSampleSize.h"
#include "MetropolisComputedDensity.h"
#include "MetropolisPipelineHelpers.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerPoints.h"
#include "MetropolisSamplerRun.h"

#include <vtkAlgorithm.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>

#include <cmath>
#include <memory>
#include <variant>

namespace metropolis
{
namespace sampler
{
namespace
{
/// The points drawn by blocks into out (d's readers dispatched once).
template<class Out>
metropolis::BlockDrawResult Draw(const metropolis::RegularGridDensity& d,
  const metropolis::BlockGrid& grid,
  const metropolis::SamplingBlocks& blocks,
  std::uint64_t points,
  std::uint64_t seed,
  int threads,
  Out&& out,
  const std::function<bool(double)>& progress)
{
  return d.WithReaders(
    [&](auto rhoAt, auto scalarAt)
    {
      const metropolis::
        DensityCorners<metropolis::RegularGridDensity, decltype(rhoAt), decltype(scalarAt)>
          corners{ d, rhoAt, scalarAt };
      return metropolis::DrawFromBlocks(
        grid, blocks, corners, points, seed, threads, out, progress);
    });
}
} // namespace

std::unique_ptr<metropolis::SamplingBlocks> ComputedBlocks(const metropolis::DensityField& field,
  const metropolis::BlockGrid& grid,
  int threads,
  std::shared_ptr<metropolis::SupportBricks>& support,
  metropolis::DensityField::ClassifiedPass* checked)
{
  auto bricks = std::make_shared<metropolis::SupportBricks>();
  auto blocks = field.WithScalarsInPlace(
    [&](const auto* scalars)
    {
      return std::make_unique<metropolis::SamplingBlocks>(metropolis::BuildComputedRhoBlocks(
        scalars, field.Function, grid, threads, bricks.get(), checked));
    });
  support = std::move(bricks);
  return blocks;
}

metropolis::BlockGrid BlockGridOf(vtkImageData* image)
{
  double origin[3];
  image->GetPoint(0, origin); // the first point of the extent, which need not start at 0
  return metropolis::BlockGrid::Of(image->GetDimensions(), origin, image->GetSpacing());
}

std::string BlockRefusalOf(const SamplerExecution& e, vtkDataSet* data)
{
  const RunOptions& run = e.Options.Run;
  if (!run.Independent && !run.Automatic)
  {
    return "the chains draw from the cell tables";
  }
  if (e.Composite || e.Distributed() || e.Passes > 1 || e.Leaves.size() != 1)
  {
    return "the draws by blocks sample one data set, serially and in one pass";
  }
  vtkImageData* image = AxisAlignedImage(data);
  if (!image || !e.Options.SetUp.UseImageFastPath)
  {
    return "the draws by blocks sample axis-aligned image data on the image fast path";
  }
  if (image->GetNumberOfPoints() < run.BlockMinimumVertices)
  {
    return "the volume is smaller than BlockDrawMinimumVertices";
  }
  if (e.Options.SetUp.PostClassified)
  {
    return "the draws by blocks read pre-classified point densities";
  }
  if (run.GenerateNormals || run.PaperRules)
  {
    return "the draws by blocks write no normals and follow no paper rules";
  }
  return "";
}

std::string BlockRefusal(const SamplerExecution& e, const LeafRun& leaf)
{
  const std::string refusal = BlockRefusalOf(e, leaf.Data);
  if (!refusal.empty())
  {
    return refusal;
  }
  vtkImageData* image = AxisAlignedImage(leaf.Data);
  if (!leaf.SetUp || !std::holds_alternative<ImageSetUp>(leaf.SetUp->Typed))
  {
    return "the draws by blocks sample axis-aligned image data on the image fast path";
  }
  const LeafSetUp& setUp = *leaf.SetUp;
  // rho's floats at the vertices: computed from the scalars (the Computed layout: port 1's
  // array, whatever was done to it since, is not read) or stored in port 1's array.
  auto* rho = vtkFloatArray::SafeDownCast(setUp.FieldDensity);
  const bool floats =
    setUp.Field.RhoComputed || (rho && rho->GetNumberOfComponents() == 1 &&
                                 rho->GetNumberOfTuples() == image->GetNumberOfPoints());
  if (!setUp.PortDensityOnPoints || !floats || !setUp.Field.InterpolatesVertexDensity())
  {
    return "the draws by blocks read pre-classified point densities";
  }
  if (!setUp.Field.Excluded.empty())
  {
    return "the draws by blocks do not leave out ghost or blanked cells";
  }
  return "";
}

const metropolis::SamplingBlocks& LeafBlocks(const SamplerExecution& e, const LeafRun& leaf)
{
  LeafSetUp& setUp = *leaf.SetUp;
  if (!setUp.Blocks)
  {
    const metropolis::BlockGrid grid = BlockGridOf(AxisAlignedImage(leaf.Data));
    const int threads = e.Options.Run.Threads;
    const metropolis::DensityField& field = setUp.Field;
    if (field.RhoComputed) // no floats stored: rho from the scalars, row by row
    {
      std::shared_ptr<metropolis::SupportBricks> support;
      setUp.Blocks = ComputedBlocks(field, grid, threads, support);
      if (auto* port = ComputedDensityArray::SafeDownCast(setUp.FieldDensity))
      {
        port->SetSupportBricks(std::move(support));
      }
    }
    else
    {
      const float* rho = vtkFloatArray::SafeDownCast(setUp.FieldDensity)->GetPointer(0);
      setUp.Blocks = std::make_unique<metropolis::SamplingBlocks>(
        metropolis::BuildRhoBlocks(rho, grid, threads));
    }
  }
  return *setUp.Blocks;
}

bool RunBlockPass(const SamplerExecution& e,
  const LeafRun& leaf,
  std::uint64_t points,
  std::uint64_t seed,
  const double bounds[6],
  const std::function<bool(double)>& progress,
  PassReport& report)
{
  const RunOptions& run = e.Options.Run;
  const metropolis::BlockGrid grid = BlockGridOf(AxisAlignedImage(leaf.Data));
  const metropolis::SamplingBlocks& blocks = LeafBlocks(e, leaf);
  const double h = std::cbrt(std::abs(grid.Spacing.x * grid.Spacing.y * grid.Spacing.z));
  report.Points = NewLeafArrays(e, static_cast<vtkIdType>(points), bounds, h);
  PointArrays* arrays = report.Points.get();
  if (!arrays)
  {
    return false;
  }
  const auto& density = *std::get<ImageSetUp>(leaf.SetUp->Typed).DensityOwner;
  const metropolis::BlockDrawResult result = Draw(
    density,
    grid,
    blocks,
    points,
    seed,
    run.Threads,
    [arrays](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& v)
    { arrays->Write(i, x, v); },
    progress);
  if (!result.Ok)
  {
    if (!e.Filter->CheckAbort())
    {
      vtkErrorWithObjectMacro(e.Filter,
        "Could not draw points: the density is numerically zero where its blocks bound it.");
    }
    report.Points.reset();
    return false;
  }
  const std::vector<std::uint64_t> one{ 0, points };
  report.Ran = true;
  report.AcceptanceRate =
    static_cast<double>(result.Accepted) / static_cast<double>(result.Candidates);
  report.EffectiveSampleSize = metropolis::EffectiveSampleSize(
    one,
    [arrays](std::uint64_t i) { return arrays->At(i); },
    [arrays](std::uint64_t i) { return arrays->Rho[i]; },
    run.Threads);
  report.StepLength = run.StepLength * h;
  report.CellSize = h;
  report.Independent = true;
  report.ByBlocks = true;
  return true;
}

} // namespace sampler
} // namespace metropolis
