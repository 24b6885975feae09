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
  this->BuildColumns(weights, n, total);
  return true;
}

void AliasTable::BuildColumns(const double* weights, std::size_t n, double total)
{
  // Vose's construction, with each column's scaled weight kept in Threshold itself (a
  // column leaves the small stack with its threshold final and is not touched again) and
  // both stacks in one buffer of n entries, small from the front and large from the back
  // (a column is in at most one of them): the same table as two stacks and a copy of the
  // weights, in half the memory, which is what its time goes to for millions of columns.
  this->Threshold.resize(n);
  this->Alias.resize(n);
  double* scaled = this->Threshold.data();
  std::uint32_t* alias = this->Alias.data();
  LargeVector<std::uint32_t> stacks(n);     // written before it is read
  std::uint32_t* small = stacks.data();     // small[0 .. smalls)
  std::uint32_t* large = stacks.data() + n; // large[-larges .. -1], the last at -larges
  std::size_t smalls = 0, larges = 0;
  const double count = static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    scaled[i] = weights[i] * count / total;
    alias[i] = static_cast<std::uint32_t>(i);
    // Onto its stack without a branch (the weights' order is random to a predictor): i is
    // written to both stacks' next free slots (distinct while smalls + larges = i < n - 1,
    // the same slot for the last column) and only its own stack grows.
    const std::size_t isSmall = scaled[i] < 1.0 ? 1 : 0;
    small[smalls] = static_cast<std::uint32_t>(i);
    *(large - larges - 1) = static_cast<std::uint32_t>(i);
    smalls += isSmall;
    larges += 1 - isSmall;
  }
  while (smalls > 0 && larges > 0)
  {
    const std::uint32_t s = small[--smalls];
    const std::uint32_t l = *(large - larges);
    alias[s] = l; // Threshold[s] is scaled[s] already
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    // l moves to the small stack when it falls below 1, without a branch: the slot s left
    // is free, so l is written there either way.
    const std::size_t drops = scaled[l] < 1.0 ? 1 : 0;
    small[smalls] = l;
    smalls += drops;
    larges -= drops;
  }
  // Whatever is left is 1 up to rounding: those columns keep themselves.
  for (std::size_t q = 0; q < smalls; ++q)
  {
    scaled[small[q]] = 1.0;
  }
  for (std::size_t q = 1; q <= larges; ++q)
  {
    scaled[*(large - q)] = 1.0;
  }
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
