#include "MetropolisSamplerDistribution.h"

#include "Core/PointShare.h"
#include "MetropolisSamplerExecution.h"

#include <vtkAlgorithm.h>
#include <vtkCommunicator.h>
#include <vtkMultiProcessController.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace metropolis
{
namespace sampler
{

RankShare ShareOverRanks(const SamplerExecution& e, double mass, bool failed)
{
  RankShare share;
  vtkMultiProcessController* controller = e.Controller;
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();
  const double* b = e.PieceBounds;
  double local[8] = { mass, failed ? 1.0 : 0.0, b[0], b[1], b[2], b[3], b[4], b[5] };
  std::vector<double> all(8 * static_cast<std::size_t>(ranks));
  controller->AllGather(local, all.data(), 8);
  bool anyFailed = false;
  std::vector<double> masses(static_cast<std::size_t>(ranks));
  double bounds[6] = {
    VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN
  };
  for (int r = 0; r < ranks; ++r)
  {
    const double* v = all.data() + 8 * r;
    masses[static_cast<std::size_t>(r)] = v[0];
    share.GlobalMass += v[0];
    anyFailed = anyFailed || v[1] != 0.0;
    for (int a = 0; a < 3; ++a)
    {
      bounds[2 * a] = std::min(bounds[2 * a], v[2 + 2 * a]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], v[3 + 2 * a]);
    }
  }
  if (anyFailed)
  {
    if (!failed)
    {
      vtkErrorWithObjectMacro(e.Filter, "Another rank failed: nothing sampled (see its message).");
    }
    return share;
  }
  if (!(share.GlobalMass > 0.0))
  {
    vtkErrorWithObjectMacro(e.Filter,
      "The transfer function maps the whole data set (all pieces) to zero density: nothing "
      "to sample.");
    return share;
  }
  share.Points =
    metropolis::ShareByMass(masses, e.Options.Run.NumberOfPoints)[static_cast<std::size_t>(rank)];
  // Distinct, deterministic streams per rank.
  share.Seed = e.Options.Run.Seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(rank + 1));
  std::copy(bounds, bounds + 6, share.Bounds);
  share.Ok = true;
  return share;
}

RankShare SerialShare(const SamplerExecution& e, double mass)
{
  RankShare share;
  if (!(mass > 0.0))
  {
    vtkErrorWithObjectMacro(e.Filter,
      "The transfer function maps the whole data set to zero density: nothing to sample. "
      "Raise the function where the data's values lie.");
    return share;
  }
  share.Points = e.Options.Run.NumberOfPoints;
  share.Seed = e.Options.Run.Seed;
  share.GlobalMass = mass;
  std::copy(e.PieceBounds, e.PieceBounds + 6, share.Bounds);
  share.Ok = true;
  return share;
}

RampRange RangeOverRanks(const SamplerExecution& e, double lo, double hi, bool failed)
{
  const double local[3] = { -lo, hi, failed ? 1.0 : 0.0 };
  double global[3] = { 0, 0, 0 };
  e.Controller->AllReduce(local, global, 3, vtkCommunicator::MAX_OP);
  if (global[2] != 0.0 && !failed)
  {
    vtkErrorWithObjectMacro(e.Filter, "Another rank failed: nothing sampled (see its message).");
  }
  return { global[2] == 0.0, -global[0], global[1] };
}

PendingCollectives::~PendingCollectives()
{
  const SamplerExecution& e = this->Execution;
  if (e.RangeOverRanks() && !this->Ranged)
  {
    RangeOverRanks(
      e, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), true);
  }
  if (e.Distributed() && !this->Shared)
  {
    ShareOverRanks(e, 0.0, true);
  }
}

} // namespace sampler
} // namespace metropolis
