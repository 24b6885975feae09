// The density rho(x) >= 0 that the chain samples, as plain data shared by
// every grid type: values at the grid's vertices (or cells) and how to turn
// them into rho (paper section 2.1).
#ifndef DensityField_h
#define DensityField_h

#include "LargeAllocation.h"
#include "TransferFunction.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace metropolis
{

/// A vector for the per-vertex and per-cell arrays (huge pages when large).
template<class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

enum class Classification
{
  /// The paper's order: transfer function at the vertices, then the cell's interpolation.
  Pre,
  /// Interpolate the scalar, then apply the transfer function (not the paper's).
  Post
};

/// rho and the interpolated input scalar at one position.
struct Evaluation
{
  double Density = 0.0;
  double Scalar = 0.0;
};

/// What the sampling tables need to know about one cell.
struct CellSummary
{
  double Volume = 0.0;          ///< volume of the region the cell's uniform draw covers
  double Bound = 0.0;           ///< an upper bound of rho over the cell (0: rho vanishes there)
  double Mass = 0.0;            ///< the integral of rho over the cell
  bool ThreeDimensional = true; ///< false: not a volume cell, skipped without a warning
};

struct DensityField
{
  bool CellCentred = false;
  Classification Mode = Classification::Pre;
  /// rho at each vertex (pre-classification) or cell (cell data); empty for post-classified point
  /// data.
  LargeVector<double> Density;
  /// The input scalar at each vertex or cell.
  LargeVector<double> Scalar;
  TransferFunction Function;
  /// Cells left out of the density (rho = 0 there, never sampled): ghost cells of a
  /// distributed piece, which another rank owns. Empty: none.
  LargeVector<unsigned char> Excluded;
  bool IsExcluded(std::int64_t cell) const
  {
    return !this->Excluded.empty() && this->Excluded[static_cast<std::size_t>(cell)] != 0;
  }

  /// Evaluate from interpolation weights over the listed vertices.
  template<typename Id>
  void Interpolate(const Id* ids, const double* weights, int n, Evaluation& e) const
  {
    double s = 0.0;
    for (int i = 0; i < n; ++i)
    {
      s += weights[i] * this->Scalar[ids[i]];
    }
    e.Scalar = s;
    if (this->Mode == Classification::Post)
    {
      e.Density = this->Function(s);
      return;
    }
    double rho = 0.0;
    for (int i = 0; i < n; ++i)
    {
      rho += weights[i] * this->Density[ids[i]];
    }
    // Weights of a point on a face may stray below zero by rounding.
    e.Density = rho > 0.0 ? rho : 0.0;
  }

  void AtCell(std::int64_t cell, Evaluation& e) const
  {
    e.Scalar = this->Scalar[cell];
    e.Density = this->Density[cell];
  }

  /// rho at a vertex (point data) or in a cell (cell data).
  double At(std::int64_t id) const
  {
    return (this->Mode == Classification::Post && !this->CellCentred)
             ? this->Function(this->Scalar[id])
             : this->Density[id];
  }

  /// Upper bound of rho over a cell with these vertices. The cells' interpolation
  /// weights are convex, so rho stays within the vertex values (pre) and the scalar
  /// within the vertex scalars (post).
  template<typename Id>
  double Bound(const Id* ids, int n) const
  {
    if (this->Mode == Classification::Post)
    {
      double lo = this->Scalar[ids[0]];
      double hi = lo;
      for (int i = 1; i < n; ++i)
      {
        lo = std::min(lo, this->Scalar[ids[i]]);
        hi = std::max(hi, this->Scalar[ids[i]]);
      }
      return this->Function.Maximum(lo, hi);
    }
    double hi = 0.0;
    for (int i = 0; i < n; ++i)
    {
      hi = std::max(hi, this->Density[ids[i]]);
    }
    return hi;
  }
};

} // namespace metropolis

#endif
