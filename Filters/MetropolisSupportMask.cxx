#include "MetropolisSupportMask.h"

#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace metropolis
{
namespace
{

SupportFlags Failure(std::string error)
{
  SupportFlags flags;
  flags.Error = std::move(error);
  flags.Ok = false;
  return flags;
}

// Flag i = value i of a one-component array is > 0 (NaN is not).
SupportFlags PositiveValues(vtkDataArray* array, vtkIdType expected, const char* where, int threads)
{
  if (array->GetNumberOfComponents() != 1)
  {
    return Failure(std::string("The Source's ") + where + " array \"Density\" has " +
                   std::to_string(array->GetNumberOfComponents()) +
                   " components; it must have one.");
  }
  if (array->GetNumberOfTuples() != expected)
  {
    return Failure(std::string("The Source's ") + where + " array \"Density\" has " +
                   std::to_string(array->GetNumberOfTuples()) + " values; expected " +
                   std::to_string(expected) + ".");
  }
  SupportFlags positive;
  positive.Values.resize(static_cast<std::size_t>(expected)); // each written below
  unsigned char* flags = positive.Values.data();
  auto flag = [&](const auto* values)
  {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (vtkIdType i = 0; i < expected; ++i)
    {
      flags[i] = values[i] > 0 ? 1 : 0;
    }
  };
  if (auto* floats = vtkFloatArray::SafeDownCast(array))
  {
    flag(floats->GetPointer(0)); // the sampler's in-place floats: read directly
  }
  else if (auto* doubles = vtkDoubleArray::SafeDownCast(array))
  {
    flag(doubles->GetPointer(0));
  }
  else
  {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (vtkIdType i = 0; i < expected; ++i)
    {
      flags[i] = array->GetComponent(i, 0) > 0.0 ? 1 : 0;
    }
  }
  return positive;
}

// Cells that carry no density whatever their Density says: ghosts another piece owns,
// blanked cells, cells a finer AMR level covers (as the sampler leaves them out).
CellFlags WithoutGhostCells(vtkDataSet* source, CellFlags mask)
{
  vtkUnsignedCharArray* ghosts = source->GetCellGhostArray();
  if (!ghosts)
  {
    return mask;
  }
  const unsigned char excluded = vtkDataSetAttributes::DUPLICATECELL |
                                 vtkDataSetAttributes::HIDDENCELL |
                                 vtkDataSetAttributes::REFINEDCELL;
  const vtkIdType n = std::min<vtkIdType>(ghosts->GetNumberOfTuples(), mask.size());
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (ghosts->GetValue(c) & excluded)
    {
      mask[static_cast<std::size_t>(c)] = 0;
    }
  }
  return mask;
}

// Point dimensions of image data, rectilinear or structured grids with cells in 3-D.
bool StructuredDimensions(vtkDataSet* source, int dims[3])
{
  if (auto* image = vtkImageData::SafeDownCast(source))
  {
    image->GetDimensions(dims);
  }
  else if (auto* rectilinear = vtkRectilinearGrid::SafeDownCast(source))
  {
    rectilinear->GetDimensions(dims);
  }
  else if (auto* structured = vtkStructuredGrid::SafeDownCast(source))
  {
    structured->GetDimensions(dims);
  }
  else
  {
    return false;
  }
  return dims[0] >= 2 && dims[1] >= 2 && dims[2] >= 2;
}

// mask[cell (i, j, k)] = 1 when one of the point values v at i..i+1, j..j+1, k..k+1 is > 0
// (NaN is not): one pass over the four rows of points each row of cells touches. Read
// straight from a float or double Density, with no flag a vertex in between, so that a
// large volume's mask touches half the fresh bytes (the kernel's zeroing of them was most
// of a first still render at 1024^3); other arrays go through their flags (0 or 1).
template<class T>
CellFlags StructuredCellMaskOfValues(const T* v, const int dims[3], int threads)
{
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  CellFlags mask(static_cast<std::size_t>((nx - 1) * (ny - 1) * (nz - 1))); // each written below
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t k = 0; k < nz - 1; ++k)
  {
    for (std::int64_t j = 0; j + 1 < ny; ++j)
    {
      const T* a = v + (k * ny + j) * nx; // row (j, k)
      const T* b = a + nx;                // (j + 1, k)
      const T* c = a + nx * ny;           // (j, k + 1)
      const T* d = c + nx;                // (j + 1, k + 1)
      unsigned char* o = mask.data() + (k * (ny - 1) + j) * (nx - 1);
      for (std::int64_t i = 0; i + 1 < nx; ++i)
      {
        o[i] =
          static_cast<unsigned char>(((a[i] > 0) | (a[i + 1] > 0)) | ((b[i] > 0) | (b[i + 1] > 0)) |
                                     ((c[i] > 0) | (c[i + 1] > 0)) | ((d[i] > 0) | (d[i + 1] > 0)));
      }
    }
  }
  return mask;
}

// The structured cell mask of float or double point values without the vertices' flags;
// false (mask untouched) for another array or grid.
bool DirectStructuredMask(vtkDataSet* source, vtkDataArray* values, int threads, CellFlags& mask)
{
  int dims[3] = { 0, 0, 0 };
  if (values->GetNumberOfComponents() != 1 ||
      values->GetNumberOfTuples() != source->GetNumberOfPoints() ||
      !StructuredDimensions(source, dims) ||
      static_cast<vtkIdType>(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1) !=
        source->GetNumberOfCells())
  {
    return false;
  }
  if (auto* floats = vtkFloatArray::SafeDownCast(values))
  {
    mask = StructuredCellMaskOfValues(floats->GetPointer(0), dims, threads);
    return true;
  }
  if (auto* doubles = vtkDoubleArray::SafeDownCast(values))
  {
    mask = StructuredCellMaskOfValues(doubles->GetPointer(0), dims, threads);
    return true;
  }
  return false;
}

// Any cell type: a cell is flagged when one of its points is.
CellFlags CellsWithPositivePoint(vtkDataSet* source, const CellFlags& positive, int threads)
{
  const vtkIdType cells = source->GetNumberOfCells();
  CellFlags mask(static_cast<std::size_t>(cells), 0);
  {
    // The first call builds any internal structure; later calls are thread-safe.
    vtkNew<vtkIdList> ids;
    source->GetCellPoints(0, ids);
  }
#pragma omp parallel num_threads(threads)
  {
    vtkNew<vtkIdList> ids;
#pragma omp for schedule(static)
    for (vtkIdType c = 0; c < cells; ++c)
    {
      source->GetCellPoints(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        if (positive[static_cast<std::size_t>(ids->GetId(k))])
        {
          mask[static_cast<std::size_t>(c)] = 1;
          break;
        }
      }
    }
  }
  return mask;
}

// The cells of a point Density's support: those with a positive corner.
CellFlags PointSupportCells(vtkDataSet* source, const CellFlags& positive, int threads)
{
  const vtkIdType cells = source->GetNumberOfCells();
  if (cells == 0)
  {
    return {};
  }
  int dims[3] = { 0, 0, 0 };
  if (StructuredDimensions(source, dims) &&
      static_cast<vtkIdType>(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1) == cells)
  {
    // Hexahedra of a structured grid: a cell's corners are i..i+1 x j..j+1 x k..k+1, so
    // a cell is flagged when one of its eight corners is.
    return StructuredCellMaskOfValues(positive.data(), dims, threads);
  }
  return CellsWithPositivePoint(source, positive, threads);
}

SupportFlags SupportMaskOf(vtkDataSet* source, int threads)
{
  if (vtkDataArray* cellDensity = source->GetCellData()->GetArray("Density"))
  {
    return PositiveValues(cellDensity, source->GetNumberOfCells(), "cell", threads);
  }
  vtkDataArray* pointDensity = source->GetPointData()->GetArray("Density");
  if (!pointDensity)
  {
    return Failure("The Source has no \"Density\" array (cell or point data) to find where "
                   "rho > 0: connect the sampler's second output (the density field), or add one.");
  }
  SupportFlags mask;
  if (DirectStructuredMask(source, pointDensity, threads, mask.Values))
  {
    return mask;
  }
  SupportFlags positive =
    PositiveValues(pointDensity, source->GetNumberOfPoints(), "point", threads);
  if (!positive.Ok)
  {
    return positive;
  }
  mask.Values = PointSupportCells(source, positive.Values, threads);
  return mask;
}

} // namespace

SupportFlags SupportMask(vtkDataSet* source, int threads)
{
  SupportFlags mask = SupportMaskOf(source, threads);
  if (mask.Ok)
  {
    mask.Values = WithoutGhostCells(source, std::move(mask.Values));
  }
  return mask;
}

} // namespace metropolis
