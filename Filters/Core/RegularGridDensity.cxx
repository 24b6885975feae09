#include "RegularGridDensity.h"

#include "CellQuadrature.h"

namespace metropolis
{

RegularGridDensity::RegularGridDensity(const int dims[3],
  const glm::dvec3& origin,
  const glm::dvec3& spacing,
  const DensityField& field)
  : Origin(origin)
  , Spacing(spacing)
  , InverseSpacing(1.0 / spacing)
  , Field(&field)
{
  for (int a = 0; a < 3; ++a)
  {
    this->Dims[a] = dims[a];
  }
  this->PointStride[0] = 1;
  this->PointStride[1] = this->Dims[0];
  this->PointStride[2] = this->Dims[0] * this->Dims[1];
  this->CellStride[0] = 1;
  this->CellStride[1] = this->Dims[0] - 1;
  this->CellStride[2] = (this->Dims[0] - 1) * (this->Dims[1] - 1);
  this->InverseCellStride[0] =
    1.0 / static_cast<double>(std::max<std::int64_t>(1, this->CellStride[1]));
  this->InverseCellStride[1] =
    1.0 / static_cast<double>(std::max<std::int64_t>(1, this->Dims[1] - 1));
  this->Last = glm::dvec3(this->Dims[0] - 1, this->Dims[1] - 1, this->Dims[2] - 1);
  this->NarrowCells = this->CellStride[2] * (this->Dims[2] - 1) < (std::int64_t(1) << 32);
  this->RowDivider = NarrowDivider(static_cast<std::uint64_t>(this->CellStride[1]));
  this->SlabDivider = NarrowDivider(static_cast<std::uint64_t>(this->Dims[1] - 1));
}

glm::dvec3 RegularGridDensity::CellCorner(std::int64_t cell) const
{
  std::int64_t i, j, k;
  this->CellIndices(cell, i, j, k);
  return this->Origin + this->Spacing * glm::dvec3(i, j, k);
}

CellSummary RegularGridDensity::Summarize(std::int64_t cell, Cursor&) const
{
  CellSummary summary;
  if (this->Field->IsExcluded(cell))
  {
    summary.ThreeDimensional = false;
    return summary;
  }
  summary.Volume = this->Spacing.x * this->Spacing.y * this->Spacing.z;
  if (this->Field->CellCentred)
  {
    summary.Bound = this->Field->DensityAt(cell);
    summary.Mass = summary.Volume * summary.Bound;
    return summary;
  }
  std::int64_t i, j, k;
  this->CellIndices(cell, i, j, k);
  std::int64_t ids[8];
  this->CornerIds(i, j, k, ids);
  summary.Bound = this->Field->Bound(ids, 8);
  if (summary.Bound <= 0.0)
  {
    return summary;
  }
  if (this->Field->Mode == Classification::Pre)
  {
    // A trilinear box integrates to its volume times the mean of its corner values.
    double sum = 0.0;
    for (std::int64_t id : ids)
    {
      sum += this->Field->DensityAt(id);
    }
    summary.Mass = summary.Volume * sum / 8.0;
    return summary;
  }
  summary.Mass = summary.Volume * IntegrateOverUnitCube(
                                    [&](const glm::dvec3& r)
                                    {
                                      const double w[8] = { (1 - r.x) * (1 - r.y) * (1 - r.z),
                                        r.x * (1 - r.y) * (1 - r.z),
                                        (1 - r.x) * r.y * (1 - r.z),
                                        r.x * r.y * (1 - r.z),
                                        (1 - r.x) * (1 - r.y) * r.z,
                                        r.x * (1 - r.y) * r.z,
                                        (1 - r.x) * r.y * r.z,
                                        r.x * r.y * r.z };
                                      Evaluation e;
                                      this->Field->Interpolate(ids, w, 8, e);
                                      return e.Density;
                                    });
  return summary;
}

std::int64_t RegularGridDensity::NumberOfSites() const
{
  return this->Field->CellCentred ? this->NumberOfCells()
                                  : this->Dims[0] * this->Dims[1] * this->Dims[2];
}

glm::dvec3 RegularGridDensity::SitePosition(std::int64_t site) const
{
  if (this->Field->CellCentred)
  {
    return this->CellCorner(site) + 0.5 * this->Spacing;
  }
  const std::int64_t i = site % this->Dims[0];
  const std::int64_t j = (site / this->Dims[0]) % this->Dims[1];
  const std::int64_t k = site / this->PointStride[2];
  return this->Origin + this->Spacing * glm::dvec3(i, j, k);
}

} // namespace metropolis
