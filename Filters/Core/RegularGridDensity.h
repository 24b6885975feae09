// rho on an axis-aligned regular grid (vtkImageData with an identity direction
// matrix): the cell is found by arithmetic and rho is trilinear, the same
// interpolant vtkVoxel gives. A test checks it against the general path.
#ifndef RegularGridDensity_h
#define RegularGridDensity_h

#include "DensityField.h"
#include "MetropolisRandom.h"
#include "NarrowDivision.h"
#include "PrefetchLine.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace metropolis
{

/// The trilinear weights of the point at fractions (fx, fy, fz) of a voxel, in vtkVoxel's
/// point order (index = ix + 2 iy + 4 iz).
inline void VoxelWeights(double fx, double fy, double fz, double w[8])
{
  const double gx = 1.0 - fx;
  const double gy = 1.0 - fy;
  const double gz = 1.0 - fz;
  w[0] = gx * gy * gz;
  w[1] = fx * gy * gz;
  w[2] = gx * fy * gz;
  w[3] = fx * fy * gz;
  w[4] = gx * gy * fz;
  w[5] = fx * gy * fz;
  w[6] = gx * fy * fz;
  w[7] = fx * fy * fz;
}

class RegularGridDensity
{
public:
  struct Cursor
  {
  };

  /// dims are point counts (each >= 2), spacing positive.
  RegularGridDensity(const int dims[3],
    const glm::dvec3& origin,
    const glm::dvec3& spacing,
    const DensityField& field);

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
  bool EvaluateAt(const glm::dvec3& x, Cursor&, double threshold, Evaluation& e) const
  {
    const glm::dvec3 t = (x - this->Origin) * this->InverseSpacing;
    // Written so that NaN fails the test.
    if (!(t.x >= 0.0 && t.y >= 0.0 && t.z >= 0.0 && t.x <= this->Last.x && t.y <= this->Last.y &&
          t.z <= this->Last.z))
    {
      return false;
    }
    const std::int64_t i = std::min(static_cast<std::int64_t>(t.x), this->Dims[0] - 2);
    const std::int64_t j = std::min(static_cast<std::int64_t>(t.y), this->Dims[1] - 2);
    const std::int64_t k = std::min(static_cast<std::int64_t>(t.z), this->Dims[2] - 2);
    if (this->Field->IsExcluded(i + this->CellStride[1] * j + this->CellStride[2] * k))
    {
      return false;
    }
    if (this->Field->CellCentred)
    {
      this->Field->AtCell(i + this->CellStride[1] * j + this->CellStride[2] * k, e);
      return !IfAccepted || (e.Density > 0.0 && threshold < e.Density);
    }
    const double fx = t.x - static_cast<double>(i);
    const double fy = t.y - static_cast<double>(j);
    const double fz = t.z - static_cast<double>(k);
    std::int64_t ids[8];
    this->CornerIds(i, j, k, ids);
    double w[8];
    VoxelWeights(fx, fy, fz, w);
    if constexpr (IfAccepted)
    {
      return this->Field->InterpolateIf(ids, w, 8, threshold, e);
    }
    this->Field->Interpolate(ids, w, 8, e);
    return true;
  }

  /// Start loading the cache lines Evaluate(x) reads (its four rows of two vertices, in
  /// each array it interpolates). No effect on results.
  void Prefetch(const glm::dvec3& x) const
  {
    const glm::dvec3 t = (x - this->Origin) * this->InverseSpacing;
    if (!(t.x >= 0.0 && t.y >= 0.0 && t.z >= 0.0 && t.x <= this->Last.x && t.y <= this->Last.y &&
          t.z <= this->Last.z))
    {
      return;
    }
    const std::int64_t i = std::min(static_cast<std::int64_t>(t.x), this->Dims[0] - 2);
    const std::int64_t j = std::min(static_cast<std::int64_t>(t.y), this->Dims[1] - 2);
    const std::int64_t k = std::min(static_cast<std::int64_t>(t.z), this->Dims[2] - 2);
    this->PrefetchValues(i, j, k);
  }
  /// Start loading the four rows of two corners of cell (i, j, k) in each array an
  /// evaluation reads.
  void PrefetchValues(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    if (this->Field->ScalarInPlace)
    {
      const char* scalars = static_cast<const char*>(this->Field->ScalarInPlace);
      if (this->Field->RhoComputed) // rho from the scalars alone
      {
        this->PrefetchCell(i, j, k, scalars, this->Field->InPlaceWidth(), nullptr, 0);
        return;
      }
      this->PrefetchCell(i,
        j,
        k,
        reinterpret_cast<const char*>(this->Field->RhoData()),
        4,
        scalars,
        this->Field->InPlaceWidth());
      return;
    }
    const bool compact = !this->Field->Compact.empty();
    const bool interleaved = compact || !this->Field->Interleaved.empty();
    // `scalar` holds the pairs (8 or 16 bytes a vertex) or the scalars alone (8 bytes).
    const char* scalar =
      compact ? reinterpret_cast<const char*>(this->Field->Compact.data())
              : reinterpret_cast<const char*>(
                  interleaved ? this->Field->Interleaved.data() : this->Field->Scalar.data());
    const char* density = (interleaved || this->Field->Density.empty())
                            ? nullptr
                            : reinterpret_cast<const char*>(this->Field->Density.data());
    this->PrefetchCell(i, j, k, scalar, compact ? 8 : (interleaved ? 16 : 8), density, 8);
  }

  std::int64_t NumberOfCells() const { return this->CellStride[2] * (this->Dims[2] - 1); }

  /// Prefetch cell (i, j, k)'s vertices (or the cell) in array a (widthA bytes an item) and
  /// array b (widthB bytes; null: none): each of the cell's four rows of two vertices, its
  /// first and last bytes.
  void PrefetchCell(std::int64_t i,
    std::int64_t j,
    std::int64_t k,
    const char* a,
    std::int64_t widthA,
    const char* b,
    std::int64_t widthB) const
  {
    if (this->Field->CellCentred)
    {
      const std::int64_t cell = i + this->CellStride[1] * j + this->CellStride[2] * k;
      PrefetchLine(a + widthA * cell);
      if (b)
      {
        PrefetchLine(b + widthB * cell);
      }
      return;
    }
    const std::int64_t v = i + this->PointStride[1] * j + this->PointStride[2] * k;
    const std::int64_t rows[4] = { v,
      v + this->PointStride[1],
      v + this->PointStride[2],
      v + this->PointStride[1] + this->PointStride[2] };
    for (std::int64_t r : rows)
    {
      PrefetchLine(a + widthA * r);
      PrefetchLine(a + widthA * (r + 2) - 1);
      if (b)
      {
        PrefetchLine(b + widthB * r);
        PrefetchLine(b + widthB * (r + 2) - 1);
      }
    }
  }

  CellSummary Summarize(std::int64_t cell, Cursor&) const;
  /// Whether SummarizeRange applies: rho trilinear (pre-classified point data) and no cell
  /// left out.
  bool SummarizesRanges() const
  {
    return this->DrawsCellsByMass() && this->Field->Excluded.empty();
  }
  /// visit(c, Summarize(c)) for every cell c of [first, end) in order, the same summaries
  /// bit for bit (the bound the largest corner, the mass the volume times the corners' sum in
  /// vtkVoxel's order over 8), with the layout's reader dispatched once and the cells walked
  /// along their rows: each cell reads the four corners its left neighbour did not (no
  /// index arithmetic, half the loads). Only where SummarizesRanges().
  template<class Visit>
  void SummarizeRange(std::int64_t first, std::int64_t end, Visit&& visit) const
  {
    const double volume = this->Spacing.x * this->Spacing.y * this->Spacing.z;
    const std::int64_t sy = this->PointStride[1], sz = this->PointStride[2];
    const std::int64_t rowCells = this->CellStride[1];
    this->WithReaders(
      [&](auto rhoAt, auto)
      {
        std::int64_t c = first;
        while (c < end)
        {
          std::int64_t i, j, k;
          this->CellIndices(c, i, j, k);
          const std::int64_t rowEnd = std::min(end, c + (rowCells - i));
          std::size_t v = static_cast<std::size_t>(i + sy * j + sz * k);
          // The corners (0,0,0), (0,1,0), (0,0,1), (0,1,1) of the first cell; each step
          // along the row takes its right face as the next cell's left.
          double left[4] = { static_cast<double>(rhoAt(v)),
            static_cast<double>(rhoAt(v + sy)),
            static_cast<double>(rhoAt(v + sz)),
            static_cast<double>(rhoAt(v + sy + sz)) };
          for (; c < rowEnd; ++c, ++v)
          {
            const double right[4] = { static_cast<double>(rhoAt(v + 1)),
              static_cast<double>(rhoAt(v + 1 + sy)),
              static_cast<double>(rhoAt(v + 1 + sz)),
              static_cast<double>(rhoAt(v + 1 + sy + sz)) };
            const double corners[8] = {
              left[0], right[0], left[1], right[1], left[2], right[2], left[3], right[3]
            };
            CellSummary summary;
            summary.Volume = volume;
            double hi = 0.0;
            for (double r : corners)
            {
              hi = std::max(hi, r);
            }
            summary.Bound = hi;
            if (hi > 0.0)
            {
              double sum = 0.0;
              for (double r : corners)
              {
                sum += r;
              }
              summary.Mass = volume * sum / 8.0;
            }
            visit(c, summary);
            std::copy(right, right + 4, left);
          }
        }
        return true;
      });
  }
  glm::dvec3 UniformPointInCell(std::int64_t cell, RandomStream& rng, Cursor&) const
  {
    const glm::dvec3 corner = this->CellCorner(cell);
    return corner + this->Spacing * glm::dvec3(rng.Uniform(), rng.Uniform(), rng.Uniform());
  }
  /// The point of three uniform numbers in the cell (uniform in it; batched draws).
  glm::dvec3 PointInCell(std::int64_t cell, const double r[3]) const
  {
    return this->CellCorner(cell) + this->Spacing * glm::dvec3(r[0], r[1], r[2]);
  }
  void PrefetchCellGeometry(std::int64_t) const {} // the corner is arithmetic

  /// Whether rho is trilinear in each cell (pre-classified point data): then the
  /// independent draws pick a cell by its exact mass (CellMass) and a point in it from rho
  /// itself (PointInCellByDensity): nothing is rejected but a cell whose stored float mass
  /// exceeds its exact one (InCellByMass).
  bool DrawsCellsByMass() const { return this->Field->InterpolatesVertexDensity(); }
  /// The integral of the trilinear rho over the cell: its volume times the mean of its
  /// corners (0 for a cell left out).
  double CellMass(std::int64_t cell) const
  {
    if (this->Field->IsExcluded(cell))
    {
      return 0.0;
    }
    double c[8];
    this->CornerDensities(cell, c);
    return MassOfCorners(this->Spacing, c);
  }
  /// f(rhoAt, scalarAt) with the readers of the pre-classified layout (DrawsCellsByMass):
  /// the layout dispatched once for a loop of draws (InCellByMass).
  template<class F>
  decltype(auto) WithReaders(F&& f) const
  {
    return this->Field->WithPreClassifiedReaders(std::forward<F>(f));
  }
  /// For the independent draws by mass, the cell of indices ijk (PrefetchCellValues'),
  /// drawn with probability its stored mass
  /// (rounded up, SamplingTables::CellMassUp) over the total: it is kept when `excess` (the
  /// target's place in the cell's stored mass, uniform on [0, stored)) is below its exact
  /// mass relative to the tables (CellMass x scale), so that each cell is kept with
  /// probability exact / stored and cells come by their exact masses. Then into x its point
  /// from rho (PointInCellByDensity's, from r) and into e rho and the scalar there (Evaluate's
  /// weights and sums, interpolated in this cell without locating the point). False when the
  /// cell is not kept (at most 2^-23 of the draws). rhoAt and scalarAt are WithReaders'.
  template<class RhoAt, class ScalarAt>
  bool InCellByMass(const std::int64_t ijk[3],
    double excess,
    double scale,
    const double r[7],
    RhoAt rhoAt,
    ScalarAt scalarAt,
    glm::dvec3& x,
    Evaluation& e) const
  {
    const std::int64_t i = ijk[0], j = ijk[1], k = ijk[2];
    std::int64_t ids[8];
    this->CornerIds(i, j, k, ids);
    double c[8];
    for (int n = 0; n < 8; ++n)
    {
      c[n] = static_cast<double>(rhoAt(static_cast<std::size_t>(ids[n])));
    }
    if (!(excess < MassOfCorners(this->Spacing, c) * scale))
    {
      return false;
    }
    const glm::dvec3 corner = this->Origin + this->Spacing * glm::dvec3(static_cast<double>(i),
                                                               static_cast<double>(j),
                                                               static_cast<double>(k));
    const glm::dvec3 f = FractionsFromCorners(c, r);
    x = corner + this->Spacing * f;
    double w[8];
    VoxelWeights(f.x, f.y, f.z, w);
    DensityField::WeightedKnown(ids, w, c, 8, scalarAt, e); // Evaluate's sums, c from rhoAt
    return true;
  }
  /// EvaluateIf at fractions f of cell ijk, the cell given instead of located (the draws by
  /// blocks, Core/BlockSampler.h): rho's trilinear sum from its corners first, the scalar
  /// only when threshold < rho. Pre-classified point data with no cell left out
  /// (DrawsCellsByMass); rhoAt and scalarAt are WithReaders'.
  template<class RhoAt, class ScalarAt>
  bool EvaluateInCellIf(const std::int64_t ijk[3],
    const double f[3],
    double threshold,
    RhoAt rhoAt,
    ScalarAt scalarAt,
    Evaluation& e) const
  {
    std::int64_t ids[8];
    this->CornerIds(ijk[0], ijk[1], ijk[2], ids);
    double w[8];
    VoxelWeights(f[0], f[1], f[2], w);
    return DensityField::WeightedIf(ids, w, 8, threshold, rhoAt, scalarAt, e);
  }
  /// The indices of `cell` into ijk, for InCellByMass, and start loading what it reads
  /// there: the four rows of two corners in rho and the scalars (one array where they are
  /// stored in pairs). No effect on results.
  void PrefetchCellValues(std::int64_t cell, std::int64_t ijk[3]) const
  {
    this->CellIndices(cell, ijk[0], ijk[1], ijk[2]);
    this->PrefetchValues(ijk[0], ijk[1], ijk[2]);
  }
  /// The integral of the trilinear rho over a cell of this spacing with corner values c:
  /// its volume times their mean (CellMass's sums).
  static double MassOfCorners(const glm::dvec3& spacing, const double c[8])
  {
    return spacing.x * spacing.y * spacing.z *
           (((c[0] + c[1]) + (c[2] + c[3])) + ((c[4] + c[5]) + (c[6] + c[7]))) / 8.0;
  }

  /// CellMass(cells[c]) for c in [first, end), into masses (ids increasing, as in the
  /// sampling tables): runs of neighbouring cells along x step their indices instead of
  /// dividing, and the layout is dispatched once.
  template<class Ids>
  void CellMasses(const Ids& cells, std::size_t first, std::size_t end, double* masses) const
  {
    const std::int64_t sy = this->PointStride[1], sz = this->PointStride[2];
    this->WithReaders(
      [&](auto rhoAt, auto)
      {
        std::int64_t previous = -2, i = 0, j = 0, k = 0;
        for (std::size_t c = first; c < end; ++c)
        {
          const std::int64_t cell = cells[c];
          if (cell == previous + 1 && i + 1 < this->CellStride[1])
          {
            ++i;
          }
          else
          {
            this->CellIndices(cell, i, j, k);
          }
          previous = cell;
          if (this->Field->IsExcluded(cell))
          {
            masses[c - first] = 0.0;
            continue;
          }
          const std::size_t v = static_cast<std::size_t>(i + sy * j + sz * k);
          const std::size_t y = static_cast<std::size_t>(sy), z = static_cast<std::size_t>(sz);
          const double corners[8] = { static_cast<double>(rhoAt(v)),
            static_cast<double>(rhoAt(v + 1)),
            static_cast<double>(rhoAt(v + y)),
            static_cast<double>(rhoAt(v + 1 + y)),
            static_cast<double>(rhoAt(v + z)),
            static_cast<double>(rhoAt(v + 1 + z)),
            static_cast<double>(rhoAt(v + y + z)),
            static_cast<double>(rhoAt(v + 1 + y + z)) };
          masses[c - first] = MassOfCorners(this->Spacing, corners);
        }
        return true;
      });
  }
  /// The point of seven uniform numbers r drawn from the trilinear rho inside the cell
  /// (DrawsCellsByMass; FractionsFromCorners).
  glm::dvec3 PointInCellByDensity(std::int64_t cell, const double r[7]) const
  {
    double c[8]; // vtkVoxel's order: index = ix + 2 iy + 4 iz
    this->CornerDensities(cell, c);
    return this->CellCorner(cell) + this->Spacing * FractionsFromCorners(c, r);
  }
  /// The fractions along x, y, z of PointInCellByDensity's point, from the corners c and
  /// seven uniform numbers r. The trilinear rho is the mixture over the corners of
  /// rho_c x w_c, and each weight w_c (integral 1/8) is a product of one hat per axis: the
  /// corner with probability rho_c / the sum of the corners (r[0]), then per axis the
  /// larger of two uniform numbers (density 2t) where the corner's index is 1 along it, the
  /// smaller (density 2 (1 - t)) where it is 0. No square root, no division.
#if defined(__GNUC__)
  __attribute__((always_inline)) // inlined into the sweeps (see SweepSliceByMass)
#endif
  static glm::dvec3
  FractionsFromCorners(const double c[8], const double r[7])
  {
    const double total = ((c[0] + c[1]) + (c[2] + c[3])) + ((c[4] + c[5]) + (c[6] + c[7]));
    const double target = r[0] * total;
    // The first corner whose running sum passes the target (the sums never fall: that is
    // the number of sums at or below it), else the last non-zero one; without branches.
    double sum = 0.0;
    int below = 0, last = 0;
    for (int n = 0; n < 8; ++n)
    {
      sum += c[n];
      below += sum <= target ? 1 : 0;
      last = c[n] > 0.0 ? n : last;
    }
    const int corner = below < 8 ? below : last;
    glm::dvec3 f;
    for (int a = 0; a < 3; ++a)
    {
      const double p = r[1 + 2 * a], q = r[2 + 2 * a];
      // The larger or the smaller by a mask, not a branch: the corner is random, and GCC's
      // branch here was mispredicted half the time on each axis.
      const std::uint64_t take = 0 - static_cast<std::uint64_t>((corner >> a) & 1);
      std::uint64_t larger, smaller;
      const double hi = std::max(p, q), lo = std::min(p, q);
      std::memcpy(&larger, &hi, sizeof larger);
      std::memcpy(&smaller, &lo, sizeof smaller);
      const std::uint64_t chosen = (larger & take) | (smaller & ~take);
      std::memcpy(&f[a], &chosen, sizeof chosen);
    }
    return f;
  }

  /// Paper Rules 2 and 3 jump to "a voxel position with non-zero rho": the grid's
  /// vertices (or, for cell data, the cell centres).
  std::int64_t NumberOfSites() const;
  glm::dvec3 SitePosition(std::int64_t site) const;
  double SiteDensity(std::int64_t site) const
  {
    return this->Field->At(site);
  }

  /// The indices (i, j, k) of a cell id, by multiplying with the strides' reciprocals and
  /// correcting by one where the product rounds (exact for ids below 2^52): no 64-bit
  /// division, where the independent draws find a cell's indices several times a candidate.
  static std::int64_t Quotient(std::int64_t n, std::int64_t d, double inverse)
  {
    std::int64_t q = static_cast<std::int64_t>(static_cast<double>(n) * inverse);
    q -= q * d > n ? 1 : 0;
    q += (q + 1) * d <= n ? 1 : 0;
    return q;
  }
  /// Below 2^32 cells, by NarrowDivider's single multiplications (the same indices).
  void CellIndices(std::int64_t cell, std::int64_t& i, std::int64_t& j, std::int64_t& k) const
  {
    if (this->NarrowCells)
    {
      const std::uint64_t n = static_cast<std::uint64_t>(cell);
      const std::uint64_t row = this->RowDivider.Quotient(n);
      const std::uint64_t slab = this->SlabDivider.Quotient(row);
      i = static_cast<std::int64_t>(n - row * static_cast<std::uint64_t>(this->CellStride[1]));
      k = static_cast<std::int64_t>(slab);
      j = static_cast<std::int64_t>(row - slab * static_cast<std::uint64_t>(this->Dims[1] - 1));
      return;
    }
    const std::int64_t row = Quotient(cell, this->CellStride[1], this->InverseCellStride[0]);
    i = cell - row * this->CellStride[1];
    k = Quotient(row, this->Dims[1] - 1, this->InverseCellStride[1]);
    j = row - k * (this->Dims[1] - 1);
  }

private:
  glm::dvec3 CellCorner(std::int64_t cell) const;
  /// rho at the cell's corners, in vtkVoxel's order.
  void CornerDensities(std::int64_t cell, double c[8]) const
  {
    std::int64_t i, j, k;
    this->CellIndices(cell, i, j, k);
    this->CornerDensities(i, j, k, c);
  }
  /// The same for the cell of indices (i, j, k).
  void CornerDensities(std::int64_t i, std::int64_t j, std::int64_t k, double c[8]) const
  {
    std::int64_t ids[8];
    this->CornerIds(i, j, k, ids);
    this->CornerDensities(ids, c);
  }
  /// The same for the corners of ids (CornerIds').
  void CornerDensities(const std::int64_t ids[8], double c[8]) const
  {
    this->Field->WithValueReaders(
      [&](auto rhoAt, auto)
      {
        for (int n = 0; n < 8; ++n)
        {
          c[n] = static_cast<double>(rhoAt(static_cast<std::size_t>(ids[n])));
        }
        return true;
      },
      [&]
      {
        for (int n = 0; n < 8; ++n)
        {
          c[n] = this->Field->Density[static_cast<std::size_t>(ids[n])];
        }
        return true;
      });
  }
  /// The cell's vertices in vtkVoxel's order.
#if defined(__GNUC__)
  __attribute__((always_inline)) // inlined into the sweeps (see SweepSliceByMass)
#endif
  void
  CornerIds(std::int64_t i, std::int64_t j, std::int64_t k, std::int64_t ids[8]) const
  {
    const std::int64_t v = i + this->PointStride[1] * j + this->PointStride[2] * k;
    const std::int64_t sy = this->PointStride[1];
    const std::int64_t sz = this->PointStride[2];
    const std::int64_t corners[8] = {
      v, v + 1, v + sy, v + 1 + sy, v + sz, v + 1 + sz, v + sy + sz, v + 1 + sy + sz
    };
    std::copy(corners, corners + 8, ids);
  }

  std::int64_t Dims[3];
  std::int64_t PointStride[3];
  std::int64_t CellStride[3];
  double InverseCellStride[2]; ///< 1 / CellStride[1] and 1 / (Dims[1] - 1) (CellIndices)
  bool NarrowCells = false;    ///< fewer than 2^32 cells: CellIndices by the dividers
  NarrowDivider RowDivider;    ///< by CellStride[1]
  NarrowDivider SlabDivider;   ///< by Dims[1] - 1
  glm::dvec3 Origin;
  glm::dvec3 Spacing;
  glm::dvec3 InverseSpacing;
  glm::dvec3 Last;
  const DensityField* Field;
};

} // namespace metropolis

#endif
