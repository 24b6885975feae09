// What both filters ask of their inputs and of the MPI set-up, written once: which fast
// path a data set can take, whether the run is distributed, and the guard that makes a
// rank take part in its collective on every way out of an execution.
#ifndef MetropolisPipelineHelpers_h
#define MetropolisPipelineHelpers_h

#include <functional>
#include <utility>
#include <vtkSmartPointer.h>

class vtkAlgorithmOutput;
class vtkDataObject;
class vtkDataSet;
class vtkImageData;
class vtkInformation;
class vtkMultiProcessController;
class vtkUnstructuredGrid;

namespace metropolis
{

/// Image data whose closed forms apply (axis-aligned: identity direction, positive
/// spacing), or nullptr.
vtkImageData* AxisAlignedImage(vtkDataSet* data);

/// True for image data whose direction matrix is not the identity (rotated or permuted
/// axes). VTK 9.1 hands out its cells as vtkVoxel, whose bounds, parametric coordinates and
/// line intersection assume axis-aligned voxels: such an image must not go through them.
bool IsObliqueImage(vtkDataSet* data);

/// The data set the general (cell-location) path may use: an oblique image (IsObliqueImage)
/// as the structured grid of its world points (hexahedra, the same point and cell ids, the
/// arrays shared; 24 bytes a point more), anything else a shallow copy of itself.
vtkSmartPointer<vtkDataSet> GeneralPathData(vtkDataSet* data);

/// An unstructured grid of tetrahedra only (at least one, with four point ids each), or
/// nullptr.
vtkUnstructuredGrid* TetrahedralGrid(vtkDataSet* data);

/// The density field (output port 1) of the vtkMetropolisPointSampler whose points
/// (output port 0) feed `points`, looking through ParaView's post filter (vtkPVPostFilter),
/// which passes a source's output on unchanged; null when the points do not come from a
/// sampler, or when its last output is a preview (no Density). The producers are recognised
/// by class name, so that neither filter's header is
/// needed here.
vtkDataObject* SamplerDensityField(vtkAlgorithmOutput* points);

/// The MPI controller when the request on this output (UPDATE_NUMBER_OF_PIECES) is one
/// piece per rank of the global controller, else nullptr: the filters then run serially.
vtkMultiProcessController* DistributedController(vtkInformation* outputInformation);

/// Runs `last` when it goes out of scope, on every way out of an execution: a rank that
/// fails before its collective still takes part in it (failed), so no other rank waits
/// forever; a streamed run ends unless the execution asked for the next pass.
class OnExit
{
public:
  explicit OnExit(std::function<void()> last)
    : Last(std::move(last))
  {
  }
  ~OnExit()
  {
    if (this->Last)
    {
      this->Last();
    }
  }
  OnExit(const OnExit&) = delete;
  OnExit& operator=(const OnExit&) = delete;

private:
  std::function<void()> Last;
};

} // namespace metropolis

#endif
