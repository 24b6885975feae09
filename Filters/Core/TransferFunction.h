// The transfer function as plain data: a scalar-to-density map with the
// semantics of vtkPiecewiseFunction (nodes with midpoint and sharpness,
// optional clamping), evaluated without VTK so the chain's threads can share it.
// A test checks it against vtkPiecewiseFunction::GetValue.
#ifndef TransferFunction_h
#define TransferFunction_h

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

  double operator()(double x) const;

  /// The supremum of the function over [lo, hi]. Every segment of a piecewise
  /// function is monotone between its two node values, so the supremum is at an
  /// end of the interval or at a node inside it.
  double Maximum(double lo, double hi) const;

  /// True when some node value is negative or NaN (densities must be >= 0).
  bool HasNegativeValues() const;
  /// True when the function is positive somewhere.
  bool HasPositiveValues() const;

  const std::vector<TransferFunctionNode>& GetNodes() const { return this->Nodes; }
  bool GetClamping() const { return this->Clamping; }

private:
  std::vector<TransferFunctionNode> Nodes;
  bool Clamping = true;
  bool Constant = false;
};

} // namespace metropolis

#endif
