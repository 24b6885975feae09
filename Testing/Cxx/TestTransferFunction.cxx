// The core's transfer function (Filters/Core/TransferFunction.h): vtkPiecewiseFunction's
// values, and the same doubles as its formula written out node by node, which the fast
// lookup (the nodes' contiguous abscissae, the +0 background's bounds, the identity remap
// of a midpoint of 0.5) must give bit for bit: the reference outputs depend on them.
#include "Core/Avx512.h"
#include "Core/ClassifyRows.h"
#include "Core/MetropolisRandom.h"
#include "Core/PairBits.h"
#include "Core/TransferFunction.h"

#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace metropolis;

namespace
{
// vtkPiecewiseFunction's formula as the core wrote it before its lookup was prepared: the
// first node with X >= x by binary search over the nodes, then the segment's remap by its
// midpoint, then the step, the line or the Hermite curve, every time.
double NodeByNode(const std::vector<TransferFunctionNode>& nodes, bool clamping, double x)
{
  const std::size_t n = nodes.size();
  if (n == 0)
  {
    return 0.0;
  }
  const auto it = std::lower_bound(nodes.begin(),
    nodes.end(),
    x,
    [](const TransferFunctionNode& node, double v) { return node.X < v; });
  const std::size_t idx = static_cast<std::size_t>(it - nodes.begin());
  if (idx >= n)
  {
    return clamping ? nodes[n - 1].Y : 0.0;
  }
  if (idx == 0)
  {
    return clamping ? nodes[0].Y : 0.0;
  }
  const TransferFunctionNode& a = nodes[idx - 1];
  const TransferFunctionNode& b = nodes[idx];
  if (a.Y == 0.0 && b.Y == 0.0 && !std::signbit(a.Y) && !std::signbit(b.Y))
  {
    return 0.0;
  }
  const double midpoint = std::min(std::max(a.Midpoint, 0.00001), 0.99999);
  double s = (x - a.X) / (b.X - a.X);
  s = s < midpoint ? 0.5 * s / midpoint : 0.5 + 0.5 * (s - midpoint) / (1.0 - midpoint);
  if (a.Sharpness > 0.99)
  {
    return s < 0.5 ? a.Y : b.Y;
  }
  if (a.Sharpness < 0.01)
  {
    return (1.0 - s) * a.Y + s * b.Y;
  }
  const double sharpness = a.Sharpness;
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
  const double tangent = (1.0 - sharpness) * (b.Y - a.Y);
  const double value = h1 * a.Y + h2 * b.Y + h3 * tangent + h4 * tangent;
  return std::min(std::max(value, std::min(a.Y, b.Y)), std::max(a.Y, b.Y));
}

bool SameBits(double a, double b)
{
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

/// Whether f gives NodeByNode's doubles at x; the failure names the case.
::testing::AssertionResult SameAsNodeByNode(const TransferFunction& f,
  const std::vector<TransferFunctionNode>& sorted,
  bool clamping,
  double x)
{
  const double expected = NodeByNode(sorted, clamping, x);
  const double got = f(x);
  if (SameBits(got, expected))
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "x " << std::hexfloat << x << ": " << got << " against " << expected << " ("
         << sorted.size() << " nodes, clamping " << clamping << ")";
}
} // namespace

// The core's transfer function equals vtkPiecewiseFunction::GetValue everywhere, for
// random nodes with midpoints and sharpness, clamping on and off, at and between nodes.
TEST(TransferFunction, MatchesVtkPiecewiseFunction)
{
  RandomStream rng(11);
  for (int trial = 0; trial < 200; ++trial)
  {
    vtkNew<vtkPiecewiseFunction> vtkf;
    vtkf->SetClamping(trial % 2);
    std::vector<TransferFunctionNode> nodes;
    const int count = 1 + static_cast<int>(rng.Below(6));
    for (int i = 0; i < count; ++i)
    {
      const double x = 10.0 * rng.Uniform() - 5.0;
      const double y = rng.Uniform() < 0.2 ? 0.0 : rng.Uniform();
      const double mid = rng.Uniform();
      const double sharp = trial % 3 == 0 ? 0.0 : rng.Uniform();
      vtkf->AddPoint(x, y, mid, sharp);
    }
    for (int i = 0; i < vtkf->GetSize(); ++i)
    {
      double v[4];
      vtkf->GetNodeValue(i, v);
      nodes.push_back({ v[0], v[1], v[2], v[3] });
    }
    const TransferFunction f(nodes, vtkf->GetClamping() != 0);
    for (int i = 0; i < 200; ++i)
    {
      const double x = 12.0 * rng.Uniform() - 6.0;
      ASSERT_NEAR(f(x), vtkf->GetValue(x), 1e-12) << "trial " << trial << " x " << x;
    }
    for (const auto& node : nodes)
    {
      ASSERT_NEAR(f(node.X), vtkf->GetValue(node.X), 1e-12);
    }
    // Maximum is a supremum: no sampled value exceeds it, and a scan that includes points
    // next to every node reaches it on piecewise-linear functions.
    const double lo = -3.0 + rng.Uniform();
    const double hi = lo + 4.0 * rng.Uniform();
    const double m = f.Maximum(lo, hi);
    double scanned = 0.0;
    for (int i = 0; i <= 2000; ++i)
    {
      const double v = f(lo + (hi - lo) * i / 2000.0);
      ASSERT_LE(v, m + 1e-15);
      scanned = std::max(scanned, v);
    }
    for (const auto& node : nodes)
    {
      for (double x : { node.X - 1e-9, node.X, node.X + 1e-9 })
      {
        if (x >= lo && x <= hi)
        {
          scanned = std::max(scanned, f(x));
        }
      }
    }
    if (trial % 3 == 0)
    {
      EXPECT_NEAR(scanned, m, 1e-6) << "trial " << trial;
    }
  }
}

TEST(TransferFunction, RampAndSigns)
{
  const TransferFunction ramp = TransferFunction::Ramp(2.0, 4.0);
  EXPECT_DOUBLE_EQ(ramp(2.0), 0.0);
  EXPECT_DOUBLE_EQ(ramp(3.0), 0.5);
  EXPECT_DOUBLE_EQ(ramp(4.0), 1.0);
  EXPECT_DOUBLE_EQ(TransferFunction::Ramp(1.0, 1.0)(7.0), 1.0);
  EXPECT_TRUE(TransferFunction({ { 0, -0.1, 0.5, 0 } }, true).HasNegativeValues());
  EXPECT_FALSE(TransferFunction({ { 0, 0.0, 0.5, 0 } }, true).HasPositiveValues());
}

// The prepared lookup gives the node-by-node formula's doubles bit for bit, with NaN for
// NaN: random functions of 1 to 14 nodes (the counted and the binary-searched lookup),
// clamping on and off, +0 and -0 and positive values (so +0 backgrounds below, above, in
// the middle and not at all), midpoints of 0.5 half the time, steps, lines, curves and the
// thresholds between them, repeated abscissae; at the nodes, next to them, in between,
// at +-infinity and NaN. Then the remap's one exception: with a midpoint of 0.5 and a
// parameter s below 2^-1021 (a segment 1e300 wide), 0.5 s rounds, and the formula's
// value is not s.
TEST(TransferFunction, SameDoublesAsTheNodeByNodeFormula)
{
  RandomStream rng(29);
  const double inf = std::numeric_limits<double>::infinity();
  const double sharpnesses[] = { 0.0, 0.005, 0.01, 0.5, 0.99, 0.995, 1.0 };
  for (int trial = 0; trial < 4000; ++trial)
  {
    const bool clamping = trial % 2 == 0;
    const int count = 1 + static_cast<int>(rng.Below(14));
    std::vector<TransferFunctionNode> nodes;
    for (int i = 0; i < count; ++i)
    {
      const double x = rng.Uniform() < 0.15 ? static_cast<double>(rng.Below(4)) // repeats
                                            : 10.0 * rng.Uniform() - 5.0;
      const double u = rng.Uniform();
      const double y = u < 0.3 ? 0.0 : (u < 0.35 ? -0.0 : rng.Uniform());
      const double mid = rng.Uniform() < 0.5 ? 0.5 : rng.Uniform();
      const double sharp = sharpnesses[rng.Below(7)];
      nodes.push_back({ x, y, mid, sharp });
    }
    const TransferFunction f(nodes, clamping);
    std::vector<TransferFunctionNode> sorted = nodes;
    std::stable_sort(sorted.begin(),
      sorted.end(),
      [](const TransferFunctionNode& a, const TransferFunctionNode& b) { return a.X < b.X; });
    std::vector<double> xs = { inf, -inf, std::nan(""), 0.0, -0.0 };
    for (const TransferFunctionNode& node : sorted)
    {
      xs.push_back(node.X);
      xs.push_back(std::nextafter(node.X, inf));
      xs.push_back(std::nextafter(node.X, -inf));
    }
    for (int i = 0; i < 100; ++i)
    {
      xs.push_back(12.0 * rng.Uniform() - 6.0);
    }
    for (double x : xs)
    {
      ASSERT_TRUE(SameAsNodeByNode(f, sorted, clamping, x)) << "trial " << trial;
    }
  }
  // s subnormal: a ramp from +0 over 1e300, at x = k 1e-20 (s = k 1e-320, odd and even
  // last bits), for a line, a step and a curve, with a midpoint of 0.5 and of 0.4.
  for (double sharp : { 0.0, 1.0, 0.5 })
  {
    for (double mid : { 0.5, 0.4 })
    {
      const std::vector<TransferFunctionNode> ramp = { { 0.0, 0.0, mid, sharp },
        { 1e300, 1.0, 0.5, 0.0 } };
      const TransferFunction f(ramp, true);
      for (int k = 1; k <= 64; ++k)
      {
        ASSERT_TRUE(SameAsNodeByNode(f, ramp, true, k * 1e-20));
      }
      ASSERT_TRUE(SameAsNodeByNode(f, ramp, true, 0x1p-1021 * 1e300));
    }
  }
}

// The +0 background's bounds (Prepare's ZeroBelow and ZeroAbove): the function is 0 up to
// the first node that is not, and past the last one, only where the edges are +0.
TEST(TransferFunction, BackgroundBoundsFollowTheEdges)
{
  // A funnel: +0 below 0.2, a ramp to 1, clamped at 1 above 0.32.
  const TransferFunction funnel(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.2, 0.0, 0.5, 0.0 }, { 0.32, 1.0, 0.5, 0.0 } }, true);
  EXPECT_EQ(funnel(-7.0), 0.0);
  EXPECT_EQ(funnel(0.2), 0.0);
  EXPECT_EQ(funnel(0.26), 0.5);
  EXPECT_EQ(funnel(0.5), 1.0);
  EXPECT_EQ(funnel(1e300), 1.0);
  // The same without clamping is +0 outside [0, 0.32].
  const TransferFunction open(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.2, 0.0, 0.5, 0.0 }, { 0.32, 1.0, 0.5, 0.0 } }, false);
  EXPECT_EQ(open(0.5), 0.0);
  EXPECT_EQ(open(0.32), 1.0);
  // A clamped -0 edge stays -0 (the background is +0 only).
  const TransferFunction negative({ { 0.0, -0.0, 0.5, 0.0 }, { 1.0, 1.0, 0.5, 0.0 } }, true);
  EXPECT_TRUE(std::signbit(negative(-1.0)));
  // A hump: +0, 1 in the middle, +0 again, clamped: 0 on both sides.
  const TransferFunction hump({ { 0.0, 0.0, 0.5, 0.0 },
                                { 1.0, 1.0, 0.5, 0.0 },
                                { 2.0, 0.0, 0.5, 0.0 },
                                { 3.0, 0.0, 0.5, 0.0 } },
    true);
  EXPECT_EQ(hump(0.5), 0.5);
  EXPECT_EQ(hump(1.5), 0.5);
  EXPECT_EQ(hump(2.5), 0.0);
  EXPECT_EQ(hump(-1.0), 0.0);
}

namespace
{
/// Random functions as SameDoublesAsTheNodeByNodeFormula draws them, with up to `most`
/// nodes: repeated abscissae, +0, -0 and positive values, midpoints of 0.5 and others, and
/// every kind of segment (steps, lines, Hermite curves).
TransferFunction RandomFunction(RandomStream& rng, int most, bool clamping)
{
  const double sharpnesses[] = { 0.0, 0.005, 0.01, 0.5, 0.99, 0.995, 1.0 };
  const int count = 1 + static_cast<int>(rng.Below(static_cast<std::uint64_t>(most)));
  std::vector<TransferFunctionNode> nodes;
  for (int i = 0; i < count; ++i)
  {
    const double x =
      rng.Uniform() < 0.15 ? static_cast<double>(rng.Below(4)) : 10.0 * rng.Uniform() - 5.0;
    const double u = rng.Uniform();
    const double y = u < 0.3 ? 0.0 : (u < 0.35 ? -0.0 : rng.Uniform());
    const double mid = rng.Uniform() < 0.5 ? 0.5 : rng.Uniform();
    nodes.push_back({ x, y, mid, sharpnesses[rng.Below(7)] });
  }
  return TransferFunction(nodes, clamping);
}

/// Abscissae for f: the special values, each node, its neighbours, and uniform ones, in a
/// random order and a count that is no multiple of 8 (so the vector path's rest is used).
std::vector<double> Abscissae(RandomStream& rng, const TransferFunction& f)
{
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> xs = { inf, -inf, std::nan(""), 0.0, -0.0 };
  for (const TransferFunctionNode& node : f.GetNodes())
  {
    xs.push_back(node.X);
    xs.push_back(std::nextafter(node.X, inf));
    xs.push_back(std::nextafter(node.X, -inf));
  }
  while (xs.size() < 203)
  {
    xs.push_back(12.0 * rng.Uniform() - 6.0);
  }
  for (std::size_t i = xs.size() - 1; i > 0; --i)
  {
    std::swap(xs[i], xs[static_cast<std::size_t>(rng.Below(i + 1))]);
  }
  return xs;
}

::testing::AssertionResult EvaluatesAsOneAtATime(const TransferFunction& f,
  const std::vector<double>& xs)
{
  std::vector<double> ys(xs.size());
  f.Evaluate(xs.data(), xs.size(), ys.data());
  for (std::size_t i = 0; i < xs.size(); ++i)
  {
    if (!SameBits(ys[i], f(xs[i])))
    {
      return ::testing::AssertionFailure()
             << "x " << std::hexfloat << xs[i] << " (entry " << i << "): " << ys[i] << " against "
             << f(xs[i]) << " (" << f.GetNodes().size() << " nodes, wide " << f.EvaluatesWide()
             << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

bool PlainPathAsked()
{
  const char* off = std::getenv("METROPOLIS_NO_AVX512");
  return off && std::string(off) == "1";
}
} // namespace

// Evaluate gives operator()'s doubles bit for bit, eight at a time where the processor has
// AVX-512 (this VM's and CI's) and the function at most WideNodes nodes, else one at a time:
// random functions of 1 to 20 nodes, clamped or not, read as densities, opacities turned
// into extinction and linear extinction; rows all in the +0 background; s subnormal.
TEST(TransferFunction, EvaluateIsOperatorLaneByLane)
{
  std::printf("Evaluate: %s\n",
    TransferFunction::Ramp(0.0, 1.0).EvaluatesWide() ? "AVX-512, eight at a time"
                                                     : "one at a time");
  RandomStream rng(31);
  int wide = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    const TransferFunction f = RandomFunction(rng, 20, trial % 2 == 0);
    const std::vector<double> xs = Abscissae(rng, f);
    const bool usable = f.GetNodes().size() <= TransferFunction::WideNodes;
    EXPECT_EQ(f.EvaluatesWide(), usable && UseAvx512()) << "trial " << trial;
    wide += f.EvaluatesWide() ? 1 : 0;
    ASSERT_TRUE(EvaluatesAsOneAtATime(f, xs)) << "trial " << trial;
    ASSERT_TRUE(EvaluatesAsOneAtATime(TransferFunction::Extinction(f, 0.7, 0.999), xs))
      << "trial " << trial;
    ASSERT_TRUE(EvaluatesAsOneAtATime(TransferFunction::LinearExtinction(f, 0.7), xs))
      << "trial " << trial;
  }
  if (PlainPathAsked())
  {
    EXPECT_EQ(wide, 0); // TestTransferFunctionPlain: the plain path
  }
  // The constant (a degenerate ramp) and a row all in the background, then one lane out.
  const TransferFunction constant = TransferFunction::Ramp(2.0, 2.0);
  EXPECT_FALSE(constant.EvaluatesWide());
  EXPECT_TRUE(EvaluatesAsOneAtATime(constant, { 1.0, 2.0, 3.0, std::nan("") }));
  const TransferFunction funnel(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.2, 0.0, 0.5, 0.0 }, { 0.32, 1.0, 0.5, 0.0 } }, true);
  std::vector<double> background(64, 0.1);
  EXPECT_TRUE(EvaluatesAsOneAtATime(funnel, background));
  background[37] = 0.25;
  EXPECT_TRUE(EvaluatesAsOneAtATime(funnel, background));
  std::vector<double> y(64);
  funnel.Evaluate(background.data(), background.size(), y.data());
  EXPECT_EQ(y[37], funnel(0.25));
  EXPECT_GT(y[37], 0.0);
  // s subnormal (the identity remap's exception) for a line, a step and a curve.
  for (double sharp : { 0.0, 1.0, 0.5 })
  {
    for (double mid : { 0.5, 0.4 })
    {
      const TransferFunction ramp({ { 0.0, 0.0, mid, sharp }, { 1e300, 1.0, 0.5, 0.0 } }, true);
      std::vector<double> xs;
      for (int k = 1; k <= 64; ++k)
      {
        xs.push_back(k * 1e-20);
      }
      xs.push_back(0x1p-1021 * 1e300);
      EXPECT_TRUE(EvaluatesAsOneAtATime(ramp, xs));
    }
  }
}

namespace
{
template<class T>
::testing::AssertionResult ClassifiesAsOneAtATime(const TransferFunction& f,
  const std::vector<T>& x,
  std::int64_t n)
{
  for (bool check : { true, false })
  {
    std::vector<float> got(static_cast<std::size_t>(n)), expected(got.size());
    ClassifiedPass a = ClassifiedPass::None(), b = ClassifiedPass::None();
    if (check)
    {
      ClassifyRow<true>(f, x.data(), n, got.data(), a);
      detail::ClassifyRowScalar<true>(f, x.data(), n, expected.data(), b);
    }
    else
    {
      ClassifyRow<false>(f, x.data(), n, got.data(), a);
      detail::ClassifyRowScalar<false>(f, x.data(), n, expected.data(), b);
    }
    if (std::memcmp(got.data(), expected.data(), got.size() * sizeof(float)) != 0)
    {
      return ::testing::AssertionFailure() << "floats differ, n " << n << ", check " << check;
    }
    // Equal figures (-0 and +0 alike: the lanes are merged in another order).
    if (a.OutOfRange != b.OutOfRange || a.NonFinite != b.NonFinite || !(a.Low == b.Low) ||
        !(a.High == b.High) || !(a.ScalarLow == b.ScalarLow) || !(a.ScalarHigh == b.ScalarHigh))
    {
      return ::testing::AssertionFailure()
             << "figures differ, n " << n << ", check " << check << ": out of range "
             << a.OutOfRange << "/" << b.OutOfRange << ", non-finite " << a.NonFinite << "/"
             << b.NonFinite << ", rho " << a.Low << ".." << a.High << " / " << b.Low << ".."
             << b.High << ", scalars " << a.ScalarLow << ".." << a.ScalarHigh << " / "
             << b.ScalarLow << ".." << b.ScalarHigh;
    }
  }
  return ::testing::AssertionSuccess();
}
} // namespace

// ClassifyRow (the set-up's pass: rho's floats and the checks' figures) equals one value at
// a time for float, double and 16-bit scalars, rows of every length around the vector's
// 8 and the chunk's 256, with non-finite scalars and rho beyond a float's range (above
// FLT_MAX, below FLT_MIN) in some rows.
TEST(ClassifyRows, SameFloatsAndFiguresAsOneAtATime)
{
  RandomStream rng(37);
  const double inf = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 600; ++trial)
  {
    TransferFunction f = RandomFunction(rng, 12, trial % 2 == 0);
    if (trial % 5 == 1 || trial % 5 == 2) // values a float cannot hold
    {
      std::vector<TransferFunctionNode> nodes = f.GetNodes();
      for (TransferFunctionNode& node : nodes)
      {
        node.Y *= trial % 5 == 1 ? 1e300 : 1e-300;
      }
      f = TransferFunction(nodes, f.GetClamping());
    }
    const std::int64_t lengths[] = { 1, 7, 8, 9, 255, 256, 257, 1000 };
    const std::int64_t n = lengths[trial % 8];
    std::vector<double> d(static_cast<std::size_t>(n));
    std::vector<float> s(d.size());
    std::vector<std::int16_t> i16(d.size());
    for (std::size_t i = 0; i < d.size(); ++i)
    {
      const double u = rng.Uniform();
      d[i] =
        u < 0.02 ? std::nan("") : (u < 0.04 ? (u < 0.03 ? inf : -inf) : 12.0 * rng.Uniform() - 6.0);
      if (trial % 3 == 0 && u >= 0.04)
      {
        d[i] = rng.Uniform() < 0.5 ? -5.5 : d[i]; // runs of the background
      }
      s[i] = static_cast<float>(d[i]);
      i16[i] = static_cast<std::int16_t>(rng.Below(13)) - 6;
    }
    ASSERT_TRUE(ClassifiesAsOneAtATime(f, d, n)) << "trial " << trial << " (double)";
    ASSERT_TRUE(ClassifiesAsOneAtATime(f, s, n)) << "trial " << trial << " (float)";
    ASSERT_TRUE(ClassifiesAsOneAtATime(f, i16, n)) << "trial " << trial << " (int16)";
  }
  // The figures themselves on a known row: NaN and infinities are counted and left out of
  // the scalars' range; 1e300 x a ramp's value leaves a float's range.
  const TransferFunction ramp({ { 0.0, 0.0, 0.5, 0.0 }, { 1.0, 1e300, 0.5, 0.0 } }, true);
  std::vector<double> row(19, 0.0);
  row[3] = std::nan("");
  row[11] = inf;
  row[12] = -inf;
  row[17] = 0.5;
  row[18] = -2.0;
  std::vector<float> rho(row.size());
  ClassifiedPass found = ClassifiedPass::None();
  ClassifyRow<true>(ramp, row.data(), 19, rho.data(), found);
  EXPECT_EQ(found.NonFinite, 3);
  EXPECT_EQ(found.ScalarLow, -2.0);
  EXPECT_EQ(found.ScalarHigh, 0.5);
  EXPECT_EQ(found.OutOfRange, 2); // 0.5e300 and the clamped 1e300 at +inf
  EXPECT_EQ(found.Low, 0.0f);
  EXPECT_EQ(found.High, inf);
}

// Float scalars find the background sixteen at a time by comparing them, as floats, with
// the largest floats at or below its bounds (WideConstants::ZeroBelowFloat, ZeroAboveFloat):
// the same verdicts as the doubles' at every float next to a bound that no float holds
// (0.2, 0.32), that a float holds (0.25, 0.75), beyond a float's range (+-1e300) and at
// the infinities, in runs of sixteen all in the background but one.
TEST(ClassifyRows, FloatsFindTheBackgroundAtItsBounds)
{
  const double bounds[][2] = { { 0.2, 0.32 },
    { 0.25, 0.75 },
    { -1e300, 1e300 },
    { -std::numeric_limits<double>::infinity(), 0.5 } };
  for (const auto& b : bounds)
  {
    for (bool clamping : { true, false })
    {
      // +0 up to b[0], a ramp to 1, then 1 (clamping) or +0 (not) past b[1]: the
      // background is x <= b[0], and x > b[1] without clamping.
      const TransferFunction f({ { b[0], 0.0, 0.5, 0.0 }, { b[1], 1.0, 0.5, 0.0 } }, clamping);
      std::vector<float> near;
      for (double edge : { b[0], b[1] })
      {
        float x = static_cast<float>(edge);
        for (int q = 0; q < 4; ++q)
        {
          x = std::nextafter(x, -std::numeric_limits<float>::infinity());
        }
        for (int q = 0; q < 9; ++q)
        {
          near.push_back(x);
          x = std::nextafter(x, std::numeric_limits<float>::infinity());
        }
      }
      near.push_back(std::numeric_limits<float>::infinity());
      near.push_back(-std::numeric_limits<float>::infinity());
      near.push_back(std::numeric_limits<float>::max());
      near.push_back(-std::numeric_limits<float>::max());
      for (float x : near)
      {
        // Sixteen copies of a background value, one of them x (in each place in turn).
        const float background = static_cast<float>(b[0]) <= b[0]
                                   ? static_cast<float>(b[0])
                                   : std::nextafter(static_cast<float>(b[0]), -INFINITY);
        for (std::size_t at = 0; at < 16; at += 5)
        {
          std::vector<float> row(40, background);
          row[at] = x;
          row[16 + at] = x;
          ASSERT_TRUE(ClassifiesAsOneAtATime(f, row, 40))
            << std::hexfloat << "x " << x << " bounds " << b[0] << ", " << b[1] << " clamping "
            << clamping;
        }
      }
    }
  }
}

// The blocks' fold of rows of rho (FoldRhoRow: the largest value and the weighted sum a
// column) the same floats and doubles sixteen and eight at a time as one at a time, over
// rows of every length around 8 and 16 with runs of +0 (the background, which the wide
// path skips sixteen at a time), -0, subnormals and positive values, folded with the
// weights 1, 2 and 4 into columns that start at +0.
TEST(ClassifyRows, FoldsAsOneAtATime)
{
  RandomStream rng(61);
  for (std::int64_t n = 1; n <= 100; ++n)
  {
    std::vector<float> maxOne(static_cast<std::size_t>(n), 0.0f), maxFast(maxOne);
    std::vector<double> sumOne(static_cast<std::size_t>(n), 0.0), sumFast(sumOne);
    for (double w : { 1.0, 2.0, 4.0, 2.0 })
    {
      std::vector<float> v(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i)
      {
        const double u = rng.Uniform();
        const bool background = (i / 16 + static_cast<std::int64_t>(w)) % 3 != 0;
        v[static_cast<std::size_t>(i)] = background && u < 0.97 ? 0.0f
                                         : u < 0.2              ? -0.0f
                                         : u < 0.3              ? 1e-42f
                                                                : static_cast<float>(u);
      }
      for (std::int64_t i = 0; i < n; ++i)
      {
        maxOne[i] = std::max(maxOne[i], v[i]);
        sumOne[i] += w * static_cast<double>(v[i]);
      }
      FoldRhoRow(v.data(), n, w, maxFast.data(), sumFast.data());
      ASSERT_EQ(std::memcmp(maxOne.data(), maxFast.data(), maxOne.size() * sizeof(float)), 0) << n;
      ASSERT_EQ(std::memcmp(sumOne.data(), sumFast.data(), sumOne.size() * sizeof(double)), 0) << n;
    }
  }
}

// The pair bits of a row of floats (a cell's two vertices along x, the support's cells) the
// same sixteen comparisons at a time as one at a time: rows of every length around the
// comparison's 16 and the word's 64, with +0, -0, negatives, subnormals, NaN and infinities
// among the values, on the path this processor takes (RowPairBits) and on AVX-512 itself
// where the processor has it.
TEST(PairBits, SameBitsSixteenAtATime)
{
  RandomStream rng(53);
  const float special[] = { 0.0f,
    -0.0f,
    -1.0f,
    1e-42f,
    -1e-42f,
    std::nanf(""),
    std::numeric_limits<float>::infinity(),
    -std::numeric_limits<float>::infinity(),
    0.25f };
  for (std::int64_t n = 1; n <= 300; ++n)
  {
    for (int trial = 0; trial < 4; ++trial)
    {
      std::vector<float> v(static_cast<std::size_t>(n));
      for (float& x : v)
      {
        // Mostly zeros (the background), runs of positive values, the special values.
        const double u = rng.Uniform();
        x = u < 0.5 ? 0.0f : u < 0.8 ? special[rng.Below(9)] : static_cast<float>(u);
      }
      const std::size_t words = static_cast<std::size_t>((n + 63) / 64);
      std::vector<std::uint64_t> one(words, 7), fast(words, 7), wide(words, 7);
      RowPairBits<float>(v.data(), n, one.data());
      RowPairBits(v.data(), n, fast.data());
      ASSERT_EQ(fast, one) << n;
      for (std::int64_t i = 0; i < n; ++i)
      {
        const bool set = v[i] > 0.0f || (i + 1 < n && v[i + 1] > 0.0f);
        ASSERT_EQ(((one[i / 64] >> (i % 64)) & 1u) != 0, set) << n << " " << i;
      }
      if (UseAvx512())
      {
        detail::RowPairBitsAvx512(v.data(), n, wide.data());
        ASSERT_EQ(wide, one) << n;
      }
    }
  }
}
