#include "MetropolisSamplerNormals.h"

#include "Core/ScalarGradient.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerRun.h"

#include <vtkAbstractCellLocator.h>
#include <vtkAlgorithm.h>
#include <vtkCellData.h>
#include <vtkCellDataToPointData.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace metropolis
{
namespace sampler
{
namespace
{

/// The sampled scalar at a leaf's points: the set-up's own values (point data: the chosen
/// component or magnitude, non-finite values as the field holds them), or for cell data
/// the point data vtkCellDataToPointData makes of the set-up's cell values.
struct PointScalars
{
  const metropolis::DensityField* Field = nullptr;
  vtkSmartPointer<vtkDoubleArray> Averaged;
  const double* Values = nullptr;

  double operator()(std::int64_t id) const
  {
    return this->Values ? this->Values[id] : this->Field->ScalarAt(id);
  }
};

PointScalars ScalarsAtPoints(const LeafRun& leaf, int threads)
{
  PointScalars s;
  const metropolis::DensityField& field = leaf.SetUp->Field;
  s.Field = &field;
  if (!field.CellCentred)
  {
    return s;
  }
  const vtkIdType cells = leaf.Data->GetNumberOfCells();
  vtkNew<vtkDoubleArray> cellScalars;
  cellScalars->SetName("s");
  cellScalars->SetNumberOfTuples(cells);
  double* values = cellScalars->GetPointer(0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (vtkIdType c = 0; c < cells; ++c)
  {
    values[c] = field.ScalarAt(c);
  }
  vtkSmartPointer<vtkDataSet> copy = vtk::TakeSmartPointer(leaf.Data->NewInstance());
  copy->CopyStructure(leaf.Data);
  copy->GetCellData()->AddArray(cellScalars);
  vtkNew<vtkCellDataToPointData> toPoints;
  toPoints->SetInputData(copy);
  toPoints->Update();
  s.Averaged = vtkDoubleArray::SafeDownCast(
    vtkDataSet::SafeDownCast(toPoints->GetOutputDataObject(0))->GetPointData()->GetArray("s"));
  s.Values = s.Averaged ? s.Averaged->GetPointer(0) : nullptr;
  if (!s.Values)
  {
    s.Field = nullptr; // no point data came back: the gradient is zero
  }
  return s;
}

/// Points [Begin, End) of the arrays: one leaf's.
struct Slice
{
  PointArrays* Arrays;
  vtkIdType Begin;
  vtkIdType End;
};

/// No prefetch.
struct NoPrefetch
{
  void operator()(const glm::dvec3&) const {}
};

/// How many points ahead a pass starts loading what a point's gradient reads: the grid is
/// read again at random (the chains had it in cache), so the pass is memory-bound.
constexpr vtkIdType PrefetchDistance = 8;

/// gradientAt(x, scratch, found) for every point of the slice, over the threads (each with
/// its scratch from make()), prefetch(x) for the point PrefetchDistance ahead (no effect on
/// results); returns how many points lay in no cell (gradient zero).
template<class MakeScratch, class GradientAt, class Prefetch = NoPrefetch>
std::int64_t WriteSlice(const Slice& slice,
  int threads,
  MakeScratch&& make,
  GradientAt&& gradientAt,
  Prefetch&& prefetch = NoPrefetch())
{
  std::int64_t missed = 0;
  PointArrays& arrays = *slice.Arrays;
#pragma omp parallel num_threads(threads) reduction(+ : missed)
  {
    auto scratch = make();
#pragma omp for schedule(static)
    for (vtkIdType i = slice.Begin; i < slice.End; ++i)
    {
      if (i + PrefetchDistance < slice.End)
      {
        prefetch(arrays.At(i + PrefetchDistance));
      }
      bool found = true;
      const glm::dvec3 gradient = gradientAt(arrays.At(i), scratch, found);
      arrays.WriteGradient(static_cast<std::uint64_t>(i), gradient);
      missed += found ? 0 : 1;
    }
  }
  return missed;
}

/// Image data: the voxel by index arithmetic (the fast path's, the last voxel owning the
/// far faces), the trilinear gradient in closed form in index space, mapped to world
/// coordinates through the direction matrix and spacing (grad_x = M^-T grad_index, with
/// x = first point + M index). vtkVoxel is not used: it assumes axis-aligned voxels.
template<class Prefetch>
std::int64_t ImageGradients(vtkImageData* image,
  const PointScalars& s,
  const Slice& slice,
  int threads,
  Prefetch&& prefetch)
{
  const int* dims = image->GetDimensions();
  double first[3];
  image->GetPoint(0, first);
  const glm::dvec3 origin(first[0], first[1], first[2]);
  const double* spacing = image->GetSpacing();
  vtkMatrix3x3* direction = image->GetDirectionMatrix();
  glm::dmat3 toIndex(0.0); // toIndex[column][row]
  if (direction->IsIdentity())
  {
    for (int a = 0; a < 3; ++a)
    {
      toIndex[a][a] = 1.0 / spacing[a]; // the fast path's own arithmetic
    }
  }
  else
  {
    glm::dmat3 toWorld;
    for (int row = 0; row < 3; ++row)
    {
      for (int column = 0; column < 3; ++column)
      {
        toWorld[column][row] = direction->GetElement(row, column) * spacing[column];
      }
    }
    toIndex = glm::inverse(toWorld);
  }
  const glm::dmat3 gradientToWorld = glm::transpose(toIndex);
  const std::int64_t d[3] = { dims[0], dims[1], dims[2] };
  const bool volume = d[0] >= 2 && d[1] >= 2 && d[2] >= 2 && s.Field;
  return WriteSlice(
    slice,
    threads,
    [] { return 0; },
    [&](const glm::dvec3& x, int, bool& found)
    {
      found = volume;
      if (!volume)
      {
        return glm::dvec3(0.0);
      }
      const glm::dvec3 t = toIndex * (x - origin);
      std::int64_t index[3];
      glm::dvec3 f;
      for (int a = 0; a < 3; ++a)
      {
        const double ta = std::max(0.0, t[a]); // NaN too
        index[a] = std::min(static_cast<std::int64_t>(ta), d[a] - 2);
        f[a] = std::min(1.0, ta - static_cast<double>(index[a]));
      }
      const std::int64_t v = index[0] + d[0] * (index[1] + d[1] * index[2]);
      const std::int64_t row = d[0];
      const std::int64_t slab = d[0] * d[1];
      const std::int64_t corners[8] = {
        v, v + 1, v + row, v + row + 1, v + slab, v + slab + 1, v + slab + row, v + slab + row + 1
      };
      double values[8];
      for (int c = 0; c < 8; ++c)
      {
        values[c] = s(corners[c]);
      }
      return gradientToWorld * metropolis::TrilinearGradient(values, f, glm::dvec3(1.0));
    },
    prefetch);
}

/// Tetrahedra: the cell the chains' search finds (or, for a point rounded to float just off
/// the mesh, the one it is least outside of), its constant gradient.
std::int64_t TetrahedraGradients(const metropolis::TetrahedralMeshDensity& mesh,
  const PointScalars& s,
  const Slice& slice,
  int threads)
{
  return WriteSlice(
    slice,
    threads,
    [] { return 0; },
    [&](const glm::dvec3& x, int, bool& found)
    {
      std::int64_t cell = mesh.FindCell(x);
      cell = cell >= 0 ? cell : mesh.NearestCell(x);
      found = cell >= 0 && s.Field;
      return found ? mesh.LinearGradient(cell, s) : glm::dvec3(0.0);
    },
    [&mesh](const glm::dvec3& x) { mesh.Prefetch(x); });
}

/// What one thread of the general path reuses.
struct CellScratch
{
  vtkSmartPointer<vtkGenericCell> Cell = vtkSmartPointer<vtkGenericCell>::New();
  vtkSmartPointer<vtkIdList> Candidates = vtkSmartPointer<vtkIdList>::New();
  std::vector<double> Weights;
  std::vector<double> Derivatives;
  std::vector<double> BestWeights;
};

/// The smallest interpolation weight of x in the cell loaded in scratch (>= 0: inside),
/// its parametric coordinates in pcoords.
double LeastWeight(const double x[3], CellScratch& scratch, double pcoords[3])
{
  int subId = 0;
  double dist2 = 0.0;
  scratch.Cell->EvaluatePosition(x, nullptr, subId, pcoords, dist2, scratch.Weights.data());
  const int n = static_cast<int>(scratch.Cell->GetNumberOfPoints());
  return n > 0 ? *std::min_element(scratch.Weights.begin(), scratch.Weights.begin() + n)
               : -std::numeric_limits<double>::infinity();
}

/// The cell x lies in, loaded in scratch with x's parametric coordinates: the locator's
/// answer when x is inside it to rounding (VTK's cells also answer "inside" up to 1e-3
/// outside their parametric range, which would take a neighbour's gradient across a face);
/// else, of the cells whose bounds come within pad of x, the one x is least outside of
/// (the lowest id on a tie). -1: none.
vtkIdType CellHolding(vtkDataSet* data,
  vtkAbstractCellLocator* locator,
  const double x[3],
  double pad,
  CellScratch& scratch,
  double pcoords[3])
{
  constexpr double inside = -1e-12; // the chains' own test (MetropolisDataSetDensity)
  double p[3] = { x[0], x[1], x[2] };
  int subId = 0;
  const vtkIdType found =
    locator->FindCell(p, 0.0, scratch.Cell, subId, pcoords, scratch.Weights.data());
  if (found >= 0 && scratch.Cell->GetCellDimension() == 3)
  {
    const int n = static_cast<int>(scratch.Cell->GetNumberOfPoints());
    if (*std::min_element(scratch.Weights.begin(), scratch.Weights.begin() + n) >= inside)
    {
      return found;
    }
  }
  double box[6] = { x[0] - pad, x[0] + pad, x[1] - pad, x[1] + pad, x[2] - pad, x[2] + pad };
  locator->FindCellsWithinBounds(box, scratch.Candidates);
  vtkIdType best = -1;
  double bestWeight = -std::numeric_limits<double>::infinity();
  double bestPcoords[3] = { 0, 0, 0 };
  for (vtkIdType k = 0; k < scratch.Candidates->GetNumberOfIds(); ++k)
  {
    const vtkIdType cell = scratch.Candidates->GetId(k);
    data->GetCell(cell, scratch.Cell);
    if (scratch.Cell->GetCellDimension() != 3)
    {
      continue;
    }
    double pc[3];
    const double least = LeastWeight(x, scratch, pc);
    if (least > bestWeight || (least == bestWeight && cell < best))
    {
      bestWeight = least;
      best = cell;
      std::copy(pc, pc + 3, bestPcoords);
    }
  }
  if (best >= 0)
  {
    data->GetCell(best, scratch.Cell);
    std::copy(bestPcoords, bestPcoords + 3, pcoords);
  }
  return best;
}

/// grad s of the cell loaded in scratch at pcoords: the shape functions' parametric
/// derivatives (vtkCell::InterpolateDerivs) through the inverse Jacobian of the cell's own
/// map. vtkCell::Derivatives would do for most cells, but vtkVoxel's assumes an axis-aligned
/// voxel, which image data with a direction matrix is not. Zero where the map is singular
/// (a pyramid's apex).
glm::dvec3 CellGradient(CellScratch& scratch, const double pcoords[3], const PointScalars& s)
{
  vtkGenericCell* cell = scratch.Cell;
  const int n = static_cast<int>(cell->GetNumberOfPoints());
  cell->InterpolateDerivs(pcoords, scratch.Derivatives.data());
  glm::dmat3 jacobian(0.0); // jacobian[a][d] = dx_a / dr_d
  glm::dvec3 dsdr(0.0);
  vtkPoints* points = cell->GetPoints();
  for (int i = 0; i < n; ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    const double value = s(cell->GetPointId(i));
    for (int d = 0; d < 3; ++d)
    {
      const double dN = scratch.Derivatives[static_cast<std::size_t>(d * n + i)];
      dsdr[d] += value * dN;
      for (int a = 0; a < 3; ++a)
      {
        jacobian[a][d] += x[a] * dN;
      }
    }
  }
  // ds/dr_d = sum_a (dx_a/dr_d) (ds/dx_a): dsdr = jacobian * grad.
  const double det = glm::determinant(jacobian);
  if (!(std::abs(det) > 0.0) || !std::isfinite(det))
  {
    return glm::dvec3(0.0);
  }
  return glm::inverse(jacobian) * dsdr;
}

/// Any other data set: the cell through the set-up's locator, VTK's shape functions.
std::int64_t GeneralGradients(const LeafSetUp& setUp,
  double cellSize,
  const PointScalars& s,
  const Slice& slice,
  int threads)
{
  vtkDataSet* data = setUp.Data;
  vtkAbstractCellLocator* locator = setUp.Locator;
  const std::size_t maxCell = static_cast<std::size_t>(std::max(1, data->GetMaxCellSize()));
  // A float-rounded point lies within a thousandth of h of its cell (UseDoublePoints).
  const double pad = 1e-3 * cellSize;
  return WriteSlice(
    slice,
    threads,
    [maxCell]
    {
      CellScratch scratch;
      scratch.Weights.resize(maxCell);
      scratch.Derivatives.resize(3 * maxCell);
      return scratch;
    },
    [&](const glm::dvec3& x, CellScratch& scratch, bool& found)
    {
      const double p[3] = { x.x, x.y, x.z };
      double pcoords[3];
      const vtkIdType cell = CellHolding(data, locator, p, pad, scratch, pcoords);
      found = cell >= 0 && s.Field && scratch.Cell->GetCellDimension() == 3;
      return found ? CellGradient(scratch, pcoords, s) : glm::dvec3(0.0);
    });
}

/// One leaf's slice, by the kind of its set-up.
std::int64_t LeafGradients(const SamplerExecution& e, const LeafRun& leaf, const Slice& slice)
{
  const int threads = e.Options.Run.Threads;
  const PointScalars s = ScalarsAtPoints(leaf, threads);
  LeafSetUp& setUp = *leaf.SetUp;
  if (auto* image = vtkImageData::SafeDownCast(leaf.Data))
  {
    // Whichever path sampled it; the fast path's grid knows what a point reads.
    auto* fast = std::get_if<ImageSetUp>(&setUp.Typed);
    if (fast && !s.Values)
    {
      const metropolis::RegularGridDensity& grid = *fast->DensityOwner;
      return ImageGradients(
        image, s, slice, threads, [&grid](const glm::dvec3& x) { grid.Prefetch(x); });
    }
    return ImageGradients(image, s, slice, threads, NoPrefetch());
  }
  if (auto* tetrahedra = std::get_if<TetrahedraSetUp>(&setUp.Typed))
  {
    return TetrahedraGradients(*tetrahedra->DensityOwner, s, slice, threads);
  }
  const double h =
    setUp.Tables(e.Options.Run.PaperRules, threads, e.Filter).CharacteristicCellSize();
  return GeneralGradients(setUp, h, s, slice, threads);
}

} // namespace

void WriteNormals(const SamplerExecution& e, RunResult& run)
{
  std::int64_t missed = 0;
  if (e.Composite && run.Shared)
  {
    PointArrays& arrays = *run.Shared;
    arrays.AllocateGradients();
    for (std::size_t i = 0; i < e.Leaves.size(); ++i)
    {
      const vtkIdType end = i + 1 < e.Leaves.size() ? e.Leaves[i + 1].Offset : arrays.Size;
      if (end > e.Leaves[i].Offset)
      {
        missed += LeafGradients(e, e.Leaves[i], Slice{ &arrays, e.Leaves[i].Offset, end });
      }
    }
  }
  else if (!e.Composite && !run.Reports.empty() && run.Reports.front().Points)
  {
    PointArrays& arrays = *run.Reports.front().Points;
    arrays.AllocateGradients();
    missed += LeafGradients(e, e.Leaves.front(), Slice{ &arrays, 0, arrays.Size });
  }
  if (missed > 0)
  {
    vtkWarningWithObjectMacro(e.Filter,
      << missed
      << " points lie in no 3-D cell the normals could be computed in: their Normals "
         "are (0, 0, 0).");
  }
}

} // namespace sampler
} // namespace metropolis
