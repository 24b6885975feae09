#include "ParticleImageReduction.h"

#include <vtkCommunicator.h>
#include <vtkObject.h>

namespace metropolis
{

RankCheckpoint::~RankCheckpoint()
{
  if (this->Controller && !this->Checked)
  {
    this->Pass(true);
  }
}

bool RankCheckpoint::Pass(bool failed)
{
  this->Checked = true;
  const int local = failed ? 1 : 0;
  int global = 0;
  this->Controller->AllReduce(&local, &global, 1, vtkCommunicator::MAX_OP);
  if (global && !failed)
  {
    vtkErrorWithObjectMacro(this->Self, "Another rank failed: no image (see its message).");
  }
  return global == 0;
}

std::int64_t SupportCellsOverRanks(vtkMultiProcessController* controller, std::int64_t cells)
{
  const long long local = cells;
  long long total = 0;
  controller->AllReduce(&local, &total, 1, vtkCommunicator::SUM_OP);
  return cells >= 0 ? total : -1;
}

bool ColoredOnAllRanks(vtkMultiProcessController* controller, bool colored, bool hasPoints)
{
  const int local = (!hasPoints || colored) ? 1 : 0;
  int all = 0;
  controller->AllReduce(&local, &all, 1, vtkCommunicator::MIN_OP);
  return all == 1;
}

PointTally ReduceImage(vtkMultiProcessController* controller,
  PixelSums& sums,
  bool colored,
  std::size_t pixels,
  const PointTally& local)
{
  if (sums.Model != RenderingModel::XRay && colored && sums.ColorSum.empty())
  {
    sums.ColorSum.assign(3 * pixels, 0.0);
  }
  ReduceVector(controller, sums.Count, vtkCommunicator::SUM_OP);
  for (std::vector<double>* v :
    { &sums.DensitySum, &sums.WeightSum, &sums.WeightedDensitySum, &sums.ColorSum })
  {
    ReduceVector(controller, *v, vtkCommunicator::SUM_OP);
  }
  const std::uint64_t counts[3] = { local.Points, local.Outside, local.Occluded };
  std::uint64_t total[3] = { 0, 0, 0 };
  controller->AllReduce(counts, total, 3, vtkCommunicator::SUM_OP);
  return PointTally{ total[0], total[1], total[2] };
}

} // namespace metropolis
