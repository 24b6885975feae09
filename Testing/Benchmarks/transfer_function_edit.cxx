// What an edit of the transfer function costs a re-execution (issue 28: no new allocation
// when the sizes did not change). The sampler at its defaults on the tornado's
// VelocityMagnitude through the funnel (0:0, 0.2:0, 0.32:1), NumberOfPoints points; after
// the first execution, rounds that each move the funnel's lower edge (0.2 <-> 0.2 + 1e-3,
// as a drag in the opacity editor does: a new set-up of about the same support) and rounds
// that change only the Seed (the draws alone, the set-up kept), alternating. Printed per
// kind: the median seconds, the minor page faults (each a fresh page the kernel zeroed; a
// huge page counts once) and the growth of the peak resident memory, with the sampler's
// counters (set-ups built, output arrays written again).
//
//   MetropolisTransferFunctionEdit [--dimension 512] [--points 1000000] [--threads 2]
//                                  [--rounds 3] [--hold-field 0]
//
// --hold-field 1: hold port 1's Density between executions, as a representation showing
// port 1 does (then its floats cannot be written again and a new array is made).
// Exit status 1 when an edit did not build a set-up or a round returned the wrong number of
// points.
#include "benchmark_process.h"
#include "benchmark_volumes.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkDataSet.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
using benchmark_process::Median;
using benchmark_process::Now;
using benchmark_process::Status;

long MinorFaults()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

} // namespace

int main(int argc, char* argv[])
{
  int dimension = 512, threads = 2, rounds = 3, holdField = 0;
  long points = 1000000;
  for (int a = 1; a + 1 < argc; a += 2)
  {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--dimension")
      dimension = std::atoi(value.c_str());
    else if (key == "--points")
      points = std::atol(value.c_str());
    else if (key == "--threads")
      threads = std::atoi(value.c_str());
    else if (key == "--rounds")
      rounds = std::atoi(value.c_str());
    else if (key == "--hold-field")
      holdField = std::atoi(value.c_str());
    else
    {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  BenchmarkVolume volume;
  volume.Build("tornado", "", dimension);
  volume.Source->Update();
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(volume.Source->GetOutputPort());
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, volume.ArrayName.c_str());
  sampler->SetTransferFunction(volume.Function);
  sampler->SetNumberOfPoints(points);
  sampler->SetNumberOfThreads(threads);
  const double inputBytes = 4.0 * dimension * dimension * static_cast<double>(dimension);
  double start = Now();
  sampler->Update();
  const double first = Now() - start;
  std::printf("tornado %d^3, %ld points, %d thread(s), %d rounds: first execution %.3f s, peak "
              "%.2f GB (the input's array %.2f GB)\n",
    dimension,
    points,
    threads,
    rounds,
    first,
    Status("VmHWM") / 1e9,
    inputBytes / 1e9);
  bool good = true;
  std::vector<double> editSeconds, editFaults, seedSeconds, seedFaults, editGrowth;
  vtkSmartPointer<vtkDataArray> held;
  for (int r = 0; r < 2 * rounds; ++r)
  {
    const bool edit = r % 2 == 0;
    if (holdField)
    {
      vtkDataSet* field = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1));
      held = field ? field->GetPointData()->GetArray("Density") : nullptr;
    }
    const vtkIdType setUps = sampler->GetNumberOfSetUps();
    if (edit)
    {
      const double low = (r / 2) % 2 == 0 ? 0.2 + 1e-3 : 0.2;
      volume.Function->RemoveAllPoints();
      volume.Function->AddPoint(0.0, 0.0);
      volume.Function->AddPoint(low, 0.0);
      volume.Function->AddPoint(0.32, 1.0);
    }
    else
    {
      sampler->SetSeed(static_cast<std::uint64_t>(r + 2));
    }
    const long faults = MinorFaults();
    const double peak = Status("VmHWM");
    start = Now();
    sampler->Update();
    const double seconds = Now() - start;
    const double faulted = static_cast<double>(MinorFaults() - faults);
    auto* out = vtkPolyData::SafeDownCast(sampler->GetOutputDataObject(0));
    good = good && out && out->GetNumberOfPoints() == points;
    good = good && (sampler->GetNumberOfSetUps() == setUps + (edit ? 1 : 0));
    (edit ? editSeconds : seedSeconds).push_back(seconds);
    (edit ? editFaults : seedFaults).push_back(faulted);
    if (edit)
    {
      editGrowth.push_back(Status("VmHWM") - peak);
    }
    std::printf("  round %d (%s): %.3f s, %.0f minor faults\n",
      r + 1,
      edit ? "transfer function" : "seed",
      seconds,
      faulted);
  }
  std::printf("transfer-function edit: %.3f s, %.0f minor faults, peak +%.0f MB; seed only: "
              "%.3f s, %.0f minor faults; set-ups %lld, output arrays reused %lld\n",
    Median(editSeconds),
    Median(editFaults),
    Median(editGrowth) / 1e6,
    Median(seedSeconds),
    Median(seedFaults),
    static_cast<long long>(sampler->GetNumberOfSetUps()),
    static_cast<long long>(sampler->GetNumberOfOutputArraysReused()));
  if (!good)
  {
    std::fprintf(stderr, "an edit built no set-up, or a round returned the wrong number of points\n");
    return 1;
  }
  return 0;
}
