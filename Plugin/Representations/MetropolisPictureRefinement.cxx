#include "MetropolisPictureRefinement.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

namespace metropolis
{
namespace picture
{

vtkSmartPointer<vtkPolyData> PointRange(vtkPolyData* points, vtkIdType begin, vtkIdType end)
{
  const vtkIdType n = end - begin;
  auto subset = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->SetDataType(points->GetPoints()->GetDataType());
  p->SetNumberOfPoints(n);
  p->GetData()->InsertTuples(0, n, begin, points->GetPoints()->GetData());
  subset->SetPoints(p);
  vtkPointData* from = points->GetPointData();
  for (int a = 0; a < from->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = from->GetArray(a);
    if (!array)
    {
      continue;
    }
    vtkSmartPointer<vtkDataArray> part = vtk::TakeSmartPointer(array->NewInstance());
    part->SetName(array->GetName());
    part->SetNumberOfComponents(array->GetNumberOfComponents());
    part->SetNumberOfTuples(n);
    part->InsertTuples(0, n, begin, array);
    subset->GetPointData()->AddArray(part);
  }
  subset->GetFieldData()->ShallowCopy(points->GetFieldData());
  return subset;
}

void StepMean::Add(vtkImageData* image)
{
  auto* color = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("ColorEstimate"));
  auto* alpha = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("Opacity"));
  auto* estimate = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("Estimate"));
  if (!color || !alpha || !estimate)
  {
    return;
  }
  const std::size_t pixels = static_cast<std::size_t>(alpha->GetNumberOfTuples());
  if (this->Steps == 0 || this->Alpha.size() != pixels)
  {
    this->Color.assign(3 * pixels, 0.0);
    this->Alpha.assign(pixels, 0.0);
    this->Steps = 0;
  }
  const double weight = 1.0 / (this->Steps + 1);
  double* c = color->GetPointer(0);
  double* a = alpha->GetPointer(0);
  double* e = estimate->GetPointer(0);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    this->Alpha[p] += (a[p] - this->Alpha[p]) * weight;
    a[p] = e[p] = this->Alpha[p];
    for (std::size_t k = 0; k < 3; ++k)
    {
      double& mean = this->Color[3 * p + k];
      mean += (c[3 * p + k] - mean) * weight;
      c[3 * p + k] = mean;
    }
  }
  ++this->Steps;
}

} // namespace picture
} // namespace metropolis
