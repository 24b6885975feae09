// The transfer function as plain data: a scalar-to-density map with the
// semantics of vtkPiecewiseFunction (nodes with midpoint and sharpness,
// optional clamping), evaluated without VTK so the chain's threads can share it.
// A test checks it against vtkPiecewiseFunction::GetValue.
#ifndef TransferFunction_h
#define TransferFunction_h

#include <algorithm>
#include <cmath>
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
  double Value(double x) const; ///< the piecewise function itself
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
