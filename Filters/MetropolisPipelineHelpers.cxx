#include "MetropolisPipelineHelpers.h"

#include <vtkAlgorithm.h>
#include <vtkAlgorithmOutput.h>
#include <vtkCellType.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiProcessController.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnstructuredGrid.h>

namespace metropolis
{

vtkImageData* AxisAlignedImage(vtkDataSet* data)
{
  vtkImageData* image = vtkImageData::SafeDownCast(data);
  if (!image || !image->GetDirectionMatrix()->IsIdentity())
  {
    return nullptr;
  }
  const double* spacing = image->GetSpacing();
  return spacing[0] > 0 && spacing[1] > 0 && spacing[2] > 0 ? image : nullptr;
}

vtkUnstructuredGrid* TetrahedralGrid(vtkDataSet* data)
{
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    return nullptr;
  }
  const vtkIdType n = grid->GetNumberOfCells();
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      return nullptr;
    }
  }
  return grid;
}

vtkDataObject* SamplerDensityField(vtkAlgorithmOutput* points)
{
  vtkAlgorithm* producer = points ? points->GetProducer() : nullptr;
  while (
    producer && producer->IsA("vtkPVPostFilter") && producer->GetNumberOfInputConnections(0) == 1)
  {
    points = producer->GetInputConnection(0, 0);
    producer = points->GetProducer();
  }
  if (!producer || !producer->IsA("vtkMetropolisPointSampler") || points->GetIndex() != 0 ||
      producer->GetNumberOfOutputPorts() < 2)
  {
    return nullptr;
  }
  return producer->GetOutputDataObject(1);
}

vtkMultiProcessController* DistributedController(vtkInformation* outputInformation)
{
  const int pieces =
    outputInformation->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
      ? outputInformation->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
      : 1;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  return pieces > 1 && controller && controller->GetNumberOfProcesses() == pieces ? controller
                                                                                  : nullptr;
}

} // namespace metropolis
