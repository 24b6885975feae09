// rho = f(scalar) rounded to float, a row of scalars at a time, with what the pass finds on
// the way: the checks that DensityField's layouts need (rho's range, rho out of a normal
// float's range, the scalars' finiteness and range). The set-up of a big volume is this
// pass; with AVX-512 it runs eight values at a time (TransferFunction::ClassifyWide), with
// the same floats and figures as one value at a time. Also the blocks' fold of such a row
// (FoldRhoRow).
#ifndef ClassifyRows_h
#define ClassifyRows_h

#include "Avx512.h"
#include "TransferFunction.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace metropolis
{

/// What a pass of rho = f(scalars) found: rho's non-zero values outside a normal float's
/// range, rho's least and largest float, and with Check the scalars' non-finite count and
/// finite least and largest.
struct ClassifiedPass
{
  std::int64_t OutOfRange = 0;
  std::int64_t NonFinite = 0;
  float Low = 0.0f, High = 0.0f;
  double ScalarLow = 0.0, ScalarHigh = 0.0;
  /// Nothing seen yet: no count, empty ranges.
  static ClassifiedPass None()
  {
    ClassifiedPass p;
    p.Low = std::numeric_limits<float>::infinity();
    p.High = -p.Low;
    p.ScalarLow = std::numeric_limits<double>::infinity();
    p.ScalarHigh = -p.ScalarLow;
    return p;
  }
  /// Widened to take what `other` saw.
  void Merge(const ClassifiedPass& other)
  {
    this->OutOfRange += other.OutOfRange;
    this->NonFinite += other.NonFinite;
    this->Low = std::min(this->Low, other.Low);
    this->High = std::max(this->High, other.High);
    this->ScalarLow = std::min(this->ScalarLow, other.ScalarLow);
    this->ScalarHigh = std::max(this->ScalarHigh, other.ScalarHigh);
  }
};

/// A thread's figures, alone on its cache line(s): threads merging rows into neighbouring
/// figures would share lines (false sharing cost the set-up a third, issue 28, stop 43).
struct alignas(64) ThreadPass
{
  ClassifiedPass Pass = ClassifiedPass::None();
};

/// rho non-zero and outside a normal float's range: the in-place float layouts cannot hold
/// it.
inline bool OutOfFloatRange(double r)
{
  return r != 0.0 && !(r >= static_cast<double>(std::numeric_limits<float>::min()) &&
                       r <= static_cast<double>(std::numeric_limits<float>::max()));
}

namespace detail
{
/// One value's share of ClassifyRow: scalar v (as a double) and its value f(v) widen r;
/// returns the float stored (DensityField::RhoOf).
inline float ClassifyOne(double v, double value, bool check, ClassifiedPass& r)
{
  if (check)
  {
    if (std::isfinite(v))
    {
      r.ScalarLow = std::min(r.ScalarLow, v);
      r.ScalarHigh = std::max(r.ScalarHigh, v);
    }
    else
    {
      ++r.NonFinite;
    }
  }
  r.OutOfRange += OutOfFloatRange(value) ? 1 : 0;
  const float stored = static_cast<float>(value);
  r.Low = std::min(r.Low, stored);
  r.High = std::max(r.High, stored);
  return stored;
}

/// ClassifyRow one value at a time (the plain path, and the reference of the wide one).
template<bool Check, class T>
void ClassifyRowScalar(const TransferFunction& f,
  const T* x,
  std::int64_t n,
  float* rho,
  ClassifiedPass& found)
{
  ClassifiedPass r = found; // in locals: callers' figures may share cache lines
  for (std::int64_t i = 0; i < n; ++i)
  {
    const double v = static_cast<double>(x[i]);
    rho[i] = ClassifyOne(v, f(v), Check, r);
  }
  found = r;
}

/// FoldRhoRow eight at a time (AVX-512; only where UseAvx512()).
void FoldRhoRowAvx512(const float* v, std::int64_t n, double w, float* max, double* sum);
} // namespace detail

/// The blocks' fold of a row of rho's floats v (BuildRhoBlocksOfRows): max[i] =
/// std::max(max[i], v[i]) and sum[i] += w x v[i] (a product, then a sum), for i < n; eight
/// at a time where the processor has AVX-512, with the same floats and doubles. max and
/// sum are the pass's: from +0, never below it and never -0 (the wide path skips sixteen
/// +0 values, which leave such a max and sum as they are).
inline void FoldRhoRow(const float* v, std::int64_t n, double w, float* max, double* sum)
{
  if (UseAvx512())
  {
    detail::FoldRhoRowAvx512(v, n, w, max, sum);
    return;
  }
  for (std::int64_t i = 0; i < n; ++i)
  {
    max[i] = std::max(max[i], v[i]);
    sum[i] += w * static_cast<double>(v[i]);
  }
}

/// rho[i] = float(f(double(x[i]))) for i < n (DensityField::RhoOf), and `found` widened by
/// what the row holds (with Check, the scalars' figures too). The same floats and the same
/// figures as one value at a time (detail::ClassifyRowScalar); where f.EvaluatesWide(),
/// eight at a time in one pass (TransferFunction::ClassifyWide: float and double scalars
/// read as they are, others converted to doubles 256 at a time). (The sign of a zero least
/// or largest value may differ: -0 and +0 compare equal.)
template<bool Check, class T>
void ClassifyRow(const TransferFunction& f,
  const T* x,
  std::int64_t n,
  float* rho,
  ClassifiedPass& found)
{
  if (!f.EvaluatesWide())
  {
    detail::ClassifyRowScalar<Check>(f, x, n, rho, found);
  }
  else if constexpr (std::is_same<T, float>::value || std::is_same<T, double>::value)
  {
    f.ClassifyWide(x, n, rho, Check, found);
  }
  else
  {
    constexpr std::int64_t chunk = 256;
    alignas(64) double xd[chunk];
    for (std::int64_t i = 0; i < n; i += chunk)
    {
      const std::int64_t m = std::min(chunk, n - i);
      for (std::int64_t j = 0; j < m; ++j)
      {
        xd[j] = static_cast<double>(x[i + j]);
      }
      f.ClassifyWide(xd, m, rho + i, Check, found);
    }
  }
}

} // namespace metropolis

#endif
