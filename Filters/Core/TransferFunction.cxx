#include "TransferFunction.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
