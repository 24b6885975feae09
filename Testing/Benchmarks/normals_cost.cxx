// What GenerateNormals costs: seconds and peak memory of one execution with and without the
// normals, on the tornado's image data (VelocityMagnitude through the funnel 0:0, 0.2:0,
// 0.32:1; dimension^3 points) and on a tetrahedral mesh of it (vtkDataSetTriangleFilter of
// a tetra-dimension^3 tornado: 5 tetrahedra a voxel, the tetrahedral fast path).
//
// Per grid, one execution sets up (untimed: the set-up and SamplingMethod Automatic's
// pilots); then in each round one execution without normals and one with, on the same Seed
// (the same points: the set-up and the method's choice are reused, the chains restart),
// each with the previous output released and VmHWM reset (/proc/self/clear_refs) just
// before it; which of the two goes first alternates. Printed: the median seconds of each,
// the median over rounds of their difference per point, each execution's peak beyond the
// resident memory before it (the input and set-up are resident) and the difference per
// point. Exit status 1 when a run returns the wrong number of points, rebuilds the
// set-up, or the normals run lacks its arrays.
//
//   MetropolisNormalsCost [--dimension 256] [--points 10000000] [--tetra-dimension 64]
//                         [--tetra-points 2000000] [--threads 2] [--rounds 3]
#include "benchmark_process.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkTornadoSource.h"

#include <vtkDataSetTriangleFilter.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace
{

using benchmark_process::Now;
using benchmark_process::Status;

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Run
{
  double Seconds = 0.0;
  double Beyond = 0.0; ///< peak minus the resident memory before
  bool Ok = false;
};

Run Execute(vtkMetropolisPointSampler* sampler, bool normals, vtkIdType points)
{
  sampler->GetOutput()->Initialize(); // the previous output's memory is not this run's
  sampler->SetGenerateNormals(normals);
  Run run;
  const double before = Status("VmRSS");
  std::ofstream("/proc/self/clear_refs") << "5";
  const double start = Now();
  sampler->Update();
  run.Seconds = Now() - start;
  run.Beyond = Status("VmHWM") - before;
  vtkPolyData* out = sampler->GetOutput();
  const bool arrays = (out->GetPointData()->GetNormals() != nullptr) &&
                      (out->GetPointData()->GetArray("GradientMagnitude") != nullptr);
  run.Ok = out->GetNumberOfPoints() == points && arrays == normals;
  return run;
}

// The rounds on one input: false when a run failed or the set-up was rebuilt.
bool Measure(const char* name, vtkDataObject* input, vtkIdType points, int threads, int rounds)
{
  vtkNew<vtkPiecewiseFunction> funnel;
  funnel->AddPoint(0.0, 0.0);
  funnel->AddPoint(0.2, 0.0);
  funnel->AddPoint(0.32, 1.0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(input);
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
  sampler->SetTransferFunction(funnel);
  sampler->SetNumberOfPoints(points);
  sampler->SetNumberOfThreads(threads);
  sampler->Update(); // the set-up
  const vtkIdType setUps = sampler->GetNumberOfSetUps();
  std::vector<double> off, on, offMemory, onMemory, difference;
  bool ok = true;
  for (int r = 0; r < rounds; ++r)
  {
    // Alternate which goes first, so that a drift of the (shared) machine falls on both.
    const bool offFirst = r % 2 == 0;
    const Run first = Execute(sampler, !offFirst, points);
    const Run second = Execute(sampler, offFirst, points);
    const Run& without = offFirst ? first : second;
    const Run& with = offFirst ? second : first;
    difference.push_back(with.Seconds - without.Seconds);
    ok = ok && without.Ok && with.Ok && sampler->GetNumberOfSetUps() == setUps;
    off.push_back(without.Seconds);
    on.push_back(with.Seconds);
    offMemory.push_back(without.Beyond);
    onMemory.push_back(with.Beyond);
  }
  const double t0 = Median(off), t1 = Median(on);
  const double m0 = Median(offMemory) / 1e6, m1 = Median(onMemory) / 1e6;
  std::printf("%-26s %10lld %8d | %8.3f %8.3f %8.1f | %9.1f %9.1f %7.1f\n",
    name,
    static_cast<long long>(points),
    threads,
    t0,
    t1,
    Median(difference) * 1e9 / static_cast<double>(points),
    m0,
    m1,
    (m1 - m0) * 1e6 / static_cast<double>(points));
  std::fflush(stdout);
  return ok;
}

} // namespace

int main(int argc, char* argv[])
{
  int dimension = 256, tetraDimension = 64, threads = 2, rounds = 3;
  long long points = 10000000, tetraPoints = 2000000;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string key = argv[i];
    const long long value = std::stoll(argv[i + 1]);
    if (key == "--dimension")
      dimension = static_cast<int>(value);
    else if (key == "--points")
      points = value;
    else if (key == "--tetra-dimension")
      tetraDimension = static_cast<int>(value);
    else if (key == "--tetra-points")
      tetraPoints = value;
    else if (key == "--threads")
      threads = static_cast<int>(value);
    else if (key == "--rounds")
      rounds = static_cast<int>(value);
    else
    {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::printf("%-26s %10s %8s | %8s %8s %8s | %9s %9s %7s\n",
    "input",
    "points",
    "threads",
    "off s",
    "on s",
    "ns/point",
    "off MB",
    "on MB",
    "B/point");
  bool ok = true;
  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);
  tornado->Update();
  const std::string image = "image " + std::to_string(dimension) + "^3";
  ok = Measure(image.c_str(), tornado->GetOutput(), points, threads, rounds) && ok;
  vtkNew<vtkTornadoSource> small;
  small->SetDimensions(tetraDimension, tetraDimension, tetraDimension);
  vtkNew<vtkDataSetTriangleFilter> tetrahedralise;
  tetrahedralise->SetInputConnection(small->GetOutputPort());
  tetrahedralise->Update();
  vtkUnstructuredGrid* mesh = tetrahedralise->GetOutput();
  const std::string tetrahedra = std::to_string(mesh->GetNumberOfCells()) + " tetrahedra";
  ok = Measure(tetrahedra.c_str(), mesh, tetraPoints, threads, rounds) && ok;
  if (!ok)
  {
    std::fprintf(stderr, "a run failed, returned the wrong points or arrays, or set up again\n");
  }
  return ok ? 0 : 1;
}
