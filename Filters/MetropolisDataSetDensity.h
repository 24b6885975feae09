// rho on any vtkDataSet with 3-D cells, through VTK's cell location: the cell
// holding a point is found by a vtkAbstractCellLocator (the chain's current cell
// is tried first), and rho comes from the cell's own interpolation functions
// (trilinear on voxels and hexahedra, barycentric on tetrahedra, VTK's shape
// functions on wedges and pyramids). It satisfies the density interface of
// MetropolisChain.h, so regular and irregular grids share one chain.
#ifndef MetropolisDataSetDensity_h
#define MetropolisDataSetDensity_h

#include "Core/CellQuadrature.h"
#include "Core/DensityField.h"
#include "Core/MetropolisRandom.h"
#include "MetropolisSamplingFiltersModule.h"

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

class vtkAbstractCellLocator;
class vtkDataSet;
class vtkGenericCell;
class vtkIdList;
class vtkPoints;

namespace metropolis
{

class METROPOLISSAMPLINGFILTERS_EXPORT DataSetDensity
{
public:
  struct Cursor
  {
    vtkSmartPointer<vtkGenericCell> Cell;
    vtkIdType CellId = -1;
    double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
    std::vector<double> Weights;
    std::vector<double> Derivatives;
    vtkSmartPointer<vtkIdList> TetraIds;
    vtkSmartPointer<vtkPoints> TetraPoints;
    vtkSmartPointer<vtkIdList> Candidates; ///< cells near a point the locator placed loosely
  };

  /// The locator must be built on data; both must outlive this object and stay unchanged.
  DataSetDensity(vtkDataSet* data, vtkAbstractCellLocator* locator, const DensityField& field);

  Cursor NewCursor() const;
  /// Of the cells whose bounds hold p, the one p lies most inside (the largest smallest
  /// interpolation weight), loaded into the cursor with its weights; `found` (the
  /// locator's answer, which VTK's cells give up to 1e-3 outside their parametric range)
  /// if none holds p better. Returns the cell.
  vtkIdType MostInside(double p[3], vtkIdType found, Cursor& cursor) const;
  bool Evaluate(const glm::dvec3& x, Cursor& cursor, Evaluation& e) const;

  std::int64_t NumberOfCells() const;
  /// Cells that are not 3-D come back with ThreeDimensional false (they are not sampled).
  CellSummary Summarize(std::int64_t cell, Cursor& cursor) const;
  /// Uniform in the cell: voxels as boxes, tetrahedra directly, other cells through VTK's
  /// tetrahedral decomposition (exact for cells with planar faces).
  glm::dvec3 UniformPointInCell(std::int64_t cell, RandomStream& rng, Cursor& cursor) const;

  std::int64_t NumberOfSites() const;
  glm::dvec3 SitePosition(std::int64_t site) const;
  double SiteDensity(std::int64_t site) const { return this->Field->At(site); }

  /// A mesh of tetrahedra only, given as the tetrahedral fast path holds it: the points as
  /// doubles (3 a point) and 4 vertex ids a cell, in the data's order (both must outlive
  /// this object). Where rho is linear in each cell or constant (pre-classified point
  /// data, cell data), the cell summaries then come from these arrays (SummarizeRange)
  /// rather than from VTK's cells: the same arithmetic on the same values as Summarize,
  /// so the same tables, without a vtkGenericCell a cell.
  void UseTetrahedra(const double* points, const std::int64_t* ids)
  {
    this->TetraPoints = points;
    this->TetraIds = ids;
  }
  bool SummarizesRanges() const
  {
    return this->TetraPoints &&
           (this->Field->CellCentred || this->Field->Mode == Classification::Pre);
  }
  /// Summarize(c) for c in [first, end) into add(c, summary), for SummarizesRanges().
  template<class Add>
  void SummarizeRange(std::int64_t first, std::int64_t end, Add&& add) const
  {
    for (std::int64_t c = first; c < end; ++c)
    {
      CellSummary summary;
      if (this->Field->IsExcluded(c))
      {
        summary.ThreeDimensional = false;
        add(c, summary);
        continue;
      }
      const std::int64_t* ids = this->TetraIds + 4 * c;
      glm::dvec3 q[4];
      for (int k = 0; k < 4; ++k)
      {
        const double* p = this->TetraPoints + 3 * ids[k];
        q[k] = glm::dvec3(p[0], p[1], p[2]);
      }
      summary.Volume = TetrahedronVolume(q[0], q[1], q[2], q[3]);
      summary.Bound =
        this->Field->CellCentred ? this->Field->DensityAt(c) : this->Field->Bound(ids, 4);
      if (!(summary.Bound > 0.0) || !(summary.Volume > 0.0))
      {
        summary.Bound = std::max(0.0, summary.Bound);
        add(c, summary);
        continue;
      }
      if (this->Field->CellCentred)
      {
        summary.Mass = summary.Bound * summary.Volume;
      }
      else
      {
        double sum = 0.0;
        for (int k = 0; k < 4; ++k)
        {
          sum += this->Field->DensityAt(ids[k]);
        }
        summary.Mass = summary.Volume * sum / 4;
      }
      add(c, summary);
    }
  }

private:
  void LoadCell(vtkIdType cell, Cursor& cursor) const;
  double DecompositionVolume(Cursor& cursor) const;
  double IntegrateParametric(int type, Cursor& cursor, bool densityToo) const;
  /// The volume of the loaded cell; other than voxels and tetrahedra it leaves the cell's
  /// tetrahedral decomposition in the cursor, which CellMass then uses.
  double CellVolume(int type, Cursor& cursor) const;
  double CellMass(int type, const CellSummary& summary, Cursor& cursor) const;

  vtkDataSet* Data;
  vtkAbstractCellLocator* Locator;
  const DensityField* Field;
  int MaxCellSize;
  std::vector<glm::dvec3> CellCentres; ///< Paper-rule sites for cell data
  const double* TetraPoints = nullptr; ///< UseTetrahedra's
  const std::int64_t* TetraIds = nullptr;
};

} // namespace metropolis

#endif
