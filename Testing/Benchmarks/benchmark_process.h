// What the C++ benchmarks read of their own process: a steady clock, and the kernel's
// memory figures (/proc/self/status: VmRSS, VmHWM, ...).
#ifndef benchmark_process_h
#define benchmark_process_h

#include <algorithm>
#include <chrono>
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

/// The median of v (0 when empty).
inline double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace benchmark_process

#endif
