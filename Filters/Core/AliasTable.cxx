#include "AliasTable.h"

#include <cmath>
#include <limits>

namespace metropolis
{

void AliasTable::Reset()
{
  this->Threshold.clear();
  this->Alias.clear();
  this->Total = 0.0;
  this->Count = 0;
  this->Uniformly = false;
}

bool AliasTable::Accept(const double* weights, std::size_t n)
{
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
  // Equal weights (every voxel of an image): a uniform index is exact and needs no table.
  this->Uniformly = allEqual;
  return true;
}

bool AliasTable::Build(const double* weights, std::size_t n)
{
  this->Reset();
  if (!this->Accept(weights, n))
  {
    return false;
  }
  if (!this->Uniformly)
  {
    this->Threshold.resize(n);
    LargeVector<std::uint32_t> stacks(n); // written before it is read
    this->BuildColumns(weights, n, this->Total, stacks.data());
  }
  return true;
}

double* AliasTable::WeightsFor(std::size_t n)
{
  this->Reset();
  this->Threshold.resize(n);
  return this->Threshold.data();
}

bool AliasTable::BuildInPlace(double* scratch)
{
  const std::size_t n = this->Threshold.size();
  if (!this->Accept(this->Threshold.data(), n))
  {
    this->Reset();
    return false;
  }
  if (this->Uniformly)
  {
    this->Threshold = LargeVector<double>();
  }
  else if (scratch)
  {
    this->BuildColumns(this->Threshold.data(), n, this->Total, scratch);
  }
  else
  {
    LargeVector<std::uint32_t> stacks(n);
    this->BuildColumns(this->Threshold.data(), n, this->Total, stacks.data());
  }
  return true;
}

template<class Index>
void AliasTable::BuildColumns(const double* weights, std::size_t n, double total, Index* stacks)
{
  // Vose's construction, with each column's scaled weight kept in Threshold itself (a
  // column leaves the small stack with its threshold final and is not touched again) and
  // both stacks in one buffer of n entries, small from the front and large from the back
  // (a column is in at most one of them): the same table as two stacks and a copy of the
  // weights, in half the memory, which is what its time goes to for millions of columns.
  // weights may be Threshold itself: column i's weight is read before its threshold is
  // written.
  this->Alias.resize(n);
  double* scaled = this->Threshold.data();
  std::uint32_t* alias = this->Alias.data();
  Index* small = stacks;     // small[0 .. smalls)
  Index* large = stacks + n; // large[-larges .. -1], the last at -larges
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
    small[smalls] = static_cast<Index>(i);
    *(large - larges - 1) = static_cast<Index>(i);
    smalls += isSmall;
    larges += 1 - isSmall;
  }
  while (smalls > 0 && larges > 0)
  {
    const auto s = static_cast<std::uint32_t>(small[--smalls]);
    const auto l = static_cast<std::uint32_t>(*(large - larges));
    alias[s] = l; // Threshold[s] is scaled[s] already
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    // l moves to the small stack when it falls below 1, without a branch: the slot s left
    // is free, so l is written there either way.
    const std::size_t drops = scaled[l] < 1.0 ? 1 : 0;
    small[smalls] = static_cast<Index>(l);
    smalls += drops;
    larges -= drops;
  }
  // Whatever is left is 1 up to rounding: those columns keep themselves.
  for (std::size_t q = 0; q < smalls; ++q)
  {
    scaled[static_cast<std::size_t>(small[q])] = 1.0;
  }
  for (std::size_t q = 1; q <= larges; ++q)
  {
    scaled[static_cast<std::size_t>(*(large - q))] = 1.0;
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
