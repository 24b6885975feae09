#include "SamplerTestData.h"

#include "Core/MetropolisChain.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkAMRBox.h>
#include <vtkAMRUtilities.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStaticCellLocator.h>
#include <vtkUniformGrid.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace testdata
{

double SlopingField(double x, double y, double z)
{
  return std::max(0.0, 1.0 + 0.5 * std::sin(x / 4.0) * std::cos(y / 5.0) - z / 6.0);
}

vtkSmartPointer<vtkPiecewiseFunction> IdentityFunction()
{
  auto tf = vtkSmartPointer<vtkPiecewiseFunction>::New();
  tf->AddPoint(0.0, 0.0);
  tf->AddPoint(2.0, 2.0);
  return tf;
}

namespace
{
vtkSmartPointer<vtkImageData> NewImage(const int dims[3],
  const double origin[3],
  const double spacing[3])
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims);
  image->SetOrigin(origin);
  image->SetSpacing(spacing);
  return image;
}
}

vtkSmartPointer<vtkImageData> MakeImage(const int dims[3],
  const double origin[3],
  const double spacing[3],
  const Field& f)
{
  auto image = NewImage(dims, origin, spacing);
  vtkNew<vtkDoubleArray> a;
  a->SetName("f");
  a->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    a->SetValue(i, f(x[0], x[1], x[2]));
  }
  image->GetPointData()->SetScalars(a);
  return image;
}

vtkSmartPointer<vtkImageData> MakeCellImage(const int dims[3],
  const double origin[3],
  const double spacing[3],
  const Field& f)
{
  auto image = NewImage(dims, origin, spacing);
  vtkNew<vtkDoubleArray> a;
  a->SetName("c");
  a->SetNumberOfTuples(image->GetNumberOfCells());
  for (vtkIdType c = 0; c < image->GetNumberOfCells(); ++c)
  {
    double b[6];
    image->GetCellBounds(c, b);
    a->SetValue(c, f(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])));
  }
  image->GetCellData()->SetScalars(a);
  return image;
}

namespace
{
void AddField(vtkUnstructuredGrid* grid, const Field& f)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName("f");
  a->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double x[3];
    grid->GetPoint(i, x);
    a->SetValue(i, f(x[0], x[1], x[2]));
  }
  grid->GetPointData()->SetScalars(a);
}

// The six Kuhn tetrahedra of a box with corners c[0..7] (bit 0: x, bit 1: y, bit 2: z):
// every path 0 -> 7 that sets one bit at a time. Neighbouring boxes split their shared
// faces the same way, so the mesh is conforming.
void AddKuhnTetrahedra(vtkUnstructuredGrid* grid, const vtkIdType c[8])
{
  const int orders[6][3] = {
    { 1, 2, 4 }, { 1, 4, 2 }, { 2, 1, 4 }, { 2, 4, 1 }, { 4, 1, 2 }, { 4, 2, 1 }
  };
  for (const auto& order : orders)
  {
    int corner = 0;
    vtkIdType ids[4];
    ids[0] = c[0];
    for (int k = 0; k < 3; ++k)
    {
      corner |= order[k];
      ids[k + 1] = c[corner];
    }
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }
}
}

vtkSmartPointer<vtkUnstructuredGrid> MakeTensorGrid(const std::vector<double>& xs,
  const std::vector<double>& ys,
  const std::vector<double>& zs,
  const Field& f,
  bool tetrahedra,
  const Transform& transform)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> values;
  values->SetName("f");
  const vtkIdType nx = static_cast<vtkIdType>(xs.size());
  const vtkIdType ny = static_cast<vtkIdType>(ys.size());
  const vtkIdType nz = static_cast<vtkIdType>(zs.size());
  for (vtkIdType k = 0; k < nz; ++k)
  {
    for (vtkIdType j = 0; j < ny; ++j)
    {
      for (vtkIdType i = 0; i < nx; ++i)
      {
        double x[3] = { xs[i], ys[j], zs[k] };
        values->InsertNextValue(f(x[0], x[1], x[2]));
        if (transform)
        {
          transform(x);
        }
        points->InsertNextPoint(x);
      }
    }
  }
  grid->SetPoints(points);
  grid->Allocate((tetrahedra ? 6 : 1) * (nx - 1) * (ny - 1) * (nz - 1));
  for (vtkIdType k = 0; k + 1 < nz; ++k)
  {
    for (vtkIdType j = 0; j + 1 < ny; ++j)
    {
      for (vtkIdType i = 0; i + 1 < nx; ++i)
      {
        vtkIdType c[8];
        for (int b = 0; b < 8; ++b)
        {
          c[b] = (i + (b & 1)) + nx * ((j + ((b >> 1) & 1)) + ny * (k + ((b >> 2) & 1)));
        }
        if (tetrahedra)
        {
          AddKuhnTetrahedra(grid, c);
        }
        else
        {
          const vtkIdType hex[8] = { c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6] };
          grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
        }
      }
    }
  }
  grid->GetPointData()->SetScalars(values);
  return grid;
}

vtkSmartPointer<vtkUnstructuredGrid> MakeGradedTetrahedra(int cells, double grading, const Field& f)
{
  return MakeTensorGrid(GradedCoordinates(cells, grading),
    GradedCoordinates(cells, grading),
    UniformCoordinates(cells),
    f);
}

std::vector<double> GradedCoordinates(int cells, double grading, double length)
{
  // Widths in geometric progression: the last is `grading` times the first.
  std::vector<double> graded(cells + 1, 0.0);
  const double ratio = cells > 1 ? std::pow(grading, 1.0 / (cells - 1)) : 1.0;
  double width = 1.0;
  for (int i = 0; i < cells; ++i)
  {
    graded[i + 1] = graded[i] + width;
    width *= ratio;
  }
  const double total = graded[cells];
  for (double& g : graded)
  {
    g *= length / total;
  }
  return graded;
}

std::vector<double> UniformCoordinates(int cells, double length, double start)
{
  std::vector<double> uniform(cells + 1);
  for (int i = 0; i <= cells; ++i)
  {
    uniform[i] = start + length * static_cast<double>(i) / cells;
  }
  return uniform;
}

vtkSmartPointer<vtkUnstructuredGrid> MakeMixedCells(const Field& f)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto cube = [&](double x0, vtkIdType c[8])
  {
    for (int b = 0; b < 8; ++b)
    {
      c[b] = points->InsertNextPoint(x0 + (b & 1), (b >> 1) & 1, (b >> 2) & 1);
    }
  };
  vtkIdType c[8];
  // Cube 0: a hexahedron (VTK order: bottom 0,1,3,2 then top).
  cube(0.0, c);
  const vtkIdType hex[8] = { c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6] };
  std::vector<std::pair<int, std::vector<vtkIdType>>> cells;
  cells.push_back({ VTK_HEXAHEDRON, { hex, hex + 8 } });
  // Cube 1: two right prisms, the square split along its diagonal, extruded along z.
  cube(1.0, c);
  // VTK's wedge: the base triangle's normal points away from the top triangle.
  cells.push_back({ VTK_WEDGE, { c[0], c[3], c[1], c[4], c[7], c[5] } });
  cells.push_back({ VTK_WEDGE, { c[0], c[2], c[3], c[4], c[6], c[7] } });
  // Cube 2: six pyramids, one per face, apex at the centre.
  cube(2.0, c);
  const vtkIdType apex = points->InsertNextPoint(2.5, 0.5, 0.5);
  const int faces[6][4] = {
    { 0, 1, 3, 2 }, { 4, 6, 7, 5 }, { 0, 4, 5, 1 }, { 2, 3, 7, 6 }, { 0, 2, 6, 4 }, { 1, 5, 7, 3 }
  };
  for (const auto& face : faces)
  {
    // VTK's pyramid: the base's normal (right-hand rule) points to the apex.
    double p0[3], p1[3], p3[3];
    points->GetPoint(c[face[0]], p0);
    points->GetPoint(c[face[1]], p1);
    points->GetPoint(c[face[3]], p3);
    const glm::dvec3 a(p0[0], p0[1], p0[2]);
    const glm::dvec3 normal =
      glm::cross(glm::dvec3(p1[0], p1[1], p1[2]) - a, glm::dvec3(p3[0], p3[1], p3[2]) - a);
    const bool towardApex = glm::dot(normal, glm::dvec3(2.5, 0.5, 0.5) - a) > 0.0;
    if (towardApex)
    {
      cells.push_back({ VTK_PYRAMID, { c[face[0]], c[face[1]], c[face[2]], c[face[3]], apex } });
    }
    else
    {
      cells.push_back({ VTK_PYRAMID, { c[face[0]], c[face[3]], c[face[2]], c[face[1]], apex } });
    }
  }
  // Cube 3: six tetrahedra.
  cube(3.0, c);
  grid->SetPoints(points);
  grid->Allocate(20);
  for (const auto& cell : cells)
  {
    grid->InsertNextCell(
      cell.first, static_cast<vtkIdType>(cell.second.size()), cell.second.data());
  }
  AddKuhnTetrahedra(grid, c);
  AddField(grid, f);
  return grid;
}

vtkSmartPointer<vtkPolyData> Sample(vtkDataSet* data,
  vtkMetropolisPointSampler* sampler,
  const char* array,
  int association)
{
  sampler->SetInputData(data);
  sampler->SetInputArrayToProcess(0, 0, 0, association, array);
  sampler->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(sampler->GetOutput());
  return out;
}

std::function<int(vtkIdType)> SpatialGroups(vtkDataSet* data, int gx, int gy, int gz)
{
  double b[6];
  data->GetBounds(b);
  const int lattice[3] = { gx, gy, gz };
  auto groups = std::make_shared<std::vector<int>>(data->GetNumberOfCells());
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    double cb[6];
    data->GetCellBounds(c, cb);
    int g[3];
    for (int k = 0; k < 3; ++k)
    {
      const double t = (0.5 * (cb[2 * k] + cb[2 * k + 1]) - b[2 * k]) / (b[2 * k + 1] - b[2 * k]);
      g[k] = std::min(lattice[k] - 1, std::max(0, static_cast<int>(lattice[k] * t)));
    }
    (*groups)[c] = g[0] + gx * (g[1] + gy * g[2]);
  }
  return [groups](vtkIdType c) { return (*groups)[c]; };
}

ErrorCatcher::ErrorCatcher(vtkObject* object)
{
  this->Command->SetClientData(this);
  this->Command->SetCallback(
    [](vtkObject*, unsigned long event, void* self, void* data)
    {
      auto* me = static_cast<ErrorCatcher*>(self);
      me->Messages += static_cast<const char*>(data);
      me->Errors += event == vtkCommand::ErrorEvent ? 1 : 0;
      me->Warnings += event == vtkCommand::WarningEvent ? 1 : 0;
    });
  object->AddObserver(vtkCommand::ErrorEvent, this->Command);
  object->AddObserver(vtkCommand::WarningEvent, this->Command);
}

std::vector<double> ExactCellMasses(vtkDataSet* data,
  const std::function<double(vtkIdType)>& rhoOfId,
  bool cellData)
{
  std::vector<double> masses(static_cast<std::size_t>(data->GetNumberOfCells()), 0.0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    data->GetCellPoints(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    std::vector<glm::dvec3> x(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      double p[3];
      data->GetPoint(ids->GetId(i), p);
      x[i] = glm::dvec3(p[0], p[1], p[2]);
    }
    const int type = data->GetCellType(c);
    double volume = 0.0;
    std::vector<double> weights(static_cast<std::size_t>(n), 1.0 / n);
    if (type == VTK_VOXEL || type == VTK_HEXAHEDRON)
    {
      double b[6];
      data->GetCellBounds(c, b);
      volume = (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
    }
    else if (type == VTK_TETRA)
    {
      volume = std::abs(glm::dot(x[1] - x[0], glm::cross(x[2] - x[0], x[3] - x[0]))) / 6.0;
    }
    else if (type == VTK_WEDGE)
    {
      // A right prism: triangle area times height.
      volume = 0.5 * glm::length(glm::cross(x[1] - x[0], x[2] - x[0])) * glm::length(x[3] - x[0]);
    }
    else if (type == VTK_PYRAMID)
    {
      volume = std::abs(glm::dot(x[1] - x[0], glm::cross(x[3] - x[0], x[4] - x[0]))) / 3.0;
      for (int i = 0; i < 4; ++i)
      {
        weights[i] = 3.0 / 16.0;
      }
      weights[4] = 0.25;
    }
    double mean = 0.0;
    if (cellData)
    {
      mean = rhoOfId(c);
    }
    else
    {
      for (vtkIdType i = 0; i < n; ++i)
      {
        mean += weights[i] * rhoOfId(ids->GetId(i));
      }
    }
    masses[c] = volume * mean;
  }
  return masses;
}

std::string DistributionCheck::Report() const
{
  std::ostringstream os;
  os << "max |z| = " << this->MaxAbsZ << "\n";
  for (std::size_t g = 0; g < this->Z.size(); ++g)
  {
    os << "  group " << g << ": expected " << this->Expected[g] << " observed " << this->Observed[g]
       << " tau " << this->Tau[g] << " z " << this->Z[g] << "\n";
  }
  return os.str();
}

DistributionCheck CheckDistribution(vtkPolyData* output,
  int chains,
  vtkDataSet* data,
  const std::vector<double>& cellMass,
  const std::function<int(vtkIdType)>& groupOfCell,
  int groups)
{
  DistributionCheck check;
  check.Expected.assign(groups, 0.0);
  double total = 0.0;
  for (vtkIdType c = 0; c < static_cast<vtkIdType>(cellMass.size()); ++c)
  {
    check.Expected[groupOfCell(c)] += cellMass[c];
    total += cellMass[c];
  }
  for (double& p : check.Expected)
  {
    p /= total;
  }
  // Which group holds each point, in output (chain) order.
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(data);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  std::vector<double> weights(static_cast<std::size_t>(data->GetMaxCellSize()));
  const vtkIdType n = output->GetNumberOfPoints();
  std::vector<int> group(static_cast<std::size_t>(n), -1);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    output->GetPoint(i, x);
    int subId;
    double pc[3];
    const vtkIdType c = locator->FindCell(x, 0.0, cell, subId, pc, weights.data());
    group[i] = c >= 0 ? groupOfCell(c) : -1;
  }
  const std::vector<std::uint64_t> offsets =
    metropolis::ChainOffsets(static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(chains));
  check.Observed.assign(groups, 0.0);
  for (int g : group)
  {
    if (g >= 0)
    {
      check.Observed[g] += 1.0 / n;
    }
  }
  for (int g = 0; g < groups; ++g)
  {
    const double p = check.Observed[g];
    double numerator = 0.0;
    double denominator = 0.0;
    for (int ch = 0; ch < chains; ++ch)
    {
      const std::uint64_t m = offsets[ch + 1] - offsets[ch];
      const std::uint64_t b =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::sqrt(double(m))));
      for (std::uint64_t s = offsets[ch]; s + b <= offsets[ch + 1]; s += b)
      {
        double sum = 0.0;
        for (std::uint64_t i = s; i < s + b; ++i)
        {
          const double v = group[i] == g ? 1.0 : 0.0;
          sum += v;
          denominator += (v - p) * (v - p);
        }
        const double d = sum / b - p;
        numerator += double(b) * double(b) * d * d;
      }
    }
    const double tau = denominator > 0.0 ? std::max(1.0, numerator / denominator) : 1.0;
    const double q = check.Expected[g];
    const double sigma = std::sqrt(std::max(q * (1.0 - q), 1e-300) * tau / n);
    const double z = (check.Observed[g] - q) / sigma;
    check.Tau.push_back(tau);
    check.Z.push_back(z);
    check.MaxAbsZ = std::max(check.MaxAbsZ, std::abs(z));
  }
  return check;
}

vtkSmartPointer<vtkOverlappingAMR> MakeTwoLevelAmr(const Field& f)
{
  auto amr = vtkSmartPointer<vtkOverlappingAMR>::New();
  const int blocks[2] = { 1, 1 };
  amr->Initialize(2, blocks);
  const double origin[3] = { 0, 0, 0 };
  amr->SetOrigin(origin);
  amr->SetGridDescription(VTK_XYZ_GRID);
  for (int level = 0; level < 2; ++level)
  {
    const double h = level == 0 ? 0.125 : 0.0625;
    const double spacing[3] = { h, h, h };
    amr->SetSpacing(level, spacing);
    const int lo[3] = { 0, 0, 0 }, hi[3] = { 7, 7, 7 };
    amr->SetAMRBox(level, 0, vtkAMRBox(lo, hi));
    auto grid = vtkSmartPointer<vtkUniformGrid>::New();
    grid->SetOrigin(0, 0, 0);
    grid->SetSpacing(h, h, h);
    grid->SetDimensions(9, 9, 9);
    vtkNew<vtkDoubleArray> values;
    values->SetName("f");
    values->SetNumberOfTuples(grid->GetNumberOfPoints());
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    {
      const double* x = grid->GetPoint(i);
      values->SetValue(i, f(x[0], x[1], x[2]));
    }
    grid->GetPointData()->AddArray(values);
    amr->SetDataSet(level, 0, grid);
    amr->SetRefinementRatio(level, 2);
  }
  vtkAMRUtilities::BlankCells(amr);
  return amr;
}

} // namespace testdata
