// The transfer function as plain data: a scalar-to-density map with the
// semantics of vtkPiecewiseFunction (nodes with midpoint and sharpness,
// optional clamping), evaluated without VTK so the chain's threads can share it.
// A test checks it against vtkPiecewiseFunction::GetValue.
#ifndef TransferFunction_h
#define TransferFunction_h

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace metropolis
{

struct ClassifiedPass; // ClassifyRows.h

struct TransferFunctionNode
{
  double X;
  double Y;
  double Midpoint;
  double Sharpness;
};

class TransferFunction
{
public:
  TransferFunction() = default;
  TransferFunction(std::vector<TransferFunctionNode> nodes, bool clamping);

  /// A ramp from 0 at lo to 1 at hi (the sampler's default). A degenerate range
  /// (lo == hi) gives the constant 1: a uniform density over the data set.
  static TransferFunction Ramp(double lo, double hi);

  /// The function read as an opacity alpha per unit distance u, as VTK's volume ray
  /// casters read their scalar opacity: the value becomes the extinction coefficient
  ///   sigma = -ln(1 - min(alpha, maximumOpacity)) / u   (per world unit),
  /// so that a slab of thickness d lets exp(-sigma d) = (1 - alpha)^(d / u) through, the
  /// casters' opacity correction. maximumOpacity < 1 keeps sigma finite (alpha = 1 would be
  /// opaque in no depth at all); negative alpha counts as 0. sigma is increasing in alpha,
  /// so Maximum stays the supremum.
  static TransferFunction Extinction(TransferFunction opacity,
    double unitDistance,
    double maximumOpacity);

  /// The function read as VTK's unstructured-grid volume mappers read their opacity
  /// (vtkProjectedTetrahedraMapper, vtkUnstructuredGridVolumeRayCastMapper): the value over
  /// the unit distance is the extinction itself, sigma = max(alpha, 0) / u.
  static TransferFunction LinearExtinction(TransferFunction opacity, double unitDistance);

#if defined(__GNUC__)
  __attribute__((always_inline))
#endif
  double
  operator()(double x) const
  {
    const double v = this->Value(x);
    return this->UnitDistance > 0.0 ? this->ExtinctionOf(v) : v;
  }

  /// y[i] = (*this)(x[i]) for i < n, the same doubles bit for bit. Eight at a time with
  /// AVX-512 (UseAvx512) for functions of at most WideNodes nodes, not NaN: the nodes
  /// counted below x, the segment's constants permuted from registers, then the same
  /// operations as Value lane by lane (compiled without contraction into fused
  /// multiply-adds). Lanes on a Hermite curve, and the extinction's logarithm, are computed
  /// one at a time; so is everything on the plain path.
  void Evaluate(const double* x, std::size_t n, double* y) const;
  /// ClassifyRow's work (ClassifyRows.h) for float or double scalars, where EvaluatesWide():
  /// Evaluate's values and the figures in one pass, eight at a time.
  /// (Defined for T float and double.)
  template<class T>
  void ClassifyWide(const T* x, std::int64_t n, float* rho, bool check, ClassifiedPass& found)
    const;
  /// The most nodes Evaluate takes eight at a time (two registers of segments).
  static constexpr std::size_t WideNodes = 17;
  /// Whether Evaluate takes this function eight at a time on this processor.
  bool EvaluatesWide() const;

  /// The supremum of the function over [lo, hi]. Every segment of a piecewise
  /// function is monotone between its two node values, so the supremum is at an
  /// end of the interval or at a node inside it.
  double Maximum(double lo, double hi) const;

  /// True when the function's values are opacities turned into extinction.
  bool IsExtinction() const
  {
    return this->UnitDistance > 0.0;
  }

  /// True when some node value is negative or NaN (densities must be >= 0).
  bool HasNegativeValues() const;
  /// True when the function is positive somewhere.
  bool HasPositiveValues() const;

  const std::vector<TransferFunctionNode>& GetNodes() const
  {
    return this->Nodes;
  }
  bool GetClamping() const
  {
    return this->Clamping;
  }

private:
  /// The piecewise function itself, inline: the set-up evaluates it at every vertex (the
  /// lookup and the step and linear segments here; the Hermite curve in Curve). It reads
  /// the nodes' abscissae and the segments' constants from contiguous arrays (Prepare) and
  /// gives the same doubles as vtkPiecewiseFunction's formula written out node by node:
  /// every operation on x is the same, in the same order; only work whose result is known
  /// exactly is skipped (a zero segment, the identity remap of a midpoint of 0.5). Always
  /// inlined: called out of line it costs as much as it computes.
#if defined(__GNUC__)
  __attribute__((always_inline))
#endif
  double
  Value(double x) const
  {
    const std::size_t n = this->Xs.size();
    if (n == 0)
    {
      return 0.0;
    }
    if (this->Constant)
    {
      return this->Nodes[0].Y;
    }
    // Below the first node or above the last one that is not +0 (Prepare), the function is
    // +0: one comparison for the transparent background of most transfer functions.
    if (x <= this->ZeroBelow || x > this->ZeroAbove)
    {
      return 0.0;
    }
    // The first node with X >= x, which is vtkPiecewiseFunction's: the number of nodes
    // with X < x (sorted; a NaN x counts none). A few nodes are counted without branches.
    std::size_t idx = 0;
    if (n <= 8)
    {
      const double* xs = this->Xs.data();
      for (std::size_t k = 0; k < n; ++k)
      {
        idx += xs[k] < x ? 1 : 0;
      }
    }
    else
    {
      idx = static_cast<std::size_t>(
        std::lower_bound(this->Xs.begin(), this->Xs.end(), x) - this->Xs.begin());
    }
    if (idx >= n)
    {
      return this->Clamping ? this->Nodes[n - 1].Y : 0.0;
    }
    if (idx == 0)
    {
      return this->Clamping ? this->Nodes[0].Y : 0.0;
    }
    // A segment that is +0 at both ends is +0 throughout, in every branch below (the step,
    // the line, the Hermite curve's sum of zero products clamped to [0, 0]): the transparent
    // background most transfer functions have, for one comparison.
    if (this->Kinds[idx - 1] == SegmentKind::Zero)
    {
      return 0.0;
    }
    const Segment& g = this->Segments[idx - 1];
    double s = (x - g.X0) / g.Width;
    // The midpoint is where the curve passes through (y1 + y2) / 2. With a midpoint of 0.5
    // (ParaView's default) the remap is the identity in floating point too, 0 <= s <= 1
    // being exact halvings and doublings and an exact s - 0.5, unless s is subnormal.
    if (!g.HalfMidpoint || (s < 0x1p-1021 && s != 0.0))
    {
      s = s < g.Midpoint ? 0.5 * s / g.Midpoint : 0.5 + 0.5 * (s - g.Midpoint) / g.Rest;
    }
    if (g.Kind == SegmentKind::Step)
    {
      return s < 0.5 ? g.Y0 : g.Y1;
    }
    if (g.Kind == SegmentKind::Line)
    {
      return (1.0 - s) * g.Y0 + s * g.Y1;
    }
    return Curve(g, s);
  }

  enum class SegmentKind : unsigned char
  {
    Zero,  ///< +0 at both nodes: +0 throughout
    Step,  ///< sharpness > 0.99
    Line,  ///< sharpness < 0.01
    Curve, ///< the Hermite curve
  };
  /// The constants of the segment from node k to node k + 1, as Value's formula uses them.
  struct Segment
  {
    double X0;        ///< node k's X
    double Width;     ///< node k + 1's X - node k's X
    double Midpoint;  ///< node k's midpoint, clamped to [0.00001, 0.99999]
    double Rest;      ///< 1 - Midpoint
    double Y0;        ///< node k's value
    double Y1;        ///< node k + 1's value
    double Sharpness; ///< node k's sharpness
    SegmentKind Kind;
    bool HalfMidpoint; ///< Midpoint == 0.5
  };
  /// Xs and Segments from Nodes (sorted); Wide from them.
  void Prepare();
  void PrepareWide();
  /// What the vector path leaves to one lane at a time, for eight lanes x, y: Value on the
  /// lanes of `curve` (a Hermite curve), then the extinction of all eight if there is one.
  static void FinishLanes(const TransferFunction& f, const double* x, double* y, unsigned curve);
  /// Value's Hermite curve on segment g at parameter s (after the midpoint).
  static double Curve(const Segment& g, double s);
  double ExtinctionOf(double alpha) const
  {
    return this->Linear ? std::max(alpha, 0.0) / this->UnitDistance
                        : -std::log1p(-std::min(std::max(alpha, 0.0), this->MaximumOpacity)) /
                            this->UnitDistance;
  }

  std::vector<TransferFunctionNode> Nodes;
  std::vector<double> Xs;         ///< the nodes' X, contiguous (Value's lookup)
  std::vector<Segment> Segments;  ///< Nodes.size() - 1 of them
  std::vector<SegmentKind> Kinds; ///< the segments' kinds, apart (Value's first test)
  /// The function is +0 at every x <= ZeroBelow and every x > ZeroAbove (NaN: nowhere).
  double ZeroBelow = std::numeric_limits<double>::quiet_NaN();
  double ZeroAbove = std::numeric_limits<double>::quiet_NaN();
  bool Clamping = true;
  bool Constant = false;
  double UnitDistance = 0.0; ///< > 0: values are opacities, turned into extinction
  double MaximumOpacity = 1.0;
  bool Linear = false; ///< sigma = alpha / u (LinearExtinction)

public:
  /// Value's constants as Evaluate's vector path reads them (PrepareWide): the segments'
  /// in arrays of 16 (unused entries 0) and their kinds as bit masks.
  struct WideConstants
  {
    bool Usable = false; ///< 1 to WideNodes nodes, none NaN (Constant, which Ramp sets after
                         ///< Prepare, is checked by EvaluatesWide)
    int Nodes = 0;
    double Xs[WideNodes] = {};
    double X0[16] = {}, Width[16] = {}, Midpoint[16] = {}, Rest[16] = {}, Y0[16] = {}, Y1[16] = {};
    std::uint16_t Step = 0, Line = 0, Curve = 0, Half = 0; ///< bit k: segment k's kind
    double ZeroBelow = 0.0, ZeroAbove = 0.0;
    /// The largest floats <= ZeroBelow and <= ZeroAbove (NaN where they are): for a float
    /// x, x <= ZeroBelow exactly when x <= ZeroBelowFloat and x > ZeroAbove exactly when
    /// x > ZeroAboveFloat, so that float scalars find the background sixteen at a time.
    float ZeroBelowFloat = 0.0f, ZeroAboveFloat = 0.0f;
    double Below = 0.0, Above = 0.0; ///< the value below the first node, above the last
  };

private:
  WideConstants Wide;
};

} // namespace metropolis

#endif
