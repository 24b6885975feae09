// The transfer function as plain data: a scalar-to-density map with the
// semantics of vtkPiecewiseFunction (nodes with midpoint and sharpness,
// optional clamping), evaluated without VTK so the chain's threads can share it.
// A test checks it against vtkPiecewiseFunction::GetValue.
#ifndef TransferFunction_h
#define TransferFunction_h

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace metropolis
{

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

  double operator()(double x) const
  {
    const double v = this->Value(x);
    return this->UnitDistance > 0.0 ? this->ExtinctionOf(v) : v;
  }

  /// The supremum of the function over [lo, hi]. Every segment of a piecewise
  /// function is monotone between its two node values, so the supremum is at an
  /// end of the interval or at a node inside it.
  double Maximum(double lo, double hi) const;

  /// True when the function's values are opacities turned into extinction.
  bool IsExtinction() const { return this->UnitDistance > 0.0; }

  /// True when some node value is negative or NaN (densities must be >= 0).
  bool HasNegativeValues() const;
  /// True when the function is positive somewhere.
  bool HasPositiveValues() const;

  const std::vector<TransferFunctionNode>& GetNodes() const { return this->Nodes; }
  bool GetClamping() const { return this->Clamping; }

private:
  /// The piecewise function itself, inline: the set-up evaluates it at every vertex (the
  /// lookup and the step and linear segments here; the Hermite curve in Curve).
  double Value(double x) const
  {
    const std::size_t n = this->Nodes.size();
    if (n == 0)
    {
      return 0.0;
    }
    if (this->Constant)
    {
      return this->Nodes[0].Y;
    }
    // First node with X >= x; vtkPiecewiseFunction walks to the same node.
    const auto it = std::lower_bound(this->Nodes.begin(),
      this->Nodes.end(),
      x,
      [](const TransferFunctionNode& node, double v) { return node.X < v; });
    const std::size_t idx = static_cast<std::size_t>(it - this->Nodes.begin());
    if (idx >= n)
    {
      return this->Clamping ? this->Nodes[n - 1].Y : 0.0;
    }
    if (idx == 0)
    {
      return this->Clamping ? this->Nodes[0].Y : 0.0;
    }
    const TransferFunctionNode& a = this->Nodes[idx - 1];
    const TransferFunctionNode& b = this->Nodes[idx];
    // A segment that is +0 at both ends is +0 throughout, in every branch below (the step,
    // the line, the Hermite curve's sum of zero products clamped to [0, 0]): the transparent
    // background most transfer functions have, for one comparison.
    if (a.Y == 0.0 && b.Y == 0.0 && !std::signbit(a.Y) && !std::signbit(b.Y))
    {
      return 0.0;
    }
    const double midpoint = std::min(std::max(a.Midpoint, 0.00001), 0.99999);
    double s = (x - a.X) / (b.X - a.X);
    // The midpoint is where the curve passes through (y1 + y2) / 2.
    s = s < midpoint ? 0.5 * s / midpoint : 0.5 + 0.5 * (s - midpoint) / (1.0 - midpoint);
    if (a.Sharpness > 0.99)
    {
      return s < 0.5 ? a.Y : b.Y;
    }
    if (a.Sharpness < 0.01)
    {
      return (1.0 - s) * a.Y + s * b.Y;
    }
    return Curve(a, b, s);
  }
  /// Value's Hermite curve between nodes a and b at parameter s (after the midpoint).
  static double Curve(const TransferFunctionNode& a, const TransferFunctionNode& b, double s);
  double ExtinctionOf(double alpha) const
  {
    return this->Linear ? std::max(alpha, 0.0) / this->UnitDistance
                        : -std::log1p(-std::min(std::max(alpha, 0.0), this->MaximumOpacity)) /
                            this->UnitDistance;
  }

  std::vector<TransferFunctionNode> Nodes;
  bool Clamping = true;
  bool Constant = false;
  double UnitDistance = 0.0; ///< > 0: values are opacities, turned into extinction
  double MaximumOpacity = 1.0;
  bool Linear = false; ///< sigma = alpha / u (LinearExtinction)
};

} // namespace metropolis

#endif
