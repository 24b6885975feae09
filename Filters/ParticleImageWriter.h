// The output image of vtkParticleImageAccumulator, formed from a finished run's sums:
// Intensity (the scalars), Estimate, Opacity, the model's sums, colours, and field data
// saying how the image was formed. The arrays of the last image are reused in place.
#ifndef ParticleImageWriter_h
#define ParticleImageWriter_h

#include "Core/EmissionAbsorption.h"
#include "Core/ParticleAccumulator.h"
#include "ParticleImageInputs.h"
#include "ParticleImageReduction.h"

#include <vtkDataArray.h>
#include <vtkSmartPointer.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

class vtkImageData;

namespace metropolis
{

/// The field-data name of a rendering model ("XRay", "Illuminant", "AttenuatedIlluminant").
const char* ModelName(RenderingModel model);

/// The settings the image is written with, read once from the filter and the sampler's
/// field data.
struct ImageOptions
{
  double TotalMass = 1.0;
  double MaximumIntensity = 255.0;
  bool ComputeOpacity = false;
  double OpacityUnitDistance = 1.0; ///< resolved: the property, or the sampler's cell size, or 1
  double AttenuationA = 50.0;
  bool SumArrays = true; ///< the sums too (Count, DensitySum, ...), not only the picture's arrays
};

/// What the image is formed from: a finished run's sums (over all ranks) and its tally.
struct ImageSums
{
  const PixelSums* Sums = nullptr;
  PointTally Tally;
  const char* ZMaxFrom = nullptr; ///< null: not the attenuated model
  std::int64_t SupportCells = -1;
  /// EmissionAbsorption: the picture (over all passes and ranks), and the largest optical
  /// depth a point stood for.
  const EmissionAbsorptionImage* Emission = nullptr;
  double OpticalDepthPerPoint = 0.0;
};

/// The image's per-pixel results and output arrays, kept with their memory between runs:
/// an output array that nothing but this holds any more (the output was re-initialised and
/// nobody kept it) is filled again in place.
class ImageBuffers
{
public:
  std::vector<double> Estimate;
  std::vector<double> Intensity;
  std::vector<double> Opacity;
  std::vector<double> ColorEstimate;
  std::vector<unsigned char> RGB;

  /// An array for the output named `name`, of `tuples` x `components` values of type A:
  /// the last image's if it is free and alike, else a new one.
  template<class A>
  A* OutputArray(const char* name, vtkIdType tuples, int components)
  {
    vtkSmartPointer<vtkDataArray>& held = this->Arrays[name];
    A* array = A::SafeDownCast(held);
    if (!array || held->GetReferenceCount() != 1 || array->GetNumberOfComponents() != components)
    {
      held = vtkSmartPointer<A>::New();
      array = static_cast<A*>(held.Get());
      array->SetName(name);
      array->SetNumberOfComponents(components);
    }
    array->SetNumberOfTuples(tuples);
    array->Modified();
    return array;
  }
  /// Lets go of the array `name` (an image that no longer writes it).
  void Release(const char* name) { this->Arrays.erase(name); }

private:
  std::map<std::string, vtkSmartPointer<vtkDataArray>> Arrays;
};

/// Estimate and Intensity from the sums (eqs. 4-7), into the buffers.
void FinishEstimates(const ImagePlane& plane,
  const ImageSums& image,
  const ImageOptions& options,
  ImageBuffers& buffers);

/// The output: its geometry, point arrays and field data (after FinishEstimates).
void WriteImage(const ParticleImageExecution& e,
  const ImageSums& image,
  const ImageOptions& options,
  ImageBuffers& buffers,
  vtkImageData* output);

} // namespace metropolis

#endif
