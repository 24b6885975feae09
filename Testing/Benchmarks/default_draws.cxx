// The default draws against the plain loop (issue 28's target: the default at least as fast
// as the loop at 256^3 on 1 thread, and 1.8x that on 2).
//
// The sampler at its defaults (SamplingMethod Automatic, which draws independently by mass
// on the tornado) on vtkTornadoSource's VelocityMagnitude through the funnel (0:0, 0.2:0,
// 0.32:1), re-executed with a new Seed each round: the set-up and Automatic's choice are
// kept. The sampler writes its output into its last output's arrays where nobody else holds
// them (vtkMetropolisPointSampler::GetNumberOfOutputArraysReused); with --hold-outputs 1
// this program holds the last output (a shallow copy, as a downstream filter does), so
// each execution's output is new and its fresh pages are counted in. Beside it, in the same process
// and in alternating rounds, PlainLoop below, the 40-line Metropolis loop of Docs/PERFORMANCE.md:
// one chain a thread, uniform steps of 5 cells, a jump to a uniform position with
// probability 1/30, trilinear rho on a float grid (rho precomputed, outside its timing),
// every step binned into a 512 x 512 count image (one a thread). It writes no point cloud.
// Printed per thread count: the median over rounds of each one's points (steps) per second
// and of the ratio sampler / loop in the same round.
//
//   MetropolisDefaultDraws [--dimension 256] [--points 20000000] [--threads 1,2] [--rounds 5]
//                          [--jump-interval 30] [--hold-outputs 0] [--block-minimum V]
//
// --block-minimum sets BlockDrawMinimumVertices (0: the draws by blocks at any size; the
// default 2^25 keeps a 256^3 volume on the draws by mass).
//
// --jump-interval N: the loop jumps with probability 1/N (0: never, a pure random walk,
// which stays in cache far more).
//
// Exit status 1 when a run returns the wrong number of points or the loop's image does not
// hold every step.
#include "benchmark_process.h"
#include "benchmark_volumes.h"
#include "plain_loop.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkPolyData.h>

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

using benchmark_process::Median;
using benchmark_process::Now;

namespace
{

// ---- The plain loop (Docs/PERFORMANCE.md, "The default draws against the plain loop"), with
// plain_loop.h's xoshiro256+ and trilinear rho ----
/// n steps of one chain, each binned into `image` (w x w counts over the grid's x and y).
void PlainLoop(const float* rho,
  long d,
  long n,
  std::uint64_t seed,
  int w,
  std::uint32_t* image,
  double jump = 1.0 / 30.0)
{
  plain_loop::Xoshiro rng(seed);
  const double last = static_cast<double>(d - 1), lambda = 5.0, toPixel = w / last;
  double x = 0, y = 0, z = 0, r = 0;
  while (!(r > 0)) // a start where rho > 0
  {
    x = rng.Uniform() * last, y = rng.Uniform() * last, z = rng.Uniform() * last;
    r = plain_loop::Trilinear(rho, d, x, y, z);
  }
  for (long step = 0; step < n; ++step)
  {
    double px, py, pz;
    if (rng.Uniform() < jump) // a jump to a uniform position of the grid
    {
      px = rng.Uniform() * last, py = rng.Uniform() * last, pz = rng.Uniform() * last;
    }
    else // a walk step
    {
      px = x + lambda * (2 * rng.Uniform() - 1), py = y + lambda * (2 * rng.Uniform() - 1);
      pz = z + lambda * (2 * rng.Uniform() - 1);
    }
    if (px >= 0 && py >= 0 && pz >= 0 && px <= last && py <= last && pz <= last)
    {
      const double q = plain_loop::Trilinear(rho, d, px, py, pz);
      if (q > 0 && (q >= r || rng.Uniform() * r < q))
      {
        x = px, y = py, z = pz, r = q;
      }
    }
    const int i = std::min(static_cast<int>(x * toPixel), w - 1);
    const int j = std::min(static_cast<int>(y * toPixel), w - 1);
    ++image[i + static_cast<long>(w) * j];
  }
}
// ---- end of the plain loop --------------------------------------------------------------

std::vector<int> Ints(const std::string& s)
{
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
  {
    out.push_back(std::atoi(item.c_str()));
  }
  return out;
}

} // namespace

int main(int argc, char* argv[])
{
  int dimension = 256, rounds = 5, jumpInterval = 30, holdOutputs = 0;
  long blockMinimum = -1;
  long points = 20000000;
  std::vector<int> threadCounts = { 1, 2 };
  for (int a = 1; a + 1 < argc; a += 2)
  {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--dimension")
      dimension = std::atoi(value.c_str());
    else if (key == "--points")
      points = std::atol(value.c_str());
    else if (key == "--threads")
      threadCounts = Ints(value);
    else if (key == "--rounds")
      rounds = std::atoi(value.c_str());
    else if (key == "--jump-interval")
      jumpInterval = std::atoi(value.c_str());
    else if (key == "--hold-outputs")
      holdOutputs = std::atoi(value.c_str());
    else if (key == "--block-minimum")
      blockMinimum = std::atol(value.c_str());
    else
    {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  BenchmarkVolume volume;
  volume.Build("tornado", "", dimension);
  volume.Source->Update();
  auto* grid = vtkImageData::SafeDownCast(volume.Source->GetOutputDataObject(0));
  vtkDataArray* magnitude = grid->GetPointData()->GetArray(volume.ArrayName.c_str());
  const long d = dimension, vertices = d * d * d;
  std::vector<float> rho(static_cast<std::size_t>(vertices));
  for (long v = 0; v < vertices; ++v)
  {
    rho[v] = static_cast<float>(volume.Function->GetValue(magnitude->GetComponent(v, 0)));
  }
  const int w = 512;
  bool good = true;
  std::printf("tornado %d^3, %ld points, %d rounds (machine: see Docs/PERFORMANCE.md)\n",
    dimension,
    points,
    rounds);
  for (int threads : threadCounts)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetInputConnection(volume.Source->GetOutputPort());
    sampler->SetInputArrayToProcess(
      0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, volume.ArrayName.c_str());
    sampler->SetTransferFunction(volume.Function);
    sampler->SetNumberOfPoints(points);
    sampler->SetNumberOfThreads(threads);
    if (blockMinimum >= 0)
    {
      sampler->SetBlockDrawMinimumVertices(blockMinimum);
    }
    double start = Now();
    sampler->Update(); // the set-up, Automatic's pilots and the first draws
    const double first = Now() - start;
    vtkAbstractArray* used =
      sampler->GetOutputDataObject(0)->GetFieldData()->GetAbstractArray("SamplingMethod");
    const std::string method = used ? used->GetVariantValue(0).ToString() : "?";
    std::vector<double> samplerRate, loopRate, ratio;
    vtkNew<vtkPolyData> held; // --hold-outputs 1: the last output, as a downstream filter holds it
    for (int r = 0; r < rounds; ++r)
    {
      if (holdOutputs)
      {
        held->ShallowCopy(sampler->GetOutputDataObject(0));
      }
      sampler->SetSeed(static_cast<std::uint64_t>(r + 2));
      start = Now();
      sampler->Update();
      const double drawn = Now() - start;
      auto* out = vtkPolyData::SafeDownCast(sampler->GetOutputDataObject(0));
      good = good && out && out->GetNumberOfPoints() == points;
      std::vector<std::vector<std::uint32_t>> images(
        static_cast<std::size_t>(threads), std::vector<std::uint32_t>(w * w, 0u));
      start = Now();
#pragma omp parallel num_threads(threads)
      {
        const int t = omp_get_thread_num();
        const long begin = points * t / threads, end = points * (t + 1) / threads;
        PlainLoop(rho.data(),
          d,
          end - begin,
          1234 + 17 * r + t,
          w,
          images[t].data(),
          jumpInterval > 0 ? 1.0 / jumpInterval : 0.0);
      }
      const double looped = Now() - start;
      std::uint64_t binned = 0;
      for (const auto& image : images)
      {
        for (std::uint32_t c : image)
        {
          binned += c;
        }
      }
      good = good && binned == static_cast<std::uint64_t>(points);
      samplerRate.push_back(points / drawn * 1e-6);
      loopRate.push_back(points / looped * 1e-6);
      ratio.push_back(looped / drawn);
      std::printf(
        "  %d thread(s), round %d: sampler %.3f s, loop %.3f s\n", threads, r + 1, drawn, looped);
    }
    std::printf("%d thread(s): first execution %.2f s; re-executions %.2f M points/s, loop %.2f "
                "M steps/s, ratio %.2f; output arrays reused %lld, recycled %lld; %s\n",
      threads,
      first,
      Median(samplerRate),
      Median(loopRate),
      Median(ratio),
      static_cast<long long>(sampler->GetNumberOfOutputArraysReused()),
      static_cast<long long>(sampler->GetNumberOfOutputArraysRecycled()),
      method.c_str());
  }
  if (!good)
  {
    std::fprintf(stderr, "a run returned the wrong number of points, or the loop lost steps\n");
    return 1;
  }
  return 0;
}
