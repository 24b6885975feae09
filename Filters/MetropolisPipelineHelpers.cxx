#include "MetropolisPipelineHelpers.h"

#include <vtkAlgorithm.h>
#include <vtkAlgorithmOutput.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStructuredGrid.h>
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

bool IsObliqueImage(vtkDataSet* data)
{
  vtkImageData* image = vtkImageData::SafeDownCast(data);
  return image && !image->GetDirectionMatrix()->IsIdentity();
}

vtkSmartPointer<vtkDataSet> GeneralPathData(vtkDataSet* data)
{
  if (!IsObliqueImage(data))
  {
    vtkSmartPointer<vtkDataSet> copy = vtk::TakeSmartPointer(data->NewInstance());
    copy->ShallowCopy(data);
    return copy;
  }
  vtkImageData* image = vtkImageData::SafeDownCast(data);
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetExtent(image->GetExtent());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const vtkIdType n = image->GetNumberOfPoints();
  points->SetNumberOfPoints(n);
  double* x = static_cast<vtkDoubleArray*>(points->GetData())->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    image->GetPoint(i, x + 3 * i); // the direction matrix applied
  }
  grid->SetPoints(points);
  grid->GetPointData()->ShallowCopy(image->GetPointData());
  grid->GetCellData()->ShallowCopy(image->GetCellData());
  grid->GetFieldData()->ShallowCopy(image->GetFieldData());
  return grid;
}

vtkUnstructuredGrid* TetrahedralGrid(vtkDataSet* data)
{
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    return nullptr;
  }
  const vtkIdType n = grid->GetNumberOfCells();
  vtkCellArray* cells = grid->GetCells();
  if (!cells || cells->GetNumberOfCells() != n || cells->GetNumberOfConnectivityIds() != 4 * n)
  {
    return nullptr;
  }
  for (vtkIdType c = 0; c < n; ++c)
  {
    // Four ids each (the fast path reads cell c's at 4c..4c+3 of the connectivity).
    if (grid->GetCellType(c) != VTK_TETRA || cells->GetCellSize(c) != 4)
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
  vtkDataObject* field = producer->GetOutputDataObject(1);
  // A preview's field holds no Density (the full run computes it): no grid to take the
  // support from.
  vtkFieldData* data = field ? field->GetFieldData() : nullptr;
  return data && data->GetArray("Preview") ? nullptr : field;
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
