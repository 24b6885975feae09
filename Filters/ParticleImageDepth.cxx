#include "ParticleImageDepth.h"

#include "MetropolisPipelineHelpers.h"

#include <vtkDataSet.h>
#include <vtkPointSet.h>

#include <algorithm>
#include <cmath>

namespace metropolis
{

GridDepth DepthFromGrid(const ParticleImageExecution& e,
  bool fastPaths,
  std::vector<SupportMaskCache>& masks,
  std::vector<double> buffer)
{
  GridDepth grid;
  grid.ZMax = std::move(buffer);
  grid.ZMax.assign(e.Pixels, -INFINITY);
  if (e.Sources.empty())
  {
    return grid;
  }
  grid.SupportCells = 0;
  grid.From = "Grid";
  masks.resize(e.Sources.size());
  for (std::size_t leafIndex = 0; leafIndex < e.Sources.size(); ++leafIndex)
  {
    vtkDataSet* leaf = e.Sources[leafIndex];
    if (leaf->GetNumberOfCells() == 0)
    {
      continue;
    }
    if (IsObliqueImage(leaf))
    {
      ++grid.ObliqueLeaves;
      continue;
    }
    SupportDepthResult depth;
    if (!ComputeSupportDepth(
          { leaf, &e.Plane, fastPaths, e.Threads, &masks[leafIndex] }, depth, grid.Error))
    {
      grid.Failed = true;
      return grid;
    }
    for (std::size_t p = 0; p < e.Pixels; ++p)
    {
      if (!std::isnan(depth.ZMax[p]))
      {
        grid.ZMax[p] = std::max(grid.ZMax[p], depth.ZMax[p]);
      }
    }
    grid.SupportCells += depth.SupportCells;
    grid.From = e.Sources.size() == 1 ? depth.Method : "Grid (composite)";
  }
  return grid;
}

void DeepestPoints(const ParticleImageExecution& e,
  const PointLeaf& part,
  const double* occluder,
  std::vector<double>& scratch,
  std::vector<double>& depth)
{
  WithPointAccess(part.Data->GetPoints(),
    [&](auto&& point)
    {
      ZMaxFromPoints(
        e.Plane, static_cast<std::uint64_t>(part.Size), point, scratch, -INFINITY, occluder);
      for (std::size_t p = 0; p < e.Pixels; ++p)
      {
        depth[p] = std::max(depth[p], scratch[p]);
      }
    });
}

void FirstSweepZMax(const std::vector<double>& fromGrid, std::vector<double>& zmax)
{
  zmax.assign(fromGrid.size(), std::nan(""));
  for (std::size_t p = 0; p < fromGrid.size(); ++p)
  {
    if (std::isfinite(fromGrid[p]))
    {
      zmax[p] = fromGrid[p];
    }
  }
}

bool SecondSweepZMax(const std::vector<double>& fromPoints, std::vector<double>& zmax)
{
  bool pending = false;
  for (std::size_t p = 0; p < zmax.size(); ++p)
  {
    const bool waiting = std::isnan(zmax[p]) && std::isfinite(fromPoints[p]);
    pending = pending || waiting;
    zmax[p] = waiting ? fromPoints[p] : std::nan("");
  }
  return pending;
}

void FinalZMax(const std::vector<double>& fromGrid,
  const std::vector<double>& fromPoints,
  std::vector<double>& zmax)
{
  for (std::size_t p = 0; p < zmax.size(); ++p)
  {
    zmax[p] = std::isfinite(fromGrid[p]) ? fromGrid[p]
                                         : (std::isfinite(fromPoints[p]) ? fromPoints[p] : 0.0);
  }
}

} // namespace metropolis
