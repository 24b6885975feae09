#include "MetropolisImageGeometry.h"

#include <vtkDataObject.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>

namespace metropolis
{

bool ImageGeometryFromInformation(vtkInformation* info, ImageGeometry& geometry)
{
  if (!info || !vtkImageData::SafeDownCast(info->Get(vtkDataObject::DATA_OBJECT())) ||
      !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return false;
  }
  int extent[6];
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  double origin[3] = { 0, 0, 0 };
  double spacing[3] = { 1, 1, 1 };
  double direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  if (info->Has(vtkDataObject::ORIGIN()))
  {
    info->Get(vtkDataObject::ORIGIN(), origin);
  }
  if (info->Has(vtkDataObject::SPACING()))
  {
    info->Get(vtkDataObject::SPACING(), spacing);
  }
  if (info->Has(vtkDataObject::DIRECTION()))
  {
    info->Get(vtkDataObject::DIRECTION(), direction);
  }
  for (int a = 0; a < 3; ++a)
  {
    geometry.Dimensions[a] = extent[2 * a + 1] - extent[2 * a] + 1;
    geometry.Bounds[2 * a] = VTK_DOUBLE_MAX;
    geometry.Bounds[2 * a + 1] = VTK_DOUBLE_MIN;
    for (int r = 0; r < 3; ++r)
    {
      geometry.Axes[3 * a + r] = direction[3 * r + a];
    }
  }
  for (int c = 0; c < 8; ++c)
  {
    // index -> physical: origin + direction (index * spacing), as vtkImageData does.
    const double ijk[3] = { static_cast<double>(extent[c & 1]),
      static_cast<double>(extent[2 + ((c >> 1) & 1)]),
      static_cast<double>(extent[4 + ((c >> 2) & 1)]) };
    for (int r = 0; r < 3; ++r)
    {
      double x = origin[r];
      for (int a = 0; a < 3; ++a)
      {
        x += direction[3 * r + a] * ijk[a] * spacing[a];
      }
      geometry.Bounds[2 * r] = std::min(geometry.Bounds[2 * r], x);
      geometry.Bounds[2 * r + 1] = std::max(geometry.Bounds[2 * r + 1], x);
    }
  }
  return true;
}

} // namespace metropolis
