// The parts of the Metropolis Image's picture that are about which points make it: a run of
// the points (the interactive subset, a refinement step's share), and the running mean of
// the refinement steps' EmissionAbsorption pictures.
#ifndef MetropolisPictureRefinement_h
#define MetropolisPictureRefinement_h

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <vector>

class vtkImageData;
class vtkPolyData;

namespace metropolis
{
namespace picture
{

/// The points begin..end-1 of a point set with all their point arrays (copied) and its
/// field data (shared).
vtkSmartPointer<vtkPolyData> PointRange(vtkPolyData* points, vtkIdType begin, vtkIdType end);

/// The steps' pictures averaged: each is an unbiased estimate from its own points (with
/// its own optical depth a point), so their mean is too, with about the noise of one
/// picture of all of them.
struct StepMean
{
  int Steps = 0; ///< the pictures in the mean
  std::vector<double> Color;
  std::vector<double> Alpha;

  void Reset() { this->Steps = 0; }
  /// Adds the image's picture (ColorEstimate, Opacity) to the mean and writes the mean
  /// back into the image's Opacity, Estimate and ColorEstimate.
  void Add(vtkImageData* image);
};

} // namespace picture
} // namespace metropolis

#endif
