#include "TetrahedralMeshDensity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace metropolis
{

TetrahedralMeshDensity::TetrahedralMeshDensity(const double* points,
  std::int64_t numberOfPoints,
  const std::int64_t* tetrahedra,
  std::int64_t numberOfTetrahedra,
  const DensityField& field,
  int numberOfThreads)
  : Points(points)
  , NumberOfPoints(numberOfPoints)
  , Tetrahedra(tetrahedra)
  , NumberOfTetrahedra(numberOfTetrahedra)
  , Field(&field)
{
  glm::dvec3 lower(INFINITY), upper(-INFINITY);
  for (std::int64_t p = 0; p < numberOfPoints; ++p)
  {
    lower = glm::min(lower, this->Point(p));
    upper = glm::max(upper, this->Point(p));
  }
  const int threads = ResolveThreads(numberOfThreads);
  this->BuildMaps(threads);
  this->SizeBins(lower, upper);
  this->FillBins(threads);
}

void TetrahedralMeshDensity::BuildMaps(int threads)
{
  static_assert(std::is_trivially_default_constructible<Affine>::value,
    "resize must not write the maps: the parallel fill is their first touch");
  this->Maps.resize(static_cast<std::size_t>(this->NumberOfTetrahedra));
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t c = 0; c < this->NumberOfTetrahedra; ++c)
  {
    const std::int64_t* ids = this->Tetrahedra + 4 * c;
    const glm::dvec3 p0 = this->Point(ids[0]);
    const glm::dmat3 edges(
      this->Point(ids[1]) - p0, this->Point(ids[2]) - p0, this->Point(ids[3]) - p0);
    const double det = glm::determinant(edges);
    const double scale = glm::length(edges[0]) * glm::length(edges[1]) * glm::length(edges[2]);
    Affine& a = this->Maps[static_cast<std::size_t>(c)];
    if (!(std::abs(det) > 1e-14 * scale) || !std::isfinite(det))
    {
      // Degenerate: never found, as VTK's cells never contain a point either.
      a.Origin = glm::dvec3(0.0);
      a.Rows[0] = a.Rows[1] = a.Rows[2] = glm::dvec3(0.0);
      a.Valid = false;
      continue;
    }
    // Barycentric l1..l3 = inverse(edges) (x - p0): the rows of the inverse.
    const glm::dmat3 inverse = glm::inverse(edges);
    for (int r = 0; r < 3; ++r)
    {
      a.Rows[r] = glm::dvec3(inverse[0][r], inverse[1][r], inverse[2][r]);
    }
    a.Origin = p0;
    a.Valid = true;
  }
}

void TetrahedralMeshDensity::SizeBins(const glm::dvec3& lower, const glm::dvec3& upper)
{
  // About two tetrahedra per bin, bins as cubic as the box allows.
  const glm::dvec3 extent = glm::max(upper - lower, glm::dvec3(1e-300));
  const double target = std::max(1.0, static_cast<double>(this->NumberOfTetrahedra) / 2.0);
  const double side = std::cbrt(extent.x * extent.y * extent.z / target);
  for (int a = 0; a < 3; ++a)
  {
    this->Bins[a] = std::max<std::int64_t>(
      1, std::min<std::int64_t>(1024, static_cast<std::int64_t>(std::ceil(extent[a] / side))));
  }
  this->Lower = lower;
  this->InverseBinSize = glm::dvec3(this->Bins[0], this->Bins[1], this->Bins[2]) / extent;
}

void TetrahedralMeshDensity::BinRange(std::int64_t c, std::int64_t lo[3], std::int64_t hi[3]) const
{
  const std::int64_t* ids = this->Tetrahedra + 4 * c;
  glm::dvec3 bl = this->Point(ids[0]), bu = bl;
  for (int k = 1; k < 4; ++k)
  {
    bl = glm::min(bl, this->Point(ids[k]));
    bu = glm::max(bu, this->Point(ids[k]));
  }
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = std::clamp<std::int64_t>(
      static_cast<std::int64_t>((bl[a] - this->Lower[a]) * this->InverseBinSize[a]),
      0,
      this->Bins[a] - 1);
    hi[a] = std::clamp<std::int64_t>(
      static_cast<std::int64_t>((bu[a] - this->Lower[a]) * this->InverseBinSize[a]),
      0,
      this->Bins[a] - 1);
  }
}

void TetrahedralMeshDensity::FillBins(int threads)
{
  const std::int64_t n = this->NumberOfTetrahedra;
  const std::int64_t bins = this->Bins[0] * this->Bins[1] * this->Bins[2];
  // visit(b) for every bin b that cell c's bounding box overlaps.
  auto forEachBin = [&](std::int64_t c, auto&& visit)
  {
    std::int64_t lo[3], hi[3];
    this->BinRange(c, lo, hi);
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    {
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      {
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
        {
          visit(static_cast<std::size_t>(i + this->Bins[0] * (j + this->Bins[1] * k)));
        }
      }
    }
  };
  // Counting pass, prefix sums, filling pass (compressed rows of cells per bin), on all
  // threads and the same lists as one pass in cell order: the cells in `chunks` contiguous
  // runs, each counted per bin on its own; bin b's list then holds run 0's cells in b, then
  // run 1's, ..., each run filling its own places (so every list is in increasing order).
  const std::int64_t chunks =
    std::max<std::int64_t>(1, std::min<std::int64_t>(threads, n / 16384 + 1));
  auto chunkBegin = [&](std::int64_t k) { return n * k / chunks; };
  std::vector<LargeVector<std::int64_t>> places(static_cast<std::size_t>(chunks));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (std::int64_t k = 0; k < chunks; ++k)
  {
    LargeVector<std::int64_t>& count = places[static_cast<std::size_t>(k)];
    count.assign(static_cast<std::size_t>(bins), 0);
    for (std::int64_t c = chunkBegin(k); c < chunkBegin(k + 1); ++c)
    {
      forEachBin(c, [&](std::size_t bin) { ++count[bin]; });
    }
  }
  this->BinStart.resize(static_cast<std::size_t>(bins + 1));
  std::int64_t at = 0;
  for (std::int64_t b = 0; b < bins; ++b)
  {
    this->BinStart[static_cast<std::size_t>(b)] = at;
    for (std::int64_t k = 0; k < chunks; ++k)
    {
      std::int64_t& place = places[static_cast<std::size_t>(k)][static_cast<std::size_t>(b)];
      const std::int64_t count = place;
      place = at; // where run k's cells in bin b start
      at += count;
    }
  }
  this->BinStart[static_cast<std::size_t>(bins)] = at;
  this->BinCells.resize(static_cast<std::size_t>(at));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (std::int64_t k = 0; k < chunks; ++k)
  {
    LargeVector<std::int64_t>& place = places[static_cast<std::size_t>(k)];
    for (std::int64_t c = chunkBegin(k); c < chunkBegin(k + 1); ++c)
    {
      forEachBin(c,
        [&](std::size_t bin)
        { this->BinCells[static_cast<std::size_t>(place[bin]++)] = static_cast<std::int32_t>(c); });
    }
  }
}

std::int64_t TetrahedralMeshDensity::Locate(const glm::dvec3& x, double w[4]) const
{
  const glm::dvec3 t = (x - this->Lower) * this->InverseBinSize;
  // Written so that NaN fails the test; the far faces belong to the last bin.
  if (!(t.x >= 0.0 && t.y >= 0.0 && t.z >= 0.0 && t.x <= this->Bins[0] && t.y <= this->Bins[1] &&
        t.z <= this->Bins[2]))
  {
    return -1;
  }
  const std::int64_t i = std::min(static_cast<std::int64_t>(t.x), this->Bins[0] - 1);
  const std::int64_t j = std::min(static_cast<std::int64_t>(t.y), this->Bins[1] - 1);
  const std::int64_t k = std::min(static_cast<std::int64_t>(t.z), this->Bins[2] - 1);
  const std::size_t b = static_cast<std::size_t>(i + this->Bins[0] * (j + this->Bins[1] * k));
  for (std::int64_t s = this->BinStart[b]; s < this->BinStart[b + 1]; ++s)
  {
    const std::int64_t cell = this->BinCells[static_cast<std::size_t>(s)];
    if (this->Inside(cell, x, w))
    {
      return cell;
    }
  }
  return -1;
}

std::int64_t TetrahedralMeshDensity::NearestCell(const glm::dvec3& x) const
{
  const glm::dvec3 t = glm::clamp((x - this->Lower) * this->InverseBinSize,
    glm::dvec3(0.0),
    glm::dvec3(static_cast<double>(this->Bins[0]),
      static_cast<double>(this->Bins[1]),
      static_cast<double>(this->Bins[2])));
  if (!(t.x >= 0.0 && t.y >= 0.0 && t.z >= 0.0))
  {
    return -1; // NaN
  }
  const std::int64_t i = std::min(static_cast<std::int64_t>(t.x), this->Bins[0] - 1);
  const std::int64_t j = std::min(static_cast<std::int64_t>(t.y), this->Bins[1] - 1);
  const std::int64_t k = std::min(static_cast<std::int64_t>(t.z), this->Bins[2] - 1);
  const std::size_t b = static_cast<std::size_t>(i + this->Bins[0] * (j + this->Bins[1] * k));
  std::int64_t nearest = -1;
  double best = -std::numeric_limits<double>::infinity();
  for (std::int64_t s = this->BinStart[b]; s < this->BinStart[b + 1]; ++s)
  {
    const std::int64_t cell = this->BinCells[static_cast<std::size_t>(s)];
    const Affine& a = this->Maps[static_cast<std::size_t>(cell)];
    if (!a.Valid)
    {
      continue;
    }
    const glm::dvec3 d = x - a.Origin;
    const double l1 = glm::dot(a.Rows[0], d);
    const double l2 = glm::dot(a.Rows[1], d);
    const double l3 = glm::dot(a.Rows[2], d);
    const double least = std::min(std::min(1.0 - l1 - l2 - l3, l1), std::min(l2, l3));
    if (least > best)
    {
      best = least;
      nearest = cell;
    }
  }
  return nearest;
}

std::int64_t TetrahedralMeshDensity::NumberOfSites() const
{
  return this->Field->CellCentred ? this->NumberOfTetrahedra : this->NumberOfPoints;
}

glm::dvec3 TetrahedralMeshDensity::SitePosition(std::int64_t site) const
{
  if (this->Field->CellCentred)
  {
    const std::int64_t* ids = this->Tetrahedra + 4 * site;
    return 0.25 *
           (this->Point(ids[0]) + this->Point(ids[1]) + this->Point(ids[2]) + this->Point(ids[3]));
  }
  return this->Point(site);
}

} // namespace metropolis
