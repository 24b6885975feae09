#include "MetropolisSupportMask.h"

#include "Core/PairBits.h"
#include "MetropolisComputedDensity.h"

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

// An error when the array is not one value a point (or cell) of `expected`; "" when it is.
std::string CheckDensityArray(vtkDataArray* array, vtkIdType expected, const char* where)
{
  if (array->GetNumberOfComponents() != 1)
  {
    return std::string("The Source's ") + where + " array \"Density\" has " +
           std::to_string(array->GetNumberOfComponents()) + " components; it must have one.";
  }
  if (array->GetNumberOfTuples() != expected)
  {
    return std::string("The Source's ") + where + " array \"Density\" has " +
           std::to_string(array->GetNumberOfTuples()) + " values; expected " +
           std::to_string(expected) + ".";
  }
  return "";
}

// visit(positive) for value i > 0 (NaN is not) of a one-component array, i in [first, end)
// in order, the float and double arrays read directly (the sampler's in-place floats).
template<class Visit>
void VisitPositive(vtkDataArray* array, vtkIdType first, vtkIdType end, Visit&& visit)
{
  if (auto* floats = vtkFloatArray::SafeDownCast(array))
  {
    const float* v = floats->GetPointer(0);
    for (vtkIdType i = first; i < end; ++i)
    {
      visit(v[i] > 0);
    }
  }
  else if (auto* doubles = vtkDoubleArray::SafeDownCast(array))
  {
    const double* v = doubles->GetPointer(0);
    for (vtkIdType i = first; i < end; ++i)
    {
      visit(v[i] > 0);
    }
  }
  else
  {
    for (vtkIdType i = first; i < end; ++i)
    {
      visit(array->GetComponent(i, 0) > 0.0);
    }
  }
}

// Piece p of [0, n) cut into `parts` contiguous pieces.
std::pair<vtkIdType, vtkIdType> Piece(vtkIdType n, vtkIdType parts, vtkIdType p)
{
  return { n * p / parts, n * (p + 1) / parts };
}

// Flag i of a one-component point array: value i > 0 (NaN is not).
CellFlags PositivePoints(vtkDataArray* array, vtkIdType expected, int threads)
{
  CellFlags flags(static_cast<std::size_t>(expected)); // each written below
  const vtkIdType parts = 8 * static_cast<vtkIdType>(threads);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (vtkIdType p = 0; p < parts; ++p)
  {
    const std::pair<vtkIdType, vtkIdType> piece = Piece(expected, parts, p);
    unsigned char* out = flags.data() + piece.first;
    VisitPositive(
      array, piece.first, piece.second, [&out](bool positive) { *out++ = positive ? 1 : 0; });
  }
  return flags;
}

// The cells of a one-component cell array whose value is > 0 (NaN is not).
CellBits PositiveCells(vtkDataArray* array, vtkIdType cells, int threads)
{
  CellBits bits(static_cast<std::size_t>(cells), threads);
  const vtkIdType parts = 8 * static_cast<vtkIdType>(threads);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (vtkIdType p = 0; p < parts; ++p)
  {
    const std::pair<vtkIdType, vtkIdType> piece = Piece(cells, parts, p);
    CellBitRun run(bits, static_cast<std::size_t>(piece.first));
    VisitPositive(array, piece.first, piece.second, [&run](bool positive) { run.Push(positive); });
  }
  return bits;
}

// Cells that carry no density whatever their Density says: ghosts another piece owns,
// blanked cells, cells a finer AMR level covers (as the sampler leaves them out).
CellBits WithoutGhostCells(vtkDataSet* source, CellBits mask)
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
      mask.Clear(static_cast<std::size_t>(c));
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

// A plane of points (nx x ny, the first point `first`) as rows of bits, W words a row
// (RowPairBits). rowAt(p, scratch) gives the nx values of the row starting at point p
// (a pointer into the array, or scratch filled with them).
template<class RowAt>
void PlanePairBits(const RowAt& rowAt,
  std::int64_t first,
  std::int64_t nx,
  std::int64_t ny,
  std::int64_t words,
  std::vector<float>& scratch,
  std::vector<std::uint64_t>& bits)
{
  for (std::int64_t j = 0; j < ny; ++j)
  {
    RowPairBits(rowAt(first + j * nx, scratch.data()), nx, bits.data() + j * words);
  }
}

// mask[cell (i, j, k)] = 1 when one of the point values at i..i+1, j..j+1, k..k+1 is > 0
// (NaN is not). Read straight from a float or double Density, with no flag a vertex in
// between, so that a large volume's mask touches half the fresh bytes (the kernel's zeroing
// of them was most of a first still render at 1024^3); other arrays go through their flags
// (0 or 1). Each plane of points is read once a thread, into rows of bits whose bit i
// covers the cells' two points along x (PlanePairBits); a row of cells is then the OR of
// four such rows, 64 cells a word. rowAt is PlanePairBits'.
template<class RowAt>
CellBits StructuredCellMaskOf(const RowAt& rowAt, const int dims[3], int threads)
{
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  const std::int64_t cellsX = nx - 1;
  const std::int64_t words = (nx + 63) / 64;
  CellBits mask(static_cast<std::size_t>(cellsX * (ny - 1) * (nz - 1)), threads);
#pragma omp parallel num_threads(threads)
  {
    std::vector<float> scratch(static_cast<std::size_t>(nx));
    std::vector<std::uint64_t> near(static_cast<std::size_t>(words * ny));
    std::vector<std::uint64_t> far(near.size());
    std::int64_t nearPlane = -1; // the plane `near` holds
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < nz - 1; ++k)
    {
      if (nearPlane != k)
      {
        PlanePairBits(rowAt, k * nx * ny, nx, ny, words, scratch, near);
      }
      PlanePairBits(rowAt, (k + 1) * nx * ny, nx, ny, words, scratch, far);
      for (std::int64_t j = 0; j + 1 < ny; ++j)
      {
        const std::uint64_t* a = near.data() + j * words; // row (j, k)
        const std::uint64_t* b = a + words;               // (j + 1, k)
        const std::uint64_t* c = far.data() + j * words;  // (j, k + 1)
        const std::uint64_t* d = c + words;               // (j + 1, k + 1)
        PushCellRow(
          mask, static_cast<std::size_t>((k * (ny - 1) + j) * cellsX), cellsX, a, b, c, d);
      }
      near.swap(far);
      nearPlane = k + 1;
    }
  }
  return mask;
}

// StructuredCellMaskOf the point values v (> 0; NaN is not).
template<class T>
CellBits StructuredCellMaskOfValues(const T* v, const int dims[3], int threads)
{
  return StructuredCellMaskOf([v](std::int64_t p, float*) { return v + p; }, dims, threads);
}

// Any cell type: a cell is flagged when one of its points is.
CellBits CellsWithPositivePoint(vtkDataSet* source, const CellFlags& positive, int threads)
{
  const vtkIdType cells = source->GetNumberOfCells();
  CellBits mask(static_cast<std::size_t>(cells), threads);
  {
    // The first call builds any internal structure; later calls are thread-safe.
    vtkNew<vtkIdList> ids;
    source->GetCellPoints(0, ids);
  }
  const vtkIdType parts = 8 * static_cast<vtkIdType>(threads);
#pragma omp parallel num_threads(threads)
  {
    vtkNew<vtkIdList> ids;
#pragma omp for schedule(dynamic, 1)
    for (vtkIdType p = 0; p < parts; ++p)
    {
      const std::pair<vtkIdType, vtkIdType> piece = Piece(cells, parts, p);
      CellBitRun run(mask, static_cast<std::size_t>(piece.first));
      for (vtkIdType c = piece.first; c < piece.second; ++c)
      {
        source->GetCellPoints(c, ids);
        bool any = false;
        for (vtkIdType k = 0; k < ids->GetNumberOfIds() && !any; ++k)
        {
          any = positive[static_cast<std::size_t>(ids->GetId(k))] != 0;
        }
        run.Push(any);
      }
    }
  }
  return mask;
}

// The cells of a point Density's support: those with a positive corner.
CellBits PointSupportCells(vtkDataSet* source, vtkDataArray* density, int threads)
{
  const vtkIdType cells = source->GetNumberOfCells();
  if (cells == 0)
  {
    return {};
  }
  int dims[3] = { 0, 0, 0 };
  const bool hexahedra =
    StructuredDimensions(source, dims) &&
    static_cast<vtkIdType>(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1) == cells;
  // Hexahedra of a structured grid: a cell's corners are i..i+1 x j..j+1 x k..k+1, so a
  // cell is flagged when one of its eight corners is; float and double values are read
  // straight, other arrays through their points' flags.
  if (hexahedra)
  {
    auto* computed = metropolis::sampler::ComputedDensityArray::SafeDownCast(density);
    if (computed && computed->SupportCells())
    {
      return CellBitsOf(*computed->SupportCells(), threads); // the set-up's, same floats
    }
    if (computed && computed->Computes())
    {
      // The sampler's Density of a large volume, computed from its scalars: rho's floats
      // from them here too, never stored.
      return computed->WithScalarValues(
        [&](const auto* s, const metropolis::TransferFunction& f)
        {
          return StructuredCellMaskOf(
            [s, &f, &dims](std::int64_t p, float* row)
            {
              for (std::int64_t i = 0; i < dims[0]; ++i)
              {
                row[i] = metropolis::DensityField::RhoOf(f, s[p + i]);
              }
              return static_cast<const float*>(row);
            },
            dims,
            threads);
        });
    }
    if (computed && computed->OwnValues())
    {
      return StructuredCellMaskOfValues(computed->OwnValues(), dims, threads);
    }
    if (auto* floats = vtkFloatArray::SafeDownCast(density))
    {
      return StructuredCellMaskOfValues(floats->GetPointer(0), dims, threads);
    }
    if (auto* doubles = vtkDoubleArray::SafeDownCast(density))
    {
      return StructuredCellMaskOfValues(doubles->GetPointer(0), dims, threads);
    }
  }
  const CellFlags positive = PositivePoints(density, source->GetNumberOfPoints(), threads);
  return hexahedra ? StructuredCellMaskOfValues(positive.data(), dims, threads)
                   : CellsWithPositivePoint(source, positive, threads);
}

SupportFlags SupportMaskOf(vtkDataSet* source, int threads)
{
  if (vtkDataArray* cellDensity = source->GetCellData()->GetArray("Density"))
  {
    const std::string error = CheckDensityArray(cellDensity, source->GetNumberOfCells(), "cell");
    if (!error.empty())
    {
      return Failure(error);
    }
    SupportFlags mask;
    mask.Values = PositiveCells(cellDensity, source->GetNumberOfCells(), threads);
    return mask;
  }
  vtkDataArray* pointDensity = source->GetPointData()->GetArray("Density");
  if (!pointDensity)
  {
    return Failure("The Source has no \"Density\" array (cell or point data) to find where "
                   "rho > 0: connect the sampler's second output (the density field), or add one.");
  }
  const std::string error = CheckDensityArray(pointDensity, source->GetNumberOfPoints(), "point");
  if (!error.empty())
  {
    return Failure(error);
  }
  SupportFlags mask;
  mask.Values = PointSupportCells(source, pointDensity, threads);
  return mask;
}

} // namespace

CellBits::CellBits(std::size_t n, int threads)
  : Words((n + 63) / 64)
  , Size(n)
{
  std::uint64_t* w = this->Words.data();
  const std::int64_t words = static_cast<std::int64_t>(this->Words.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < words; ++i)
  {
    w[i] = 0;
  }
}

CellBits CellBitsOf(const SupportBricks& bricks, int threads)
{
  const std::int64_t nx = bricks.Cells[0], ny = bricks.Cells[1], nz = bricks.Cells[2];
  CellBits bits(static_cast<std::size_t>(nx * ny * nz), threads);
  const std::int64_t edge = SupportBricks::Edge;
  const std::int64_t words = (nx + 63) / 64;
  // A row of cells at a time: its bytes, eight cells a block, gathered into words, then
  // pushed (rows of different threads meet inside words); the rows of a row of blocks
  // without a set cell are left as the zeroed words they are.
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::uint64_t> row(static_cast<std::size_t>(words));
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t r = 0; r < bricks.Count[1] * bricks.Count[2]; ++r)
    {
      if (!bricks.RowAny(r))
      {
        continue;
      }
      const std::int64_t by = r % bricks.Count[1], bz = r / bricks.Count[1];
      for (std::int64_t k = edge * bz; k < std::min(edge * (bz + 1), nz); ++k)
      {
        for (std::int64_t j = edge * by; j < std::min(edge * (by + 1), ny); ++j)
        {
          std::fill(row.begin(), row.end(), 0);
          for (std::int64_t i0 = 0; i0 < nx; i0 += edge)
          {
            row[static_cast<std::size_t>(i0 / 64)] |=
              static_cast<std::uint64_t>(bricks.Byte(i0, j, k)) << (i0 % 64);
          }
          CellBitRun run(bits, static_cast<std::size_t>(nx * (j + ny * k)));
          for (std::int64_t w = 0; w < words; ++w)
          {
            run.PushBits(row[static_cast<std::size_t>(w)],
              static_cast<unsigned>(std::min<std::int64_t>(64, nx - 64 * w)));
          }
        }
      }
    }
  }
  return bits;
}

std::int64_t CellBits::CountSet(int threads) const
{
  const std::uint64_t* w = this->Words.data();
  const std::int64_t words = static_cast<std::int64_t>(this->Words.size());
  std::int64_t count = 0;
#pragma omp parallel for reduction(+ : count) schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < words; ++i)
  {
    count += __builtin_popcountll(w[i]);
  }
  return count;
}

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
