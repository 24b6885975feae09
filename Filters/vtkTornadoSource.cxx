#include "vtkTornadoSource.h"

#include "Core/Threads.h"
#include "MetropolisLargeArrays.h"

#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <cmath>

namespace
{
// The piece to fill: its extent, its points along each axis, the whole grid's spacing in
// [0, 1]^3 and the time.
struct TornadoBox
{
  int Extent[6];
  vtkIdType Points[3];
  double Step[3];
  double Time;
};

// Crawfis's formula: a spiral funnel whose centre and radius change with height.
struct FunnelSlice
{
  double Z, Xc, Yc, R, R2;
};

FunnelSlice FunnelAt(double z, double t)
{
  return { z,
    0.5 + 0.1 * std::sin(0.04 * t + 10.0 * z),
    0.5 + 0.1 * std::cos(0.03 * t + 3.0 * z),
    0.1 + 0.4 * z * z + 0.1 * z * std::sin(8.0 * z),
    0.2 + 0.1 * z };
}

struct VelocityVector
{
  double U[3];
};

VelocityVector VelocityAt(const FunnelSlice& f, double x, double y)
{
  const double z = f.Z, xc = f.Xc, yc = f.Yc, r = f.R, r2 = f.R2;
  double temp = std::sqrt((y - yc) * (y - yc) + (x - xc) * (x - xc));
  double scale = std::abs(r - temp);
  scale = scale > r2 ? 0.8 - scale : 1.0;
  double z0 = 0.1 * (0.1 - temp * z);
  z0 = z0 < 0.0 ? 0.0 : z0;
  temp = std::sqrt(temp * temp + z0 * z0);
  scale = (r + r2 - temp) * scale / (temp + 1e-11);
  scale = scale / (1.0 + z);
  return { { scale * (y - yc) + 0.1 * (x - xc), scale * -(x - xc) + 0.1 * (y - yc), scale * z0 } };
}

struct TornadoArrays
{
  vtkSmartPointer<vtkFloatArray> Velocity; ///< filled only when asked for
  vtkSmartPointer<vtkFloatArray> Magnitude;
};

TornadoArrays FillTornado(const TornadoBox& box, bool withVelocity)
{
  const vtkIdType nx = box.Points[0], ny = box.Points[1], nz = box.Points[2];
  TornadoArrays arrays{ vtkSmartPointer<vtkFloatArray>::New(),
    vtkSmartPointer<vtkFloatArray>::New() };
  arrays.Velocity->SetName("Velocity");
  arrays.Velocity->SetNumberOfComponents(3);
  if (withVelocity)
  {
    metropolis::AllocateLargeTuples(arrays.Velocity.GetPointer(), nx * ny * nz);
  }
  arrays.Magnitude->SetName("VelocityMagnitude");
  metropolis::AllocateLargeTuples(arrays.Magnitude.GetPointer(), nx * ny * nz);
  float* v = withVelocity ? arrays.Velocity->GetPointer(0) : nullptr;
  float* m = arrays.Magnitude->GetPointer(0);
  // The source has no NumberOfThreads property: all the threads OpenMP offers, stated.
#pragma omp parallel for schedule(static) num_threads(metropolis::ResolveThreads(0))
  for (vtkIdType kz = 0; kz < nz; ++kz)
  {
    const FunnelSlice slice = FunnelAt((box.Extent[4] + kz) * box.Step[2], box.Time);
    for (vtkIdType ky = 0; ky < ny; ++ky)
    {
      const double y = (box.Extent[2] + ky) * box.Step[1];
      for (vtkIdType kx = 0; kx < nx; ++kx)
      {
        const VelocityVector u = VelocityAt(slice, (box.Extent[0] + kx) * box.Step[0], y);
        const vtkIdType id = kx + nx * (ky + ny * kz);
        for (int c = 0; v && c < 3; ++c)
        {
          v[3 * id + c] = static_cast<float>(u.U[c]);
        }
        m[id] = static_cast<float>(std::sqrt(u.U[0] * u.U[0] + u.U[1] * u.U[1] + u.U[2] * u.U[2]));
      }
    }
  }
  return arrays;
}
} // namespace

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
  TornadoBox box;
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), box.Extent);
  output->SetExtent(box.Extent);
  output->SetOrigin(0, 0, 0);
  output->SetSpacing(1, 1, 1);
  for (int a = 0; a < 3; ++a)
  {
    box.Points[a] = box.Extent[2 * a + 1] - box.Extent[2 * a] + 1;
    box.Step[a] = 1.0 / (this->Dimensions[a] - 1.0);
  }
  box.Time = this->Time;
  const TornadoArrays arrays = FillTornado(box, this->GenerateVelocity != 0);
  if (this->GenerateVelocity)
  {
    output->GetPointData()->SetVectors(arrays.Velocity);
  }
  output->GetPointData()->SetScalars(arrays.Magnitude);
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
