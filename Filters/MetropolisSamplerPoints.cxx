#include "MetropolisSamplerPoints.h"

#include "Core/Threads.h"
#include "MetropolisLargeArrays.h"

#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkScalarsToColors.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unistd.h>
#include <vector>

namespace metropolis
{
namespace sampler
{
namespace
{

// One vertex cell per point, in the smallest index type that holds n.
template<typename IdArray>
void SetIdentityVertices(vtkCellArray* verts, vtkIdType n, int threads)
{
  vtkNew<IdArray> offsets;
  vtkNew<IdArray> connectivity;
  metropolis::AllocateLargeTuples(offsets.GetPointer(), n + 1);
  metropolis::AllocateLargeTuples(connectivity.GetPointer(), n);
  auto* o = offsets->GetPointer(0);
  auto* c = connectivity->GetPointer(0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (vtkIdType i = 0; i < n; ++i)
  {
    o[i] = static_cast<typename IdArray::ValueType>(i);
    c[i] = static_cast<typename IdArray::ValueType>(i);
  }
  o[n] = static_cast<typename IdArray::ValueType>(n);
  verts->SetData(offsets, connectivity);
}

} // namespace

bool UseDoublePoints(int precision, const double bounds[6], double h)
{
  if (precision != vtkAlgorithm::DEFAULT_PRECISION)
  {
    return precision == vtkAlgorithm::DOUBLE_PRECISION;
  }
  double maxAbs = 0.0;
  for (int i = 0; i < 6; ++i)
  {
    maxAbs = std::max(maxAbs, std::abs(bounds[i]));
  }
  return maxAbs * std::ldexp(1.0, -23) > 1e-3 * h;
}

bool FitsInMemory(vtkObject* reporter, vtkIdType n, const PointsLayout& layout, int passes)
{
  const double bytesPerPoint =
    (layout.Double ? 24.0 : 12.0) + 16.0 +
    (layout.Vertices ? (n < std::numeric_limits<vtkTypeInt32>::max() ? 8.0 : 16.0) : 0.0) +
    (layout.Colors ? 3.0 : 0.0) + (layout.Normals ? 16.0 : 0.0);
  const double required = bytesPerPoint * static_cast<double>(n);
  const double physical =
    static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (physical > 0.0 && required > physical)
  {
    vtkErrorWithObjectMacro(reporter,
      << (passes > 1 ? "One pass of " : "NumberOfPoints ") << n << (passes > 1 ? " points" : "")
      << " needs " << required / 1e9 << " GB for the output; this machine has " << physical / 1e9
      << " GB of memory. Lower NumberOfPoints, or stream them in more passes (the "
         "accumulator's NumberOfPasses).");
    return false;
  }
  return true;
}

namespace
{
// *kept when nobody but the filter holds it and it has n tuples of its type's components,
// written again (its name set, marked modified so that cached ranges go); else a new
// array of n tuples, kept there.
template<typename ArrayType>
vtkSmartPointer<ArrayType> Free(vtkSmartPointer<vtkDataArray>* kept,
  vtkIdType n,
  int components,
  KeptPointArrays* counts)
{
  if (kept && *kept && (*kept)->GetReferenceCount() == 1 && ArrayType::SafeDownCast(*kept) &&
      (*kept)->GetNumberOfComponents() == components && (*kept)->GetNumberOfTuples() == n)
  {
    ++counts->Reused;
    (*kept)->Modified();
    return ArrayType::SafeDownCast(*kept);
  }
  auto fresh = vtkSmartPointer<ArrayType>::New();
  fresh->SetNumberOfComponents(components);
  metropolis::AllocateLargeTuples(fresh.GetPointer(), n, counts ? counts->Memory.get() : nullptr);
  if (kept)
  {
    *kept = fresh;
  }
  return fresh;
}
} // namespace

PointArrays::PointArrays(vtkIdType n,
  bool useDouble,
  const std::string& scalarName,
  const double bounds[6],
  KeptPointArrays* kept)
  : Size(n)
{
  vtkSmartPointer<vtkDataArray> densities, scalars;
  if (kept)
  {
    densities = kept->Densities;
    scalars = kept->Scalars;
  }
  vtkSmartPointer<vtkDataArray>* coordinates = kept ? &kept->Coordinates : nullptr;
  if (useDouble)
  {
    auto doubles = Free<vtkDoubleArray>(coordinates, n, 3, kept);
    this->Doubles = doubles->GetPointer(0);
    this->Coordinates = doubles;
  }
  else
  {
    auto floats = Free<vtkFloatArray>(coordinates, n, 3, kept);
    this->Floats = floats->GetPointer(0);
    this->Coordinates = floats;
  }
  // The kept Density and scalar are held here too while they are looked at: their count is
  // the kept pointers' own then, plus these.
  if (kept)
  {
    kept->Densities = nullptr;
    kept->Scalars = nullptr;
  }
  this->Densities = Free<vtkDoubleArray>(kept ? &densities : nullptr, n, 1, kept);
  this->Scalars = Free<vtkDoubleArray>(kept ? &scalars : nullptr, n, 1, kept);
  if (kept)
  {
    kept->Densities = this->Densities;
    kept->Scalars = this->Scalars;
  }
  this->Densities->SetName("Density");
  this->Scalars->SetName(scalarName.c_str());
  this->Rho = this->Densities->GetPointer(0);
  this->S = this->Scalars->GetPointer(0);
  for (int a = 0; a < 3; ++a)
  {
    this->Lower[a] = static_cast<float>(bounds[2 * a]);
    if (static_cast<double>(this->Lower[a]) < bounds[2 * a])
    {
      this->Lower[a] = std::nextafter(this->Lower[a], std::numeric_limits<float>::infinity());
    }
    this->Upper[a] = static_cast<float>(bounds[2 * a + 1]);
    if (static_cast<double>(this->Upper[a]) > bounds[2 * a + 1])
    {
      this->Upper[a] = std::nextafter(this->Upper[a], -std::numeric_limits<float>::infinity());
    }
    this->Upper[a] = std::max(this->Upper[a], this->Lower[a]);
  }
}

void PointArrays::AllocateGradients()
{
  this->Normals = vtkSmartPointer<vtkFloatArray>::New();
  this->Normals->SetName("Normals");
  this->Normals->SetNumberOfComponents(3);
  metropolis::AllocateLargeTuples(this->Normals.GetPointer(), this->Size);
  this->GradientMagnitudes = vtkSmartPointer<vtkFloatArray>::New();
  this->GradientMagnitudes->SetName("GradientMagnitude");
  metropolis::AllocateLargeTuples(this->GradientMagnitudes.GetPointer(), this->Size);
}

namespace
{
/// Points whose bounds the sampler found while it cached the coordinates' ranges (one
/// parallel pass over them): vtkPoints::ComputeBounds passes over every point again on one
/// thread, which ParaView's data information and the render view's bounds call (0.35 s
/// for 10M points). The known bounds hold while the points and their array are unmodified
/// since they were set (the modification time then is theirs); after any change the
/// bounds are computed as vtkPoints computes them.
class vtkMetropolisPoints : public vtkPoints
{
public:
  static vtkMetropolisPoints* New();
  vtkTypeMacro(vtkMetropolisPoints, vtkPoints);
  /// bounds: (xmin, xmax, ymin, ymax, zmin, zmax) of the current data, exactly.
  void SetKnownBounds(const double bounds[6])
  {
    std::copy(bounds, bounds + 6, this->Known);
    this->KnownTime = this->GetMTime();
  }
  void ComputeBounds() override
  {
    if (this->KnownTime != 0 && this->GetMTime() == this->KnownTime &&
        this->GetNumberOfPoints() > 0)
    {
      if (this->ComputeTime.GetMTime() < this->KnownTime)
      {
        std::copy(this->Known, this->Known + 6, this->Bounds);
        this->ComputeTime.Modified();
      }
      return;
    }
    this->KnownTime = 0;
    this->Superclass::ComputeBounds();
  }

protected:
  vtkMetropolisPoints() = default;
  ~vtkMetropolisPoints() override = default;

private:
  double Known[6] = { 0, 0, 0, 0, 0, 0 };
  vtkMTimeType KnownTime = 0;
  vtkMetropolisPoints(const vtkMetropolisPoints&) = delete;
  void operator=(const vtkMetropolisPoints&) = delete;
};
vtkStandardNewMacro(vtkMetropolisPoints);
} // namespace

void PointArrays::CacheRanges(int threads, double* bounds) const
{
  // Per thread: x, y, z, Density, scalar (least, largest); the scalar's also over finite
  // values (a post-classified scalar may be NaN; VTK's GetRange skips NaN, GetFiniteRange
  // infinities too); the squared norm of the coordinates.
  constexpr int Slots = 7;
  const int team = ResolveThreads(threads);
  std::vector<double> found(static_cast<std::size_t>(2 * Slots * team));
  const vtkIdType n = this->Size;
#pragma omp parallel num_threads(team)
  {
    // This thread's extremes in its own variables, written to `found` once at the end: the
    // threads' slots share cache lines, and updating them there point by point made two
    // threads take 3x one's time (false sharing).
    double mine[2 * Slots];
    for (int k = 0; k < Slots; ++k)
    {
      mine[2 * k] = VTK_DOUBLE_MAX;
      mine[2 * k + 1] = -VTK_DOUBLE_MAX;
    }
    auto add = [&mine](int k, double v)
    {
      mine[2 * k] = v < mine[2 * k] ? v : mine[2 * k]; // NaN changes neither
      mine[2 * k + 1] = v > mine[2 * k + 1] ? v : mine[2 * k + 1];
    };
#pragma omp for schedule(static)
    for (vtkIdType i = 0; i < n; ++i)
    {
      double squared = 0.0;
      for (int a = 0; a < 3; ++a)
      {
        const double x =
          this->Doubles ? this->Doubles[3 * i + a] : static_cast<double>(this->Floats[3 * i + a]);
        add(a, x);
        squared += x * x;
      }
      add(6, squared);
      add(3, this->Rho[i]);
      add(4, this->S[i]);
      if (std::isfinite(this->S[i]))
      {
        add(5, this->S[i]);
      }
    }
#ifdef _OPENMP
    std::copy(mine, mine + 2 * Slots, found.data() + 2 * Slots * omp_get_thread_num());
#else
    std::copy(mine, mine + 2 * Slots, found.data());
#endif
  }
  double all[2 * Slots];
  for (int k = 0; k < Slots; ++k)
  {
    all[2 * k] = VTK_DOUBLE_MAX;
    all[2 * k + 1] = -VTK_DOUBLE_MAX;
    for (int t = 0; t < team; ++t)
    {
      all[2 * k] = std::min(all[2 * k], found[static_cast<std::size_t>(2 * (Slots * t + k))]);
      all[2 * k + 1] =
        std::max(all[2 * k + 1], found[static_cast<std::size_t>(2 * (Slots * t + k) + 1)]);
    }
  }
  // Coordinates and Density are finite: their finite ranges are their ranges.
  metropolis::SetCachedRanges(this->Coordinates, all, all);
  metropolis::SetCachedNormRanges(this->Coordinates, all + 12, all + 12);
  metropolis::SetCachedRanges(this->Densities, all + 6, all + 6);
  metropolis::SetCachedRanges(this->Scalars, all + 8, all + 10);
  if (bounds)
  {
    std::copy(all, all + 6, bounds);
  }
}

void PointArrays::Attach(vtkPolyData* output,
  vtkScalarsToColors* lut,
  bool vertices,
  int threads,
  vtkSmartPointer<vtkCellArray>* kept)
{
  vtkNew<vtkMetropolisPoints> points;
  points->SetData(this->Coordinates);
  output->SetPoints(points);
  output->GetPointData()->AddArray(this->Densities);
  output->GetPointData()->SetScalars(this->Densities);
  output->GetPointData()->AddArray(this->Scalars);
  if (lut)
  {
    // The lookup table's own mapping (range, log scale, NaN colour), once for all points.
    vtkSmartPointer<vtkUnsignedCharArray> colors = vtk::TakeSmartPointer(
      lut->MapScalars(this->Scalars, VTK_COLOR_MODE_MAP_SCALARS, -1, VTK_RGB));
    colors->SetName("Colors");
    output->GetPointData()->AddArray(colors);
  }
  if (this->Normals)
  {
    output->GetPointData()->SetNormals(this->Normals);
    output->GetPointData()->AddArray(this->GradientMagnitudes);
  }
  double bounds[6];
  this->CacheRanges(threads, bounds); // last: vtkPoints::SetData may name (modify) the coordinates
  points->SetKnownBounds(bounds);
  if (!vertices && kept)
  {
    *kept = nullptr; // no vertex cells now: do not hold the last ones' memory
  }
  if (vertices)
  {
    if (kept && *kept && (*kept)->GetNumberOfCells() == this->Size)
    {
      output->SetVerts(*kept); // 0..n-1 again: no new pages, no writes
      return;
    }
    vtkNew<vtkCellArray> verts;
    if (this->Size < std::numeric_limits<vtkTypeInt32>::max())
    {
      SetIdentityVertices<vtkTypeInt32Array>(verts, this->Size, threads);
    }
    else
    {
      SetIdentityVertices<vtkTypeInt64Array>(verts, this->Size, threads);
    }
    output->SetVerts(verts);
    if (kept)
    {
      *kept = verts.GetPointer();
    }
  }
}

} // namespace sampler
} // namespace metropolis
