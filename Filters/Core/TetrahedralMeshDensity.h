// rho on a mesh of tetrahedra located without VTK's virtual cell machinery: each
// tetrahedron keeps the affine map from world to barycentric coordinates, and a uniform
// bin grid lists the tetrahedra overlapping each bin. rho is the linear interpolant of
// the vertex values, the same as vtkTetra gives (a test checks it against the general
// locator path). Cell ids are the mesh's own, so the sampling tables built by the general
// path apply unchanged.
#ifndef TetrahedralMeshDensity_h
#define TetrahedralMeshDensity_h

#include "CellQuadrature.h"
#include "DensityField.h"
#include "MetropolisRandom.h"
#include "PrefetchLine.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdint>

namespace metropolis
{

class TetrahedralMeshDensity
{
public:
  struct Cursor
  {
    std::int64_t Cell = -1; ///< the cell of the last point found: tried first
  };

  /// points: 3 per point; tetrahedra: 4 point ids per cell. Both must outlive this object.
  TetrahedralMeshDensity(const double* points,
    std::int64_t numberOfPoints,
    const std::int64_t* tetrahedra,
    std::int64_t numberOfTetrahedra,
    const DensityField& field,
    int numberOfThreads = 0);

  Cursor NewCursor() const { return {}; }

  bool Evaluate(const glm::dvec3& x, Cursor& cursor, Evaluation& e) const
  {
    return this->EvaluateAt<false>(x, cursor, 0.0, e);
  }
  /// Evaluate for a candidate accepted when t < rho (t >= 0): true when it is, with e as
  /// Evaluate's; the scalars are read only then (DensityField::InterpolateIf).
  bool EvaluateIf(const glm::dvec3& x, Cursor& cursor, double t, Evaluation& e) const
  {
    return this->EvaluateAt<true>(x, cursor, t, e);
  }

  template<bool IfAccepted>
  bool EvaluateAt(const glm::dvec3& x, Cursor& cursor, double threshold, Evaluation& e) const
  {
    double w[4];
    std::int64_t cell = -1;
    if (cursor.Cell >= 0 && this->Inside(cursor.Cell, x, w))
    {
      cell = cursor.Cell;
    }
    else
    {
      cell = this->Locate(x, w);
      if (cell < 0)
      {
        return false;
      }
      cursor.Cell = cell;
    }
    if (this->Field->IsExcluded(cell))
    {
      return false;
    }
    if (this->Field->CellCentred)
    {
      this->Field->AtCell(cell, e);
      return !IfAccepted || (e.Density > 0.0 && threshold < e.Density);
    }
    if constexpr (IfAccepted)
    {
      return this->Field->InterpolateIf(this->Tetrahedra + 4 * cell, w, 4, threshold, e);
    }
    this->Field->Interpolate(this->Tetrahedra + 4 * cell, w, 4, e);
    return true;
  }

  /// Start loading what Evaluate(x) is likely to read when x leaves the current cell: the
  /// bin's list of candidates and the maps of its first ones. No effect on results.
  void Prefetch(const glm::dvec3& x) const
  {
    const glm::dvec3 t = (x - this->Lower) * this->InverseBinSize;
    if (!(t.x >= 0.0 && t.y >= 0.0 && t.z >= 0.0 && t.x <= this->Bins[0] && t.y <= this->Bins[1] &&
          t.z <= this->Bins[2]))
    {
      return;
    }
    const std::int64_t i = std::min(static_cast<std::int64_t>(t.x), this->Bins[0] - 1);
    const std::int64_t j = std::min(static_cast<std::int64_t>(t.y), this->Bins[1] - 1);
    const std::int64_t k = std::min(static_cast<std::int64_t>(t.z), this->Bins[2] - 1);
    const std::size_t b = static_cast<std::size_t>(i + this->Bins[0] * (j + this->Bins[1] * k));
    const std::int64_t first = this->BinStart[b];
    const std::int64_t last = std::min<std::int64_t>(this->BinStart[b + 1], first + 4);
    for (std::int64_t s = first; s < last; ++s)
    {
      PrefetchLine(
        &this->Maps[static_cast<std::size_t>(this->BinCells[static_cast<std::size_t>(s)])]);
    }
  }

  glm::dvec3 UniformPointInCell(std::int64_t cell, RandomStream& rng, Cursor&) const
  {
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    return UniformInTetrahedron(
      this->Point(ids[0]), this->Point(ids[1]), this->Point(ids[2]), this->Point(ids[3]), rng);
  }
  /// The point of three uniform numbers in the cell (uniform in it; batched draws).
  glm::dvec3 PointInCell(std::int64_t cell, const double r[3]) const
  {
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    return UniformInTetrahedron(this->Point(ids[0]),
      this->Point(ids[1]),
      this->Point(ids[2]),
      this->Point(ids[3]),
      r[0],
      r[1],
      r[2]);
  }
  /// Start loading the cell's vertex ids (PointInCell's first reads) and its map.
  void PrefetchCellGeometry(std::int64_t cell) const
  {
    PrefetchLine(this->Tetrahedra + 4 * cell);
    const char* map = reinterpret_cast<const char*>(&this->Maps[static_cast<std::size_t>(cell)]);
    PrefetchLine(map);
    PrefetchLine(map + sizeof(Affine) - 1);
  }
  /// Then its vertices' coordinates and values (after PrefetchCellGeometry).
  void PrefetchCellData(std::int64_t cell) const
  {
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    for (int v = 0; v < 4; ++v)
    {
      PrefetchLine(this->Points + 3 * ids[v]);
      if (this->Field->CellCentred)
      {
        continue;
      }
      this->Field->PrefetchValues(ids[v]);
    }
    if (this->Field->CellCentred)
    {
      this->Field->PrefetchValues(cell);
    }
  }
  /// Whether rho is linear in each cell (pre-classified point data): then the independent
  /// draws pick a cell by its exact mass (CellMass) and a point in it from rho itself
  /// (PointInCellByDensity), as on image data: nothing is rejected but a cell whose stored
  /// float mass exceeds its exact one (InCellByMass).
  bool DrawsCellsByMass() const { return this->Field->InterpolatesVertexDensity(); }
  /// The integral of the linear rho over the cell: its volume times the mean of its
  /// corners (0 for a cell left out).
  double CellMass(std::int64_t cell) const
  {
    if (this->Field->IsExcluded(cell))
    {
      return 0.0;
    }
    double c[4];
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    for (int k = 0; k < 4; ++k)
    {
      c[k] = this->Field->DensityAt(ids[k]);
    }
    return this->MassOfCorners(cell, c);
  }
  /// CellMass(cells[c]) for c in [first, end), into masses, with the layout dispatched
  /// once (WithReaders: the same values InCellByMass reads).
  template<class Ids>
  void CellMasses(const Ids& cells, std::size_t first, std::size_t end, double* masses) const
  {
    this->WithReaders(
      [&](auto rhoAt, auto)
      {
        for (std::size_t c = first; c < end; ++c)
        {
          const std::int64_t cell = cells[c];
          if (this->Field->IsExcluded(cell))
          {
            masses[c - first] = 0.0;
            continue;
          }
          const std::int64_t* ids = this->Tetrahedra + 4 * cell;
          double v[4];
          for (int k = 0; k < 4; ++k)
          {
            v[k] = static_cast<double>(rhoAt(static_cast<std::size_t>(ids[k])));
          }
          masses[c - first] = this->MassOfCorners(cell, v);
        }
        return true;
      });
  }
  /// f(rhoAt, scalarAt) with the readers of the pre-classified layout (DrawsCellsByMass).
  template<class F>
  decltype(auto) WithReaders(F&& f) const
  {
    return this->Field->WithPreClassifiedReaders(std::forward<F>(f));
  }
  /// The point of numbers r[0..4] drawn from the linear rho inside the cell (r[5], r[6]
  /// unused; DrawsCellsByMass), from the corner values c: the linear rho is the mixture
  /// over the corners of rho_k x lambda_k, and lambda_k's share of the cell is
  /// Dirichlet(2, 1, 1, 1) in the barycentric coordinates. The corner with probability
  /// rho_k / the sum (r[0]), then the spacings of four sorted uniform numbers (r[1..4]):
  /// with a <= b <= c <= d, lambda_k = b (the first two spacings together) and the other
  /// corners, in order, c - b, d - c, 1 - d. Into w the barycentric coordinates.
  glm::dvec3 PointFromCorners(std::int64_t cell,
    const double c[4],
    const double r[7],
    double w[4]) const
  {
    const double total = (c[0] + c[1]) + (c[2] + c[3]);
    const double target = r[0] * total;
    double sum = 0.0;
    int below = 0, last = 0;
    for (int k = 0; k < 4; ++k)
    {
      sum += c[k];
      below += sum <= target ? 1 : 0;
      last = c[k] > 0.0 ? k : last;
    }
    const int corner = below < 4 ? below : last;
    double u[4] = { r[1], r[2], r[3], r[4] };
    auto order = [&](int i, int j)
    {
      const double lo = std::min(u[i], u[j]), hi = std::max(u[i], u[j]);
      u[i] = lo;
      u[j] = hi;
    };
    order(0, 1);
    order(2, 3);
    order(0, 2);
    order(1, 3);
    order(1, 2);
    const double rest[3] = { u[2] - u[1], u[3] - u[2], 1.0 - u[3] };
    for (int k = 0, o = 0; k < 4; ++k)
    {
      w[k] = k == corner ? u[1] : rest[o++];
    }
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    return w[0] * this->Point(ids[0]) + w[1] * this->Point(ids[1]) + w[2] * this->Point(ids[2]) +
           w[3] * this->Point(ids[3]);
  }
  glm::dvec3 PointInCellByDensity(std::int64_t cell, const double r[7]) const
  {
    double c[4], w[4];
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    this->WithReaders(
      [&](auto rhoAt, auto)
      {
        for (int k = 0; k < 4; ++k)
        {
          c[k] = static_cast<double>(rhoAt(static_cast<std::size_t>(ids[k])));
        }
        return true;
      });
    return this->PointFromCorners(cell, c, r, w);
  }
  /// For the independent draws by mass: the cell h[0] (PrefetchCellValues'), drawn with
  /// probability its stored mass, is kept when `excess` is below its exact mass relative
  /// to the tables (CellMass x scale), as on image data
  /// (RegularGridDensity::InCellByMass); then into x its point from rho
  /// (PointFromCorners) and into e rho and the scalar there, interpolated with the point's
  /// own barycentric coordinates. False when the cell is not kept.
  template<class RhoAt, class ScalarAt>
  bool InCellByMass(const std::int64_t h[3],
    double excess,
    double scale,
    const double r[7],
    RhoAt rhoAt,
    ScalarAt scalarAt,
    glm::dvec3& x,
    Evaluation& e) const
  {
    const std::int64_t cell = h[0];
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    double c[4];
    for (int k = 0; k < 4; ++k)
    {
      c[k] = static_cast<double>(rhoAt(static_cast<std::size_t>(ids[k])));
    }
    if (!(excess < this->MassOfCorners(cell, c) * scale))
    {
      return false;
    }
    double w[4];
    x = this->PointFromCorners(cell, c, r, w);
    DensityField::WeightedKnown(ids, w, c, 4, scalarAt, e); // c from rhoAt
    return true;
  }
  /// The cell's handle for InCellByMass (h[0] = cell), and start loading what it reads.
  void PrefetchCellValues(std::int64_t cell, std::int64_t h[3]) const
  {
    h[0] = cell;
    h[1] = h[2] = 0;
    PrefetchLine(this->Tetrahedra + 4 * cell);
    this->PrefetchCellData(cell);
  }

  /// The next Evaluate tries this cell first (a point known to lie in it: no search).
  void HintCell(Cursor& cursor, std::int64_t cell) const { cursor.Cell = cell; }

  /// The cell holding x, as the chains search it (-1: none).
  std::int64_t FindCell(const glm::dvec3& x) const
  {
    double w[4];
    return this->Locate(x, w);
  }
  /// Of the cells x's bin lists, the one x is least outside of (its smallest barycentric
  /// coordinate the largest): for a point rounded to float just off the mesh. -1: none.
  std::int64_t NearestCell(const glm::dvec3& x) const;
  /// The gradient of the linear interpolant of valueAt(vertex id) over the cell: constant
  /// in it, from its barycentric map (zero for a degenerate cell).
  template<class ValueAt>
  glm::dvec3 LinearGradient(std::int64_t cell, ValueAt&& valueAt) const
  {
    const Affine& a = this->Maps[static_cast<std::size_t>(cell)];
    if (!a.Valid)
    {
      return glm::dvec3(0.0);
    }
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    const double s0 = static_cast<double>(valueAt(ids[0]));
    // s = s0 + sum_r (s_r - s0) l_r, and grad l_r is row r - 1 of the map.
    return (static_cast<double>(valueAt(ids[1])) - s0) * a.Rows[0] +
           (static_cast<double>(valueAt(ids[2])) - s0) * a.Rows[1] +
           (static_cast<double>(valueAt(ids[3])) - s0) * a.Rows[2];
  }

  std::int64_t NumberOfCells() const { return this->NumberOfTetrahedra; }
  std::int64_t NumberOfSites() const;
  glm::dvec3 SitePosition(std::int64_t site) const;
  double SiteDensity(std::int64_t site) const { return this->Field->At(site); }

private:
  glm::dvec3 Point(std::int64_t id) const
  {
    return glm::dvec3(this->Points[3 * id], this->Points[3 * id + 1], this->Points[3 * id + 2]);
  }

  /// The cell's volume (from its corners, as the tables' summaries compute it) times the
  /// mean of the corner values c.
  double MassOfCorners(std::int64_t cell, const double c[4]) const
  {
    const std::int64_t* ids = this->Tetrahedra + 4 * cell;
    const double volume = TetrahedronVolume(
      this->Point(ids[0]), this->Point(ids[1]), this->Point(ids[2]), this->Point(ids[3]));
    return volume * (((c[0] + c[1]) + (c[2] + c[3])) / 4);
  }

  /// Barycentric weights of x in the cell (vertex order); false outside (or degenerate).
  bool Inside(std::int64_t cell, const glm::dvec3& x, double w[4]) const
  {
    const Affine& a = this->Maps[static_cast<std::size_t>(cell)];
    if (!a.Valid)
    {
      return false;
    }
    const glm::dvec3 d = x - a.Origin;
    const double l1 = a.Rows[0].x * d.x + a.Rows[0].y * d.y + a.Rows[0].z * d.z;
    const double l2 = a.Rows[1].x * d.x + a.Rows[1].y * d.y + a.Rows[1].z * d.z;
    const double l3 = a.Rows[2].x * d.x + a.Rows[2].y * d.y + a.Rows[2].z * d.z;
    const double l0 = 1.0 - l1 - l2 - l3;
    constexpr double slack = -1e-12;
    if (!(l0 >= slack && l1 >= slack && l2 >= slack && l3 >= slack))
    {
      return false;
    }
    w[0] = l0;
    w[1] = l1;
    w[2] = l2;
    w[3] = l3;
    return true;
  }

  std::int64_t Locate(const glm::dvec3& x, double w[4]) const;

  // The constructor's steps: every tetrahedron's barycentric map (on all threads, their
  // first touch); the bin grid's size over the points' box; its lists of cells per bin.
  void BuildMaps(int threads);
  void SizeBins(const glm::dvec3& lower, const glm::dvec3& upper);
  void FillBins(int threads);
  /// The bins [lo, hi] (inclusive, per axis) that tetrahedron c's bounding box overlaps.
  void BinRange(std::int64_t c, std::int64_t lo[3], std::int64_t hi[3]) const;

  /// Trivially constructible, so that sizing the maps writes nothing and the parallel
  /// loop that fills every one is the first touch of their pages (on all threads).
  struct Affine
  {
    glm::dvec3 Origin;
    glm::dvec3 Rows[3];
    bool Valid;
  };

  const double* Points;
  std::int64_t NumberOfPoints;
  const std::int64_t* Tetrahedra;
  std::int64_t NumberOfTetrahedra;
  const DensityField* Field;
  LargeVector<Affine> Maps;
  // The bin grid: bin b lists BinCells[BinStart[b] .. BinStart[b + 1]).
  glm::dvec3 Lower{ 0.0 };
  glm::dvec3 InverseBinSize{ 1.0 };
  std::int64_t Bins[3] = { 1, 1, 1 };
  LargeVector<std::int64_t> BinStart;
  LargeVector<std::int32_t> BinCells;
};

} // namespace metropolis

#endif
