// Walker's alias table (Vose's construction): O(n) to build, O(1) per draw.
// The sampler uses it for Rule 3 jumps, choosing a non-zero cell with
// probability proportional to its volume.
#ifndef AliasTable_h
#define AliasTable_h

#include "LargeAllocation.h"
#include "MetropolisRandom.h"
#include "PrefetchLine.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace metropolis
{

class AliasTable
{
public:
  /// Build from non-negative weights. Returns false (and leaves the table empty)
  /// when no weight is positive and finite, or a weight is negative or NaN.
  bool Build(const double* weights, std::size_t n);
  /// n equal weights w (> 0, finite): a uniform draw, no table.
  bool BuildUniform(std::size_t n, double w)
  {
    this->Threshold.clear();
    this->Alias.clear();
    this->Count = 0;
    this->Total = 0.0;
    this->Uniformly = false;
    if (n == 0 || n > UINT32_MAX || !(w > 0.0) || !std::isfinite(w))
    {
      return false;
    }
    this->Count = n;
    this->Total = static_cast<double>(n) * w;
    this->Uniformly = true;
    return true;
  }
  bool Build(const std::vector<double>& weights)
  {
    return this->Build(weights.data(), weights.size());
  }
  /// Build in place, without a copy of the weights: the caller writes n weights into
  /// WeightsFor(n) (the table's own threshold array), then calls BuildInPlace, which
  /// builds the table Build would from them. `scratch` (n doubles the caller no longer
  /// needs, or nullptr) holds the construction's stacks, where Build allocates them:
  /// the draws by blocks' set-up hands its blocks' masses after summing them, so that the
  /// table takes no fresh memory but its aliases (a fresh page costs up to 2 ms a MB on the
  /// development VM, issue 28).
  double* WeightsFor(std::size_t n);
  bool BuildInPlace(double* scratch = nullptr);

  /// An index drawn with probability weight[i] / sum(weights).
  std::size_t Sample(RandomStream& rng) const
  {
    double coin = 0.0;
    const std::size_t column = this->Column(rng, coin);
    return this->Resolve(column, coin);
  }
  /// Sample in two steps, for draws in batches (the random numbers first, the table's
  /// memory later): the column and its coin (the same draws as Sample), then the index.
  std::size_t Column(RandomStream& rng, double& coin) const
  {
    const std::size_t column = static_cast<std::size_t>(rng.Below(this->Count));
    coin = this->Uniformly ? 0.0 : rng.Uniform();
    return column;
  }
  std::size_t Resolve(std::size_t column, double coin) const
  {
    if (this->Uniformly)
    {
      return column;
    }
    return coin < this->Threshold[column] ? column : this->Alias[column];
  }
  /// Start loading what Resolve(column, .) reads.
  void Prefetch(std::size_t column) const
  {
    if (!this->Uniformly)
    {
      PrefetchLine(this->Threshold.data() + column);
      PrefetchLine(this->Alias.data() + column);
    }
  }

  std::size_t Size() const { return this->Count; }
  /// True when every weight was the same (Sample draws a uniform index).
  bool Uniform() const { return this->Uniformly; }
  bool Empty() const { return this->Count == 0; }
  double TotalWeight() const { return this->Total; }

  /// The probability with which Sample returns i, reconstructed from the table
  /// (for tests: it must equal weight[i] / sum(weights)).
  std::vector<double> Probabilities() const;

private:
  /// Empties the table (no column).
  void Reset();
  /// Whether n weights are a table's (non-negative, finite, their sum in index order,
  /// `total`, positive and finite), and whether they are all equal. On true, Count and
  /// Total are set, and Uniformly when they are all equal.
  bool Accept(const double* weights, std::size_t n);
  /// The columns of n weights (not all equal) whose positive finite sum is total, into
  /// Threshold (which may hold the weights themselves) and Alias; `stacks` is n entries of
  /// scratch (indices below 2^32, exact in either type).
  template<class Index>
  void BuildColumns(const double* weights, std::size_t n, double total, Index* stacks);

  std::size_t Count = 0;
  /// Huge pages for millions of columns (the preview's blocks at 1024^3: 2M columns),
  /// whose fresh memory is most of the table's cost.
  LargeVector<double> Threshold; ///< empty when Uniformly (no column needs an alias)
  LargeVector<std::uint32_t> Alias;
  double Total = 0.0;
  bool Uniformly = false;
};

} // namespace metropolis

#endif
