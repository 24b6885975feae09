#include "AliasTable.h"

#include <cmath>
#include <limits>

namespace metropolis
{

bool AliasTable::Build(const double* weights, std::size_t n)
{
  this->Threshold.clear();
  this->Alias.clear();
  this->Total = 0.0;
  this->Count = 0;
  this->Uniformly = false;
  if (n == 0 || n > std::numeric_limits<std::uint32_t>::max())
  {
    return false;
  }
  double total = 0.0;
  bool allEqual = true;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double w = weights[i];
    if (!(w >= 0.0) || !std::isfinite(w))
    {
      return false;
    }
    total += w;
    allEqual = allEqual && w == weights[0];
  }
  if (!(total > 0.0) || !std::isfinite(total))
  {
    return false;
  }
  this->Total = total;
  this->Count = n;
  if (allEqual)
  {
    // Equal weights (every voxel of an image): a uniform index is exact and needs no table.
    this->Uniformly = true;
    return true;
  }
  this->Threshold.assign(n, 1.0);
  this->Alias.resize(n);
  std::vector<double> scaled(n);
  std::vector<std::uint32_t> small;
  std::vector<std::uint32_t> large;
  for (std::size_t i = 0; i < n; ++i)
  {
    scaled[i] = weights[i] * static_cast<double>(n) / total;
    this->Alias[i] = static_cast<std::uint32_t>(i);
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
  }
  while (!small.empty() && !large.empty())
  {
    const std::uint32_t s = small.back();
    small.pop_back();
    const std::uint32_t l = large.back();
    this->Threshold[s] = scaled[s];
    this->Alias[s] = l;
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0)
    {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Whatever is left is 1 up to rounding: those columns keep themselves.
  for (std::uint32_t i : small)
  {
    this->Threshold[i] = 1.0;
  }
  for (std::uint32_t i : large)
  {
    this->Threshold[i] = 1.0;
  }
  return true;
}

std::vector<double> AliasTable::Probabilities() const
{
  const std::size_t n = this->Count;
  std::vector<double> p(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (this->Uniformly)
    {
      p[i] += 1.0 / static_cast<double>(n);
      continue;
    }
    p[i] += this->Threshold[i] / static_cast<double>(n);
    p[this->Alias[i]] += (1.0 - this->Threshold[i]) / static_cast<double>(n);
  }
  return p;
}

} // namespace metropolis
