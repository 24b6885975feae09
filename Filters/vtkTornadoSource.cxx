#include "vtkTornadoSource.h"

#include "MetropolisLargeArrays.h"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <cmath>

vtkStandardNewMacro(vtkTornadoSource);

vtkTornadoSource::vtkTornadoSource()
{
  this->SetNumberOfInputPorts(0);
}

int vtkTornadoSource::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  for (int a = 0; a < 3; ++a)
  {
    if (this->Dimensions[a] < 2)
    {
      vtkErrorMacro("Dimensions must be at least 2 along every axis.");
      return 0;
    }
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int extent[6] = {
    0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1
  };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

int vtkTornadoSource::RequestData(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  int extent[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent);
  output->SetExtent(extent);
  output->SetOrigin(0, 0, 0);
  output->SetSpacing(1, 1, 1);
  const vtkIdType nx = extent[1] - extent[0] + 1;
  const vtkIdType ny = extent[3] - extent[2] + 1;
  const vtkIdType nz = extent[5] - extent[4] + 1;
  vtkNew<vtkFloatArray> velocity;
  velocity->SetName("Velocity");
  velocity->SetNumberOfComponents(3);
  if (this->GenerateVelocity)
  {
    metropolis::AllocateLargeTuples(velocity.GetPointer(), nx * ny * nz);
  }
  vtkNew<vtkFloatArray> magnitude;
  magnitude->SetName("VelocityMagnitude");
  metropolis::AllocateLargeTuples(magnitude.GetPointer(), nx * ny * nz);
  float* v = this->GenerateVelocity ? velocity->GetPointer(0) : nullptr;
  float* m = magnitude->GetPointer(0);
  const double dx = 1.0 / (this->Dimensions[0] - 1.0);
  const double dy = 1.0 / (this->Dimensions[1] - 1.0);
  const double dz = 1.0 / (this->Dimensions[2] - 1.0);
  const double t = this->Time;
#pragma omp parallel for schedule(static)
  for (vtkIdType kz = 0; kz < nz; ++kz)
  {
    // Crawfis's formula: a spiral funnel whose centre and radius change with height.
    const double z = (extent[4] + kz) * dz;
    const double xc = 0.5 + 0.1 * std::sin(0.04 * t + 10.0 * z);
    const double yc = 0.5 + 0.1 * std::cos(0.03 * t + 3.0 * z);
    const double r = 0.1 + 0.4 * z * z + 0.1 * z * std::sin(8.0 * z);
    const double r2 = 0.2 + 0.1 * z;
    for (vtkIdType ky = 0; ky < ny; ++ky)
    {
      const double y = (extent[2] + ky) * dy;
      for (vtkIdType kx = 0; kx < nx; ++kx)
      {
        const double x = (extent[0] + kx) * dx;
        double temp = std::sqrt((y - yc) * (y - yc) + (x - xc) * (x - xc));
        double scale = std::abs(r - temp);
        scale = scale > r2 ? 0.8 - scale : 1.0;
        double z0 = 0.1 * (0.1 - temp * z);
        z0 = z0 < 0.0 ? 0.0 : z0;
        temp = std::sqrt(temp * temp + z0 * z0);
        scale = (r + r2 - temp) * scale / (temp + 1e-11);
        scale = scale / (1.0 + z);
        const double u[3] = {
          scale * (y - yc) + 0.1 * (x - xc), scale * -(x - xc) + 0.1 * (y - yc), scale * z0
        };
        const vtkIdType id = kx + nx * (ky + ny * kz);
        for (int c = 0; v && c < 3; ++c)
        {
          v[3 * id + c] = static_cast<float>(u[c]);
        }
        m[id] = static_cast<float>(std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
      }
    }
  }
  if (this->GenerateVelocity)
  {
    output->GetPointData()->SetVectors(velocity);
  }
  output->GetPointData()->SetScalars(magnitude);
  return 1;
}

void vtkTornadoSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Time: " << this->Time << "\n";
  os << indent << "GenerateVelocity: " << this->GenerateVelocity << "\n";
}
