#include "MetropolisSamplerPreview.h"

#include "Core/PreviewBlocks.h"
#include "MetropolisPipelineHelpers.h"
#include "MetropolisSamplerBlocks.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerOutput.h"
#include "MetropolisSamplerPoints.h"
#include "MetropolisSamplerRun.h"

#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <cmath>
#include <cstdint>
#include <memory>

namespace metropolis
{
namespace sampler
{
namespace
{
/// f(const T* values) for the array's value type, where the preview reads it in place;
/// false (f not called) for any other type.
template<class F>
bool WithValues(vtkDataArray* array, F&& f)
{
  void* data = array->GetVoidPointer(0);
  switch (array->GetDataType())
  {
    case VTK_FLOAT:
      f(static_cast<const float*>(data));
      return true;
    case VTK_DOUBLE:
      f(static_cast<const double*>(data));
      return true;
    case VTK_SIGNED_CHAR:
    case VTK_CHAR:
      f(static_cast<const signed char*>(data));
      return true;
    case VTK_UNSIGNED_CHAR:
      f(static_cast<const unsigned char*>(data));
      return true;
    case VTK_SHORT:
      f(static_cast<const std::int16_t*>(data));
      return true;
    case VTK_UNSIGNED_SHORT:
      f(static_cast<const std::uint16_t*>(data));
      return true;
    default:
      return false;
  }
}

bool PreviewType(int type)
{
  return type == VTK_FLOAT || type == VTK_DOUBLE || type == VTK_SIGNED_CHAR || type == VTK_CHAR ||
         type == VTK_UNSIGNED_CHAR || type == VTK_SHORT || type == VTK_UNSIGNED_SHORT;
}
/// The transfer function of the preview (the default ramp over the array's finite range,
/// cached by the array while it is unchanged), into f; false when it has no positive or
/// some negative value.
bool PreviewFunction(const SetUpOptions& setUp,
  vtkDataArray* array,
  metropolis::TransferFunction& f)
{
  double range[2] = { 0.0, 1.0 };
  if (!setUp.HasTransferFunction)
  {
    array->GetFiniteRange(range, 0);
  }
  f = setUp.Function(range[0], range[1]);
  return f.HasPositiveValues() && !f.HasNegativeValues() && range[0] <= range[1];
}
/// The preview's n points into new (or kept) output arrays (NewLeafArrays: bounds, h), its
/// figures into result; null when nothing was drawn (rho vanishes, the points do not fit in
/// memory, or the user aborted).
std::unique_ptr<PointArrays> DrawPreviewPoints(SamplerExecution& e,
  vtkDataArray* array,
  const metropolis::BlockGrid& grid,
  const metropolis::TransferFunction& f,
  std::uint64_t n,
  const double bounds[6],
  double h,
  metropolis::BlockDrawResult& result)
{
  // The preview's stream is its own: a seed of the run's (the full run's points are not
  // these).
  const int threads = e.Options.Run.Threads;
  const std::uint64_t seed = metropolis::SplitMixAt(e.Options.Run.Seed, 0x70726576ULL);
  std::unique_ptr<PointArrays> arrays;
  vtkAlgorithm* filter = e.Filter;
  WithValues(array,
    [&](const auto* s)
    {
      const metropolis::SamplingBlocks blocks =
        metropolis::BuildPreviewBlocks(s, grid, f, threads, metropolis::PreviewBlockEdge(grid));
      filter->UpdateProgress(0.4);
      if (!blocks.Ok() || filter->CheckAbort() ||
          !(arrays = NewLeafArrays(e, static_cast<vtkIdType>(n), bounds, h)))
      {
        return;
      }
      PointArrays* out = arrays.get();
      result = metropolis::DrawFromBlocks(
        grid,
        blocks,
        metropolis::PreviewCorners<std::remove_cv_t<std::remove_pointer_t<decltype(s)>>>{
          s, grid, f },
        n,
        seed,
        threads,
        [out](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& v)
        { out->Write(i, x, v); },
        [filter](double done)
        {
          filter->UpdateProgress(0.4 + 0.6 * done);
          return !filter->CheckAbort();
        });
    });
  return result.Ok ? std::move(arrays) : nullptr;
}
} // namespace

std::string PreviewRefusal(const SamplerExecution& e, vtkIdType minimumVertices)
{
  if (e.Composite || e.Distributed() || e.Passes > 1 || e.Leaves.size() != 1)
  {
    return "the preview samples one data set, serially and in one pass";
  }
  const LeafRun& leaf = e.Leaves.front();
  vtkImageData* image = AxisAlignedImage(leaf.Data);
  if (!image || !e.Options.SetUp.UseImageFastPath)
  {
    return "the preview samples axis-aligned image data";
  }
  if (image->GetNumberOfPoints() < minimumVertices)
  {
    return "the volume is smaller than the preview's minimum";
  }
  if (image->GetCellGhostArray() || image->GetPointGhostArray())
  {
    return "the preview does not leave out ghost cells";
  }
  vtkDataArray* array = leaf.Array;
  if (leaf.Association != vtkDataObject::FIELD_ASSOCIATION_POINTS || !array ||
      array->GetNumberOfComponents() != 1 || !array->HasStandardMemoryLayout() ||
      !PreviewType(array->GetDataType()) ||
      array->GetNumberOfTuples() != image->GetNumberOfPoints())
  {
    return "the preview reads one-component point scalars (float, double, 8- or 16-bit) in place";
  }
  if (e.Options.SetUp.PostClassified || e.Options.Run.GenerateNormals)
  {
    return "the preview draws pre-classified densities without normals";
  }
  return "";
}

bool RunPreview(SamplerExecution& e, vtkIdType points)
{
  const LeafRun& leaf = e.Leaves.front();
  vtkImageData* image = AxisAlignedImage(leaf.Data);
  vtkDataArray* array = leaf.Array;
  const RunOptions& run = e.Options.Run;
  metropolis::TransferFunction f;
  if (!PreviewFunction(e.Options.SetUp, array, f))
  {
    return false; // the full run says why
  }
  const metropolis::BlockGrid grid = BlockGridOf(image);
  const std::uint64_t n =
    std::min<std::uint64_t>(static_cast<std::uint64_t>(points), run.NumberOfPoints);
  if (n == 0)
  {
    return false;
  }
  double bounds[6];
  image->GetBounds(bounds);
  const double h = std::cbrt(std::abs(grid.Spacing.x * grid.Spacing.y * grid.Spacing.z));
  metropolis::BlockDrawResult result;
  std::unique_ptr<PointArrays> arrays = DrawPreviewPoints(e, array, grid, f, n, bounds, h, result);
  if (!result.Ok || !arrays)
  {
    return false;
  }
  PreviewFigures figures;
  figures.TotalMass = result.Mass;
  figures.MassError = result.MassError;
  figures.Acceptance =
    static_cast<double>(result.Accepted) / static_cast<double>(result.Candidates);
  figures.CellSize = h;
  figures.Bounds = bounds;
  figures.Seed = run.Seed;
  WritePreviewOutput(e, *arrays, figures);
  return true;
}

} // namespace sampler
} // namespace metropolis
