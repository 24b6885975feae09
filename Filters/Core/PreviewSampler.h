// The preview: a few exact independent draws from a large image volume's rho before its
// set-up exists, so that a picture of the right density appears within about a second and
// the full run refines it.
//
// No per-vertex or per-cell table is built. One pass over the scalars, read in place,
// takes the least and largest scalar of each block of PreviewBlockCells^3 cells; the
// transfer function's supremum over that range (TransferFunction::Maximum) bounds rho on
// the block, since rho there interpolates the transfer function's values at the block's
// vertices (pre-classified point data). A candidate is a block drawn with probability
// bound x volume (an alias table), a point uniform in it, accepted with probability
// rho / bound, rho evaluated from the eight corners' scalars through the transfer
// function (no stored rho). Accepted points are exact independent draws from rho: the
// preview differs from the full run only in how many points it has, so its error is
// statistical and known (the pixel counts' Poisson-like noise; Docs/Sampler.md, Preview).
// The candidates' acceptance also gives an unbiased estimate of the total mass (the
// X-ray picture's scale) with its standard error.
#ifndef MetropolisPreviewSampler_h
#define MetropolisPreviewSampler_h

#include "AliasTable.h"
#include "DensityField.h"
#include "MetropolisRandom.h"
#include "RegularGridDensity.h"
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

/// Cells along each edge of a preview block.
constexpr std::int64_t PreviewBlockCells = 8;
/// Candidates in one chunk of the preview's draws: each chunk has its own stream, and the
/// accepted points are taken in chunk order, so the output depends on neither the thread
/// count nor how far past the last needed chunk the threads ran.
constexpr std::uint64_t PreviewChunk = 16384;

/// An axis-aligned grid of point scalars: dims vertices, the first at origin.
struct PreviewGrid
{
  std::int64_t Dims[3] = { 0, 0, 0 };
  glm::dvec3 Origin{ 0.0 };
  glm::dvec3 Spacing{ 1.0 };
  /// The grid of an image's point counts, first point and spacing.
  static PreviewGrid Of(const int dims[3], const double origin[3], const double spacing[3])
  {
    PreviewGrid g;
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
struct PreviewBlocks
{
  std::int64_t Count[3] = { 0, 0, 0 }; ///< blocks along each axis
  std::vector<double> Bound;           ///< per block (x fastest): rho <= Bound there
  AliasTable Table;                    ///< over the blocks, weights Bound x volume
  double Weight = 0.0;                 ///< the sum of those weights (world units)
  /// False when no block has a positive bound (rho is zero everywhere, or the blocks'
  /// weights are not finite).
  bool Ok() const { return !this->Table.Empty(); }
  /// Block b's first cell and its cells along each axis.
  void Cells(const PreviewGrid& g, std::size_t b, std::int64_t first[3], std::int64_t n[3]) const
  {
    const std::int64_t bx = static_cast<std::int64_t>(b) % this->Count[0];
    const std::int64_t rest = static_cast<std::int64_t>(b) / this->Count[0];
    const std::int64_t index[3] = { bx, rest % this->Count[1], rest / this->Count[1] };
    for (int a = 0; a < 3; ++a)
    {
      first[a] = index[a] * PreviewBlockCells;
      n[a] = std::min(PreviewBlockCells, g.Dims[a] - 1 - first[a]);
    }
  }
};

/// lo[i], hi[i]: the least and largest scalar at x index i over the vertex rows j0..j1 of
/// the planes k0..k1 (elementwise, in memory order; written so that NaN changes neither).
template<class T>
void ColumnRanges(const T* s,
  const PreviewGrid& g,
  std::int64_t j0,
  std::int64_t j1,
  std::int64_t k0,
  std::int64_t k1,
  std::vector<T>& lo,
  std::vector<T>& hi)
{
  const std::int64_t nx = g.Dims[0], ny = g.Dims[1];
  std::fill(lo.begin(),
    lo.end(),
    std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity()
                                         : std::numeric_limits<T>::max());
  std::fill(hi.begin(),
    hi.end(),
    std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                         : std::numeric_limits<T>::lowest());
  for (std::int64_t k = k0; k <= k1; ++k)
  {
    for (std::int64_t j = j0; j <= j1; ++j)
    {
      const T* row = s + nx * (j + ny * k);
      for (std::int64_t i = 0; i < nx; ++i)
      {
        const T v = row[i];
        // Written so that NaN changes neither.
        lo[i] = v < lo[i] ? v : lo[i];
        hi[i] = v > hi[i] ? v : hi[i];
      }
    }
  }
}

/// The blocks of g's cells with rho's bound on each, from the scalars s (vertex i + nx (j +
/// ny k)), on `threads` threads. A non-finite scalar counts as rho 0 at its vertex (as in
/// the set-up): NaN takes no part in the range, and an infinite scalar only widens it (a
/// looser bound, never a wrong one).
template<class T>
PreviewBlocks BuildPreviewBlocks(const T* s,
  const PreviewGrid& g,
  const TransferFunction& f,
  int threads)
{
  PreviewBlocks blocks;
  for (int a = 0; a < 3; ++a)
  {
    if (g.Dims[a] < 2)
    {
      return blocks;
    }
    blocks.Count[a] = (g.Dims[a] - 2) / PreviewBlockCells + 1;
  }
  const std::int64_t nx = g.Dims[0], ny = g.Dims[1];
  const std::int64_t rows = blocks.Count[1] * blocks.Count[2];
  const std::size_t total = static_cast<std::size_t>(blocks.Count[0] * rows);
  blocks.Bound.assign(total, 0.0);
  std::vector<double> weights(total, 0.0);
  const double cellVolume = g.Spacing.x * g.Spacing.y * g.Spacing.z;
#pragma omp parallel num_threads(ResolveThreads(threads))
  {
    std::vector<T> lo(static_cast<std::size_t>(nx)), hi(static_cast<std::size_t>(nx));
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t r = 0; r < rows; ++r)
    {
      // The row of blocks (., by, bz): each x's least and largest scalar over the row's
      // vertex rows, then each block's over its columns.
      const std::int64_t by = r % blocks.Count[1], bz = r / blocks.Count[1];
      const std::int64_t j0 = by * PreviewBlockCells, k0 = bz * PreviewBlockCells;
      const std::int64_t j1 = std::min(j0 + PreviewBlockCells, ny - 1);
      const std::int64_t k1 = std::min(k0 + PreviewBlockCells, g.Dims[2] - 1);
      ColumnRanges(s, g, j0, j1, k0, k1, lo, hi);
      const double volumeRow =
        cellVolume * static_cast<double>((j1 - j0) * (k1 - k0)); // cells in y and z
      for (std::int64_t bx = 0; bx < blocks.Count[0]; ++bx)
      {
        const std::int64_t i0 = bx * PreviewBlockCells;
        const std::int64_t i1 = std::min(i0 + PreviewBlockCells, nx - 1);
        double a = static_cast<double>(lo[i0]), b = static_cast<double>(hi[i0]);
        for (std::int64_t i = i0 + 1; i <= i1; ++i)
        {
          a = std::min(a, static_cast<double>(lo[i]));
          b = std::max(b, static_cast<double>(hi[i]));
        }
        const std::size_t block = static_cast<std::size_t>(bx + blocks.Count[0] * r);
        const double bound = a <= b ? f.Maximum(a, b) : 0.0; // a > b: no finite scalar
        blocks.Bound[block] = bound > 0.0 ? bound : 0.0;
        weights[block] = blocks.Bound[block] * volumeRow * static_cast<double>(i1 - i0);
      }
    }
  }
  double sum = 0.0;
  for (double w : weights)
  {
    sum += w;
  }
  if (sum > 0.0 && std::isfinite(sum) && blocks.Table.Build(weights))
  {
    blocks.Weight = sum;
  }
  return blocks;
}

/// What the preview's draws report.
struct PreviewResult
{
  bool Ok = false;              ///< the points were drawn (false: aborted, or rho ~ 0)
  std::uint64_t Candidates = 0; ///< in the chunks up to the one that completed the points
  std::uint64_t Accepted = 0;   ///< of those (at least the points asked for)
  /// The total mass estimated from the acceptance (Weight x Accepted / Candidates) and its
  /// standard error (binomial).
  double Mass = 0.0;
  double MassError = 0.0;
};

/// rho and the scalar at fractions (fx, fy, fz) of cell (i, j, k) of g: the trilinear
/// interpolation of the transfer function's values at its corners (a non-finite scalar
/// gives rho 0 and scalar 0 at its vertex, as the set-up's layouts do).
template<class T>
Evaluation PreviewEvaluate(const T* s,
  const PreviewGrid& g,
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

/// A chunk of the preview's draws: its candidates and the accepted ones among them.
struct PreviewChunkDraws
{
  std::vector<glm::dvec3> X;
  std::vector<Evaluation> E;
  std::uint64_t Candidates = 0;
};

/// PreviewChunk candidates from RandomStream(key) into c (DrawPreview's step 1).
template<class T>
void DrawPreviewChunk(const T* s,
  const PreviewGrid& g,
  const TransferFunction& f,
  const PreviewBlocks& blocks,
  std::uint64_t key,
  PreviewChunkDraws& c)
{
  RandomStream rng(key);
  const std::int64_t sy = g.Dims[0], sz = g.Dims[0] * g.Dims[1];
  c.X.clear();
  c.E.clear();
  // In batches: every candidate's numbers and cell first, loading its corners' rows,
  // then the evaluations (the corners lie anywhere in a volume far larger than the
  // caches).
  constexpr std::uint64_t Batch = 32;
  std::int64_t cellOf[Batch][3];
  double fractionOf[Batch][3], thresholdOf[Batch];
  for (std::uint64_t q0 = 0; q0 < PreviewChunk; q0 += Batch)
  {
    for (std::uint64_t q = 0; q < Batch; ++q)
    {
      const std::size_t b = blocks.Table.Sample(rng);
      std::int64_t first[3], cells[3];
      blocks.Cells(g, b, first, cells);
      for (int a = 0; a < 3; ++a)
      {
        const double t = rng.Uniform() * static_cast<double>(cells[a]);
        const std::int64_t i = std::min(static_cast<std::int64_t>(t), cells[a] - 1);
        cellOf[q][a] = first[a] + i;
        fractionOf[q][a] = t - static_cast<double>(i);
      }
      thresholdOf[q] = rng.Uniform() * blocks.Bound[b];
      const T* corner = s + cellOf[q][0] + sy * cellOf[q][1] + sz * cellOf[q][2];
      __builtin_prefetch(corner);
      __builtin_prefetch(corner + 1);
      __builtin_prefetch(corner + sy);
      __builtin_prefetch(corner + sy + 1);
      __builtin_prefetch(corner + sz);
      __builtin_prefetch(corner + sz + 1);
      __builtin_prefetch(corner + sz + sy);
      __builtin_prefetch(corner + sz + sy + 1);
    }
    for (std::uint64_t q = 0; q < Batch; ++q)
    {
      const Evaluation e = PreviewEvaluate(s, g, f, cellOf[q], fractionOf[q]);
      if (thresholdOf[q] < e.Density)
      {
        c.X.push_back(
          g.Origin + g.Spacing * glm::dvec3(static_cast<double>(cellOf[q][0]) + fractionOf[q][0],
                                   static_cast<double>(cellOf[q][1]) + fractionOf[q][1],
                                   static_cast<double>(cellOf[q][2]) + fractionOf[q][2]));
        c.E.push_back(e);
      }
    }
  }
  c.Candidates = PreviewChunk;
}

/// n exact independent draws from rho on g (BuildPreviewBlocks' blocks), written as
/// out(i, x, e) for i in [0, n) (x in world coordinates, e = rho and the scalar there).
/// Chunk c of PreviewChunk candidates draws from RandomStream(SplitMixAt(seed, c)): per
/// candidate the block (AliasTable::Sample), three uniform fractions of the block's box, and
/// u, accepted when u x bound < rho. The accepted points, in chunk order, are the output:
/// the same for any thread count. progress(fraction) returning false stops the draws
/// (Ok false).
template<class T, class Out>
PreviewResult DrawPreview(const T* s,
  const PreviewGrid& g,
  const TransferFunction& f,
  const PreviewBlocks& blocks,
  std::uint64_t n,
  std::uint64_t seed,
  int threads,
  Out&& out,
  const std::function<bool(double)>& progress = nullptr)
{
  PreviewResult result;
  if (!blocks.Ok())
  {
    return result;
  }
  const int team = ResolveThreads(threads);
  // Chunks in waves of a few per thread; each keeps its accepted points until they are
  // written in chunk order.
  const std::size_t wave = static_cast<std::size_t>(4 * team);
  std::vector<PreviewChunkDraws> chunks(wave);
  std::uint64_t written = 0, chunk = 0, emptyRun = 0;
  while (written < n)
  {
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
    for (std::int64_t w = 0; w < static_cast<std::int64_t>(wave); ++w)
    {
      DrawPreviewChunk(s,
        g,
        f,
        blocks,
        SplitMixAt(seed, chunk + static_cast<std::uint64_t>(w)),
        chunks[static_cast<std::size_t>(w)]);
    }
    for (std::size_t w = 0; w < wave && written < n; ++w)
    {
      const PreviewChunkDraws& c = chunks[w];
      result.Candidates += c.Candidates;
      result.Accepted += c.X.size();
      const std::uint64_t take = std::min<std::uint64_t>(c.X.size(), n - written);
      for (std::uint64_t i = 0; i < take; ++i)
      {
        out(written + i, c.X[i], c.E[i]);
      }
      written += take;
      emptyRun = c.X.empty() ? emptyRun + c.Candidates : 0;
    }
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
