// Exact independent draws from a large image volume's rho by blocks of cells, without any
// per-cell table: the preview (a few points before the set-up exists) and the full run's
// independent draws on large images (vtkMetropolisPointSampler::BlockDrawMinimumVertices).
//
// The cells are grouped in blocks of Edge^3 (BlockCells; the preview's blocks are larger on
// large volumes, PreviewBlockEdge). Each block has a bound of rho on it; a
// candidate is a block drawn with probability bound x volume (an alias table), a point
// uniform in it, accepted with probability rho / bound. Accepted points are exact
// independent draws from rho, whatever the bounds (as long as they bound): the bounds
// only set the acceptance. Two sources of bounds and rho:
//  - the preview (PreviewBlocks.h: BuildPreviewBlocks, PreviewCorners): the least and
//    largest scalar of each block, read in place, bound rho through the transfer function's
//    supremum; rho at a candidate comes from its eight corners' scalars (no stored rho);
//  - the full run (BuildRhoBlocks): rho's floats at the vertices (port 1's Density) give
//    each block's largest vertex value (rho is trilinear in a cell, so it is largest at a
//    corner: the tightest bound) and its exact mass in the same pass; the candidates are
//    evaluated by the density itself (RegularGridDensity::EvaluateInCellIf).
// The preview's error is statistical and known (the pixel counts' Poisson-like noise;
// Docs/Sampler.md, Preview); its candidates' acceptance gives an unbiased estimate of the
// total mass (the X-ray picture's scale) with its standard error.
#ifndef MetropolisBlockSampler_h
#define MetropolisBlockSampler_h

#include "AliasTable.h"
#include "DensityField.h"
#include "MetropolisRandom.h"
#include "PairBits.h"
#include "PrefetchLine.h"
#include "RegularGridDensity.h"
#include "SupportBricks.h"
#include "Threads.h"
#include "TransferFunction.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace metropolis
{

/// Cells along each edge of a block (the full run's blocks, and the preview's smallest).
constexpr std::int64_t BlockCells = 8;
/// Candidates in one chunk of the draws: each chunk has its own stream, and the
/// accepted points are taken in chunk order, so the output depends on neither the thread
/// count nor how far past the last needed chunk the threads ran.
constexpr std::uint64_t BlockChunk = 16384;

/// An axis-aligned grid of point scalars: dims vertices, the first at origin.
struct BlockGrid
{
  std::int64_t Dims[3] = { 0, 0, 0 };
  glm::dvec3 Origin{ 0.0 };
  glm::dvec3 Spacing{ 1.0 };
  /// The grid of an image's point counts, first point and spacing.
  static BlockGrid Of(const int dims[3], const double origin[3], const double spacing[3])
  {
    BlockGrid g;
    for (int a = 0; a < 3; ++a)
    {
      g.Dims[a] = dims[a];
      g.Origin[a] = origin[a];
      g.Spacing[a] = spacing[a];
    }
    return g;
  }
};

/// The blocks' bounds of rho and the table that draws a block by bound x volume.
struct SamplingBlocks
{
  std::int64_t Edge = BlockCells;      ///< cells along each edge of a block
  std::int64_t Count[3] = { 0, 0, 0 }; ///< blocks along each axis
  LargeVector<double> Bound;           ///< per block (x fastest): rho <= Bound there
  AliasTable Table;                    ///< over the blocks, weights Bound x volume
  double Weight = 0.0;                 ///< the sum of those weights (world units)
  /// The exact integral of rho (BuildRhoBlocks: the sum of the blocks' cell masses); the
  /// preview's blocks have none (-1: it is estimated from the acceptance).
  double Mass = -1.0;
  /// False when no block has a positive bound (rho is zero everywhere, or the blocks'
  /// weights are not finite).
  bool Ok() const { return !this->Table.Empty(); }
  /// Block b's first cell and its cells along each axis.
  void Cells(const BlockGrid& g, std::size_t b, std::int64_t first[3], std::int64_t n[3]) const
  {
    const std::int64_t bx = static_cast<std::int64_t>(b) % this->Count[0];
    const std::int64_t rest = static_cast<std::int64_t>(b) / this->Count[0];
    const std::int64_t index[3] = { bx, rest % this->Count[1], rest / this->Count[1] };
    for (int a = 0; a < 3; ++a)
    {
      first[a] = index[a] * this->Edge;
      n[a] = std::min(this->Edge, g.Dims[a] - 1 - first[a]);
    }
  }
};

/// Blocks of edge cells along an axis of `vertices` vertices (at least 2).
constexpr std::int64_t BlocksAlong(std::int64_t vertices, std::int64_t edge)
{
  return (vertices - 2) / edge + 1;
}

namespace detail
{
/// The vertex rows j0..j1 of the planes k0..k1 that a row of blocks (., by, bz) spans.
struct BlockRow
{
  std::int64_t J0, J1, K0, K1;
};

/// blocks.Edge, blocks.Count for g and blocks.Bound (sized, not written: the passes write
/// every block's, so its pages are first touched there, on all threads, as are the table's
/// weights, blocks.Table.WeightsFor), and how many blocks there are: 0 when an axis has
/// fewer than two vertices (no cells).
inline std::size_t StartBlocks(const BlockGrid& g, std::int64_t edge, SamplingBlocks& blocks)
{
  blocks.Edge = edge;
  for (int a = 0; a < 3; ++a)
  {
    if (g.Dims[a] < 2)
    {
      return 0;
    }
    blocks.Count[a] = BlocksAlong(g.Dims[a], edge);
  }
  const std::size_t total =
    static_cast<std::size_t>(blocks.Count[0] * blocks.Count[1] * blocks.Count[2]);
  blocks.Bound = LargeVector<double>(total);
  return total;
}

/// Row r (= by + Count[1] bz) of blocks.
inline BlockRow RowOf(const BlockGrid& g, const SamplingBlocks& blocks, std::int64_t r)
{
  const std::int64_t by = r % blocks.Count[1], bz = r / blocks.Count[1];
  BlockRow row;
  row.J0 = by * blocks.Edge;
  row.K0 = bz * blocks.Edge;
  row.J1 = std::min(row.J0 + blocks.Edge, g.Dims[1] - 1);
  row.K1 = std::min(row.K0 + blocks.Edge, g.Dims[2] - 1);
  return row;
}

/// The blocks' alias table from their weights (bound x volume), written into
/// blocks.Table.WeightsFor, and their sum; `scratch` (a double a block, or
/// nullptr) is the table's stacks (AliasTable::BuildInPlace).
inline void FinishBlocks(SamplingBlocks& blocks, double* scratch = nullptr)
{
  if (blocks.Table.BuildInPlace(scratch))
  {
    blocks.Weight = blocks.Table.TotalWeight();
  }
}

} // namespace detail

namespace detail
{
/// Per x index, over the vertex rows of each of a group of rows of blocks: rho's largest
/// value, and its sum with each vertex counted once per cell of the row's blocks in y and z
/// sharing it (Fold); with Words > 0 also every vertex row's RowPairBits, row (j, k) of the
/// group's row q at Words x ((j - J0) + (BlockCells + 1) (k - K0)) of PairsOf(q).
struct RhoColumns
{
  RhoColumns(std::int64_t rows, std::int64_t nx, std::int64_t words)
    : Max(static_cast<std::size_t>(rows * nx))
    , Sum(Max.size())
    , Row(static_cast<std::size_t>(nx))
    , Pairs(static_cast<std::size_t>(rows * (BlockCells + 1) * (BlockCells + 1) * words))
    , Nx(nx)
    , Words(words)
  {
  }
  void Reset(std::int64_t rows)
  {
    std::fill(this->Max.begin(), this->Max.begin() + rows * this->Nx, 0.0f);
    std::fill(this->Sum.begin(), this->Sum.begin() + rows * this->Nx, 0.0);
  }
  float* MaxOf(std::int64_t q) { return this->Max.data() + q * this->Nx; }
  double* SumOf(std::int64_t q) { return this->Sum.data() + q * this->Nx; }
  std::uint64_t* PairsOf(std::int64_t q)
  {
    return this->Pairs.data() + q * (BlockCells + 1) * (BlockCells + 1) * this->Words;
  }
  std::vector<float> Max;
  std::vector<double> Sum;
  std::vector<float> Row; ///< scratch for a computed row
  std::vector<std::uint64_t> Pairs;
  std::int64_t Nx, Words;
};

/// The tasks of a pass over the blocks' scalars in memory order, on `threads` threads: a
/// task is a layer of blocks (bz) and a group of its consecutive block rows (by0 .. by1 - 1)
/// whose scratch (rowBytes a block row) fits in about 256 KiB; task(bz, by0, by1, scratch)
/// with each thread's scratch from make(group).
template<class MakeScratch, class Task>
void ForEachBlockTask(const SamplingBlocks& blocks,
  std::int64_t rowBytes,
  int threads,
  MakeScratch&& make,
  Task&& task)
{
  constexpr std::int64_t ScratchBytes = std::int64_t(256) << 10;
  const std::int64_t group = std::max<std::int64_t>(
    1, std::min<std::int64_t>(ScratchBytes / std::max<std::int64_t>(rowBytes, 1), blocks.Count[1]));
  const std::int64_t groups = (blocks.Count[1] + group - 1) / group;
  const std::int64_t tasks = groups * blocks.Count[2];
#pragma omp parallel num_threads(ResolveThreads(threads))
  {
    auto scratch = make(group);
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t t = 0; t < tasks; ++t)
    {
      const std::int64_t bz = t / groups, by0 = (t % groups) * group;
      task(bz, by0, std::min(by0 + group, blocks.Count[1]), scratch); // by1: past the last
    }
  }
}

/// Vertex row (j, k)'s values v into the group's row q (block row `row`): its largest
/// values and weighted sums (FoldRhoRow), and its pair bits (a copy of `pairs` when given,
/// else computed; returns where they are).
inline const std::uint64_t* FoldIntoRow(RhoColumns& columns,
  std::int64_t q,
  const BlockRow& row,
  std::int64_t j,
  std::int64_t k,
  const float* v,
  const std::uint64_t* pairs)
{
  const double wz = (k == row.K0 || k == row.K1) ? 1.0 : 2.0;
  const double w = wz * ((j == row.J0 || j == row.J1) ? 1.0 : 2.0);
  FoldRhoRow(v, columns.Nx, w, columns.MaxOf(q), columns.SumOf(q));
  if (columns.Words == 0)
  {
    return nullptr;
  }
  std::uint64_t* into =
    columns.PairsOf(q) + columns.Words * ((j - row.J0) + (BlockCells + 1) * (k - row.K0));
  if (pairs)
  {
    std::copy(pairs, pairs + columns.Words, into);
  }
  else
  {
    RowPairBits(v, columns.Nx, into);
  }
  return into;
}

/// One task of BuildRhoBlocksOfRows: the rows of blocks by0 .. by1 - 1 of layer bz, read
/// plane after plane, each plane's vertex rows of the group in memory order: each vertex
/// row is taken once (rowAt) and folded into the one or two block rows that hold it, each
/// block row's rows in the order (k, then j) of one block row at a time.
template<class RowAt>
void FoldBlockTask(RowAt&& rowAt,
  const BlockGrid& g,
  const SamplingBlocks& blocks,
  std::int64_t bz,
  std::int64_t by0,
  std::int64_t by1,
  RhoColumns& columns)
{
  columns.Reset(by1 - by0);
  const BlockRow first = RowOf(g, blocks, by0 + blocks.Count[1] * bz);
  const std::int64_t j1 = std::min(by1 * BlockCells, g.Dims[1] - 1);
  for (std::int64_t k = first.K0; k <= first.K1; ++k)
  {
    for (std::int64_t j = first.J0; j <= j1; ++j)
    {
      const float* v = rowAt(j, k, columns.Row.data());
      const std::int64_t by = j / BlockCells;
      const std::uint64_t* pairs = nullptr;
      if (by < by1)
      {
        pairs = FoldIntoRow(
          columns, by - by0, RowOf(g, blocks, by + blocks.Count[1] * bz), j, k, v, nullptr);
      }
      if (j % BlockCells == 0 && by > by0) // on the boundary with the block row before
      {
        FoldIntoRow(
          columns, by - 1 - by0, RowOf(g, blocks, by - 1 + blocks.Count[1] * bz), j, k, v, pairs);
      }
    }
  }
}
/// The bounds, weights and masses of block row r from its columns' largest values `max`
/// and weighted sums `sum` (RhoColumns): each block's largest vertex value over its
/// columns, and its mass, the columns' sums (the ends once, the interior twice) x cell
/// volume / 8.
inline void BoundRhoRow(const BlockGrid& g,
  std::int64_t r,
  const float* max,
  const double* sum,
  SamplingBlocks& blocks,
  double* weights,
  double* masses)
{
  const std::int64_t nx = g.Dims[0];
  const BlockRow row = RowOf(g, blocks, r);
  const double cellVolume = g.Spacing.x * g.Spacing.y * g.Spacing.z;
  const double volumeRow = cellVolume * static_cast<double>((row.J1 - row.J0) * (row.K1 - row.K0));
  for (std::int64_t bx = 0; bx < blocks.Count[0]; ++bx)
  {
    const std::int64_t i0 = bx * BlockCells;
    const std::int64_t i1 = std::min(i0 + BlockCells, nx - 1);
    float bound = max[i0];
    double blockSum = sum[i0] + sum[i1];
    for (std::int64_t i = i0 + 1; i < i1; ++i)
    {
      bound = std::max(bound, max[i]);
      blockSum += 2.0 * sum[i];
    }
    bound = std::max(bound, max[i1]);
    const std::size_t block = static_cast<std::size_t>(bx + blocks.Count[0] * r);
    const double blockVolume = volumeRow * static_cast<double>(i1 - i0);
    blocks.Bound[block] = static_cast<double>(bound);
    weights[block] = blocks.Bound[block] * blockVolume;
    masses[block] = blockSum * cellVolume / 8.0;
  }
}
} // namespace detail

/// The blocks of g's cells from rho's values at the vertices (rho[i + nx (j + ny k)], finite
/// and >= 0, as pre-classification writes them; rho trilinear in each cell), on `threads`
/// threads: each block's bound is its largest vertex value, and its mass the exact
/// integral of rho over its cells, the sum over its vertices of rho x (cells of the block
/// sharing the vertex) x cell volume / 8 (each cell's mass is its volume times the mean of
/// its corners). Mass is the blocks' masses summed in block order. rowAt(j, k, scratch)
/// gives vertex row (j, k)'s values, a pointer to them or to scratch (nx floats) filled
/// with them; it is called once for each row of each layer of blocks (the planes between
/// two layers twice), from `threads` threads. With `support`, also the cells where rho > 0
/// somewhere, from the same floats (their vertex rows' RowPairBits, SupportBricks::AddRow).
template<class RowAt>
SamplingBlocks BuildRhoBlocksOfRows(RowAt&& rowAt,
  const BlockGrid& g,
  int threads,
  SupportBricks* support = nullptr)
{
  SamplingBlocks blocks;
  const std::size_t total = detail::StartBlocks(g, BlockCells, blocks);
  if (total == 0)
  {
    return blocks;
  }
  const std::int64_t nx = g.Dims[0];
  const std::int64_t words = support ? (nx + 63) / 64 : 0;
  if (support)
  {
    const std::int64_t cells[3] = { g.Dims[0] - 1, g.Dims[1] - 1, g.Dims[2] - 1 };
    support->Start(cells, blocks.Count);
  }
  // Every block's weight and mass written by its task: the weights into the table's own
  // storage, the masses into a buffer that then holds the table's stacks.
  double* weights = blocks.Table.WeightsFor(total);
  LargeVector<double> masses(total);
  // FoldBlockTask's tasks: the scalars stream through once, the planes between layers
  // twice, where a block row at a time would take each of 9 short pieces of 9 planes and
  // the rows between block rows twice.
  const std::int64_t rowBytes = nx * 12 + (BlockCells + 1) * (BlockCells + 1) * words * 8;
  detail::ForEachBlockTask(
    blocks,
    rowBytes,
    threads,
    [nx, words](std::int64_t group) { return detail::RhoColumns(group, nx, words); },
    [&](std::int64_t bz, std::int64_t by0, std::int64_t by1, detail::RhoColumns& columns)
    {
      detail::FoldBlockTask(rowAt, g, blocks, bz, by0, by1, columns);
      for (std::int64_t by = by0; by < by1; ++by)
      {
        const std::int64_t r = by + blocks.Count[1] * bz;
        detail::BoundRhoRow(
          g, r, columns.MaxOf(by - by0), columns.SumOf(by - by0), blocks, weights, masses.data());
        if (support)
        {
          support->AddRow(
            r, columns.PairsOf(by - by0), words, blocks.Bound.data() + r * blocks.Count[0]);
        }
      }
    });
  double mass = 0.0;
  for (double m : masses)
  {
    mass += m;
  }
  blocks.Mass = mass;
  detail::FinishBlocks(blocks, masses.data());
  return blocks;
}

/// BuildRhoBlocksOfRows from rho's stored floats at the vertices (rho[i + nx (j + ny k)]).
inline SamplingBlocks BuildRhoBlocks(const float* rho, const BlockGrid& g, int threads)
{
  const std::int64_t nx = g.Dims[0], ny = g.Dims[1];
  return BuildRhoBlocksOfRows([rho, nx, ny](std::int64_t j, std::int64_t k, float*)
    { return rho + nx * (j + ny * k); },
    g,
    threads);
}

/// BuildRhoBlocksOfRows from the scalars s at the vertices, rho = f(s) rounded to float
/// computed row by row (DensityField's Computed layout: the same floats, so the same
/// blocks bit for bit). With `checked`, what the same pass found over every vertex, as
/// DensityField::ClassifyInto<true, false> finds it (so the set-up evaluates the transfer
/// function once a vertex, not twice): rho's least and largest float, the scalars' finite
/// least and largest, and counts of non-finite scalars and of non-zero rho outside a normal
/// float's range that are 0 exactly when there are none (a vertex on a boundary between
/// block rows is counted again). Blocks built from non-finite scalars or such rho are not
/// the field's: the caller discards them.
template<class T>
SamplingBlocks BuildComputedRhoBlocks(const T* s,
  const TransferFunction& f,
  const BlockGrid& g,
  int threads,
  SupportBricks* support = nullptr,
  DensityField::ClassifiedPass* checked = nullptr)
{
  const std::int64_t nx = g.Dims[0], ny = g.Dims[1];
  // Each thread's figures, merged after the pass.
  std::vector<ThreadPass> parts(static_cast<std::size_t>(ResolveThreads(threads)));
  SamplingBlocks blocks = BuildRhoBlocksOfRows(
    [s, &f, nx, ny, &parts](std::int64_t j, std::int64_t k, float* row)
    {
      // DensityField::RhoOf's floats
      ClassifyRow<true>(f,
        s + nx * (j + ny * k),
        nx,
        row,
        parts[static_cast<std::size_t>(omp_get_thread_num())].Pass);
      return static_cast<const float*>(row);
    },
    g,
    threads,
    support);
  if (checked)
  {
    *checked = DensityField::ClassifiedPass::None();
    for (const ThreadPass& p : parts)
    {
      checked->Merge(p.Pass);
    }
  }
  return blocks;
}

/// What the draws report.
struct BlockDrawResult
{
  bool Ok = false; ///< the points were drawn (false: aborted, or rho ~ 0)
  /// The candidates up to the one that completed the points: whole chunks where the blocks'
  /// mass is not known (the preview); where it is (the full run), the chunk that completed
  /// them counts up to the batch that held its last point (DrawFromBlocks).
  std::uint64_t Candidates = 0;
  std::uint64_t Accepted = 0; ///< of those (at least the points asked for)
  /// The total mass estimated from the acceptance (Weight x Accepted / Candidates) and its
  /// standard error (binomial).
  double Mass = 0.0;
  double MassError = 0.0;
};

/// A chunk of the draws: its candidates and the accepted ones among them.
struct BlockChunkDraws
{
  std::vector<glm::dvec3> X;
  std::vector<Evaluation> E;
  std::uint64_t Candidates = 0;
  /// The accepted candidates after each batch evaluated (BlockBatch candidates a batch).
  std::vector<std::uint32_t> AcceptedBy;
};

/// The full run's candidates: evaluated by the density itself (a RegularGridDensity's
/// EvaluateInCellIf, with its pre-classified readers rhoAt and scalarAt).
template<class Density, class RhoAt, class ScalarAt>
struct DensityCorners
{
  const Density& D;
  RhoAt RhoReader;
  ScalarAt ScalarReader;
  /// Start loading cell's corners in rho and the scalars.
  void Prefetch(const std::int64_t cell[3]) const
  {
    this->D.PrefetchValues(cell[0], cell[1], cell[2]);
  }
  bool Accept(const std::int64_t cell[3],
    const double fraction[3],
    double threshold,
    Evaluation& e) const
  {
    return this->D.EvaluateInCellIf(
      cell, fraction, threshold, this->RhoReader, this->ScalarReader, e);
  }
};

namespace detail
{
/// One candidate of DrawBlockChunk's pipeline: its numbers, then its block and cell.
struct BlockCandidate
{
  std::size_t Column, Block;
  double Coin, R[3], U;
  std::int64_t Cell[3];
  double Fraction[3];
};
/// Candidates in a batch of DrawBlockChunk's pipeline.
constexpr std::uint64_t BlockBatch = 32;

/// Step 1: each candidate's numbers, in this order: the alias table's column and coin,
/// three uniform fractions of its block's box, u; its table column loaded.
inline void DrawNumbers(const SamplingBlocks& blocks, RandomStream& rng, BlockCandidate* batch)
{
  for (std::uint64_t q = 0; q < BlockBatch; ++q)
  {
    BlockCandidate& d = batch[q];
    d.Column = blocks.Table.Column(rng, d.Coin);
    for (double& r : d.R)
    {
      r = rng.Uniform();
    }
    d.U = rng.Uniform();
    blocks.Table.Prefetch(d.Column);
  }
}

/// Step 2: each candidate's block (the table resolved) and cell; its block's bound and its
/// corners loaded.
template<class Corners>
void LocateCandidates(const BlockGrid& g,
  const SamplingBlocks& blocks,
  const Corners& corners,
  BlockCandidate* batch)
{
  for (std::uint64_t q = 0; q < BlockBatch; ++q)
  {
    BlockCandidate& d = batch[q];
    d.Block = blocks.Table.Resolve(d.Column, d.Coin);
    std::int64_t first[3], n[3];
    blocks.Cells(g, d.Block, first, n);
    for (int a = 0; a < 3; ++a)
    {
      const double t = d.R[a] * static_cast<double>(n[a]);
      const std::int64_t i = std::min(static_cast<std::int64_t>(t), n[a] - 1);
      d.Cell[a] = first[a] + i;
      d.Fraction[a] = t - static_cast<double>(i);
    }
    PrefetchLine(blocks.Bound.data() + d.Block);
    corners.Prefetch(d.Cell);
  }
}

/// Step 3: each candidate evaluated, the accepted ones (u x bound < rho) into c.
template<class Corners>
void EvaluateCandidates(const BlockGrid& g,
  const SamplingBlocks& blocks,
  const Corners& corners,
  const BlockCandidate* batch,
  BlockChunkDraws& c)
{
  for (std::uint64_t q = 0; q < BlockBatch; ++q)
  {
    const BlockCandidate& d = batch[q];
    Evaluation e;
    if (corners.Accept(d.Cell, d.Fraction, d.U * blocks.Bound[d.Block], e))
    {
      c.X.push_back(
        g.Origin + g.Spacing * glm::dvec3(static_cast<double>(d.Cell[0]) + d.Fraction[0],
                                 static_cast<double>(d.Cell[1]) + d.Fraction[1],
                                 static_cast<double>(d.Cell[2]) + d.Fraction[2]));
      c.E.push_back(e);
    }
  }
}
} // namespace detail

/// BlockChunk candidates from RandomStream(key) into c (DrawFromBlocks' step 1); corners
/// evaluates them (PreviewCorners, or the full run's DensityCorners). Each candidate takes,
/// in this order, the alias table's column and coin, three uniform fractions of its block's
/// box and u (accepted when u x bound < rho). The chunk stops after the batch that brings
/// its accepted candidates to `need`: the ones after them would not be written. Its
/// accepted candidates are those of the whole chunk's draws up to there.
template<class Corners>
void DrawBlockChunk(const BlockGrid& g,
  const SamplingBlocks& blocks,
  const Corners& corners,
  std::uint64_t key,
  BlockChunkDraws& c,
  std::uint64_t need = std::numeric_limits<std::uint64_t>::max())
{
  RandomStream rng(key);
  c.X.clear();
  c.E.clear();
  c.AcceptedBy.clear();
  // A pipeline of batches, since the table's entries and the corners lie anywhere in
  // memory far larger than the caches: batch k + 2 draws its numbers and loads its table
  // columns, batch k + 1 resolves its blocks and cells and loads their bounds and corners,
  // batch k is evaluated.
  constexpr std::uint64_t Batches = BlockChunk / detail::BlockBatch;
  detail::BlockCandidate ring[3][detail::BlockBatch];
  for (std::uint64_t k = 0; k < Batches + 2; ++k)
  {
    if (k < Batches)
    {
      detail::DrawNumbers(blocks, rng, ring[k % 3]);
    }
    if (k >= 1 && k - 1 < Batches)
    {
      detail::LocateCandidates(g, blocks, corners, ring[(k - 1) % 3]);
    }
    if (k >= 2)
    {
      detail::EvaluateCandidates(g, blocks, corners, ring[(k - 2) % 3], c);
      c.AcceptedBy.push_back(static_cast<std::uint32_t>(c.X.size()));
      if (c.X.size() >= need)
      {
        break;
      }
    }
  }
  c.Candidates = detail::BlockBatch * c.AcceptedBy.size();
}

namespace detail
{
/// How many chunks the next wave of DrawFromBlocks draws, for `left` points still to write:
/// the chunks the blocks' expected acceptance (Mass / Weight, where Mass is known) says they
/// take, and a quarter more, from 1 to `most`. Which chunks are drawn, and so the points,
/// do not depend on it: a few points take one chunk, not `most` (16 on 4 threads).
inline std::size_t WaveOf(const SamplingBlocks& blocks, std::uint64_t left, std::size_t most)
{
  const double p = blocks.Weight > 0.0 ? blocks.Mass / blocks.Weight : 0.0;
  if (!(p > 0.0 && p <= 1.0))
  {
    return most;
  }
  const double chunks = 1.25 * static_cast<double>(left) / (p * static_cast<double>(BlockChunk));
  return chunks >= static_cast<double>(most)
           ? most
           : std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(chunks)));
}

/// Chunk c's candidates and accepted ones into result: the whole chunk's, or where it
/// completed the points of a run that stops early (`last`), those up to the batch that held
/// the last of its `take` points written.
inline void CountChunk(const BlockChunkDraws& c,
  std::uint64_t take,
  bool last,
  BlockDrawResult& result)
{
  if (!last)
  {
    result.Candidates += c.Candidates;
    result.Accepted += c.X.size();
    return;
  }
  const auto batch =
    std::lower_bound(c.AcceptedBy.begin(), c.AcceptedBy.end(), static_cast<std::uint32_t>(take));
  result.Candidates += BlockBatch * static_cast<std::uint64_t>(batch - c.AcceptedBy.begin() + 1);
  result.Accepted += *batch;
}

/// out(start[w] + i, ...) for the first take[w] points of chunks w < used, on team threads.
template<class Out>
void WriteChunks(const std::vector<BlockChunkDraws>& chunks,
  const std::vector<std::uint64_t>& start,
  const std::vector<std::uint64_t>& take,
  std::size_t used,
  int team,
  Out&& out)
{
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (std::int64_t w = 0; w < static_cast<std::int64_t>(used); ++w)
  {
    const BlockChunkDraws& c = chunks[static_cast<std::size_t>(w)];
    const std::uint64_t first = start[static_cast<std::size_t>(w)];
    for (std::uint64_t i = 0; i < take[static_cast<std::size_t>(w)]; ++i)
    {
      out(first + i, c.X[i], c.E[i]);
    }
  }
}
} // namespace detail

/// n exact independent draws from rho on g (BuildPreviewBlocks' or BuildRhoBlocks' blocks,
/// candidates evaluated by corners: DrawBlockChunk), written as out(i, x, e) for i in
/// [0, n) (x in world coordinates, e = rho and the scalar there).
/// Chunk c of BlockChunk candidates draws from RandomStream(SplitMixAt(seed, c)): per
/// candidate the block (AliasTable::Sample), three uniform fractions of the block's box, and
/// u, accepted when u x bound < rho. The accepted points, in chunk order, are the output:
/// the same for any thread count (out is called from several threads, each i once).
/// Where the blocks' mass is known (the full run), a chunk stops once it holds the points
/// still to write (DrawBlockChunk's need): 1,000 points take about 1,000 / acceptance
/// candidates, not a chunk of 16,384. The candidates then counted of the chunk that
/// completed the points are those up to the batch that held its last point written, so
/// that they do not depend on the waves (nor on the thread count). The preview, whose mass
/// is estimated from the acceptance, draws whole chunks: a fixed number of candidates, not
/// a stopping rule, so that Accepted / Candidates is unbiased.
/// progress(fraction) returning false stops the draws
/// (Ok false).
template<class Corners, class Out>
BlockDrawResult DrawFromBlocks(const BlockGrid& g,
  const SamplingBlocks& blocks,
  const Corners& corners,
  std::uint64_t n,
  std::uint64_t seed,
  int threads,
  Out&& out,
  const std::function<bool(double)>& progress = nullptr)
{
  BlockDrawResult result;
  if (!blocks.Ok())
  {
    return result;
  }
  const int team = ResolveThreads(threads);
  // Chunks in waves of a few per thread; each keeps its accepted points until they are
  // written in chunk order.
  const std::size_t most = static_cast<std::size_t>(4 * team);
  std::vector<BlockChunkDraws> chunks(most);
  std::vector<std::uint64_t> start(most), take(most);
  std::uint64_t written = 0, chunk = 0, emptyRun = 0;
  const bool stopEarly = blocks.Mass >= 0.0;
  while (written < n)
  {
    const std::size_t wave = detail::WaveOf(blocks, n - written, most);
    const std::uint64_t need = stopEarly ? n - written : std::numeric_limits<std::uint64_t>::max();
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
    for (std::int64_t w = 0; w < static_cast<std::int64_t>(wave); ++w)
    {
      DrawBlockChunk(g,
        blocks,
        corners,
        SplitMixAt(seed, chunk + static_cast<std::uint64_t>(w)),
        chunks[static_cast<std::size_t>(w)],
        need);
    }
    // Each chunk's place in the output, in chunk order; then the chunks' points written
    // there on all threads.
    std::size_t used = 0;
    for (std::size_t w = 0; w < wave && written < n; ++w)
    {
      const BlockChunkDraws& c = chunks[w];
      start[w] = written;
      take[w] = std::min<std::uint64_t>(c.X.size(), n - written);
      written += take[w];
      detail::CountChunk(c, take[w], stopEarly && written == n, result);
      used = w + 1;
      emptyRun = c.X.empty() ? emptyRun + c.Candidates : 0;
    }
    detail::WriteChunks(chunks, start, take, used, team, out);
    chunk += wave;
    if (emptyRun > (std::uint64_t(1) << 26) || (progress && !progress(double(written) / n)))
    {
      return result; // rho is numerically zero on the candidates, or stopped
    }
  }
  const double p = static_cast<double>(result.Accepted) / static_cast<double>(result.Candidates);
  result.Mass = blocks.Weight * p;
  result.MassError =
    blocks.Weight * std::sqrt(p * (1.0 - p) / static_cast<double>(result.Candidates));
  result.Ok = true;
  return result;
}

} // namespace metropolis

#endif
