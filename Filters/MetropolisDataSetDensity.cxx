#include "MetropolisDataSetDensity.h"

#include "Core/CellQuadrature.h"

#include <vtkAbstractCellLocator.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataSet.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkPoints.h>

#include <algorithm>

namespace metropolis
{

namespace
{
// The corners of tetrahedron t of a decomposition (four points per tetrahedron).
void TetraCorners(vtkPoints* points, vtkIdType t, glm::dvec3 q[4])
{
  for (int k = 0; k < 4; ++k)
  {
    double v[3];
    points->GetPoint(4 * t + k, v);
    q[k] = glm::dvec3(v[0], v[1], v[2]);
  }
}
}

DataSetDensity::DataSetDensity(vtkDataSet* data,
  vtkAbstractCellLocator* locator,
  const DensityField& field)
  : Data(data)
  , Locator(locator)
  , Field(&field)
  , MaxCellSize(std::max(1, data->GetMaxCellSize()))
{
  // Calling GetCell once from one thread lets data sets build their lazy structures
  // before the threads share them.
  vtkNew<vtkGenericCell> cell;
  if (data->GetNumberOfCells() > 0)
  {
    data->GetCell(0, cell);
  }
  if (field.CellCentred)
  {
    const vtkIdType n = data->GetNumberOfCells();
    this->CellCentres.resize(static_cast<std::size_t>(n));
    std::vector<double> weights(static_cast<std::size_t>(this->MaxCellSize));
    for (vtkIdType c = 0; c < n; ++c)
    {
      data->GetCell(c, cell);
      double pc[3];
      double x[3];
      int subId = cell->GetParametricCenter(pc);
      cell->EvaluateLocation(subId, pc, x, weights.data());
      this->CellCentres[static_cast<std::size_t>(c)] = glm::dvec3(x[0], x[1], x[2]);
    }
  }
}

DataSetDensity::Cursor DataSetDensity::NewCursor() const
{
  Cursor cursor;
  cursor.Cell = vtkSmartPointer<vtkGenericCell>::New();
  cursor.Weights.resize(static_cast<std::size_t>(this->MaxCellSize));
  cursor.Derivatives.resize(3 * static_cast<std::size_t>(this->MaxCellSize));
  cursor.TetraIds = vtkSmartPointer<vtkIdList>::New();
  cursor.TetraPoints = vtkSmartPointer<vtkPoints>::New();
  cursor.TetraPoints->SetDataTypeToDouble();
  return cursor;
}

void DataSetDensity::LoadCell(vtkIdType cell, Cursor& cursor) const
{
  this->Data->GetCell(cell, cursor.Cell);
  cursor.CellId = cell;
  cursor.Cell->GetBounds(cursor.Bounds);
}

bool DataSetDensity::Evaluate(const glm::dvec3& x, Cursor& cursor, Evaluation& e) const
{
  double p[3] = { x.x, x.y, x.z };
  double pcoords[3];
  int subId = 0;
  vtkIdType found = -1;
  const double* b = cursor.Bounds;
  if (cursor.CellId >= 0 && p[0] >= b[0] && p[0] <= b[1] && p[1] >= b[2] && p[1] <= b[3] &&
      p[2] >= b[4] && p[2] <= b[5])
  {
    // Most accepted moves of a short walk stay near the current cell: try it first.
    double dist2;
    // VTK's cells answer "inside" up to 1e-3 outside their parametric range; interpolating
    // there would extrapolate this cell's rho across the face. Keep the hint only when the
    // point is inside to rounding (no negative weight).
    if (cursor.Cell->EvaluatePosition(p, nullptr, subId, pcoords, dist2, cursor.Weights.data()) ==
          1 &&
        *std::min_element(cursor.Weights.begin(),
          cursor.Weights.begin() + cursor.Cell->GetNumberOfPoints()) >= -1e-12)
    {
      found = cursor.CellId;
    }
  }
  if (found < 0)
  {
    found = this->Locator->FindCell(p, 0.0, cursor.Cell, subId, pcoords, cursor.Weights.data());
    if (found < 0)
    {
      cursor.CellId = -1;
      return false;
    }
    cursor.CellId = found;
    cursor.Cell->GetBounds(cursor.Bounds);
  }
  if (cursor.Cell->GetCellDimension() != 3 || this->Field->IsExcluded(found))
  {
    return false;
  }
  if (this->Field->CellCentred)
  {
    this->Field->AtCell(found, e);
  }
  else
  {
    this->Field->Interpolate(cursor.Cell->GetPointIds()->GetPointer(0),
      cursor.Weights.data(),
      static_cast<int>(cursor.Cell->GetNumberOfPoints()),
      e);
  }
  return true;
}

std::int64_t DataSetDensity::NumberOfCells() const
{
  return this->Data->GetNumberOfCells();
}

double DataSetDensity::DecompositionVolume(Cursor& cursor) const
{
  cursor.Cell->Triangulate(0, cursor.TetraIds, cursor.TetraPoints);
  const vtkIdType n = cursor.TetraPoints->GetNumberOfPoints() / 4;
  double volume = 0.0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    glm::dvec3 q[4];
    TetraCorners(cursor.TetraPoints, t, q);
    volume += TetrahedronVolume(q[0], q[1], q[2], q[3]);
  }
  return volume;
}

double DataSetDensity::IntegrateParametric(int type, Cursor& cursor, bool densityToo) const
{
  // Integrate |J| (and rho |J|) over the cell's parametric domain, written as the unit
  // cube: wedges and tetrahedra through the collapsed (Duffy) map of the cube.
  vtkGenericCell* cell = cursor.Cell;
  const int n = static_cast<int>(cell->GetNumberOfPoints());
  vtkPoints* points = cell->GetPoints();
  const vtkIdType* ids = cell->GetPointIds()->GetPointer(0);
  return IntegrateOverUnitCube(
    [&](const glm::dvec3& u)
    {
      double r[3];
      double collapse = 1.0;
      if (type == VTK_WEDGE)
      {
        r[0] = u.x;
        r[1] = (1.0 - u.x) * u.y;
        r[2] = u.z;
        collapse = 1.0 - u.x;
      }
      else if (type == VTK_TETRA)
      {
        r[0] = u.x;
        r[1] = (1.0 - u.x) * u.y;
        r[2] = (1.0 - u.x) * (1.0 - u.y) * u.z;
        collapse = (1.0 - u.x) * (1.0 - u.x) * (1.0 - u.y);
      }
      else
      {
        r[0] = u.x;
        r[1] = u.y;
        r[2] = u.z;
      }
      cell->InterpolateDerivs(r, cursor.Derivatives.data());
      glm::dmat3 jacobian(0.0);
      for (int i = 0; i < n; ++i)
      {
        double x[3];
        points->GetPoint(i, x);
        for (int a = 0; a < 3; ++a)
        {
          for (int d = 0; d < 3; ++d)
          {
            jacobian[d][a] += x[a] * cursor.Derivatives[d * n + i];
          }
        }
      }
      const double volumeFactor = std::abs(glm::determinant(jacobian)) * collapse;
      if (!densityToo)
      {
        return volumeFactor;
      }
      Evaluation e;
      if (this->Field->CellCentred)
      {
        this->Field->AtCell(cursor.CellId, e);
      }
      else
      {
        cell->InterpolateFunctions(r, cursor.Weights.data());
        this->Field->Interpolate(ids, cursor.Weights.data(), n, e);
      }
      return volumeFactor * e.Density;
    });
}

CellSummary DataSetDensity::Summarize(std::int64_t cellId, Cursor& cursor) const
{
  CellSummary summary;
  if (this->Field->IsExcluded(cellId))
  {
    summary.ThreeDimensional = false;
    return summary;
  }
  const int type = this->Data->GetCellType(cellId);
  if (vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) != 3)
  {
    summary.ThreeDimensional = false;
    return summary;
  }
  this->LoadCell(cellId, cursor);
  vtkGenericCell* cell = cursor.Cell;
  const int n = static_cast<int>(cell->GetNumberOfPoints());
  const vtkIdType* ids = cell->GetPointIds()->GetPointer(0);
  if (type == VTK_VOXEL)
  {
    const double* b = cursor.Bounds;
    summary.Volume = (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
  }
  else if (type == VTK_TETRA)
  {
    glm::dvec3 q[4];
    TetraCorners(cell->GetPoints(), 0, q);
    summary.Volume = TetrahedronVolume(q[0], q[1], q[2], q[3]);
  }
  else
  {
    summary.Volume = this->DecompositionVolume(cursor);
  }
  summary.Bound =
    this->Field->CellCentred ? this->Field->DensityAt(cellId) : this->Field->Bound(ids, n);
  if (!(summary.Bound > 0.0) || !(summary.Volume > 0.0))
  {
    summary.Bound = std::max(0.0, summary.Bound);
    return summary;
  }
  const bool closedForm = type == VTK_VOXEL || type == VTK_TETRA;
  const bool parametric =
    closedForm || type == VTK_HEXAHEDRON || type == VTK_WEDGE || type == VTK_PYRAMID;
  if (this->Field->CellCentred)
  {
    // Planar-faced cells: the decomposition volume is exact; warped hexahedra need |J|.
    summary.Mass =
      summary.Bound *
      (parametric && !closedForm ? this->IntegrateParametric(type, cursor, false) : summary.Volume);
  }
  else if (closedForm && this->Field->Mode == Classification::Pre)
  {
    // Trilinear boxes and linear tetrahedra: volume times the mean of the vertex values.
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
    {
      sum += this->Field->DensityAt(ids[i]);
    }
    summary.Mass = summary.Volume * sum / n;
  }
  else if (parametric)
  {
    summary.Mass = this->IntegrateParametric(type, cursor, true);
  }
  else
  {
    // Other 3-D cells: the centroid rule on each tetrahedron of VTK's decomposition.
    const vtkIdType tets = cursor.TetraPoints->GetNumberOfPoints() / 4;
    for (vtkIdType t = 0; t < tets; ++t)
    {
      glm::dvec3 q[4];
      TetraCorners(cursor.TetraPoints, t, q);
      double centre[3] = { 0, 0, 0 };
      for (int a = 0; a < 3; ++a)
      {
        centre[a] = 0.25 * (q[0][a] + q[1][a] + q[2][a] + q[3][a]);
      }
      double pc[3];
      double dist2;
      int subId;
      cell->EvaluatePosition(centre, nullptr, subId, pc, dist2, cursor.Weights.data());
      Evaluation e;
      this->Field->Interpolate(ids, cursor.Weights.data(), n, e);
      summary.Mass += TetrahedronVolume(q[0], q[1], q[2], q[3]) * e.Density;
    }
  }
  return summary;
}

glm::dvec3 DataSetDensity::UniformPointInCell(std::int64_t cellId,
  RandomStream& rng,
  Cursor& cursor) const
{
  this->LoadCell(cellId, cursor);
  const int type = cursor.Cell->GetCellType();
  if (type == VTK_VOXEL)
  {
    const double* b = cursor.Bounds;
    return glm::dvec3(b[0] + (b[1] - b[0]) * rng.Uniform(),
      b[2] + (b[3] - b[2]) * rng.Uniform(),
      b[4] + (b[5] - b[4]) * rng.Uniform());
  }
  vtkPoints* points = cursor.Cell->GetPoints();
  if (type != VTK_TETRA)
  {
    cursor.Cell->Triangulate(0, cursor.TetraIds, cursor.TetraPoints);
    points = cursor.TetraPoints;
  }
  const vtkIdType tets = points->GetNumberOfPoints() / 4;
  vtkIdType chosen = 0;
  glm::dvec3 q[4];
  if (tets > 1)
  {
    double total = 0.0;
    double volumes[16];
    const vtkIdType counted = std::min<vtkIdType>(tets, 16);
    for (vtkIdType t = 0; t < counted; ++t)
    {
      TetraCorners(points, t, q);
      volumes[t] = TetrahedronVolume(q[0], q[1], q[2], q[3]);
      total += volumes[t];
    }
    double u = rng.Uniform() * total;
    for (chosen = 0; chosen + 1 < counted && u >= volumes[chosen]; ++chosen)
    {
      u -= volumes[chosen];
    }
  }
  TetraCorners(points, chosen, q);
  return UniformInTetrahedron(q[0], q[1], q[2], q[3], rng);
}

std::int64_t DataSetDensity::NumberOfSites() const
{
  return this->Field->CellCentred ? this->Data->GetNumberOfCells()
                                  : this->Data->GetNumberOfPoints();
}

glm::dvec3 DataSetDensity::SitePosition(std::int64_t site) const
{
  if (this->Field->CellCentred)
  {
    return this->CellCentres[static_cast<std::size_t>(site)];
  }
  double x[3];
  this->Data->GetPoint(site, x);
  return glm::dvec3(x[0], x[1], x[2]);
}

} // namespace metropolis
