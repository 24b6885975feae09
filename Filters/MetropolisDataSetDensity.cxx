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

// The loaded cell's points and their ids, read once per cell.
struct LoadedCell
{
  vtkGenericCell* Cell;
  vtkPoints* Points;
  const vtkIdType* Ids;
  int N;
};

LoadedCell LoadedCellOf(vtkGenericCell* cell)
{
  return { cell,
    cell->GetPoints(),
    cell->GetPointIds()->GetPointer(0),
    static_cast<int>(cell->GetNumberOfPoints()) };
}

// A point of the unit cube mapped into the cell's parametric domain, and the map's
// Jacobian (the collapsed Duffy map for wedges and tetrahedra).
struct ParametricPoint
{
  double R[3];
  double Collapse = 1.0;
};

ParametricPoint CollapsedPoint(int type, const glm::dvec3& u)
{
  ParametricPoint p;
  if (type == VTK_WEDGE)
  {
    p.R[0] = u.x;
    p.R[1] = (1.0 - u.x) * u.y;
    p.R[2] = u.z;
    p.Collapse = 1.0 - u.x;
  }
  else if (type == VTK_TETRA)
  {
    p.R[0] = u.x;
    p.R[1] = (1.0 - u.x) * u.y;
    p.R[2] = (1.0 - u.x) * (1.0 - u.y) * u.z;
    p.Collapse = (1.0 - u.x) * (1.0 - u.x) * (1.0 - u.y);
  }
  else
  {
    p.R[0] = u.x;
    p.R[1] = u.y;
    p.R[2] = u.z;
  }
  return p;
}

// |det J| of the cell's map at parametric point r; derivatives is scratch (3 per point).
double JacobianDeterminant(const LoadedCell& cell, double r[3], std::vector<double>& derivatives)
{
  cell.Cell->InterpolateDerivs(r, derivatives.data());
  glm::dmat3 jacobian(0.0);
  for (int i = 0; i < cell.N; ++i)
  {
    double x[3];
    cell.Points->GetPoint(i, x);
    for (int a = 0; a < 3; ++a)
    {
      for (int d = 0; d < 3; ++d)
      {
        jacobian[d][a] += x[a] * derivatives[d * cell.N + i];
      }
    }
  }
  return std::abs(glm::determinant(jacobian));
}

// rho at parametric point r of the cursor's cell.
double ParametricDensity(const DensityField& field,
  const LoadedCell& cell,
  double r[3],
  DataSetDensity::Cursor& cursor)
{
  Evaluation e;
  if (field.CellCentred)
  {
    field.AtCell(cursor.CellId, e);
  }
  else
  {
    cell.Cell->InterpolateFunctions(r, cursor.Weights.data());
    field.Interpolate(cell.Ids, cursor.Weights.data(), cell.N, e);
  }
  return e.Density;
}

// The centroid rule on each tetrahedron of the decomposition held in the cursor.
double CentroidRuleMass(const DensityField& field, DataSetDensity::Cursor& cursor)
{
  const LoadedCell cell = LoadedCellOf(cursor.Cell);
  const vtkIdType tets = cursor.TetraPoints->GetNumberOfPoints() / 4;
  double mass = 0.0;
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
    cell.Cell->EvaluatePosition(centre, nullptr, subId, pc, dist2, cursor.Weights.data());
    Evaluation e;
    field.Interpolate(cell.Ids, cursor.Weights.data(), cell.N, e);
    mass += TetrahedronVolume(q[0], q[1], q[2], q[3]) * e.Density;
  }
  return mass;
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
  cursor.Candidates = vtkSmartPointer<vtkIdList>::New();
  return cursor;
}

namespace
{
double SmallestWeight(const std::vector<double>& weights, vtkIdType n)
{
  return n > 0 ? *std::min_element(weights.begin(), weights.begin() + n) : -INFINITY;
}
} // namespace

vtkIdType DataSetDensity::MostInside(double p[3], vtkIdType found, Cursor& cursor) const
{
  const double e = 1e-9 * (1.0 + std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]));
  double box[6] = { p[0] - e, p[0] + e, p[1] - e, p[1] + e, p[2] - e, p[2] + e };
  this->Locator->FindCellsWithinBounds(box, cursor.Candidates);
  vtkIdType best = found;
  double bestWeight = SmallestWeight(cursor.Weights, cursor.Cell->GetNumberOfPoints());
  double pcoords[3], dist2;
  int subId = 0;
  for (vtkIdType k = 0; k < cursor.Candidates->GetNumberOfIds(); ++k)
  {
    const vtkIdType id = cursor.Candidates->GetId(k);
    if (id == found)
    {
      continue;
    }
    this->Data->GetCell(id, cursor.Cell);
    if (cursor.Cell->GetCellDimension() == 3 &&
        cursor.Cell->EvaluatePosition(p, nullptr, subId, pcoords, dist2, cursor.Weights.data()) >= 0)
    {
      const double w = SmallestWeight(cursor.Weights, cursor.Cell->GetNumberOfPoints());
      if (w > bestWeight)
      {
        bestWeight = w;
        best = id;
      }
    }
  }
  this->Data->GetCell(best, cursor.Cell);
  cursor.Cell->EvaluatePosition(p, nullptr, subId, pcoords, dist2, cursor.Weights.data());
  return best;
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
    // Outside the cell by more than rounding: the point may lie in a neighbour, whose own
    // interpolant (not this one's extrapolated) is the field there.
    if (SmallestWeight(cursor.Weights, cursor.Cell->GetNumberOfPoints()) < -1e-12)
    {
      found = this->MostInside(p, found, cursor);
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
  const LoadedCell cell = LoadedCellOf(cursor.Cell);
  return IntegrateOverUnitCube(
    [&](const glm::dvec3& u)
    {
      ParametricPoint r = CollapsedPoint(type, u); // VTK reads r through a non-const pointer
      const double volumeFactor = JacobianDeterminant(cell, r.R, cursor.Derivatives) * r.Collapse;
      if (!densityToo)
      {
        return volumeFactor;
      }
      return volumeFactor * ParametricDensity(*this->Field, cell, r.R, cursor);
    });
}

double DataSetDensity::CellVolume(int type, Cursor& cursor) const
{
  if (type == VTK_VOXEL)
  {
    const double* b = cursor.Bounds;
    return (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
  }
  if (type == VTK_TETRA)
  {
    glm::dvec3 q[4];
    TetraCorners(cursor.Cell->GetPoints(), 0, q);
    return TetrahedronVolume(q[0], q[1], q[2], q[3]);
  }
  return this->DecompositionVolume(cursor);
}

double DataSetDensity::CellMass(int type, const CellSummary& summary, Cursor& cursor) const
{
  const bool closedForm = type == VTK_VOXEL || type == VTK_TETRA;
  const bool parametric =
    closedForm || type == VTK_HEXAHEDRON || type == VTK_WEDGE || type == VTK_PYRAMID;
  if (this->Field->CellCentred)
  {
    // Planar-faced cells: the decomposition volume is exact; warped hexahedra need |J|.
    return summary.Bound * (parametric && !closedForm
                               ? this->IntegrateParametric(type, cursor, false)
                               : summary.Volume);
  }
  if (closedForm && this->Field->Mode == Classification::Pre)
  {
    // Trilinear boxes and linear tetrahedra: volume times the mean of the vertex values.
    const LoadedCell cell = LoadedCellOf(cursor.Cell);
    double sum = 0.0;
    for (int i = 0; i < cell.N; ++i)
    {
      sum += this->Field->DensityAt(cell.Ids[i]);
    }
    return summary.Volume * sum / cell.N;
  }
  if (parametric)
  {
    return this->IntegrateParametric(type, cursor, true);
  }
  // Other 3-D cells: the tetrahedra DecompositionVolume left in the cursor.
  return CentroidRuleMass(*this->Field, cursor);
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
  summary.Volume = this->CellVolume(type, cursor);
  summary.Bound = this->Field->CellCentred
                    ? this->Field->DensityAt(cellId)
                    : this->Field->Bound(cursor.Cell->GetPointIds()->GetPointer(0),
                        static_cast<int>(cursor.Cell->GetNumberOfPoints()));
  if (!(summary.Bound > 0.0) || !(summary.Volume > 0.0))
  {
    summary.Bound = std::max(0.0, summary.Bound);
    return summary;
  }
  summary.Mass = this->CellMass(type, summary, cursor);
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
