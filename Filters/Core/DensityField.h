// The density rho(x) >= 0 that the chain samples, as plain data shared by
// every grid type: values at the grid's vertices (or cells) and how to turn
// them into rho (paper section 2.1).
#ifndef DensityField_h
#define DensityField_h

#include "ClassifyRows.h"
#include "LargeAllocation.h"
#include "PrefetchLine.h"
#include "Threads.h"
#include "TransferFunction.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace metropolis
{

enum class Classification
{
  /// The paper's order: transfer function at the vertices, then the cell's interpolation.
  Pre,
  /// Interpolate the scalar, then apply the transfer function (not the paper's).
  Post
};

/// rho and the interpolated input scalar at one position.
struct Evaluation
{
  double Density = 0.0;
  double Scalar = 0.0;
};

/// What the sampling tables need to know about one cell.
struct CellSummary
{
  double Volume = 0.0;          ///< volume of the region the cell's uniform draw covers
  double Bound = 0.0;           ///< an upper bound of rho over the cell (0: rho vanishes there)
  double Mass = 0.0;            ///< the integral of rho over the cell
  bool ThreeDimensional = true; ///< false: not a volume cell, skipped without a warning
};

struct DensityField
{
  bool CellCentred = false;
  Classification Mode = Classification::Pre;
  /// rho at each vertex (pre-classification) or cell (cell data); empty for post-classified point
  /// data.
  LargeVector<double> Density;
  /// The input scalar at each vertex or cell.
  LargeVector<double> Scalar;
  /// Pre-classified values may instead be stored interleaved, (rho, scalar) per vertex or
  /// cell (PreClassify()): the 2 x 8 values a trilinear evaluation reads then lie in 4 to 8
  /// cache lines instead of 8 to 16. Empty: Density and Scalar hold them.
  LargeVector<double> Interleaved;
  /// The compact layout, when the scalars are exactly floats (float, 8- and 16-bit integer
  /// arrays) and every non-zero rho is a normal float: (rho, scalar) per vertex or cell as two
  /// floats (8 bytes instead of 16; PreClassifyCompact). rho is then the transfer function
  /// rounded to float (a relative 6e-8), and every evaluation, bound, mass and output uses
  /// that same rho: the sampler is exact for the density it reports. Empty: not used.
  LargeVector<float> Compact;
  /// The split layout, for a float or 8- or 16-bit integer input array read in place: rho
  /// as a float per vertex or cell (RhoFloat, 4 bytes) and the scalar from the input's own
  /// array (ScalarInPlace, of type InPlaceKind, which must outlive the field and stay
  /// unchanged; no copy). The same values as the compact layout, bit for bit
  /// (PreClassifyInPlace). Empty / null: not used.
  enum class InPlaceType
  {
    Float,
    Int8,
    UInt8,
    Int16,
    UInt16
  };
  LargeVector<float> RhoFloat;
  /// Or no floats at all (RhoComputed, the "Computed" layout: 0 bytes a vertex): rho at a
  /// vertex is Function(scalar) rounded to float, computed where it is read (RhoAt), the
  /// same float the split layout stores, so that every evaluation, bound and mass is the
  /// same bit for bit. For volumes too large to hold a float a vertex beside the input
  /// (PreClassifyInPlace's `computed`).
  bool RhoComputed = false;
  /// Or rho's floats in memory the caller owns (PreClassifyInPlace's `into`: an output
  /// array that shares them, so that they are stored once); null: RhoFloat holds them.
  float* RhoExternal = nullptr;
  const void* ScalarInPlace = nullptr;
  /// rho's floats of the split layout, wherever they are held (null when RhoComputed).
  const float* RhoData() const
  {
    return this->RhoExternal ? this->RhoExternal : this->RhoFloat.data();
  }
  /// rho of scalar v as the split layout stores it: Function(v) rounded to float.
  template<class T>
  static float RhoOf(const TransferFunction& f, T v)
  {
    return static_cast<float>(f(static_cast<double>(v)));
  }
  InPlaceType InPlaceKind = InPlaceType::Float;
  /// The least and largest of rho's floats of the split layout (PreClassifyInPlace), for
  /// port 1's range without another pass.
  float RhoRange[2] = { 0.0f, 0.0f };
  /// ScalarInPlace's floating-point scalars are not yet known to be finite: the
  /// pre-classification checks them in its own pass (instead of a range pass before it) and
  /// finds their range (ScalarRange). NonFiniteInPlace: how many it found not finite, in
  /// which case nothing is left in place and the caller copies the scalars.
  bool CheckFinite = false;
  std::int64_t NonFiniteInPlace = 0;
  double ScalarRange[2] = { 0.0, 0.0 }; ///< the checked scalars' finite least and largest
  bool ScalarRangeFound = false;        ///< ScalarRange holds them

  /// f(const T* data) for an in-place array of type `kind`.
  template<class F>
  static decltype(auto) WithScalars(InPlaceType kind, const void* data, F&& f)
  {
    switch (kind)
    {
      case InPlaceType::Int8:
        return f(static_cast<const signed char*>(data));
      case InPlaceType::UInt8:
        return f(static_cast<const unsigned char*>(data));
      case InPlaceType::Int16:
        return f(static_cast<const std::int16_t*>(data));
      case InPlaceType::UInt16:
        return f(static_cast<const std::uint16_t*>(data));
      case InPlaceType::Float:
      default:
        return f(static_cast<const float*>(data));
    }
  }
  /// f(const T* scalars) for the in-place array's type T.
  template<class F>
  decltype(auto) WithScalarsInPlace(F&& f) const
  {
    return WithScalars(this->InPlaceKind, this->ScalarInPlace, std::forward<F>(f));
  }
  /// Bytes a scalar of the in-place array.
  int InPlaceWidth() const
  {
    return this->WithScalarsInPlace([](const auto* v) { return static_cast<int>(sizeof(*v)); });
  }
  template<class T>
  static constexpr InPlaceType InPlaceTypeOf()
  {
    if constexpr (std::is_same_v<T, signed char>)
      return InPlaceType::Int8;
    else if constexpr (std::is_same_v<T, unsigned char>)
      return InPlaceType::UInt8;
    else if constexpr (std::is_same_v<T, std::int16_t>)
      return InPlaceType::Int16;
    else if constexpr (std::is_same_v<T, std::uint16_t>)
      return InPlaceType::UInt16;
    else
    {
      static_assert(std::is_same_v<T, float>, "float, 8- or 16-bit integers");
      return InPlaceType::Float;
    }
  }
  TransferFunction Function;
  /// Cells left out of the density (rho = 0 there, never sampled): ghost cells of a
  /// distributed piece, which another rank owns. Empty: none.
  LargeVector<unsigned char> Excluded;
  /// The layout that holds rho and the scalars, by the name the sampler's output reports
  /// (DensityStorage): "InPlace" (rho as floats, the scalars read from the input's own
  /// array: 4 bytes a vertex or cell), "FloatPairs" ((rho, scalar) as floats: 8 bytes),
  /// "DoublePairs" ((rho, scalar) as doubles: 16 bytes), "Scalars" (post-classified: the
  /// scalars as doubles, rho evaluated at each position: 8 bytes) or "Separate" (rho and
  /// the scalar in two arrays of doubles: 16 bytes).
  const char* StorageName() const
  {
    if (this->ScalarInPlace)
    {
      return this->RhoComputed ? "Computed" : "InPlace";
    }
    if (!this->Compact.empty())
    {
      return "FloatPairs";
    }
    if (!this->Interleaved.empty())
    {
      return "DoublePairs";
    }
    return this->Mode == Classification::Post && this->Density.empty() ? "Scalars" : "Separate";
  }
  /// rho and the scalar at a vertex or cell, from whichever layout holds them.
  double DensityAt(std::int64_t id) const
  {
    if (this->ScalarInPlace)
    {
      if (this->RhoComputed)
      {
        return this->WithScalarsInPlace(
          [this, id](const auto* v) { return static_cast<double>(RhoOf(this->Function, v[id])); });
      }
      return static_cast<double>(this->RhoData()[static_cast<std::size_t>(id)]);
    }
    if (!this->Compact.empty())
    {
      return static_cast<double>(this->Compact[2 * static_cast<std::size_t>(id)]);
    }
    return this->Interleaved.empty() ? this->Density[static_cast<std::size_t>(id)]
                                     : this->Interleaved[2 * static_cast<std::size_t>(id)];
  }
  double ScalarAt(std::int64_t id) const
  {
    if (this->ScalarInPlace)
    {
      return this->WithScalarsInPlace([id](const auto* v) { return static_cast<double>(v[id]); });
    }
    if (!this->Compact.empty())
    {
      return static_cast<double>(this->Compact[2 * static_cast<std::size_t>(id) + 1]);
    }
    return this->Interleaved.empty() ? this->Scalar[static_cast<std::size_t>(id)]
                                     : this->Interleaved[2 * static_cast<std::size_t>(id) + 1];
  }

  /// Pre-classification of the scalars: Interleaved = (Function(scalar), scalar) per
  /// vertex or cell, and Scalar is released. A non-finite scalar gets density 0 and scalar
  /// 0 (so it cannot poison interpolation). Every evaluation equals that of separate
  /// Density and Scalar arrays holding the same values, bit for bit.
  void PreClassify(int numberOfThreads = 0)
  {
    const std::int64_t n = static_cast<std::int64_t>(this->Scalar.size());
    this->Mode = Classification::Pre;
    LargeVector<double>().swap(this->Density);
    this->Interleaved.resize(2 * static_cast<std::size_t>(n));
    double* pairs = this->Interleaved.data();
    const double* scalar = this->Scalar.data();
    const int threads = ResolveThreads(numberOfThreads);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i)
    {
      const double v = scalar[i];
      const bool finite = std::isfinite(v);
      pairs[2 * i] = finite ? this->Function(v) : 0.0;
      pairs[2 * i + 1] = finite ? v : 0.0;
    }
    LargeVector<double>().swap(this->Scalar);
  }

  /// Pre-classification when the scalars were written straight into Interleaved's odd
  /// slots (2 i + 1; Scalar empty): fills the even ones with Function(scalar). The same
  /// values as PreClassify, without the separate Scalar array (8 bytes a vertex less at the
  /// peak of the set-up, and one pass less).
  void PreClassifyInterleaved(int numberOfThreads = 0)
  {
    const std::int64_t n = static_cast<std::int64_t>(this->Interleaved.size() / 2);
    this->Mode = Classification::Pre;
    LargeVector<double>().swap(this->Density);
    LargeVector<double>().swap(this->Scalar);
    double* pairs = this->Interleaved.data();
    const int threads = ResolveThreads(numberOfThreads);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i)
    {
      const double v = pairs[2 * i + 1];
      const bool finite = std::isfinite(v);
      pairs[2 * i] = finite ? this->Function(v) : 0.0;
      pairs[2 * i + 1] = finite ? v : 0.0;
    }
  }

  /// Pre-classification in the compact layout, when the scalars were written (exactly) as
  /// floats into Compact's odd slots: fills the even ones with Function(scalar) as a float.
  /// Returns false, and leaves the field in the double layout (Interleaved, the same
  /// scalars), when some non-zero rho is not a normal float (below 1.2e-38 or above 3.4e38).
  bool PreClassifyCompact(int numberOfThreads = 0)
  {
    const std::int64_t n = static_cast<std::int64_t>(this->Compact.size() / 2);
    this->Mode = Classification::Pre;
    LargeVector<double>().swap(this->Density);
    LargeVector<double>().swap(this->Scalar);
    LargeVector<double>().swap(this->Interleaved);
    float* pairs = this->Compact.data();
    const int threads = ResolveThreads(numberOfThreads);
    std::int64_t outOfRange = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : outOfRange)
    for (std::int64_t i = 0; i < n; ++i)
    {
      const double v = static_cast<double>(pairs[2 * i + 1]);
      const bool finite = std::isfinite(v);
      const double rho = finite ? this->Function(v) : 0.0;
      if (rho != 0.0 && !(rho >= static_cast<double>(std::numeric_limits<float>::min()) &&
                          rho <= static_cast<double>(std::numeric_limits<float>::max())))
      {
        ++outOfRange;
      }
      pairs[2 * i] = static_cast<float>(rho);
      pairs[2 * i + 1] = finite ? pairs[2 * i + 1] : 0.0f;
    }
    if (outOfRange == 0)
    {
      return true;
    }
    // The field spans more than a float can hold: double pairs, the same scalars.
    this->Interleaved.resize(2 * static_cast<std::size_t>(n));
    double* wide = this->Interleaved.data();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i)
    {
      const double v = static_cast<double>(pairs[2 * i + 1]);
      wide[2 * i] = this->Function(v);
      wide[2 * i + 1] = v;
    }
    LargeVector<float>().swap(this->Compact);
    return false;
  }

  /// What one pass of ClassifyInto found (ClassifyRows.h).
  using ClassifiedPass = metropolis::ClassifiedPass;
  /// rho non-zero and outside a normal float's range: the in-place float layouts cannot
  /// hold it.
  static bool OutOfFloatRange(double r)
  {
    return metropolis::OutOfFloatRange(r);
  }
  /// rho[i] = Function(scalars[i]) as floats, on `threads` threads; with Check the scalars'
  /// finiteness and range in the same pass (CheckFinite). Without Store nothing is written
  /// (rho unused): the pass only finds what the Computed layout needs to know.
  template<bool Check, bool Store, class T>
  ClassifiedPass ClassifyInto(const T* scalars, std::int64_t n, int threads, float* rho) const
  {
    // Pieces of 4096 values (ClassifyRow), statically shared; each thread's figures merged.
    constexpr std::int64_t piece = 4096;
    const std::int64_t pieces = (n + piece - 1) / piece;
    const int team = ResolveThreads(threads);
    std::vector<ClassifiedPass> parts(static_cast<std::size_t>(team), ClassifiedPass::None());
#pragma omp parallel num_threads(team)
    {
      ClassifiedPass part = ClassifiedPass::None();
      float scratch[Store ? 1 : piece];
#pragma omp for schedule(static)
      for (std::int64_t p = 0; p < pieces; ++p)
      {
        const std::int64_t first = p * piece, m = std::min(piece, n - first);
        ClassifyRow<Check>(this->Function, scalars + first, m, Store ? rho + first : scratch, part);
      }
      parts[static_cast<std::size_t>(omp_get_thread_num())] = part;
    }
    ClassifiedPass found = ClassifiedPass::None();
    for (const ClassifiedPass& part : parts)
    {
      found.Merge(part);
    }
    return found; // without Check, the scalars' figures are None()'s
  }

  /// Pre-classification of n scalars read in place (float, every one finite, or 8- or
  /// 16-bit integers): RhoFloat = Function(scalar) as floats. Returns false, and uses
  /// nothing in place, when some non-zero rho is not a normal float; the caller then copies
  /// the scalars (double pairs). `into`, when given, receives the n floats instead of
  /// RhoFloat and must outlive the field (RhoExternal). With `computed` no float is
  /// stored (RhoComputed; `into` unused): the same pass checks the scalars and rho's range.
  /// `found`, with `computed`: that pass's figures, found by the caller over the same
  /// scalars and function (BuildComputedRhoBlocks' `checked`): no pass here.
  template<class T>
  bool PreClassifyInPlace(const T* scalars,
    std::int64_t n,
    int numberOfThreads = 0,
    float* into = nullptr,
    bool computed = false,
    const ClassifiedPass* found = nullptr)
  {
    this->RhoComputed = false;
    if (computed)
    {
      into = nullptr;
    }
    this->Mode = Classification::Pre;
    LargeVector<double>().swap(this->Density);
    LargeVector<double>().swap(this->Scalar);
    LargeVector<double>().swap(this->Interleaved);
    LargeVector<float>().swap(this->Compact);
    LargeVector<float>().swap(this->RhoFloat);
    this->RhoExternal = into;
    if (!into && !computed)
    {
      this->RhoFloat.resize(static_cast<std::size_t>(n));
    }
    float* rho = into ? into : this->RhoFloat.data();
    const int threads = ResolveThreads(numberOfThreads);
    const bool check = this->CheckFinite && std::is_floating_point<T>::value;
    this->CheckFinite = false;
    ClassifiedPass pass;
    if (computed && found)
    {
      pass = *found;
      if (!check) // as ClassifyInto<false, false> reports them
      {
        pass.NonFinite = 0;
        pass.ScalarLow = ClassifiedPass::None().ScalarLow;
        pass.ScalarHigh = ClassifiedPass::None().ScalarHigh;
      }
    }
    else
    {
      pass = computed ? (check ? this->ClassifyInto<true, false>(scalars, n, threads, rho)
                               : this->ClassifyInto<false, false>(scalars, n, threads, rho))
                      : (check ? this->ClassifyInto<true, true>(scalars, n, threads, rho)
                               : this->ClassifyInto<false, true>(scalars, n, threads, rho));
    }
    this->RhoRange[0] = pass.Low;
    this->RhoRange[1] = pass.High;
    if (check)
    {
      this->ScalarRange[0] = pass.ScalarLow;
      this->ScalarRange[1] = pass.ScalarHigh;
      this->ScalarRangeFound = true;
    }
    this->NonFiniteInPlace = pass.NonFinite;
    if (pass.NonFinite > 0 || pass.OutOfRange > 0)
    {
      LargeVector<float>().swap(this->RhoFloat);
      this->RhoExternal = nullptr;
      return false;
    }
    this->ScalarInPlace = scalars;
    this->InPlaceKind = InPlaceTypeOf<T>();
    this->RhoComputed = computed;
    return true;
  }

  /// Pre-classification of the n scalars that ScalarInPlace (of type InPlaceKind, RhoFloat
  /// still empty) points to: read in place with rho as floats (PreClassifyInPlace) or, when
  /// some non-zero rho is not a normal float, copied into exact double pairs. False, with
  /// no layout at all, when CheckFinite found non-finite scalars (NonFiniteInPlace): the
  /// caller copies them, with rho 0 there.
  bool PreClassifyScalarsInPlace(std::int64_t n,
    int numberOfThreads = 0,
    float* into = nullptr,
    bool computed = false,
    const ClassifiedPass* found = nullptr)
  {
    const void* data = this->ScalarInPlace;
    this->ScalarInPlace = nullptr;
    const int threads = ResolveThreads(numberOfThreads);
    WithScalars(this->InPlaceKind,
      data,
      [&](const auto* scalars)
      {
        if (this->PreClassifyInPlace(scalars, n, threads, into, computed, found) ||
            this->NonFiniteInPlace > 0)
        {
          return;
        }
        this->Interleaved.resize(2 * static_cast<std::size_t>(n));
        double* pairs = this->Interleaved.data();
#pragma omp parallel for schedule(static) num_threads(threads)
        for (std::int64_t i = 0; i < n; ++i)
        {
          pairs[2 * i + 1] = static_cast<double>(scalars[i]);
        }
        this->PreClassifyInterleaved(threads);
      });
    return this->NonFiniteInPlace == 0;
  }

  /// Start loading vertex (or cell) id's values, whichever layout holds them.
  void PrefetchValues(std::int64_t id) const
  {
    const std::size_t i = static_cast<std::size_t>(id);
    if (this->ScalarInPlace)
    {
      if (!this->RhoComputed)
      {
        PrefetchLine(this->RhoData() + i);
      }
      PrefetchLine(static_cast<const char*>(this->ScalarInPlace) + i * this->InPlaceWidth());
    }
    else if (!this->Compact.empty())
    {
      PrefetchLine(this->Compact.data() + 2 * i);
    }
    else if (!this->Interleaved.empty())
    {
      PrefetchLine(this->Interleaved.data() + 2 * i);
    }
    else
    {
      if (!this->Scalar.empty())
      {
        PrefetchLine(this->Scalar.data() + i);
      }
      if (!this->Density.empty())
      {
        PrefetchLine(this->Density.data() + i);
      }
    }
  }

  bool IsExcluded(std::int64_t cell) const
  {
    return !this->Excluded.empty() && this->Excluded[static_cast<std::size_t>(cell)] != 0;
  }

  /// e = the weighted sums of rhoAt and scalarAt over the listed vertices (rho clamped at 0:
  /// weights of a point on a face may stray below zero by rounding).
  template<typename Id, class RhoAt, class ScalarAt>
  static void Weighted(const Id* ids,
    const double* weights,
    int n,
    RhoAt rhoAt,
    ScalarAt scalarAt,
    Evaluation& e)
  {
    double s = 0.0;
    double rho = 0.0;
    for (int i = 0; i < n; ++i)
    {
      const std::size_t id = static_cast<std::size_t>(ids[i]);
      rho += weights[i] * static_cast<double>(rhoAt(id));
      s += weights[i] * static_cast<double>(scalarAt(id));
    }
    e.Scalar = s;
    e.Density = rho > 0.0 ? rho : 0.0;
  }

  /// Weighted when rho's values at the vertices are already read (rho[i] for ids[i], as
  /// rhoAt gives them): the same sums in the same order, the scalars from scalarAt.
  template<typename Id, class ScalarAt>
  static void WeightedKnown(const Id* ids,
    const double* weights,
    const double* rho,
    int n,
    ScalarAt scalarAt,
    Evaluation& e)
  {
    double sum = 0.0, s = 0.0;
    for (int i = 0; i < n; ++i)
    {
      sum += weights[i] * rho[i];
      s += weights[i] * static_cast<double>(scalarAt(static_cast<std::size_t>(ids[i])));
    }
    e.Scalar = s;
    e.Density = sum > 0.0 ? sum : 0.0;
  }

  /// Weighted for a candidate accepted when t < rho, with t >= 0: rho first, the scalar
  /// only when accepted (each the same sum as Weighted's). False when rejected.
  template<typename Id, class RhoAt, class ScalarAt>
  static bool WeightedIf(const Id* ids,
    const double* weights,
    int n,
    double t,
    RhoAt rhoAt,
    ScalarAt scalarAt,
    Evaluation& e)
  {
    double rho = 0.0;
    for (int i = 0; i < n; ++i)
    {
      rho += weights[i] * static_cast<double>(rhoAt(static_cast<std::size_t>(ids[i])));
    }
    e.Density = rho > 0.0 ? rho : 0.0;
    if (!(e.Density > 0.0 && t < e.Density))
    {
      return false;
    }
    double s = 0.0;
    for (int i = 0; i < n; ++i)
    {
      s += weights[i] * static_cast<double>(scalarAt(static_cast<std::size_t>(ids[i])));
    }
    e.Scalar = s;
    return true;
  }

  /// f(rhoAt, scalarAt) with the readers of the pre-classified layout that holds rho and
  /// the scalar (in place, compact or interleaved pairs), or otherwise() when the values
  /// are in the separate arrays Density and Scalar (or rho is post-classified).
  template<class F, class G>
  decltype(auto) WithValueReaders(F&& f, G&& otherwise) const
  {
    if (this->ScalarInPlace)
    {
      if (this->RhoComputed)
      {
        const TransferFunction* fn = &this->Function;
        return this->WithScalarsInPlace(
          [&](const auto* v)
          {
            return f([fn, v](std::size_t id) { return RhoOf(*fn, v[id]); },
              [v](std::size_t id) { return v[id]; });
          });
      }
      const float* r = this->RhoData();
      return this->WithScalarsInPlace(
        [&](const auto* v) {
          return f([r](std::size_t id) { return r[id]; }, [v](std::size_t id) { return v[id]; });
        });
    }
    if (!this->Compact.empty())
    {
      const float* v = this->Compact.data();
      return f(
        [v](std::size_t id) { return v[2 * id]; }, [v](std::size_t id) { return v[2 * id + 1]; });
    }
    if (!this->Interleaved.empty())
    {
      const double* v = this->Interleaved.data();
      return f(
        [v](std::size_t id) { return v[2 * id]; }, [v](std::size_t id) { return v[2 * id + 1]; });
    }
    return otherwise();
  }

  /// Whether rho is the cells' interpolant of the vertex values (pre-classified point data):
  /// trilinear in voxels, linear in tetrahedra, so that a cell's exact mass and a point from
  /// rho itself are in closed form (the independent draws by mass).
  bool InterpolatesVertexDensity() const
  {
    return !this->CellCentred && this->Mode == Classification::Pre;
  }
  /// f(rhoAt, scalarAt) with the readers of pre-classified point data, whatever the layout
  /// (WithValueReaders, else the doubles of Density and Scalar): the layout dispatched once
  /// for a loop of draws by mass.
  template<class F>
  decltype(auto) WithPreClassifiedReaders(F&& f) const
  {
    return this->WithValueReaders(f,
      [&]
      {
        const double* r = this->Density.data();
        const double* v = this->Scalar.data();
        return f([r](std::size_t id) { return r[id]; }, [v](std::size_t id) { return v[id]; });
      });
  }

  /// Interpolate for a candidate accepted when t < rho (t >= 0; the independent draws):
  /// pre-classified, the scalars are read only for accepted candidates. The evaluation of
  /// an accepted one is Interpolate's, bit for bit.
  template<typename Id>
  bool InterpolateIf(const Id* ids, const double* weights, int n, double t, Evaluation& e) const
  {
    return this->WithValueReaders([&](auto rhoAt, auto scalarAt)
      { return WeightedIf(ids, weights, n, t, rhoAt, scalarAt, e); },
      [&]
      {
        if (this->Mode == Classification::Pre && !this->Density.empty())
        {
          const double* r = this->Density.data();
          const double* v = this->Scalar.data();
          return WeightedIf(
            ids,
            weights,
            n,
            t,
            [r](std::size_t id) { return r[id]; },
            [v](std::size_t id) { return v[id]; },
            e);
        }
        this->Interpolate(ids, weights, n, e);
        return e.Density > 0.0 && t < e.Density;
      });
  }

  /// Evaluate from interpolation weights over the listed vertices.
  template<typename Id>
  void Interpolate(const Id* ids, const double* weights, int n, Evaluation& e) const
  {
    // Every pre-classified layout: the same sums in the same order, so that equal stored
    // values give equal evaluations, bit for bit.
    if (this->WithValueReaders(
          [&](auto rhoAt, auto scalarAt)
          {
            Weighted(ids, weights, n, rhoAt, scalarAt, e);
            return true;
          },
          [] { return false; }))
    {
      return;
    }
    double s = 0.0;
    for (int i = 0; i < n; ++i)
    {
      s += weights[i] * this->Scalar[ids[i]];
    }
    e.Scalar = s;
    if (this->Mode == Classification::Post)
    {
      e.Density = this->Function(s);
      return;
    }
    double rho = 0.0;
    for (int i = 0; i < n; ++i)
    {
      rho += weights[i] * this->Density[ids[i]];
    }
    // Weights of a point on a face may stray below zero by rounding.
    e.Density = rho > 0.0 ? rho : 0.0;
  }

  void AtCell(std::int64_t cell, Evaluation& e) const
  {
    e.Scalar = this->ScalarAt(cell);
    e.Density = this->DensityAt(cell);
  }

  /// rho at a vertex (point data) or in a cell (cell data).
  double At(std::int64_t id) const
  {
    return (this->Mode == Classification::Post && !this->CellCentred)
             ? this->Function(this->Scalar[id])
             : this->DensityAt(id);
  }

  /// Upper bound of rho over a cell with these vertices. The cells' interpolation
  /// weights are convex, so rho stays within the vertex values (pre) and the scalar
  /// within the vertex scalars (post).
  template<typename Id>
  double Bound(const Id* ids, int n) const
  {
    if (this->Mode == Classification::Post)
    {
      double lo = this->Scalar[ids[0]];
      double hi = lo;
      for (int i = 1; i < n; ++i)
      {
        lo = std::min(lo, this->Scalar[ids[i]]);
        hi = std::max(hi, this->Scalar[ids[i]]);
      }
      return this->Function.Maximum(lo, hi);
    }
    double hi = 0.0;
    for (int i = 0; i < n; ++i)
    {
      hi = std::max(hi, this->DensityAt(ids[i]));
    }
    return hi;
  }
};

} // namespace metropolis

#endif
