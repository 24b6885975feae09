#include "MetropolisSupportDepth.h"

#include "MetropolisPipelineHelpers.h"
#include "MetropolisSupportMask.h"

#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDataSetAttributes.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/glm.hpp>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace metropolis
{
namespace
{

// A pixel centre within this many cell widths of a cell face counts as on it (both
// neighbouring columns are searched), as the cells' inclusive intersection tests do.
constexpr double FaceSlack = 1e-9;

// The axis index (0, 1, 2) a unit vector lies along, or -1.
int AxisOf(const glm::dvec3& v)
{
  for (int a = 0; a < 3; ++a)
  {
    if (std::abs(v[a]) > 1.0 - 1e-12)
    {
      return a;
    }
  }
  return -1;
}

// The cell columns along one axis whose closed extents contain a coordinate.
struct ColumnRange
{
  std::int64_t Lo;
  std::int64_t Hi;
};

// Image data seen along one of its axes: the view along axis A, right along B, up along C.
struct ColumnWalk
{
  double Origin[3];
  double Spacing[3];
  std::int64_t N[3]; // cells along each axis
  std::int64_t Stride[3];
  int A, B, C;
  double SignRight, SignUp;
  bool ViewerOnPlus; // depth z = -d.x grows along +axis A

  ColumnRange Columns(int axis, double x) const
  {
    const double f = (x - this->Origin[axis]) / this->Spacing[axis];
    return { std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(f - 1.0 - FaceSlack))),
      std::min<std::int64_t>(
        this->N[axis] - 1, static_cast<std::int64_t>(std::floor(f + FaceSlack))) };
  }
};

std::optional<ColumnWalk> ColumnWalkOf(vtkImageData* image, const ImagePlane& plane)
{
  const int* dims = image->GetDimensions();
  ColumnWalk w;
  w.A = AxisOf(plane.Direction);
  w.B = AxisOf(plane.Right);
  w.C = AxisOf(plane.Up);
  if (w.A < 0 || w.B < 0 || w.C < 0 || dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    return std::nullopt;
  }
  image->GetPoint(0, w.Origin);
  image->GetSpacing(w.Spacing);
  for (int a = 0; a < 3; ++a)
  {
    w.N[a] = dims[a] - 1;
  }
  w.Stride[0] = 1;
  w.Stride[1] = w.N[0];
  w.Stride[2] = w.N[0] * w.N[1];
  w.SignRight = plane.Right[w.B] > 0 ? 1.0 : -1.0;
  w.SignUp = plane.Up[w.C] > 0 ? 1.0 : -1.0;
  w.ViewerOnPlus = plane.Direction[w.A] < 0;
  return w;
}

// The depth where the column starting at cell `base` first meets the support, seen from
// the viewer's side: the face of that cell turned towards the viewer. -inf when it misses.
double ColumnEntry(const ColumnWalk& w, const CellBits& mask, std::int64_t base)
{
  const int a = w.A;
  const double* origin = w.Origin;
  const double* spacing = w.Spacing;
  for (std::int64_t step = 0; step < w.N[a]; ++step)
  {
    const std::int64_t ka = w.ViewerOnPlus ? w.N[a] - 1 - step : step;
    if (mask[static_cast<std::size_t>(base + ka * w.Stride[a])])
    {
      return w.ViewerOnPlus ? origin[a] + static_cast<double>(ka + 1) * spacing[a]
                            : -(origin[a] + static_cast<double>(ka) * spacing[a]);
    }
  }
  return -std::numeric_limits<double>::infinity();
}

// z_max of pixel p: the largest entry depth over the columns its centre lies on (more than
// one on a face).
double ColumnsDepth(const ColumnWalk& w,
  const ImagePlane& plane,
  const CellBits& mask,
  std::int64_t p)
{
  const std::int64_t width = plane.Width;
  const double u = plane.U0 + (static_cast<double>(p % width) + 0.5) * plane.Du;
  const double v = plane.V0 + (static_cast<double>(p / width) + 0.5) * plane.Dv;
  const ColumnRange right = w.Columns(w.B, w.SignRight * u);
  const ColumnRange up = w.Columns(w.C, w.SignUp * v);
  double best = -std::numeric_limits<double>::infinity();
  for (std::int64_t ib = right.Lo; ib <= right.Hi; ++ib)
  {
    for (std::int64_t ic = up.Lo; ic <= up.Hi; ++ic)
    {
      best = std::max(best, ColumnEntry(w, mask, ib * w.Stride[w.B] + ic * w.Stride[w.C]));
    }
  }
  return std::isfinite(best) ? best : std::numeric_limits<double>::quiet_NaN();
}

// Image data seen along one of its axes: walk the cell columns. None when not applicable.
std::optional<std::vector<double>> ImageDepth(vtkDataSet* source,
  const ImagePlane& plane,
  const CellBits& mask,
  int threads)
{
  vtkImageData* image = AxisAlignedImage(source);
  const std::optional<ColumnWalk> walk =
    image ? ColumnWalkOf(image, plane) : std::optional<ColumnWalk>();
  if (!walk)
  {
    return std::nullopt;
  }
  const std::int64_t pixels = static_cast<std::int64_t>(plane.Width) * plane.Height;
  std::vector<double> zmax(static_cast<std::size_t>(pixels));
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < pixels; ++p)
  {
    zmax[static_cast<std::size_t>(p)] = ColumnsDepth(*walk, plane, mask, p);
  }
  return zmax;
}

// The depths of a line's ends in front of and behind the data.
struct LineDepths
{
  double Front;
  double Back;
};

// The data's bounding box projected on the view direction, with a margin either side.
LineDepths DataDepths(vtkDataSet* source, const ImagePlane& plane)
{
  double bounds[6];
  source->GetBounds(bounds);
  double zlo = INFINITY, zhi = -INFINITY, extent = 0.0;
  for (int k = 0; k < 8; ++k)
  {
    const glm::dvec3 corner(bounds[k & 1], bounds[2 + ((k >> 1) & 1)], bounds[4 + ((k >> 2) & 1)]);
    const double z = plane.Project(corner).z;
    zlo = std::min(zlo, z);
    zhi = std::max(zhi, z);
  }
  for (int a = 0; a < 3; ++a)
  {
    extent = std::max(extent, bounds[2 * a + 1] - bounds[2 * a]);
  }
  const double margin = 0.01 * std::max(extent, 1e-300);
  return { zhi + margin, zlo - margin };
}

// The pixels i0..i1 x j0..j1 whose centres lie in a box's projection.
struct PixelSpan
{
  int I0, I1, J0, J1;
};

PixelSpan CoveredPixels(const ImagePlane& plane, const double b[6])
{
  double ulo = INFINITY, uhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
  for (int k = 0; k < 8; ++k)
  {
    const glm::dvec3 p =
      plane.Project(glm::dvec3(b[k & 1], b[2 + ((k >> 1) & 1)], b[4 + ((k >> 2) & 1)]));
    ulo = std::min(ulo, p.x);
    uhi = std::max(uhi, p.x);
    vlo = std::min(vlo, p.y);
    vhi = std::max(vhi, p.y);
  }
  // Pixel centres U0 + (i + 1/2) du inside [ulo, uhi] (and likewise for v).
  return { std::max(0, static_cast<int>(std::ceil((ulo - plane.U0) / plane.Du - 0.5 - FaceSlack))),
    std::min(
      plane.Width - 1, static_cast<int>(std::floor((uhi - plane.U0) / plane.Du - 0.5 + FaceSlack))),
    std::max(0, static_cast<int>(std::ceil((vlo - plane.V0) / plane.Dv - 0.5 - FaceSlack))),
    std::min(plane.Height - 1,
      static_cast<int>(std::floor((vhi - plane.V0) / plane.Dv - 0.5 + FaceSlack))) };
}

// The largest depth per pixel so far, raised by any thread (a compare-and-swap maximum).
struct SharedMaxima
{
  explicit SharedMaxima(std::size_t pixels)
    : Slots(pixels)
  {
    for (auto& z : this->Slots)
    {
      z.store(-INFINITY, std::memory_order_relaxed);
    }
  }
  void Raise(std::size_t p, double z)
  {
    std::atomic<double>& slot = this->Slots[p];
    double previous = slot.load(std::memory_order_relaxed);
    while (previous < z && !slot.compare_exchange_weak(previous, z, std::memory_order_relaxed))
    {
    }
  }
  // NaN where no line met the support.
  std::vector<double> Depths() const
  {
    std::vector<double> zmax(this->Slots.size());
    for (std::size_t p = 0; p < zmax.size(); ++p)
    {
      const double z = this->Slots[p].load(std::memory_order_relaxed);
      zmax[p] = std::isfinite(z) ? z : std::numeric_limits<double>::quiet_NaN();
    }
    return zmax;
  }

  std::vector<std::atomic<double>> Slots;
};

// One cell over the pixel centres its projected bounding box covers; the line through each
// centre meets the cell where Kind::Depth says.
template<class Kind>
void RasteriseCell(Kind& kind,
  vtkIdType c,
  const ImagePlane& plane,
  const LineDepths& ends,
  SharedMaxima& best)
{
  double b[6];
  if (!kind.Bounds(c, b))
  {
    return;
  }
  const PixelSpan span = CoveredPixels(plane, b);
  for (int j = span.J0; j <= span.J1; ++j)
  {
    const double v = plane.V0 + (j + 0.5) * plane.Dv;
    for (int i = span.I0; i <= span.I1; ++i)
    {
      const double u = plane.U0 + (i + 0.5) * plane.Du;
      const glm::dvec3 front = u * plane.Right + v * plane.Up - ends.Front * plane.Direction;
      const glm::dvec3 back = u * plane.Right + v * plane.Up - ends.Back * plane.Direction;
      if (const std::optional<double> z = kind.Depth(c, front, back))
      {
        best.Raise(static_cast<std::size_t>(i) + plane.Width * static_cast<std::size_t>(j), *z);
      }
    }
  }
}

// The first calls build any internal structure; later calls are thread-safe.
void BuildCellStructures(vtkDataSet* source)
{
  if (source->GetNumberOfCells() > 0)
  {
    vtkNew<vtkGenericCell> cell;
    source->GetCell(0, cell);
    double b[6];
    source->GetCellBounds(0, b);
  }
}

// Any data set: every support cell rasterised over the pixel centres its projected bounding
// box covers; the line through each centre meets the cell where CellKind::Depth says (the
// largest depth on the line inside the cell). CellKind is made once per thread:
//   bool Bounds(vtkIdType c, double b[6]);
//   std::optional<double> Depth(vtkIdType c, const glm::dvec3& front, const glm::dvec3& back);
// front and back are the line's ends in front of and behind the data.
template<class MakeKind>
std::vector<double> RasteriseDepth(vtkDataSet* source,
  const ImagePlane& plane,
  const CellBits& mask,
  int threads,
  MakeKind&& makeKind)
{
  const LineDepths ends = DataDepths(source, plane);
  SharedMaxima best(static_cast<std::size_t>(plane.Width) * plane.Height);
  const vtkIdType cells = source->GetNumberOfCells();
  BuildCellStructures(source);
#pragma omp parallel num_threads(threads)
  {
    auto kind = makeKind();
    // The set cells a word at a time (the maxima do not depend on the order): a solid
    // volume's shell is a small part of its cells.
    const std::int64_t words = static_cast<std::int64_t>(mask.WordCount());
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t w = 0; w < words; ++w)
    {
      for (std::uint64_t bits = mask.WordAt(static_cast<std::size_t>(w)); bits != 0;
           bits &= bits - 1)
      {
        const vtkIdType c = static_cast<vtkIdType>(64 * w + __builtin_ctzll(bits));
        if (c < cells)
        {
          RasteriseCell(kind, c, plane, ends, best);
        }
      }
    }
  }
  return best.Depths();
}

// Any cell type: the cell's own IntersectWithLine (VTK's cell machinery).
struct VtkCellKind
{
  vtkDataSet* Source;
  const ImagePlane* Plane;
  double Tolerance;
  vtkSmartPointer<vtkGenericCell> Cell = vtkSmartPointer<vtkGenericCell>::New();
  vtkIdType Loaded = -1;

  bool Bounds(vtkIdType c, double b[6])
  {
    this->Source->GetCellBounds(c, b);
    return true;
  }
  std::optional<double> Depth(vtkIdType c, const glm::dvec3& front, const glm::dvec3& back)
  {
    if (this->Loaded != c)
    {
      this->Source->GetCell(c, this->Cell);
      this->Loaded = c;
    }
    double p1[3] = { front.x, front.y, front.z };
    double p2[3] = { back.x, back.y, back.z };
    double t, x[3], pcoords[3];
    int subId;
    if (!this->Cell->IntersectWithLine(p1, p2, this->Tolerance, t, x, pcoords, subId))
    {
      return std::nullopt;
    }
    return -glm::dot(this->Plane->Direction, glm::dvec3(x[0], x[1], x[2]));
  }
};

// Where the line front + s (back - front), s in [0, 1], enters a convex cell whose inside
// is {x : l_q(x) >= 0} for affine l_q, given l_q at both ends: the largest s at which some
// l_q turns non-negative, if all are non-negative there. The depth there, linearly.
inline std::optional<double> EnterConvex(const double* l0,
  const double* l1,
  int n,
  const LineDepths& ends)
{
  double enter = 0.0, leave = 1.0;
  for (int q = 0; q < n; ++q)
  {
    const double d = l1[q] - l0[q];
    if (d == 0.0)
    {
      if (l0[q] < 0.0)
      {
        return std::nullopt;
      }
      continue;
    }
    const double s = -l0[q] / d;
    if (d > 0.0)
    {
      enter = std::max(enter, s);
    }
    else
    {
      leave = std::min(leave, s);
    }
  }
  // A line that only touches the cell (an edge or a corner: enter = leave up to rounding)
  // meets it, as VTK's cell intersection with its tolerance does.
  if (enter > leave + 1e-12)
  {
    return std::nullopt;
  }
  return ends.Front + enter * (ends.Back - ends.Front);
}

// The depths of a line's ends along the view.
LineDepths DepthsOf(const ImagePlane& plane, const glm::dvec3& front, const glm::dvec3& back)
{
  return { -glm::dot(plane.Direction, front), -glm::dot(plane.Direction, back) };
}

// The voxels of image data (identity direction matrix), any view: boxes, so the line's
// entry follows from the slab method (the six faces' signed distances).
struct BoxKind
{
  const double* Origin;
  const double* Spacing;
  const std::int64_t* Cells; // cells along x, y
  const ImagePlane* Plane;

  void Box(vtkIdType c, double b[6]) const
  {
    const std::int64_t ijk[3] = { c % this->Cells[0],
      (c / this->Cells[0]) % this->Cells[1],
      c / (this->Cells[0] * this->Cells[1]) };
    for (int a = 0; a < 3; ++a)
    {
      b[2 * a] = this->Origin[a] + this->Spacing[a] * static_cast<double>(ijk[a]);
      b[2 * a + 1] = this->Origin[a] + this->Spacing[a] * static_cast<double>(ijk[a] + 1);
    }
  }
  bool Bounds(vtkIdType c, double b[6])
  {
    this->Box(c, b);
    return true;
  }
  std::optional<double> Depth(vtkIdType c, const glm::dvec3& front, const glm::dvec3& back) const
  {
    double b[6];
    this->Box(c, b);
    double l0[6], l1[6];
    for (int a = 0; a < 3; ++a)
    {
      l0[2 * a] = front[a] - b[2 * a];
      l1[2 * a] = back[a] - b[2 * a];
      l0[2 * a + 1] = b[2 * a + 1] - front[a];
      l1[2 * a + 1] = b[2 * a + 1] - back[a];
    }
    return EnterConvex(l0, l1, 6, DepthsOf(*this->Plane, front, back));
  }
};

} // namespace

// The support cells a line can enter first, of image data's voxels (c = i + nx (j + ny k)):
// a support cell whose every face turned towards the viewer borders another support cell
// is entered, on any line through it, where the line leaves that neighbour or later
// (closed cells), so it never holds the largest depth: only the others are rasterised.
// The same z_max; on a solid volume a shell of cells instead of all of them.
CellBits FrontShell(const CellBits& mask, const int dims[3], const ImagePlane& plane, int threads)
{
  const std::int64_t n[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const std::int64_t stride[3] = { 1, n[0], n[0] * n[1] };
  int step[3]; // towards the viewer (depth z = -d . x grows along +axis where d < 0)
  for (int a = 0; a < 3; ++a)
  {
    step[a] = plane.Direction[a] < 0.0 ? 1 : (plane.Direction[a] > 0.0 ? -1 : 0);
  }
  CellBits shell(mask.size(), threads);
  // A row of cells (j, k) 64 at a time: a cell is on the shell where it is set and, along
  // some axis with a step, its neighbour towards the viewer is outside the grid or unset.
  // The neighbours' bits are the mask's at the row shifted by the step's stride; a row's
  // end cell has no neighbour along x, a row with none along y or z reads none.
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t k = 0; k < n[2]; ++k)
  {
    const bool zInside = step[2] != 0 && k + step[2] >= 0 && k + step[2] < n[2];
    for (std::int64_t j = 0; j < n[1]; ++j)
    {
      const bool yInside = step[1] != 0 && j + step[1] >= 0 && j + step[1] < n[1];
      const std::int64_t row = stride[1] * j + stride[2] * k;
      CellBitRun run(shell, static_cast<std::size_t>(row));
      for (std::int64_t i = 0; i < n[0]; i += 64)
      {
        const unsigned count = static_cast<unsigned>(std::min<std::int64_t>(64, n[0] - i));
        const std::uint64_t lanes =
          count == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << count) - 1;
        const std::int64_t c = row + i;
        const std::uint64_t set = mask.Bits64(static_cast<std::size_t>(c)) & lanes;
        if (set == 0)
        {
          run.PushBits(0, count);
          continue;
        }
        std::uint64_t covered = ~std::uint64_t(0); // behind a set neighbour on every axis
        if (step[0] > 0)
        {
          std::uint64_t next = mask.Bits64(static_cast<std::size_t>(c + 1));
          if (i + count == n[0]) // the row's last cell: none to its +x
          {
            next &= ~(std::uint64_t(1) << (count - 1));
          }
          covered &= next;
        }
        else if (step[0] < 0)
        {
          // Cell i - 1's bit at lane i: the word before shifted in; the row's first has none.
          covered &= i == 0 ? mask.Bits64(static_cast<std::size_t>(c)) << 1
                            : mask.Bits64(static_cast<std::size_t>(c - 1));
        }
        if (step[1] != 0)
        {
          covered &= yInside ? mask.Bits64(static_cast<std::size_t>(c + step[1] * stride[1])) : 0;
        }
        if (step[2] != 0)
        {
          covered &= zInside ? mask.Bits64(static_cast<std::size_t>(c + step[2] * stride[2])) : 0;
        }
        run.PushBits(set & ~covered, count);
      }
    }
  }
  return shell;
}

namespace
{

// Tetrahedra: the line's barycentric coordinates are affine along it.
struct TetraKind
{
  vtkUnstructuredGrid* Grid;
  const ImagePlane* Plane;
  vtkSmartPointer<vtkIdList> Ids = vtkSmartPointer<vtkIdList>::New();
  glm::dvec3 P[4] = {};
  glm::dmat3 Inverse{ 1.0 };
  bool Flat = false;
  vtkIdType Loaded = -1;

  bool Load(vtkIdType c)
  {
    if (this->Loaded == c)
    {
      return !this->Flat;
    }
    this->Loaded = c;
    vtkIdType n;
    const vtkIdType* ids;
    this->Grid->GetCells()->GetCellAtId(c, n, ids, this->Ids);
    for (int k = 0; k < 4; ++k)
    {
      double x[3];
      this->Grid->GetPoint(ids[k], x);
      this->P[k] = glm::dvec3(x[0], x[1], x[2]);
    }
    const glm::dmat3 m(this->P[1] - this->P[0], this->P[2] - this->P[0], this->P[3] - this->P[0]);
    const double det = glm::determinant(m);
    this->Flat = !(std::abs(det) > 0.0) || !std::isfinite(det);
    if (!this->Flat)
    {
      this->Inverse = glm::inverse(m);
    }
    return !this->Flat;
  }
  bool Bounds(vtkIdType c, double b[6])
  {
    if (!this->Load(c))
    {
      return false;
    }
    for (int a = 0; a < 3; ++a)
    {
      b[2 * a] = std::min({ this->P[0][a], this->P[1][a], this->P[2][a], this->P[3][a] });
      b[2 * a + 1] = std::max({ this->P[0][a], this->P[1][a], this->P[2][a], this->P[3][a] });
    }
    return true;
  }
  std::optional<double> Depth(vtkIdType c, const glm::dvec3& front, const glm::dvec3& back)
  {
    if (!this->Load(c))
    {
      return std::nullopt;
    }
    const glm::dvec3 b0 = this->Inverse * (front - this->P[0]);
    const glm::dvec3 b1 = this->Inverse * (back - this->P[0]);
    const double l0[4] = { 1.0 - b0.x - b0.y - b0.z, b0.x, b0.y, b0.z };
    const double l1[4] = { 1.0 - b1.x - b1.y - b1.z, b1.x, b1.y, b1.z };
    return EnterConvex(l0, l1, 4, DepthsOf(*this->Plane, front, back));
  }
};

// The line-intersection tolerance of VTK's cells: a small fraction of the data's extent.
double CellTolerance(vtkDataSet* source)
{
  double bounds[6];
  source->GetBounds(bounds);
  double extent = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    extent = std::max(extent, bounds[2 * a + 1] - bounds[2 * a]);
  }
  return 1e-9 * std::max(extent, 1e-300);
}

// Image data, any view: only the front shell's voxels, as boxes.
std::vector<double> VoxelBoxDepth(vtkImageData* image,
  const ImagePlane& plane,
  const CellBits& mask,
  int threads)
{
  const int* dims = image->GetDimensions();
  const std::int64_t cells[2] = { dims[0] - 1, dims[1] - 1 };
  double origin[3];
  image->GetPoint(0, origin);
  const double* spacing = image->GetSpacing();
  return RasteriseDepth(image,
    plane,
    FrontShell(mask, dims, plane, threads),
    threads,
    [&]() {
      return BoxKind{ origin, spacing, cells, &plane };
    });
}

// All-tetrahedra grids, any view: barycentric coordinates along the line.
std::vector<double> TetraDepth(vtkUnstructuredGrid* grid,
  const ImagePlane& plane,
  const CellBits& mask,
  int threads)
{
  return RasteriseDepth(grid, plane, mask, threads, [&]() { return TetraKind{ grid, &plane }; });
}

// Any data set: VTK's own cell intersection.
std::vector<double> CellIntersectionDepth(vtkDataSet* source,
  const ImagePlane& plane,
  const CellBits& mask,
  int threads)
{
  const double tolerance = CellTolerance(source);
  return RasteriseDepth(source,
    plane,
    mask,
    threads,
    [&]() {
      return VtkCellKind{ source, &plane, tolerance };
    });
}

// z_max and the method that found it.
struct MethodDepth
{
  std::vector<double> ZMax;
  const char* Method;
};

// The fastest method that applies to the source.
MethodDepth DepthOf(const SupportDepthRequest& request, const CellBits& mask)
{
  vtkDataSet* source = request.Source;
  const ImagePlane& plane = *request.Plane;
  const int threads = request.Threads;
  if (request.AllowFastPaths)
  {
    if (std::optional<std::vector<double>> zmax = ImageDepth(source, plane, mask, threads))
    {
      return { std::move(*zmax), "Grid (image columns)" };
    }
    if (vtkImageData* image = AxisAlignedImage(source))
    {
      return { VoxelBoxDepth(image, plane, mask, threads), "Grid (voxel boxes)" };
    }
    if (vtkUnstructuredGrid* grid = metropolis::TetrahedralGrid(source))
    {
      return { TetraDepth(grid, plane, mask, threads), "Grid (tetrahedra)" };
    }
  }
  return { CellIntersectionDepth(source, plane, mask, threads), "Grid (cell intersection)" };
}

// Rebuilds the held support mask unless it is the source's, unchanged since.
bool RefreshMask(vtkDataSet* source, int threads, SupportMaskCache& held, std::string& error)
{
  if (held.Source != source || held.Time != source->GetMTime() || held.Mask.empty())
  {
    held = SupportMaskCache();
    SupportFlags mask = SupportMask(source, threads);
    if (!mask.Ok)
    {
      error = std::move(mask.Error);
      return false;
    }
    held.Mask = std::move(mask.Values);
    held.Source = source;
    held.Time = source->GetMTime();
    held.Count = held.Mask.CountSet(threads);
  }
  return true;
}

} // namespace

bool ComputeSupportDepth(const SupportDepthRequest& request,
  SupportDepthResult& result,
  std::string& error)
{
  SupportMaskCache local;
  SupportMaskCache& held = request.Cache ? *request.Cache : local;
  if (!RefreshMask(request.Source, request.Threads, held, error))
  {
    return false;
  }
  result.SupportCells = held.Count;
  MethodDepth depth = DepthOf(request, held.Mask);
  result.ZMax = std::move(depth.ZMax);
  result.Method = depth.Method;
  return true;
}

} // namespace metropolis
