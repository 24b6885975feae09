// What bounds a large volume's set-up on this machine (issue 28), side by side in one process:
//   - fresh pages: `--megabytes` of new memory written once, a page at a time, with 4 KiB
//     pages and with transparent huge pages (metropolis::AllocateLarge, as port 1's Density
//     and the sampler's tables get it), each round a new allocation; with `--pause S` the
//     process sleeps S seconds between rounds, long enough for a VM's free page reporting
//     to hand the freed memory back to the host (the next round's pages are then as new
//     as a fresh process's);
//   - the transfer function over the tornado's floats (the funnel 0.2 -> 0.32) into floats,
//     as the pre-classification does: the node-by-node formula (the lookup by binary search
//     and the midpoint remap every time, as the core evaluated it before issue 28) against
//     metropolis::TransferFunction's prepared lookup, beside one read pass; the two must
//     give the same floats bit for bit (exit status 1 otherwise).
//
//   MetropolisFirstTouch [--megabytes 4096] [--dimension 512] [--threads 2] [--rounds 3]
//                        [--pause 0]
#include "LargeAllocation.h"
#include "TransferFunction.h"
#include "benchmark_process.h"
#include "vtkTornadoSource.h"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace
{
using benchmark_process::Now;

// Seconds to write one byte a 4 KiB page of `bytes` new bytes on `threads` threads: the
// kernel's page faults and zeroing, and on a VM the host's backing of the pages.
double TouchFresh(std::size_t bytes, bool huge, int threads)
{
  const double t = Now();
  char* p = nullptr;
  if (huge)
  {
    p = static_cast<char*>(metropolis::AllocateLarge(bytes));
  }
  else
  {
#if defined(__linux__)
    void* m = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    p = m == MAP_FAILED ? nullptr : static_cast<char*>(m);
#if defined(MADV_NOHUGEPAGE)
    if (p)
    {
      madvise(p, bytes, MADV_NOHUGEPAGE);
    }
#endif
#else
    p = static_cast<char*>(std::malloc(bytes));
#endif
  }
  if (!p)
  {
    return -1.0;
  }
  const std::int64_t pages = static_cast<std::int64_t>(bytes / 4096);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < pages; ++i)
  {
    p[4096 * i] = 1;
  }
  const double seconds = Now() - t;
  if (huge)
  {
    std::free(p);
  }
  else
  {
#if defined(__linux__)
    munmap(p, bytes);
#else
    std::free(p);
#endif
  }
  return seconds;
}

// The transfer function as the core evaluated it before issue 28, node by node.
double NodeByNode(const std::vector<metropolis::TransferFunctionNode>& nodes, double x)
{
  const std::size_t n = nodes.size();
  const auto it = std::lower_bound(nodes.begin(),
    nodes.end(),
    x,
    [](const metropolis::TransferFunctionNode& node, double v) { return node.X < v; });
  const std::size_t idx = static_cast<std::size_t>(it - nodes.begin());
  if (idx >= n)
  {
    return nodes[n - 1].Y;
  }
  if (idx == 0)
  {
    return nodes[0].Y;
  }
  const metropolis::TransferFunctionNode& a = nodes[idx - 1];
  const metropolis::TransferFunctionNode& b = nodes[idx];
  if (a.Y == 0.0 && b.Y == 0.0 && !std::signbit(a.Y) && !std::signbit(b.Y))
  {
    return 0.0;
  }
  const double midpoint = std::min(std::max(a.Midpoint, 0.00001), 0.99999);
  double s = (x - a.X) / (b.X - a.X);
  s = s < midpoint ? 0.5 * s / midpoint : 0.5 + 0.5 * (s - midpoint) / (1.0 - midpoint);
  return (1.0 - s) * a.Y + s * b.Y; // the funnel's segments are lines
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
} // namespace

int main(int argc, char** argv)
{
  long long megabytes = 4096;
  int dimension = 512, threads = 2, rounds = 3;
  double pause = 0.0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::atof(argv[++i]) : 0.0; };
    if (a == "--megabytes")
      megabytes = static_cast<long long>(next());
    else if (a == "--dimension")
      dimension = static_cast<int>(next());
    else if (a == "--threads")
      threads = static_cast<int>(next());
    else if (a == "--rounds")
      rounds = static_cast<int>(next());
    else if (a == "--pause")
      pause = next();
    else
    {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::size_t bytes = static_cast<std::size_t>(megabytes) << 20;
  std::printf("fresh pages, %lld MB written a page at a time, %d threads, %.0f s between rounds\n",
    megabytes,
    threads,
    pause);
  for (int r = 0; r < rounds; ++r)
  {
    for (bool huge : { false, true })
    {
      if (pause > 0.0)
      {
        std::this_thread::sleep_for(std::chrono::duration<double>(pause));
      }
      const double s = TouchFresh(bytes, huge, threads);
      std::printf("  round %d, %s: %.3f s (%.2f GB/s)\n",
        r,
        huge ? "huge pages" : "4 KiB pages",
        s,
        static_cast<double>(bytes) / 1e9 / s);
    }
  }

  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);
  tornado->SetGenerateVelocity(false);
  tornado->Update();
  auto* magnitude = vtkFloatArray::SafeDownCast(
    tornado->GetOutput()->GetPointData()->GetArray("VelocityMagnitude"));
  if (!magnitude)
  {
    std::fprintf(stderr, "no float VelocityMagnitude\n");
    return 1;
  }
  const float* v = magnitude->GetPointer(0);
  const std::int64_t n = magnitude->GetNumberOfTuples();
  const std::vector<metropolis::TransferFunctionNode> nodes = {
    { 0.0, 0.0, 0.5, 0.0 }, { 0.2, 0.0, 0.5, 0.0 }, { 0.32, 1.0, 0.5, 0.0 }
  };
  const metropolis::TransferFunction prepared(nodes, true);
  std::vector<float> before(static_cast<std::size_t>(n)), after(static_cast<std::size_t>(n));
  std::vector<double> read, byNode, byLookup;
  for (int r = 0; r < rounds; ++r)
  {
    double sum = 0.0; // a vectorised pass since stop 42 (benchmark_process::ReadPass)
    read.push_back(benchmark_process::ReadPass(v, n, threads, sum));
    double t = Now();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i)
    {
      before[static_cast<std::size_t>(i)] = static_cast<float>(NodeByNode(nodes, v[i]));
    }
    byNode.push_back(Now() - t);
    t = Now();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i)
    {
      after[static_cast<std::size_t>(i)] = static_cast<float>(prepared(v[i]));
    }
    byLookup.push_back(Now() - t);
    std::printf("%d^3 round %d: read %.3f s (sum %.6g), node by node %.3f s, prepared %.3f s\n",
      dimension,
      r,
      read.back(),
      sum,
      byNode.back(),
      byLookup.back());
  }
  const bool same = std::memcmp(before.data(), after.data(), sizeof(float) * before.size()) == 0;
  std::printf("medians of %d, %d threads, %lld values: read pass %.3f s; the transfer function "
              "node by node %.3f s (%.1fx the read), prepared %.3f s (%.1fx the read, %.2fx "
              "faster); the same floats: %s\n",
    rounds,
    threads,
    static_cast<long long>(n),
    Median(read),
    Median(byNode),
    Median(byNode) / Median(read),
    Median(byLookup),
    Median(byLookup) / Median(read),
    Median(byNode) / Median(byLookup),
    same ? "yes" : "NO");
  return same ? 0 : 1;
}
