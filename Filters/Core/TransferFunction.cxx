#include "TransferFunction.h"

#include "Avx512.h"
#include "ClassifyRows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace metropolis
{

TransferFunction::TransferFunction(std::vector<TransferFunctionNode> nodes, bool clamping)
  : Nodes(std::move(nodes))
  , Clamping(clamping)
{
  std::stable_sort(this->Nodes.begin(),
    this->Nodes.end(),
    [](const TransferFunctionNode& a, const TransferFunctionNode& b) { return a.X < b.X; });
  this->Prepare();
}

void TransferFunction::Prepare()
{
  this->Xs.clear();
  this->Segments.clear();
  this->Kinds.clear();
  for (const TransferFunctionNode& node : this->Nodes)
  {
    this->Xs.push_back(node.X);
  }
  for (std::size_t k = 0; k + 1 < this->Nodes.size(); ++k)
  {
    const TransferFunctionNode& a = this->Nodes[k];
    const TransferFunctionNode& b = this->Nodes[k + 1];
    Segment g;
    g.X0 = a.X;
    g.Width = b.X - a.X;
    g.Midpoint = std::min(std::max(a.Midpoint, 0.00001), 0.99999);
    g.Rest = 1.0 - g.Midpoint;
    g.Y0 = a.Y;
    g.Y1 = b.Y;
    g.Sharpness = a.Sharpness;
    g.HalfMidpoint = g.Midpoint == 0.5;
    if (a.Y == 0.0 && b.Y == 0.0 && !std::signbit(a.Y) && !std::signbit(b.Y))
    {
      g.Kind = SegmentKind::Zero;
    }
    else if (a.Sharpness > 0.99)
    {
      g.Kind = SegmentKind::Step;
    }
    else if (a.Sharpness < 0.01)
    {
      g.Kind = SegmentKind::Line;
    }
    else
    {
      g.Kind = SegmentKind::Curve;
    }
    this->Segments.push_back(g);
    this->Kinds.push_back(g.Kind);
  }
  // Where the edges are +0 (a +0 end node under clamping, or no clamping) the zero segments
  // next to them extend the +0 background: x <= ZeroBelow finds node idx <= that node's,
  // x > ZeroAbove one past it, both an edge or a zero segment.
  const auto positiveZero = [](double y) { return y == 0.0 && !std::signbit(y); };
  const std::size_t n = this->Nodes.size();
  const double none = std::numeric_limits<double>::quiet_NaN();
  this->ZeroBelow = none;
  this->ZeroAbove = none;
  if (n > 0 && (!this->Clamping || positiveZero(this->Nodes[0].Y)))
  {
    std::size_t j = 0;
    while (j + 1 < n && this->Kinds[j] == SegmentKind::Zero)
    {
      ++j;
    }
    this->ZeroBelow = this->Nodes[j].X;
  }
  if (n > 0 && (!this->Clamping || positiveZero(this->Nodes[n - 1].Y)))
  {
    std::size_t j = n - 1;
    while (j > 0 && this->Kinds[j - 1] == SegmentKind::Zero)
    {
      --j;
    }
    this->ZeroAbove = this->Nodes[j].X;
  }
  this->PrepareWide();
}

namespace
{
/// The largest float <= d (NaN for NaN; -inf below -FLT_MAX, FLT_MAX from it to +inf
/// exclusive).
float FloatAtMost(double d)
{
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d)
  {
    f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  }
  return f;
}
} // namespace

void TransferFunction::PrepareWide()
{
  WideConstants& w = this->Wide;
  w = WideConstants();
  const std::size_t n = this->Nodes.size();
  w.Usable = n >= 1 && n <= WideNodes &&
             std::none_of(this->Xs.begin(), this->Xs.end(), [](double x) { return std::isnan(x); });
  if (!w.Usable)
  {
    return;
  }
  w.Nodes = static_cast<int>(n);
  std::copy(this->Xs.begin(), this->Xs.end(), w.Xs);
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    const Segment& g = this->Segments[k];
    w.X0[k] = g.X0;
    w.Width[k] = g.Width;
    w.Midpoint[k] = g.Midpoint;
    w.Rest[k] = g.Rest;
    w.Y0[k] = g.Y0;
    w.Y1[k] = g.Y1;
    const auto bit = static_cast<std::uint16_t>(1u << k);
    w.Step |= g.Kind == SegmentKind::Step ? bit : 0;
    w.Line |= g.Kind == SegmentKind::Line ? bit : 0;
    w.Curve |= g.Kind == SegmentKind::Curve ? bit : 0;
    w.Half |= g.HalfMidpoint ? bit : 0;
  }
  w.ZeroBelow = this->ZeroBelow;
  w.ZeroAbove = this->ZeroAbove;
  w.ZeroBelowFloat = FloatAtMost(this->ZeroBelow);
  w.ZeroAboveFloat = FloatAtMost(this->ZeroAbove);
  w.Below = this->Clamping ? this->Nodes[0].Y : 0.0;
  w.Above = this->Clamping ? this->Nodes[n - 1].Y : 0.0;
}

namespace
{
#if defined(__GNUC__) && defined(__x86_64__)
#define METROPOLIS_TRANSFER_AVX512 1
// (GCC 12 warns that _mm512_undefined_*'s deliberately unset value, which the intrinsics
// pass for lanes that no mask leaves unset, may be used: none is.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
/// Entry `segment` of each lane from a table of 16 in two registers.
__attribute__((target("avx512f,avx512dq"))) inline __m512d At(const __m512d* t, __m512i segment)
{
  return _mm512_permutex2var_pd(t[0], segment, t[1]);
}

/// Value's constants in registers (WideConstants): the segments' in two registers of 8.
struct WideTables
{
  __m512d ZeroBelow, ZeroAbove, Below, Above;
  __m512d X0[2], Width[2], Midpoint[2], Rest[2], Y0[2], Y1[2];
  __m512i Step, Line, Curve, Half, Nodes, LastSegment;
  const double* Xs;
  int Count;
};

__attribute__((target("avx512f,avx512dq"), always_inline)) inline void Pair(const double* t,
  __m512d* into)
{
  into[0] = _mm512_loadu_pd(t);
  into[1] = _mm512_loadu_pd(t + 8);
}

__attribute__((target("avx512f,avx512dq"), always_inline)) inline WideTables TablesOf(
  const TransferFunction::WideConstants& w)
{
  WideTables t;
  t.ZeroBelow = _mm512_set1_pd(w.ZeroBelow);
  t.ZeroAbove = _mm512_set1_pd(w.ZeroAbove);
  t.Below = _mm512_set1_pd(w.Below);
  t.Above = _mm512_set1_pd(w.Above);
  Pair(w.X0, t.X0);
  Pair(w.Width, t.Width);
  Pair(w.Midpoint, t.Midpoint);
  Pair(w.Rest, t.Rest);
  Pair(w.Y0, t.Y0);
  Pair(w.Y1, t.Y1);
  t.Step = _mm512_set1_epi64(w.Step);
  t.Line = _mm512_set1_epi64(w.Line);
  t.Curve = _mm512_set1_epi64(w.Curve);
  t.Half = _mm512_set1_epi64(w.Half);
  t.Nodes = _mm512_set1_epi64(w.Nodes);
  t.LastSegment = _mm512_set1_epi64(std::max(w.Nodes - 2, 0));
  t.Xs = w.Xs;
  t.Count = w.Nodes;
  return t;
}

/// Values8's lanes on a step (`step`) or a line (`line`) segment: s across the segment,
/// the midpoint's remap where the midpoint is not 0.5 or s is subnormal, then the step's or
/// the line's value, into r (Value's operations in Value's order).
__attribute__((target("avx512f,avx512dq"), always_inline)) inline __m512d StepsAndLines(
  const WideTables& t,
  __m512d v,
  __m512i segment,
  __m512i bit,
  __mmask8 step,
  __mmask8 line,
  __m512d r)
{
  const __m512d half = _mm512_set1_pd(0.5);
  const __m512d m = At(t.Midpoint, segment);
  __m512d s = _mm512_div_pd(_mm512_sub_pd(v, At(t.X0, segment)), At(t.Width, segment));
  const __mmask8 whole = _mm512_mask_test_epi64_mask(step | line, t.Half, bit);
  const __mmask8 remap =
    static_cast<__mmask8>((step | line) & ~whole) |
    (_mm512_mask_cmp_pd_mask(step | line, s, _mm512_set1_pd(0x1p-1021), _CMP_LT_OQ) &
      _mm512_cmp_pd_mask(s, _mm512_setzero_pd(), _CMP_NEQ_UQ));
  if (remap)
  {
    const __mmask8 first = _mm512_mask_cmp_pd_mask(remap, s, m, _CMP_LT_OQ);
    const __m512d low = _mm512_div_pd(_mm512_mul_pd(half, s), m);
    const __m512d high = _mm512_add_pd(
      half, _mm512_div_pd(_mm512_mul_pd(half, _mm512_sub_pd(s, m)), At(t.Rest, segment)));
    s = _mm512_mask_mov_pd(s, first, low);
    s = _mm512_mask_mov_pd(s, static_cast<__mmask8>(remap & ~first), high);
  }
  const __m512d a = At(t.Y0, segment), b = At(t.Y1, segment);
  const __mmask8 toFirst = _mm512_mask_cmp_pd_mask(step, s, half, _CMP_LT_OQ);
  r = _mm512_mask_mov_pd(r, step, b);
  r = _mm512_mask_mov_pd(r, toFirst, a);
  return _mm512_mask_mov_pd(r,
    line,
    _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(_mm512_set1_pd(1.0), s), a), _mm512_mul_pd(s, b)));
}

/// Value at eight x; `curve` gets the lanes on a Hermite curve (their values unset, for the
/// caller), `background` whether all eight are in the +0 background (x <= ZeroBelow or
/// x > ZeroAbove). Each operation is Value's, in its order, on the lanes Value would take it on
/// (this file is compiled with -ffp-contract=off: no product and sum is fused).
__attribute__((target("avx512f,avx512dq"), always_inline)) inline __m512d Values8(
  const WideTables& t,
  __m512d v,
  __mmask8& curve,
  bool& background)
{
  const __m512d zero = _mm512_setzero_pd();
  const __m512i ones = _mm512_set1_epi64(1);
  // x <= ZeroBelow or x > ZeroAbove: +0 (NaN bounds: never).
  const __mmask8 below =
    _mm512_cmp_pd_mask(v, t.ZeroBelow, _CMP_LE_OQ) | _mm512_cmp_pd_mask(v, t.ZeroAbove, _CMP_GT_OQ);
  curve = 0;
  background = below == 0xff;
  if (background) // the transparent background most volumes are mostly made of
  {
    return zero;
  }
  // idx = the nodes with X < x (a NaN x counts none).
  __m512i idx = _mm512_setzero_si512();
  for (int k = 0; k < t.Count; ++k)
  {
    const __mmask8 less = _mm512_cmp_pd_mask(_mm512_set1_pd(t.Xs[k]), v, _CMP_LT_OQ);
    idx = _mm512_mask_add_epi64(idx, less, idx, ones);
  }
  const __mmask8 past = _mm512_cmpge_epi64_mask(idx, t.Nodes) & ~below;
  const __mmask8 before = _mm512_cmpeq_epi64_mask(idx, _mm512_setzero_si512()) & ~below;
  __m512d r = _mm512_mask_mov_pd(zero, past, t.Above);
  r = _mm512_mask_mov_pd(r, before, t.Below);
  // The lanes inside a segment: its kind's bit, as Value's Kinds (Zero: no bit, +0).
  const __m512i segment = _mm512_max_epi64(
    _mm512_min_epi64(_mm512_sub_epi64(idx, ones), t.LastSegment), _mm512_setzero_si512());
  const __mmask8 inside = static_cast<__mmask8>(~(below | past | before));
  const __m512i bit = _mm512_sllv_epi64(ones, segment);
  const __mmask8 step = _mm512_mask_test_epi64_mask(inside, t.Step, bit);
  const __mmask8 line = _mm512_mask_test_epi64_mask(inside, t.Line, bit);
  curve = _mm512_mask_test_epi64_mask(inside, t.Curve, bit);
  if (step | line)
  {
    r = StepsAndLines(t, v, segment, bit, step, line, r);
  }
  return r;
}

/// The lanes Values8 leaves to one at a time: those on a curve, then every lane's
/// extinction where the function has one (TransferFunction::FinishLanes).
using FinishLanes = void (*)(const TransferFunction&, const double*, double*, unsigned);

/// Evaluate for x[0..n), n a multiple of 8, eight at a time.
__attribute__((target("avx512f,avx512dq"))) void ValuesAvx512(const TransferFunction& f,
  const TransferFunction::WideConstants& w,
  FinishLanes finish,
  bool extinction,
  const double* x,
  std::size_t n,
  double* y)
{
  const WideTables t = TablesOf(w);
  for (std::size_t i = 0; i < n; i += 8)
  {
    __mmask8 curve;
    bool background;
    _mm512_storeu_pd(y + i, Values8(t, _mm512_loadu_pd(x + i), curve, background));
    if (curve || extinction)
    {
      finish(f, x + i, y + i, curve);
    }
  }
}

/// Eight scalars of type T as doubles (exactly).
__attribute__((target("avx512f,avx512dq"), always_inline)) inline __m512d Load8(const float* x)
{
  return _mm512_cvtps_pd(_mm256_loadu_ps(x));
}
__attribute__((target("avx512f,avx512dq"), always_inline)) inline __m512d Load8(const double* x)
{
  return _mm512_loadu_pd(x);
}

/// ClassifyRow's figures eight lanes at a time, with the comparisons of ClassifyOne lane by
/// lane: vminpd(a, b) is a < b ? a : b and vmaxpd(a, b) is a > b ? a : b, which are
/// std::min(b, a) and std::max(b, a); the conversion to float rounds as static_cast does
/// (the current rounding mode). MergeInto merges the lanes in lane order.
struct LaneFigures
{
  __m512d ScalarLow, ScalarHigh;
  __m512 ScalarLowFloat, ScalarHighFloat; ///< float scalars sixteen at a time
  __m256 Low, High;
  std::int64_t NonFinite = 0, OutOfRange = 0;
  bool Zeros = false; ///< some eight were all +0 (the background)

  __attribute__((target("avx512f,avx512dq"), always_inline)) void Start()
  {
    const double inf = std::numeric_limits<double>::infinity();
    this->ScalarLow = _mm512_set1_pd(inf);
    this->ScalarHigh = _mm512_set1_pd(-inf);
    this->ScalarLowFloat = _mm512_set1_ps(std::numeric_limits<float>::infinity());
    this->ScalarHighFloat = _mm512_set1_ps(-std::numeric_limits<float>::infinity());
    this->Low = _mm256_set1_ps(std::numeric_limits<float>::infinity());
    this->High = _mm256_set1_ps(-std::numeric_limits<float>::infinity());
  }
  /// The scalars' non-finite count and finite range.
  __attribute__((target("avx512f,avx512dq"), always_inline)) void AddScalars(__m512d v)
  {
    const __m512d infinity = _mm512_set1_pd(std::numeric_limits<double>::infinity());
    const __mmask8 finite = _mm512_cmp_pd_mask(_mm512_abs_pd(v), infinity, _CMP_LT_OQ);
    if (finite != 0xff)
    {
      this->NonFinite += 8 - __builtin_popcount(finite);
    }
    this->ScalarLow = _mm512_mask_min_pd(this->ScalarLow, finite, v, this->ScalarLow);
    this->ScalarHigh = _mm512_mask_max_pd(this->ScalarHigh, finite, v, this->ScalarHigh);
  }
  /// Sixteen float scalars' non-finite count and finite range (their doubles' figures).
  __attribute__((target("avx512f,avx512dq"), always_inline)) void AddScalars(__m512 x)
  {
    const __m512 infinity = _mm512_set1_ps(std::numeric_limits<float>::infinity());
    const __mmask16 finite = _mm512_cmp_ps_mask(_mm512_abs_ps(x), infinity, _CMP_LT_OQ);
    if (finite != 0xffff)
    {
      this->NonFinite += 16 - __builtin_popcount(finite);
    }
    this->ScalarLowFloat =
      _mm512_mask_min_ps(this->ScalarLowFloat, finite, x, this->ScalarLowFloat);
    this->ScalarHighFloat =
      _mm512_mask_max_ps(this->ScalarHighFloat, finite, x, this->ScalarHighFloat);
  }
  /// rho's values r: out of a normal float's range (OutOfFloatRange), and their floats'
  /// range; returns the floats.
  __attribute__((target("avx512f,avx512dq"), always_inline)) __m256 AddValues(__m512d r)
  {
    const __m512d floatMin = _mm512_set1_pd(static_cast<double>(std::numeric_limits<float>::min()));
    const __m512d floatMax = _mm512_set1_pd(static_cast<double>(std::numeric_limits<float>::max()));
    const __mmask8 inRange =
      _mm512_cmp_pd_mask(r, floatMin, _CMP_GE_OQ) & _mm512_cmp_pd_mask(r, floatMax, _CMP_LE_OQ);
    const __mmask8 outside =
      _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(~inRange), r, _mm512_setzero_pd(), _CMP_NEQ_UQ);
    if (outside)
    {
      this->OutOfRange += __builtin_popcount(outside);
    }
    const __m256 stored = _mm512_cvtpd_ps(r);
    this->Low = _mm256_min_ps(stored, this->Low);
    this->High = _mm256_max_ps(stored, this->High);
    return stored;
  }
  __attribute__((target("avx512f,avx512dq"))) void MergeInto(ClassifiedPass& r, bool check) const
  {
    alignas(64) double sl[8], sh[8];
    alignas(64) float slf[16], shf[16];
    alignas(32) float fl[8], fh[8];
    _mm512_store_pd(sl, this->ScalarLow);
    _mm512_store_pd(sh, this->ScalarHigh);
    _mm512_store_ps(slf, this->ScalarLowFloat);
    _mm512_store_ps(shf, this->ScalarHighFloat);
    _mm256_store_ps(fl, this->Low);
    _mm256_store_ps(fh, this->High);
    r.NonFinite += this->NonFinite;
    r.OutOfRange += this->OutOfRange;
    if (this->Zeros)
    {
      r.Low = std::min(r.Low, 0.0f);
      r.High = std::max(r.High, 0.0f);
    }
    for (int q = 0; q < 8; ++q)
    {
      r.Low = std::min(r.Low, fl[q]);
      r.High = std::max(r.High, fh[q]);
      if (check)
      {
        r.ScalarLow = std::min(r.ScalarLow, sl[q]);
        r.ScalarHigh = std::max(r.ScalarHigh, sh[q]);
      }
    }
    for (int q = 0; q < 16 && check; ++q)
    {
      r.ScalarLow = std::min(r.ScalarLow, static_cast<double>(slf[q]));
      r.ScalarHigh = std::max(r.ScalarHigh, static_cast<double>(shf[q]));
    }
  }
};

/// ClassifyAvx512's first step on `groups` (<= 64) groups of sixteen float scalars x: their
/// figures (LaneFigures::AddScalars), and +0 into rho for each group wholly in the
/// background (compared as floats with the largest floats at or below its bounds: the same
/// verdicts as the doubles'); returns the other groups (bit g: group g), all of them where
/// the function has an extinction. A loop of its own: the background's few registers, not
/// the whole function's.
__attribute__((target("avx512f,avx512dq"), noinline)) std::uint64_t BackgroundGroups(
  const TransferFunction::WideConstants& w,
  const float* x,
  std::int64_t groups,
  float* rho,
  bool check,
  bool extinction,
  LaneFigures& lanes)
{
  const __m512 zeroBelow = _mm512_set1_ps(w.ZeroBelowFloat);
  const __m512 zeroAbove = _mm512_set1_ps(w.ZeroAboveFloat);
  LaneFigures figures = lanes;
  std::uint64_t others = 0;
  bool zeros = false;
  for (std::int64_t g = 0; g < groups; ++g)
  {
    const __m512 v = _mm512_loadu_ps(x + 16 * g);
    if (check)
    {
      figures.AddScalars(v);
    }
    const __mmask16 background =
      _mm512_cmp_ps_mask(v, zeroBelow, _CMP_LE_OQ) | _mm512_cmp_ps_mask(v, zeroAbove, _CMP_GT_OQ);
    if (background == 0xffff && !extinction)
    {
      _mm512_storeu_ps(rho + 16 * g, _mm512_setzero_ps());
      zeros = true;
    }
    else
    {
      others |= std::uint64_t(1) << g;
    }
  }
  figures.Zeros = figures.Zeros || zeros;
  lanes = figures;
  return others;
}

/// Eight values of ClassifyAvx512 (doubles v, whose scalars' figures are taken) into rho.
__attribute__((target("avx512f,avx512dq"), always_inline)) inline void ClassifyEight(
  const WideTables& t,
  const TransferFunction& f,
  FinishLanes finish,
  bool extinction,
  __m512d v,
  float* rho,
  LaneFigures& lanes)
{
  __mmask8 curve;
  bool background;
  __m512d r = Values8(t, v, curve, background);
  if (background && !extinction) // eight +0: in range, and +0 joins rho's range once
  {
    _mm256_storeu_ps(rho, _mm256_setzero_ps());
    lanes.Zeros = true;
    return;
  }
  if (curve || extinction)
  {
    alignas(64) double xs[8], ys[8];
    _mm512_store_pd(xs, v);
    _mm512_store_pd(ys, r);
    finish(f, xs, ys, curve);
    r = _mm512_load_pd(ys);
  }
  _mm256_storeu_ps(rho, lanes.AddValues(r));
}

/// ClassifyRow (ClassifyRows.h) eight at a time: the values as ValuesAvx512 finds them, then
/// their figures (LaneFigures); the rest (n mod 8) one at a time.
template<class T>
__attribute__((target("avx512f,avx512dq"))) void ClassifyAvx512(const TransferFunction& f,
  const TransferFunction::WideConstants& w,
  FinishLanes finish,
  bool extinction,
  const T* x,
  std::int64_t n,
  float* rho,
  bool check,
  ClassifiedPass& found)
{
  const WideTables t = TablesOf(w);
  LaneFigures lanes;
  lanes.Start();
  std::int64_t i = 0;
  if constexpr (std::is_same<T, float>::value)
  {
    // Sixteen floats at a time, 1,024 at a time: the background's groups first (+0), then
    // the others as two times eight doubles.
    while (i + 16 <= n)
    {
      const std::int64_t groups = std::min<std::int64_t>(64, (n - i) / 16);
      std::uint64_t others = BackgroundGroups(w, x + i, groups, rho + i, check, extinction, lanes);
      for (; others != 0; others &= others - 1)
      {
        const std::int64_t at = i + 16 * __builtin_ctzll(others);
        const __m512 v = _mm512_loadu_ps(x + at);
        const __m256 low = _mm512_castps512_ps256(v);
        const __m256 high = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
        ClassifyEight(t, f, finish, extinction, _mm512_cvtps_pd(low), rho + at, lanes);
        ClassifyEight(t, f, finish, extinction, _mm512_cvtps_pd(high), rho + at + 8, lanes);
      }
      i += 16 * groups; // the rest (fewer than 16) below
    }
  }
  for (; i + 8 <= n; i += 8)
  {
    const __m512d v = Load8(x + i);
    if (check)
    {
      lanes.AddScalars(v);
    }
    ClassifyEight(t, f, finish, extinction, v, rho + i, lanes);
  }
  ClassifiedPass r = found;
  lanes.MergeInto(r, check);
  for (; i < n; ++i)
  {
    const double v = static_cast<double>(x[i]);
    rho[i] = detail::ClassifyOne(v, f(v), check, r);
  }
  found = r;
}
#pragma GCC diagnostic pop
#endif
} // namespace

bool TransferFunction::EvaluatesWide() const
{
#ifdef METROPOLIS_TRANSFER_AVX512
  return this->Wide.Usable && !this->Constant && UseAvx512();
#else
  return false;
#endif
}

void TransferFunction::FinishLanes(const TransferFunction& f,
  const double* x,
  double* y,
  unsigned curve)
{
  for (; curve != 0; curve &= curve - 1)
  {
    const int q = __builtin_ctz(curve);
    y[q] = f.Value(x[q]);
  }
  if (f.UnitDistance > 0.0)
  {
    for (int q = 0; q < 8; ++q)
    {
      y[q] = f.ExtinctionOf(y[q]);
    }
  }
}

void TransferFunction::Evaluate(const double* x, std::size_t n, double* y) const
{
  std::size_t done = 0;
#ifdef METROPOLIS_TRANSFER_AVX512
  if (this->EvaluatesWide())
  {
    done = n / 8 * 8;
    ValuesAvx512(*this, this->Wide, &FinishLanes, this->UnitDistance > 0.0, x, done, y);
  }
#endif
  for (std::size_t i = done; i < n; ++i)
  {
    y[i] = (*this)(x[i]);
  }
}

template<class T>
void TransferFunction::ClassifyWide(const T* x,
  std::int64_t n,
  float* rho,
  bool check,
  ClassifiedPass& found) const
{
#ifdef METROPOLIS_TRANSFER_AVX512
  ClassifyAvx512(
    *this, this->Wide, &FinishLanes, this->UnitDistance > 0.0, x, n, rho, check, found);
#else
  (void)x, (void)n, (void)rho, (void)check, (void)found;
#endif
}
template void TransferFunction::ClassifyWide(const float*,
  std::int64_t,
  float*,
  bool,
  ClassifiedPass&) const;
template void TransferFunction::ClassifyWide(const double*,
  std::int64_t,
  float*,
  bool,
  ClassifiedPass&) const;

TransferFunction TransferFunction::Ramp(double lo, double hi)
{
  if (!(hi > lo))
  {
    TransferFunction constant({ { lo, 1.0, 0.5, 0.0 } }, true);
    constant.Constant = true;
    return constant;
  }
  return TransferFunction({ { lo, 0.0, 0.5, 0.0 }, { hi, 1.0, 0.5, 0.0 } }, true);
}

TransferFunction TransferFunction::Extinction(TransferFunction opacity,
  double unitDistance,
  double maximumOpacity)
{
  opacity.UnitDistance = unitDistance;
  opacity.MaximumOpacity = std::min(std::max(maximumOpacity, 0.0), 1.0 - 1e-12);
  return opacity;
}

TransferFunction TransferFunction::LinearExtinction(TransferFunction opacity, double unitDistance)
{
  opacity.UnitDistance = unitDistance;
  opacity.Linear = true;
  return opacity;
}

double TransferFunction::Curve(const Segment& g, double s)
{
  const double sharpness = g.Sharpness;
  // Sharpness in between: a Hermite curve on a sharpened parameter, clamped to the nodes' range.
  if (s < 0.5)
  {
    s = 0.5 * std::pow(s * 2.0, 1.0 + 10.0 * sharpness);
  }
  else if (s > 0.5)
  {
    s = 1.0 - 0.5 * std::pow((1.0 - s) * 2.0, 1.0 + 10.0 * sharpness);
  }
  const double ss = s * s;
  const double sss = ss * s;
  const double h1 = 2.0 * sss - 3.0 * ss + 1.0;
  const double h2 = -2.0 * sss + 3.0 * ss;
  const double h3 = sss - 2.0 * ss + s;
  const double h4 = sss - ss;
  const double tangent = (1.0 - sharpness) * (g.Y1 - g.Y0);
  const double value = h1 * g.Y0 + h2 * g.Y1 + h3 * tangent + h4 * tangent;
  return std::min(std::max(value, std::min(g.Y0, g.Y1)), std::max(g.Y0, g.Y1));
}

double TransferFunction::Maximum(double lo, double hi) const
{
  double best = std::max(this->Value(lo), this->Value(hi));
  if (!this->Constant && this->Nodes.size() >= 2)
  {
    // (One node: a constant (clamping) or zero everywhere but at the node itself.)
    for (const TransferFunctionNode& node : this->Nodes)
    {
      if (node.X >= lo && node.X <= hi)
      {
        best = std::max(best, node.Y);
      }
    }
  }
  // Extinction is increasing in the opacity: the supremum of the one is at the other's.
  return this->UnitDistance > 0.0 ? this->ExtinctionOf(best) : best;
}

bool TransferFunction::HasNegativeValues() const
{
  return std::any_of(this->Nodes.begin(),
    this->Nodes.end(),
    [](const TransferFunctionNode& node) { return !(node.Y >= 0.0); });
}

bool TransferFunction::HasPositiveValues() const
{
  return std::any_of(this->Nodes.begin(),
    this->Nodes.end(),
    [](const TransferFunctionNode& node) { return node.Y > 0.0; });
}

} // namespace metropolis
