// Building the sampling tables (SamplingTables.h) from a density's cell summaries: the
// cells in blocks summarized on all threads, merged in block order (the same tables
// whatever the number of threads), the buffers of replaced tables written again; and the
// paper rules' sites.
#ifndef BuildSamplingTables_h
#define BuildSamplingTables_h

#include "SamplingTables.h"
#include "Threads.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

namespace detail
{
// A block's non-zero cells, as compactly as the build allows (this is the set-up's peak):
// 2-byte offsets in the block, the bounds (4 bytes when they are floats), and the volumes
// only when they differ.
struct TableBlock
{
  std::vector<std::uint16_t> Offsets;
  /// The bounds as floats while each is exactly one (always for the float layouts, whose
  /// bounds are corner values), else all as doubles (Bound): the same values either way.
  std::vector<float> BoundFloat;
  std::vector<double> Bound;
  void AddBound(double b)
  {
    if (this->Bound.empty())
    {
      const float f = static_cast<float>(b);
      if (static_cast<double>(f) == b)
      {
        this->BoundFloat.push_back(f);
        return;
      }
      this->Bound.assign(this->BoundFloat.begin(), this->BoundFloat.end());
      std::vector<float>().swap(this->BoundFloat);
    }
    this->Bound.push_back(b);
  }
  double BoundAt(std::size_t i) const
  {
    return this->Bound.empty() ? static_cast<double>(this->BoundFloat[i]) : this->Bound[i];
  }
  double FirstVolume = -1.0;
  std::vector<double> Volume; ///< empty while every volume equals FirstVolume
  double Mass = 0.0;
  std::int64_t Degenerate = 0;
  void AddVolume(double v)
  {
    if (this->FirstVolume < 0.0)
    {
      this->FirstVolume = v;
    }
    if (this->Volume.empty() && v != this->FirstVolume)
    {
      this->Volume.assign(this->Offsets.size() - 1, this->FirstVolume);
    }
    if (!this->Volume.empty())
    {
      this->Volume.push_back(v);
    }
  }
  double VolumeAt(std::size_t i) const
  {
    return this->Volume.empty() ? this->FirstVolume : this->Volume[i];
  }
};

/// What the merge needs of all blocks before copying: where each block's entries start
/// (At, the counts' prefix; At.back() the total), the largest bound, the first volume and
/// whether all volumes equal it (the serial loop's answers, from per-block ones).
struct BlockLayout
{
  std::vector<std::size_t> At;
  double Largest = 0.0;
  double FirstVolume = -1.0;
  bool EqualVolumes = true;
};
inline BlockLayout LayOutBlocks(const std::vector<TableBlock>& parts, int threads)
{
  const std::int64_t count = static_cast<std::int64_t>(parts.size());
  BlockLayout layout;
  layout.At.assign(parts.size() + 1, 0);
  std::vector<double> largestOf(parts.size(), 0.0), firstOf(parts.size(), -1.0);
  std::vector<char> equalOf(parts.size(), 1);
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads)
  for (std::int64_t b = 0; b < count; ++b)
  {
    const TableBlock& part = parts[static_cast<std::size_t>(b)];
    const std::size_t k = static_cast<std::size_t>(b);
    layout.At[k + 1] = part.Offsets.size();
    for (std::size_t i = 0; i < part.Offsets.size(); ++i)
    {
      largestOf[k] = std::max(largestOf[k], part.BoundAt(i));
      firstOf[k] = firstOf[k] < 0.0 ? part.VolumeAt(i) : firstOf[k];
      equalOf[k] = equalOf[k] && part.VolumeAt(i) == firstOf[k];
    }
  }
  for (std::size_t b = 0; b < parts.size(); ++b)
  {
    layout.Largest = std::max(layout.Largest, largestOf[b]);
    if (layout.At[b + 1] > 0)
    {
      layout.FirstVolume = layout.FirstVolume < 0.0 ? firstOf[b] : layout.FirstVolume;
      layout.EqualVolumes = layout.EqualVolumes && equalOf[b] && firstOf[b] == layout.FirstVolume;
    }
    layout.At[b + 1] += layout.At[b];
  }
  return layout;
}

/// The blocks' volumes as one running sum in entry order (the serial loop's bits). A block
/// of one volume is read through its count (from `at`) and FirstVolume only, so that the
/// copy may free its entries meanwhile.
inline double SupportVolumeInOrder(const std::vector<TableBlock>& parts,
  const std::vector<std::size_t>& at)
{
  double supportVolume = 0.0;
  for (std::size_t b = 0; b < parts.size(); ++b)
  {
    const TableBlock& part = parts[b];
    if (part.Volume.empty())
    {
      for (std::size_t i = at[b]; i < at[b + 1]; ++i)
      {
        supportVolume += part.FirstVolume;
      }
    }
    else
    {
      for (double v : part.Volume)
      {
        supportVolume += v;
      }
    }
  }
  return supportVolume;
}

/// Block b's entries into the tables from `place`; a block of one volume is then freed but
/// for what SupportVolumeInOrder reads.
inline void CopyBlock(TableBlock& part,
  std::int64_t first,
  std::size_t place,
  const BlockLayout& layout,
  SamplingTables& tables)
{
  for (std::size_t i = 0; i < part.Offsets.size(); ++i)
  {
    tables.Cells.Set(place + i, first + part.Offsets[i]);
    tables.CellBound[place + i] = RelativeBoundUp(part.BoundAt(i), layout.Largest);
    if (!layout.EqualVolumes)
    {
      tables.CellVolume[place + i] = part.VolumeAt(i);
    }
  }
  if (part.Volume.empty())
  {
    std::vector<std::uint16_t>().swap(part.Offsets);
    std::vector<float>().swap(part.BoundFloat);
    std::vector<double>().swap(part.Bound);
  }
}

/// The tables from the blocks' cells, in block order: the relative float bounds, the
/// volumes (or one for all), the mass, the volume alias table. On `threads` threads with
/// the serial loop's results: each block's entries go to their place (LayOutBlocks) in
/// parallel (CopyBlock), while one thread forms the support volume as the serial loop did
/// (SupportVolumeInOrder: the same bits); a block is freed once copied where its volumes
/// are one value (image data), else once the sum has read it.
inline void MergeBlocks(std::vector<TableBlock>& parts,
  std::int64_t n,
  std::int64_t blockSize,
  SamplingTables& tables,
  int threads)
{
  const BlockLayout layout = LayOutBlocks(parts, threads);
  const std::size_t total = layout.At.back();
  tables.Cells.Reserve(n, total);
  tables.Cells.Resize(total);
  FitCapacity(tables.CellBound, total);
  FitCapacity(tables.CellVolume, layout.EqualVolumes ? 0 : total);
  tables.CellBound.resize(total);
  tables.BoundScale = layout.Largest;
  if (!layout.EqualVolumes)
  {
    tables.CellVolume.resize(total);
  }
  const std::int64_t count = static_cast<std::int64_t>(parts.size());
  double supportVolume = 0.0;
#pragma omp parallel num_threads(threads)
  {
#pragma omp single nowait
    supportVolume = SupportVolumeInOrder(parts, layout.At);
#pragma omp for schedule(dynamic, 16) nowait
    for (std::int64_t b = 0; b < count; ++b)
    {
      CopyBlock(parts[static_cast<std::size_t>(b)],
        b * blockSize,
        layout.At[static_cast<std::size_t>(b)],
        layout,
        tables);
    }
  }
  tables.SupportVolume += supportVolume;
  for (TableBlock& part : parts)
  {
    tables.TotalMass += part.Mass;
    tables.DegenerateCells += part.Degenerate;
    part = TableBlock();
  }
  if (total > 0 && layout.EqualVolumes)
  {
    // Equal volumes (an image's voxels): one value for all, and a uniform draw.
    tables.UniformCellVolume = layout.FirstVolume;
    tables.CellsByVolume.BuildUniform(total, layout.FirstVolume);
  }
  else
  {
    tables.CellsByVolume.Build(tables.CellVolume.data(), tables.CellVolume.size());
  }
}

/// Densities that summarize a run of cells at once (RegularGridDensity::SummarizeRange).
template<class Density, class = void>
struct SummarizesRanges : std::false_type
{
};
template<class Density>
struct SummarizesRanges<Density,
  std::void_t<decltype(std::declval<const Density&>().SummarizesRanges())>> : std::true_type
{
};
} // namespace detail

/// Build the tables. Deterministic (block order) whatever the number of threads. With
/// cellMeans (one float per cell of the data set, zeroed), each non-zero cell's mean
/// density mass / volume is written there (a positive mean stays positive), so that the
/// cell masses need not be kept. With recycled (old tables), their buffers are written
/// again (SamplingTables::AdoptBuffers); recycled is left empty.
template<class Density>
SamplingTables BuildSamplingTables(const Density& density,
  int threads,
  float* cellMeans = nullptr,
  SamplingTables* recycled = nullptr)
{
  SamplingTables tables;
  if (recycled)
  {
    tables.AdoptBuffers(std::move(*recycled));
    *recycled = SamplingTables();
  }
  const std::int64_t n = density.NumberOfCells();
  constexpr std::int64_t blockSize = 1 << 16;
  const std::int64_t blocks = (n + blockSize - 1) / blockSize;
  static_assert(blockSize <= 65536, "offsets are 16-bit");
  using Block = detail::TableBlock;
  std::vector<Block> parts(static_cast<std::size_t>(blocks));
#pragma omp parallel num_threads(threads)
  {
    auto cursor = density.NewCursor();
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < blocks; ++b)
    {
      Block& part = parts[static_cast<std::size_t>(b)];
      const std::int64_t end = std::min(n, (b + 1) * blockSize);
      auto add = [&](std::int64_t c, const CellSummary& s)
      {
        if (!s.ThreeDimensional)
        {
          return;
        }
        if (!(s.Volume > 0.0) || !std::isfinite(s.Volume))
        {
          ++part.Degenerate;
          return;
        }
        if (s.Bound > 0.0)
        {
          part.Offsets.push_back(static_cast<std::uint16_t>(c - b * blockSize));
          part.AddVolume(s.Volume);
          part.AddBound(s.Bound);
          part.Mass += s.Mass;
          if (cellMeans)
          {
            const double mean = s.Mass / s.Volume;
            cellMeans[c] = mean > 0.0 ? std::max(static_cast<float>(mean),
                                          std::numeric_limits<float>::denorm_min())
                                      : 0.0f;
          }
        }
      };
      if constexpr (detail::SummarizesRanges<Density>::value)
      {
        if (density.SummarizesRanges())
        {
          density.SummarizeRange(b * blockSize, end, add);
          continue;
        }
      }
      for (std::int64_t c = b * blockSize; c < end; ++c)
      {
        add(c, density.Summarize(c, cursor));
      }
    }
  }
  detail::MergeBlocks(parts, n, blockSize, tables, ResolveThreads(threads));
  return tables;
}

/// The sites with rho > 0 (paper Rules 2 and 3), in increasing order whatever the number of
/// threads; once per set-up.
template<class Density>
void BuildSites(const Density& density, SamplingTables& tables, int threads)
{
  if (tables.HaveSites)
  {
    return;
  }
  const std::int64_t n = density.NumberOfSites();
  const std::int64_t blockSize = 1 << 18;
  const std::int64_t blocks = (n + blockSize - 1) / blockSize;
  std::vector<std::vector<std::int64_t>> parts(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t b = 0; b < blocks; ++b)
  {
    std::vector<std::int64_t>& part = parts[static_cast<std::size_t>(b)];
    for (std::int64_t s = b * blockSize; s < std::min(n, (b + 1) * blockSize); ++s)
    {
      if (density.SiteDensity(s) > 0.0)
      {
        part.push_back(s);
      }
    }
  }
  std::size_t total = 0;
  for (const auto& part : parts)
  {
    total += part.size();
  }
  tables.Sites.reserve(total);
  for (auto& part : parts)
  {
    tables.Sites.insert(tables.Sites.end(), part.begin(), part.end());
    std::vector<std::int64_t>().swap(part);
  }
  tables.HaveSites = true;
}

} // namespace metropolis

#endif
