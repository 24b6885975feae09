// What the C++ benchmarks read of their own process: a steady clock, and the kernel's
// memory figures (/proc/self/status: VmRSS, VmHWM, ...).
#ifndef benchmark_process_h
#define benchmark_process_h

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace benchmark_process
{

/// Seconds on a steady clock.
inline double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// A /proc/self/status field (kB there) in bytes; 0 if absent.
inline double Status(const char* key)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
  {
    if (line.compare(0, n, key) == 0 && line[n] == ':')
    {
      return std::stod(line.substr(n + 1)) * 1024.0;
    }
  }
  return 0.0;
}

/// Seconds of one pass over the n floats v on `threads` threads (0: OpenMP's default), the
/// memory floor of a pass over an array, and their sum. Each thread keeps 16 independent
/// float sums, so that the adds vectorise and the memory bounds the pass. Up to stop 41 the
/// benchmarks summed into one double a thread, a chain of dependent adds that took 5x as
/// long on the 2-core VM (0.34 s against 0.067 s at 1024^3): ScalarSumPass, kept to compare.
inline double ReadPass(const float* v, std::int64_t n, int threads, double& sum)
{
  constexpr std::int64_t Lanes = 16;
  const double t0 = Now();
  double total = 0.0;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads()) reduction(+ : total)
  {
    float lanes[Lanes] = {};
#pragma omp for schedule(static)
    for (std::int64_t b = 0; b < n / Lanes; ++b)
    {
      for (std::int64_t l = 0; l < Lanes; ++l)
      {
        lanes[l] += v[Lanes * b + l];
      }
    }
    for (float l : lanes)
    {
      total += l;
    }
  }
  for (std::int64_t i = n / Lanes * Lanes; i < n; ++i)
  {
    total += v[i];
  }
  sum = total;
  return Now() - t0;
}

/// The pass of the benchmarks up to stop 41: one double sum a thread (latency-bound).
inline double ScalarSumPass(const float* v, std::int64_t n, int threads)
{
  const double t0 = Now();
  double total = 0.0;
#pragma omp parallel for num_threads(threads > 0 ? threads : omp_get_max_threads()) reduction(+ : total) schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
  {
    total += v[i];
  }
  volatile double keep = total;
  (void)keep;
  return Now() - t0;
}

/// The median of v (0 when empty).
inline double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace benchmark_process

#endif
