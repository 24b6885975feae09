#include "ParticleImageRun.h"

#include "ParticleImageDepth.h"
#include "ParticleImageEmission.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkCommunicator.h>
#include <vtkInformation.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace metropolis
{

void ParticleImageRun::Reset()
{
  ParticleImageRun fresh;
  // The buffers move into the fresh state emptied (their memory kept).
  auto keep = [](std::vector<double>& to, std::vector<double>& from)
  {
    to.swap(from);
    to.clear();
  };
  for (auto member : { &PixelSums::DensitySum,
         &PixelSums::WeightSum,
         &PixelSums::WeightedDensitySum,
         &PixelSums::ZMax,
         &PixelSums::ColorSum })
  {
    keep(fresh.Sums.*member, this->Sums.*member);
  }
  fresh.Sums.Count.swap(this->Sums.Count);
  fresh.Sums.Count.clear();
  keep(fresh.FromGrid, this->FromGrid);
  keep(fresh.FromPoints, this->FromPoints);
  fresh.Emission = std::move(this->Emission);
  fresh.Image = std::move(this->Image);
  fresh.Scratch = std::move(this->Scratch);
  fresh.Masks = std::move(this->Masks);
  *this = std::move(fresh);
}

void ParticleImageRun::EndExecution(vtkInformation* request,
  vtkInformation* inputInfo,
  bool continuing)
{
  if (continuing)
  {
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return;
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  if (this->Active && inputInfo)
  {
    const int whole[2] = { 0, 1 };
    inputInfo->Set(vtkMetropolisSamplingKeys::PASS(), whole, 2);
  }
  this->Reset();
}

bool ParticleImageRun::BeginLocal(const ParticleImageExecution& e,
  RenderingModel model,
  bool fastPaths,
  std::string& error)
{
  this->Sums.Model = model;
  if (!this->Attenuated())
  {
    return true;
  }
  GridDepth grid = DepthFromGrid(e, fastPaths, this->Masks, std::move(this->FromGrid));
  this->FromGrid = std::move(grid.ZMax);
  this->FromPoints.assign(e.Pixels, -INFINITY);
  this->SupportCells = grid.SupportCells;
  this->ZMaxFrom = grid.ObliqueLeaves > 0 && grid.SupportCells == 0 ? "Points" : grid.From;
  this->ObliqueSources = grid.ObliqueLeaves;
  error = grid.Error;
  return !grid.Failed;
}

void ParticleImageRun::BeginShared(ParticleImageExecution& e, bool countAttenuated)
{
  this->Colored = e.Colors;
  if (e.Controller)
  {
    if (this->Attenuated())
    {
      ReduceVector(e.Controller, this->FromGrid, vtkCommunicator::MAX_OP);
      this->SupportCells = SupportCellsOverRanks(e.Controller, this->SupportCells);
    }
    this->Colored = ColoredOnAllRanks(e.Controller, this->Colored, e.Points > 0);
  }
  this->Sums.Occluder = std::move(e.Occluder);
  this->Sums.CountAttenuated = countAttenuated;
  if (this->Emitting())
  {
    ClearImage(this->Emission, e.Pixels);
    return;
  }
  ResetSums(e.Plane, this->Sums, this->Colored);
  if (this->Attenuated())
  {
    FirstSweepZMax(this->FromGrid, this->Sums.ZMax);
  }
}

void ParticleImageRun::AccumulatePass(const ParticleImageExecution& e, double attenuation)
{
  if (this->Emitting())
  {
    // Each pass its own picture, with its own share of optical depth; averaged at the end.
    const double share = EmissionShare(e);
    this->LargestShare = std::max(this->LargestShare, share);
    const EmissionAbsorptionImage pass =
      CompositeExecution(e, this->Colored, share, this->Sums.Occluder, this->Scratch.Composite);
    AddImage(this->Emission, pass);
    ++this->EmissionPasses;
    this->Tally.Points += static_cast<std::uint64_t>(e.Points);
    this->Tally.Outside += pass.Outside;
    this->Tally.Occluded += pass.Occluded;
    return;
  }
  const bool firstSweep = this->Sweep == 0;
  if (firstSweep && this->Attenuated())
  {
    const double* occluder = this->Sums.Occluder.empty() ? nullptr : this->Sums.Occluder.data();
    for (const PointLeaf& part : e.Parts)
    {
      if (part.Size > 0)
      {
        DeepestPoints(e, part, occluder, this->Scratch.Depth, this->FromPoints);
      }
    }
  }
  const PointTally left = this->AccumulatePoints(e, attenuation);
  if (firstSweep)
  {
    this->Tally.Points += static_cast<std::uint64_t>(e.Points);
    this->Tally.Outside += left.Outside;
    this->Tally.Occluded += left.Occluded;
  }
}

PointTally ParticleImageRun::AccumulatePoints(const ParticleImageExecution& e, double attenuation)
{
  // The core counts the points it leaves out into the sums: from zero, this call's.
  this->Sums.Outside = 0;
  this->Sums.Occluded = 0;
  for (const PointLeaf& part : e.Parts)
  {
    if (part.Size == 0)
    {
      continue;
    }
    PointColors colors = this->Colored ? part.Colors : PointColors();
    if (e.Shading.On && e.Normals)
    {
      colors.Normals = part.Normals;
      colors.Shading = &e.Shading;
    }
    WithPointAccess(part.Data->GetPoints(),
      [&](auto&& point)
      {
        AccumulateMore(e.Plane,
          static_cast<std::uint64_t>(part.Size),
          point,
          part.Density,
          attenuation,
          this->Sums,
          colors);
      });
  }
  PointTally left;
  left.Outside = this->Sums.Outside;
  left.Occluded = this->Sums.Occluded;
  return left;
}

ParticleImageRun::Next ParticleImageRun::FinishPass(const ParticleImageExecution& e,
  int passes,
  double attenuation)
{
  if (this->Pass + 1 < passes)
  {
    ++this->Pass;
    return Next::Pass;
  }
  if (!this->Attenuated())
  {
    return Next::Image;
  }
  if (this->Sweep == 0)
  {
    if (e.Controller)
    {
      ReduceVector(e.Controller, this->FromPoints, vtkCommunicator::MAX_OP);
    }
    // Pixels with points but no z_max from the grid: weight their points with the
    // points' z_max.
    if (SecondSweepZMax(this->FromPoints, this->Sums.ZMax))
    {
      this->Sweep = 1;
      this->Pass = 0;
      if (passes > 1)
      {
        return Next::Sweep;
      }
      this->AccumulatePass(e, attenuation);
    }
  }
  FinalZMax(this->FromGrid, this->FromPoints, this->Sums.ZMax);
  return Next::Image;
}

PointTally ParticleImageRun::ReduceOverRanks(const ParticleImageExecution& e)
{
  if (this->Emitting())
  {
    if (this->EmissionPasses > 1)
    {
      ScaleImage(this->Emission, 1.0 / this->EmissionPasses);
    }
    if (!e.Controller)
    {
      return this->Tally;
    }
    CompositeOverRanks(e.Controller, this->Emission);
    double share = this->LargestShare;
    e.Controller->AllReduce(&this->LargestShare, &share, 1, vtkCommunicator::MAX_OP);
    this->LargestShare = share;
    const std::uint64_t local[3] = {
      this->Tally.Points, this->Tally.Outside, this->Tally.Occluded
    };
    std::uint64_t total[3] = { 0, 0, 0 };
    e.Controller->AllReduce(local, total, 3, vtkCommunicator::SUM_OP);
    return PointTally{ total[0], total[1], total[2] };
  }
  if (!e.Controller)
  {
    return this->Tally;
  }
  return ReduceImage(e.Controller, this->Sums, this->Colored, e.Pixels, this->Tally);
}

} // namespace metropolis
