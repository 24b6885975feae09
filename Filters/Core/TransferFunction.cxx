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

double TransferFunction::Curve(const TransferFunctionNode& a,
  const TransferFunctionNode& b,
  double s)
{
  const double sharpness = a.Sharpness;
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
