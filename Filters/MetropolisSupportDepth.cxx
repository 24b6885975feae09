#include "MetropolisSupportDepth.h"

#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace metropolis
{
namespace
{

// A pixel centre within this many cell widths of a cell face counts as on it (both
// neighbouring columns are searched), as the cells' inclusive intersection tests do.
constexpr double FaceSlack = 1e-9;

// positive[i] = value i of a one-component array is > 0 (NaN is not).
bool PositiveValues(vtkDataArray* array,
  vtkIdType expected,
  const char* where,
  std::vector<unsigned char>& positive,
  std::string& error,
  int threads)
{
  if (array->GetNumberOfComponents() != 1)
  {
    error = std::string("The Source's ") + where + " array \"Density\" has " +
            std::to_string(array->GetNumberOfComponents()) + " components; it must have one.";
    return false;
  }
  if (array->GetNumberOfTuples() != expected)
  {
    error = std::string("The Source's ") + where + " array \"Density\" has " +
            std::to_string(array->GetNumberOfTuples()) + " values; expected " +
            std::to_string(expected) + ".";
    return false;
  }
  positive.assign(static_cast<std::size_t>(expected), 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (vtkIdType i = 0; i < expected; ++i)
  {
    positive[static_cast<std::size_t>(i)] = array->GetComponent(i, 0) > 0.0 ? 1 : 0;
  }
  return true;
}

bool SupportMask(vtkDataSet* source,
  std::vector<unsigned char>& mask,
  std::string& error,
  int threads)
{
  const vtkIdType cells = source->GetNumberOfCells();
  if (vtkDataArray* cellDensity = source->GetCellData()->GetArray("Density"))
  {
    return PositiveValues(cellDensity, cells, "cell", mask, error, threads);
  }
  vtkDataArray* pointDensity = source->GetPointData()->GetArray("Density");
  if (!pointDensity)
  {
    error = "The Source has no \"Density\" array (cell or point data) to find where rho > 0: "
            "connect the sampler's second output (the density field), or add one.";
    return false;
  }
  std::vector<unsigned char> positive;
  if (!PositiveValues(pointDensity, source->GetNumberOfPoints(), "point", positive, error, threads))
  {
    return false;
  }
  mask.assign(static_cast<std::size_t>(cells), 0);
  if (cells == 0)
  {
    return true;
  }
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
  return true;
}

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

// Image data seen along one of its axes: walk the cell columns. False when not applicable.
bool ImageDepth(vtkDataSet* source,
  const ImagePlane& plane,
  const std::vector<unsigned char>& mask,
  std::vector<double>& zmax,
  int threads)
{
  vtkImageData* image = vtkImageData::SafeDownCast(source);
  if (!image || !image->GetDirectionMatrix()->IsIdentity())
  {
    return false;
  }
  const int* dims = image->GetDimensions();
  const double* spacing = image->GetSpacing();
  const int a = AxisOf(plane.Direction);
  const int b = AxisOf(plane.Right);
  const int c = AxisOf(plane.Up);
  if (a < 0 || b < 0 || c < 0 || dims[0] < 2 || dims[1] < 2 || dims[2] < 2 ||
      !(spacing[0] > 0 && spacing[1] > 0 && spacing[2] > 0))
  {
    return false;
  }
  double origin[3];
  image->GetPoint(0, origin);
  const std::int64_t n[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const double signRight = plane.Right[b] > 0 ? 1.0 : -1.0;
  const double signUp = plane.Up[c] > 0 ? 1.0 : -1.0;
  const bool viewerOnPlus = plane.Direction[a] < 0; // depth z = -d.x grows along +axis a
  const std::int64_t stride[3] = { 1, n[0], n[0] * n[1] };
  // The cell columns along an axis whose closed extent contains coordinate x.
  auto columns = [&](int axis, double x, std::int64_t& lo, std::int64_t& hi)
  {
    const double f = (x - origin[axis]) / spacing[axis];
    lo = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(f - 1.0 - FaceSlack)));
    hi = std::min<std::int64_t>(n[axis] - 1, static_cast<std::int64_t>(std::floor(f + FaceSlack)));
  };
  const std::int64_t width = plane.Width;
  const std::int64_t pixels = width * plane.Height;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < pixels; ++p)
  {
    const double u = plane.U0 + (static_cast<double>(p % width) + 0.5) * plane.Du;
    const double v = plane.V0 + (static_cast<double>(p / width) + 0.5) * plane.Dv;
    std::int64_t b0, b1, c0, c1;
    columns(b, signRight * u, b0, b1);
    columns(c, signUp * v, c0, c1);
    double best = -std::numeric_limits<double>::infinity();
    for (std::int64_t ib = b0; ib <= b1; ++ib)
    {
      for (std::int64_t ic = c0; ic <= c1; ++ic)
      {
        const std::int64_t base = ib * stride[b] + ic * stride[c];
        for (std::int64_t step = 0; step < n[a]; ++step)
        {
          const std::int64_t ka = viewerOnPlus ? n[a] - 1 - step : step;
          if (mask[static_cast<std::size_t>(base + ka * stride[a])])
          {
            const double z = viewerOnPlus ? origin[a] + static_cast<double>(ka + 1) * spacing[a]
                                          : -(origin[a] + static_cast<double>(ka) * spacing[a]);
            best = std::max(best, z);
            break;
          }
        }
      }
    }
    zmax[static_cast<std::size_t>(p)] =
      std::isfinite(best) ? best : std::numeric_limits<double>::quiet_NaN();
  }
  return true;
}

// Any data set: rasterise each support cell over the pixel centres of its projected box.
void GeneralDepth(vtkDataSet* source,
  const ImagePlane& plane,
  const std::vector<unsigned char>& mask,
  std::vector<double>& zmax,
  int threads)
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
  const double zFront = zhi + margin;
  const double zBack = zlo - margin;
  const double tolerance = 1e-9 * std::max(extent, 1e-300);

  const std::size_t pixels = static_cast<std::size_t>(plane.Width) * plane.Height;
  std::vector<std::atomic<double>> best(pixels);
  for (auto& z : best)
  {
    z.store(-INFINITY, std::memory_order_relaxed);
  }
  const vtkIdType cells = source->GetNumberOfCells();
  if (cells > 0)
  {
    // The first calls build any internal structure; later calls are thread-safe.
    vtkNew<vtkGenericCell> cell;
    source->GetCell(0, cell);
    double b[6];
    source->GetCellBounds(0, b);
  }
#pragma omp parallel num_threads(threads)
  {
    vtkNew<vtkGenericCell> cell;
#pragma omp for schedule(dynamic, 4096)
    for (vtkIdType c = 0; c < cells; ++c)
    {
      if (!mask[static_cast<std::size_t>(c)])
      {
        continue;
      }
      double b[6];
      source->GetCellBounds(c, b);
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
      const int i0 =
        std::max(0, static_cast<int>(std::ceil((ulo - plane.U0) / plane.Du - 0.5 - FaceSlack)));
      const int i1 = std::min(plane.Width - 1,
        static_cast<int>(std::floor((uhi - plane.U0) / plane.Du - 0.5 + FaceSlack)));
      const int j0 =
        std::max(0, static_cast<int>(std::ceil((vlo - plane.V0) / plane.Dv - 0.5 - FaceSlack)));
      const int j1 = std::min(plane.Height - 1,
        static_cast<int>(std::floor((vhi - plane.V0) / plane.Dv - 0.5 + FaceSlack)));
      if (i0 > i1 || j0 > j1)
      {
        continue;
      }
      source->GetCell(c, cell);
      for (int j = j0; j <= j1; ++j)
      {
        const double v = plane.V0 + (j + 0.5) * plane.Dv;
        for (int i = i0; i <= i1; ++i)
        {
          const double u = plane.U0 + (i + 0.5) * plane.Du;
          const glm::dvec3 front = u * plane.Right + v * plane.Up - zFront * plane.Direction;
          const glm::dvec3 back = u * plane.Right + v * plane.Up - zBack * plane.Direction;
          double p1[3] = { front.x, front.y, front.z };
          double p2[3] = { back.x, back.y, back.z };
          double t, x[3], pcoords[3];
          int subId;
          if (cell->IntersectWithLine(p1, p2, tolerance, t, x, pcoords, subId))
          {
            const double z = -glm::dot(plane.Direction, glm::dvec3(x[0], x[1], x[2]));
            std::atomic<double>& slot =
              best[static_cast<std::size_t>(i) + plane.Width * static_cast<std::size_t>(j)];
            double previous = slot.load(std::memory_order_relaxed);
            while (
              previous < z && !slot.compare_exchange_weak(previous, z, std::memory_order_relaxed))
            {
            }
          }
        }
      }
    }
  }
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const double z = best[p].load(std::memory_order_relaxed);
    zmax[p] = std::isfinite(z) ? z : std::numeric_limits<double>::quiet_NaN();
  }
}

} // namespace

bool ComputeSupportDepth(vtkDataSet* source,
  const ImagePlane& plane,
  bool allowImagePath,
  int threads,
  SupportDepthResult& result,
  std::string& error)
{
  std::vector<unsigned char> mask;
  if (!SupportMask(source, mask, error, threads))
  {
    return false;
  }
  result.SupportCells = std::count(mask.begin(), mask.end(), static_cast<unsigned char>(1));
  result.ZMax.assign(
    static_cast<std::size_t>(plane.Width) * plane.Height, std::numeric_limits<double>::quiet_NaN());
  result.UsedImagePath = allowImagePath && ImageDepth(source, plane, mask, result.ZMax, threads);
  if (!result.UsedImagePath)
  {
    GeneralDepth(source, plane, mask, result.ZMax, threads);
  }
  return true;
}

} // namespace metropolis
