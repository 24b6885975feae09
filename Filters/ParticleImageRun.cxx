#include "ParticleImageRun.h"

#include "ParticleImageDepth.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkCommunicator.h>
#include <vtkInformation.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>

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
  this->ZMaxFrom = grid.From;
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
  ResetSums(e.Plane, this->Sums, this->Colored);
  if (this->Attenuated())
  {
    FirstSweepZMax(this->FromGrid, this->Sums.ZMax);
  }
}

void ParticleImageRun::AccumulatePass(const ParticleImageExecution& e, double attenuation)
{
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
    const PointColors colors = this->Colored ? part.Colors : PointColors();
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
  if (!e.Controller)
  {
    return this->Tally;
  }
  return ReduceImage(e.Controller, this->Sums, this->Colored, e.Pixels, this->Tally);
}

} // namespace metropolis
