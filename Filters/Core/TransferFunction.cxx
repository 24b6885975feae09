#include "TransferFunction.h"

#include <algorithm>
#include <cmath>

namespace metropolis
{

TransferFunction::TransferFunction(std::vector<TransferFunctionNode> nodes, bool clamping)
  : Nodes(std::move(nodes))
  , Clamping(clamping)
{
  std::stable_sort(this->Nodes.begin(),
    this->Nodes.end(),
    [](const TransferFunctionNode& a, const TransferFunctionNode& b) { return a.X < b.X; });
}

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

double TransferFunction::Value(double x) const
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
  // A segment that is +0 at both ends is +0 throughout, in every branch below (the step, the
  // line, the Hermite curve's sum of zero products clamped to [0, 0]): the transparent
  // background most transfer functions have, for one comparison (the set-up evaluates the
  // function at every vertex).
  if (a.Y == 0.0 && b.Y == 0.0 && !std::signbit(a.Y) && !std::signbit(b.Y))
  {
    return 0.0;
  }
  const double midpoint = std::min(std::max(a.Midpoint, 0.00001), 0.99999);
  const double sharpness = a.Sharpness;
  double s = (x - a.X) / (b.X - a.X);
  // The midpoint is where the curve passes through (y1 + y2) / 2.
  s = s < midpoint ? 0.5 * s / midpoint : 0.5 + 0.5 * (s - midpoint) / (1.0 - midpoint);
  if (sharpness > 0.99)
  {
    return s < 0.5 ? a.Y : b.Y;
  }
  if (sharpness < 0.01)
  {
    return (1.0 - s) * a.Y + s * b.Y;
  }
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
  const double tangent = (1.0 - sharpness) * (b.Y - a.Y);
  const double value = h1 * a.Y + h2 * b.Y + h3 * tangent + h4 * tangent;
  return std::min(std::max(value, std::min(a.Y, b.Y)), std::max(a.Y, b.Y));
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
