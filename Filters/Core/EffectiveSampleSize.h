// The effective sample size of a point set drawn by chains (batch means per chain),
// computed in chain order so that it does not depend on the number of threads.
#ifndef MetropolisEffectiveSampleSize_h
#define MetropolisEffectiveSampleSize_h

#include "Threads.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

/// Effective sample size by batch means. For each of x, y, z and rho, the integrated
/// autocorrelation time is tau = b Var(batch means) / Var(samples), with batches of
/// b = floor(sqrt(n_c)) consecutive points inside each chain and deviations taken from the
/// pooled mean, so chains stuck in different regions raise tau. ESS = N / max tau.
template<class PointAt, class DensityAt>
double EffectiveSampleSize(const std::vector<std::uint64_t>& offsets,
  PointAt&& pointAt,
  DensityAt&& densityAt,
  int numberOfThreads = 0)
{
  const int threads = ResolveThreads(numberOfThreads);
  const std::uint64_t total = offsets.back();
  if (total < 2)
  {
    return static_cast<double>(total);
  }
  auto statistic = [&](std::uint64_t i, double v[4])
  {
    const glm::dvec3 p = pointAt(i);
    v[0] = p.x;
    v[1] = p.y;
    v[2] = p.z;
    v[3] = densityAt(i);
  };
  // Per-chain partial sums in parallel, combined in chain order: the result does not
  // depend on the number of threads.
  const std::int64_t chains = static_cast<std::int64_t>(offsets.size()) - 1;
  struct Partial
  {
    double Sum[4] = { 0, 0, 0, 0 };
    double Variance[4] = { 0, 0, 0, 0 };
    double BatchVariance[4] = { 0, 0, 0, 0 };
    std::uint64_t Batches = 0;
  };
  std::vector<Partial> partial(static_cast<std::size_t>(chains));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < chains; ++c)
  {
    // Sums in local variables, stored once: neighbouring chains' partials share cache
    // lines, and threads writing them point by point wait on each other. The same sums.
    double sum[4] = { 0, 0, 0, 0 };
    for (std::uint64_t i = offsets[c]; i < offsets[c + 1]; ++i)
    {
      double v[4];
      statistic(i, v);
      for (int s = 0; s < 4; ++s)
      {
        sum[s] += v[s];
      }
    }
    std::copy(sum, sum + 4, partial[c].Sum);
  }
  double mean[4] = { 0, 0, 0, 0 };
  for (const Partial& p : partial)
  {
    for (int s = 0; s < 4; ++s)
    {
      mean[s] += p.Sum[s];
    }
  }
  for (double& m : mean)
  {
    m /= static_cast<double>(total);
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t c = 0; c < chains; ++c)
  {
    Partial part = partial[c]; // a local copy, as above, stored back at the end
    const std::uint64_t n = offsets[c + 1] - offsets[c];
    const std::uint64_t b =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::sqrt(static_cast<double>(n))));
    for (std::uint64_t start = offsets[c]; start + b <= offsets[c + 1]; start += b)
    {
      double sum[4] = { 0, 0, 0, 0 };
      for (std::uint64_t i = start; i < start + b; ++i)
      {
        double v[4];
        statistic(i, v);
        for (int s = 0; s < 4; ++s)
        {
          sum[s] += v[s];
          part.Variance[s] += (v[s] - mean[s]) * (v[s] - mean[s]);
        }
      }
      for (int s = 0; s < 4; ++s)
      {
        const double d = sum[s] / static_cast<double>(b) - mean[s];
        part.BatchVariance[s] += static_cast<double>(b) * static_cast<double>(b) * d * d;
      }
      ++part.Batches;
    }
    partial[c] = part;
  }
  double variance[4] = { 0, 0, 0, 0 };
  double batchVariance[4] = { 0, 0, 0, 0 };
  std::uint64_t batches = 0;
  for (const Partial& p : partial)
  {
    for (int s = 0; s < 4; ++s)
    {
      variance[s] += p.Variance[s];
      batchVariance[s] += p.BatchVariance[s];
    }
    batches += p.Batches;
  }
  if (batches == 0)
  {
    return static_cast<double>(total);
  }
  // tau = b Var(batch means) / Var(x) = sum_j b^2 d_j^2 / sum_i (x_i - mean)^2; at least 1.
  double tau = 1.0;
  for (int s = 0; s < 4; ++s)
  {
    if (variance[s] > 0.0)
    {
      tau = std::max(tau, batchVariance[s] / variance[s]);
    }
  }
  return static_cast<double>(total) / tau;
}

} // namespace metropolis

#endif
