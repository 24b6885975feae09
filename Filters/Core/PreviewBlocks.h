// The preview's blocks (vtkMetropolisPointSampler::PreviewPoints): the bounds of rho on
// blocks of a large image's cells from one pass over its scalars read in place, and the
// candidates' rho from their corners' scalars through the transfer function, for the exact
// draws of BlockSampler.h (DrawFromBlocks) before any set-up exists.
//  - BuildPreviewBlocks: the least and largest scalar of each block; the transfer
//    function's supremum over that range (TransferFunction::Maximum) bounds rho on the
//    block, since pre-classified rho there interpolates the function's values at the
//    block's vertices. Blocks of 8^3 cells, larger on large volumes (PreviewBlockEdge).
//  - PreviewCorners / PreviewEvaluate: rho at a candidate (no stored rho).
// The preview's error is statistical and known (Docs/Sampler.md, Preview).
#ifndef MetropolisPreviewBlocks_h
#define MetropolisPreviewBlocks_h

#include "BlockSampler.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace metropolis
{

/// The most blocks the preview makes (PreviewBlockEdge): its tables (bounds, weights and
/// the alias table's 24 bytes a block) stay under 10 MB, where 8^3-cell blocks of a 1024^3
/// volume would take 2M blocks and 80 MB of fresh memory, whose page faults cost more than
/// the looser bounds of larger blocks (Docs/PERFORMANCE.md, issue 28, stop 42).
constexpr std::size_t PreviewMaximumBlocks = std::size_t(1) << 18;
/// The largest block edge the preview takes.
constexpr std::int64_t PreviewLargestEdge = 64;

/// lo[i], hi[i] widened to take row[i], for i < n (elementwise; written so that NaN changes
/// neither).
template<class T>
void FoldRow(const T* row, std::int64_t n, T* lo, T* hi)
{
  for (std::int64_t i = 0; i < n; ++i)
  {
    const T v = row[i];
    lo[i] = v < lo[i] ? v : lo[i];
    hi[i] = v > hi[i] ? v : hi[i];
  }
}

/// The preview's block edge on g: BlockCells, doubled (up to PreviewLargestEdge) while there
/// would be more than PreviewMaximumBlocks blocks. 8 up to 513^3 vertices, 16 up to 1025^3.
inline std::int64_t PreviewBlockEdge(const BlockGrid& g)
{
  std::int64_t edge = BlockCells;
  auto blocks = [&g](std::int64_t e)
  {
    double n = 1.0;
    for (int a = 0; a < 3; ++a)
    {
      n *= g.Dims[a] < 2 ? 0.0 : static_cast<double>(BlocksAlong(g.Dims[a], e));
    }
    return n;
  };
  while (edge < PreviewLargestEdge && blocks(edge) > static_cast<double>(PreviewMaximumBlocks))
  {
    edge *= 2;
  }
  return edge;
}

namespace detail
{
/// The least and largest scalar at each x of a group of block rows (PreviewRanges of
/// `rows` rows of nx values), reset to the empty range.
template<class T>
struct PreviewRanges
{
  PreviewRanges(std::int64_t rows, std::int64_t nx)
    : Lo(static_cast<std::size_t>(rows * nx))
    , Hi(Lo.size())
    , Nx(nx)
  {
  }
  void Reset(std::int64_t rows)
  {
    std::fill(this->Lo.begin(), this->Lo.begin() + rows * this->Nx, Highest());
    std::fill(this->Hi.begin(), this->Hi.begin() + rows * this->Nx, Lowest());
  }
  T* LoOf(std::int64_t row) { return this->Lo.data() + row * this->Nx; }
  T* HiOf(std::int64_t row) { return this->Hi.data() + row * this->Nx; }
  static T Highest()
  {
    return std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity()
                                                : std::numeric_limits<T>::max();
  }
  static T Lowest()
  {
    return std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                                : std::numeric_limits<T>::lowest();
  }
  std::vector<T> Lo, Hi;
  std::int64_t Nx;
};

/// One task of BuildPreviewBlocks: the block rows by0 .. by1 - 1 of layer bz. Its planes
/// are read one after the other, each plane's rows of the group in memory order
/// (contiguous), and each row is folded into the one or two block rows that hold it.
template<class T>
void FoldPreviewTask(const T* s,
  const BlockGrid& g,
  std::int64_t edge,
  std::int64_t bz,
  std::int64_t by0,
  std::int64_t by1,
  PreviewRanges<T>& ranges)
{
  const std::int64_t nx = g.Dims[0], ny = g.Dims[1], nz = g.Dims[2];
  ranges.Reset(by1 - by0);
  const std::int64_t k0 = bz * edge, k1 = std::min(k0 + edge, nz - 1);
  const std::int64_t j0 = by0 * edge, j1 = std::min(by1 * edge, ny - 1);
  for (std::int64_t k = k0; k <= k1; ++k)
  {
    for (std::int64_t j = j0; j <= j1; ++j)
    {
      // Vertex row j is in block rows j / edge and, on a boundary, the one before.
      const T* row = s + nx * (j + ny * k);
      const std::int64_t by = j / edge;
      if (by < by1)
      {
        FoldRow(row, nx, ranges.LoOf(by - by0), ranges.HiOf(by - by0));
      }
      if (j % edge == 0 && by > by0)
      {
        FoldRow(row, nx, ranges.LoOf(by - 1 - by0), ranges.HiOf(by - 1 - by0));
      }
    }
  }
}

/// The bounds and weights of block row (., by, bz) from its ranges at each x: each block's
/// range over its columns, the function's supremum there.
template<class T>
void BoundPreviewRow(const BlockGrid& g,
  const TransferFunction& f,
  std::int64_t by,
  std::int64_t bz,
  const T* rowLo,
  const T* rowHi,
  SamplingBlocks& blocks,
  double* weights)
{
  const std::int64_t nx = g.Dims[0], edge = blocks.Edge;
  const BlockRow row = RowOf(g, blocks, by + blocks.Count[1] * bz);
  const double cellVolume = g.Spacing.x * g.Spacing.y * g.Spacing.z;
  const double volumeRow = cellVolume * static_cast<double>((row.J1 - row.J0) * (row.K1 - row.K0));
  for (std::int64_t bx = 0; bx < blocks.Count[0]; ++bx)
  {
    const std::int64_t i0 = bx * edge;
    const std::int64_t i1 = std::min(i0 + edge, nx - 1);
    double a = static_cast<double>(rowLo[i0]), b = static_cast<double>(rowHi[i0]);
    for (std::int64_t i = i0 + 1; i <= i1; ++i)
    {
      a = std::min(a, static_cast<double>(rowLo[i]));
      b = std::max(b, static_cast<double>(rowHi[i]));
    }
    const std::size_t block =
      static_cast<std::size_t>(bx + blocks.Count[0] * (by + blocks.Count[1] * bz));
    const double bound = a <= b ? f.Maximum(a, b) : 0.0; // a > b: no finite scalar
    blocks.Bound[block] = bound > 0.0 ? bound : 0.0;
    weights[block] = blocks.Bound[block] * volumeRow * static_cast<double>(i1 - i0);
  }
}
} // namespace detail

/// The blocks of edge^3 of g's cells (PreviewBlockEdge; any edge >= 1 draws exactly) with
/// rho's bound on each, from the scalars s (vertex i + nx (j + ny k)), on `threads`
/// threads. A non-finite scalar counts as rho 0 at its vertex (as in the set-up): NaN takes
/// no part in the range, and an infinite scalar only widens it (a looser bound, never a
/// wrong one).
template<class T>
SamplingBlocks BuildPreviewBlocks(const T* s,
  const BlockGrid& g,
  const TransferFunction& f,
  int threads,
  std::int64_t edge)
{
  SamplingBlocks blocks;
  const std::size_t total = detail::StartBlocks(g, edge, blocks);
  if (total == 0)
  {
    return blocks;
  }
  const std::int64_t nx = g.Dims[0];
  double* weights = blocks.Table.WeightsFor(total); // every block written by its task
  // A task is a layer of blocks and a group of its block rows (ForEachBlockTask): the
  // scalars stream through once (the planes and rows on a boundary twice), where a block
  // row at a time would read 17 short pieces of 17 planes.
  detail::ForEachBlockTask(
    blocks,
    2 * nx * static_cast<std::int64_t>(sizeof(T)),
    threads,
    [nx](std::int64_t group) { return detail::PreviewRanges<T>(group, nx); },
    [&](std::int64_t bz, std::int64_t by0, std::int64_t by1, detail::PreviewRanges<T>& ranges)
    {
      detail::FoldPreviewTask(s, g, edge, bz, by0, by1, ranges);
      for (std::int64_t by = by0; by < by1; ++by)
      {
        detail::BoundPreviewRow(
          g, f, by, bz, ranges.LoOf(by - by0), ranges.HiOf(by - by0), blocks, weights);
      }
    });
  detail::FinishBlocks(blocks);
  return blocks;
}

/// rho and the scalar at fractions (fx, fy, fz) of cell (i, j, k) of g: the trilinear
/// interpolation of the transfer function's values at its corners (a non-finite scalar
/// gives rho 0 and scalar 0 at its vertex, as the set-up's layouts do).
template<class T>
Evaluation PreviewEvaluate(const T* s,
  const BlockGrid& g,
  const TransferFunction& f,
  const std::int64_t cell[3],
  const double fraction[3])
{
  const std::int64_t nx = g.Dims[0], sy = nx, sz = nx * g.Dims[1];
  const std::int64_t v = cell[0] + sy * cell[1] + sz * cell[2];
  const std::int64_t ids[8] = {
    v, v + 1, v + sy, v + 1 + sy, v + sz, v + 1 + sz, v + sy + sz, v + 1 + sy + sz
  };
  double w[8];
  VoxelWeights(fraction[0], fraction[1], fraction[2], w);
  Evaluation e;
  double rho = 0.0, scalar = 0.0;
  for (int n = 0; n < 8; ++n)
  {
    const double value = static_cast<double>(s[ids[n]]);
    if (std::isfinite(value))
    {
      rho += w[n] * f(value);
      scalar += w[n] * value;
    }
  }
  e.Density = rho > 0.0 ? rho : 0.0;
  e.Scalar = scalar;
  return e;
}

/// The preview's candidates: rho and the scalar from the eight corners' scalars s through
/// the transfer function f (PreviewEvaluate).
template<class T>
struct PreviewCorners
{
  const T* S;
  const BlockGrid& G;
  const TransferFunction& F;
  /// Start loading cell's eight corners.
  void Prefetch(const std::int64_t cell[3]) const
  {
    const std::int64_t sy = this->G.Dims[0], sz = this->G.Dims[0] * this->G.Dims[1];
    const T* corner = this->S + cell[0] + sy * cell[1] + sz * cell[2];
    PrefetchLine(corner);
    PrefetchLine(corner + 1);
    PrefetchLine(corner + sy);
    PrefetchLine(corner + sy + 1);
    PrefetchLine(corner + sz);
    PrefetchLine(corner + sz + 1);
    PrefetchLine(corner + sz + sy);
    PrefetchLine(corner + sz + sy + 1);
  }
  /// Whether the candidate at fraction of cell is accepted (threshold < rho), with rho and
  /// the scalar there in e.
  bool Accept(const std::int64_t cell[3],
    const double fraction[3],
    double threshold,
    Evaluation& e) const
  {
    e = PreviewEvaluate(this->S, this->G, this->F, cell, fraction);
    return threshold < e.Density;
  }
};

} // namespace metropolis

#endif
