#include "ParticleImageWriter.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace metropolis
{

namespace
{

void AddVector(vtkFieldData* fd, const char* name, const glm::dvec3& v)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(3);
  array->InsertNextTuple3(v.x, v.y, v.z);
  fd->AddArray(array);
}

void AddScalar(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

void AddString(vtkFieldData* fd, const char* name, const char* value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

/// Copies values into the output array `name` (the last image's where free) and adds it.
vtkDoubleArray* AddDoubles(ImageBuffers& buffers,
  vtkPointData* pd,
  const char* name,
  const std::vector<double>& values,
  int components)
{
  auto* array = buffers.OutputArray<vtkDoubleArray>(
    name, static_cast<vtkIdType>(values.size() / components), components);
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  pd->AddArray(array);
  return array;
}

/// The model's sums as point arrays (SumArrays).
void WriteSumArrays(const ParticleImageExecution& e,
  const PixelSums& sums,
  ImageBuffers& buffers,
  vtkPointData* pd)
{
  if (!sums.Count.empty())
  {
    auto* count =
      buffers.OutputArray<vtkTypeUInt64Array>("Count", static_cast<vtkIdType>(e.Pixels), 1);
    std::copy(sums.Count.begin(), sums.Count.end(), count->GetPointer(0));
    pd->AddArray(count);
  }
  if (!sums.DensitySum.empty())
  {
    AddDoubles(buffers, pd, "DensitySum", sums.DensitySum, 1);
  }
  if (!sums.WeightSum.empty())
  {
    AddDoubles(buffers, pd, "WeightSum", sums.WeightSum, 1);
    AddDoubles(buffers, pd, "WeightedDensitySum", sums.WeightedDensitySum, 1);
    AddDoubles(buffers, pd, "ZMax", sums.ZMax, 1);
  }
}

/// Opacity (with ComputeOpacity), the model's sums and the colour image.
void WriteSums(const ParticleImageExecution& e,
  const ImageSums& image,
  const ImageOptions& options,
  ImageBuffers& buffers,
  vtkImageData* output)
{
  const PixelSums& sums = *image.Sums;
  vtkPointData* pd = output->GetPointData();
  if (options.ComputeOpacity)
  {
    FinishOpacity(sums,
      image.Tally.Points,
      options.TotalMass,
      e.Plane.Du * e.Plane.Dv,
      options.OpacityUnitDistance,
      buffers.Opacity);
    AddDoubles(buffers, pd, "Opacity", buffers.Opacity, 1);
    AddScalar(output->GetFieldData(), "OpacityUnitDistance", options.OpacityUnitDistance);
  }
  if (options.SumArrays)
  {
    WriteSumArrays(e, sums, buffers, pd);
  }
  else
  {
    for (const char* name :
      { "Count", "DensitySum", "WeightSum", "WeightedDensitySum", "ZMax", "ColorSum" })
    {
      buffers.Release(name);
    }
  }
  if (!sums.ColorSum.empty())
  {
    FinishColors(sums, buffers.Estimate, buffers.ColorEstimate, buffers.RGB);
    if (options.SumArrays)
    {
      AddDoubles(buffers, pd, "ColorSum", sums.ColorSum, 3);
    }
    AddDoubles(buffers, pd, "ColorEstimate", buffers.ColorEstimate, 3);
    auto* rgbArray =
      buffers.OutputArray<vtkUnsignedCharArray>("RGB", static_cast<vtkIdType>(e.Pixels), 3);
    std::copy(buffers.RGB.begin(), buffers.RGB.end(), rgbArray->GetPointer(0));
    pd->AddArray(rgbArray);
  }
}

/// Field data: the model, the counts, the plane's axes, where the bounds and z_max came from.
void WriteFieldData(const ParticleImageExecution& e,
  const ImageSums& image,
  const ImageOptions& options,
  const std::vector<double>& estimate,
  vtkFieldData* fd)
{
  AddString(fd, "RenderingModel", ModelName(image.Sums->Model));
  AddScalar(fd, "NumberOfPoints", static_cast<double>(image.Tally.Points));
  AddScalar(fd, "OutsidePoints", static_cast<double>(image.Tally.Outside));
  if (!image.Sums->Occluder.empty())
  {
    AddScalar(fd, "OccludedPoints", static_cast<double>(image.Tally.Occluded));
  }
  AddScalar(fd, "TotalMass", options.TotalMass);
  double peak = 0.0;
  for (double v : estimate)
  {
    peak = std::max(peak, v);
  }
  AddScalar(fd, "MaximumEstimate", peak);
  AddVector(fd, "ViewDirection", e.Plane.Direction);
  AddVector(fd, "ViewRight", e.Plane.Right);
  AddVector(fd, "ViewUp", e.Plane.Up);
  AddString(fd, "PlaneBoundsFrom", e.BoundsFrom);
  if (image.ZMaxFrom)
  {
    AddString(fd, "ZMaxSource", image.ZMaxFrom);
    AddScalar(fd, "AttenuationA", options.AttenuationA);
    if (image.SupportCells >= 0)
    {
      AddScalar(fd, "SupportCells", static_cast<double>(image.SupportCells));
    }
  }
}

/// EmissionAbsorption: Estimate and Opacity the picture's alpha, ColorEstimate its
/// premultiplied colour C, RGB its bytes (255 C: the picture over black, as a ray caster
/// draws it), Intensity I_max times the mean of C's three channels (I_max Alpha for white
/// points).
void FinishEmission(const EmissionAbsorptionImage& picture,
  const ImageOptions& options,
  ImageBuffers& buffers)
{
  const std::size_t pixels = picture.Alpha.size();
  buffers.Estimate = picture.Alpha;
  buffers.Opacity = picture.Alpha;
  buffers.ColorEstimate = picture.Color;
  buffers.Intensity.assign(pixels, 0.0);
  buffers.RGB.assign(3 * pixels, 0);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    double sum = 0.0;
    for (std::size_t k = 0; k < 3; ++k)
    {
      const double c = std::min(std::max(picture.Color[3 * p + k], 0.0), 1.0);
      sum += c;
      buffers.RGB[3 * p + k] = static_cast<unsigned char>(std::lround(255.0 * c));
    }
    buffers.Intensity[p] = options.MaximumIntensity * sum / 3.0;
  }
}

void WriteEmission(const ImageSums& image, ImageBuffers& buffers, vtkImageData* output)
{
  vtkPointData* pd = output->GetPointData();
  const vtkIdType pixels = static_cast<vtkIdType>(buffers.Opacity.size());
  AddDoubles(buffers, pd, "Opacity", buffers.Opacity, 1);
  AddDoubles(buffers, pd, "ColorEstimate", buffers.ColorEstimate, 3);
  auto* rgbArray = buffers.OutputArray<vtkUnsignedCharArray>("RGB", pixels, 3);
  std::copy(buffers.RGB.begin(), buffers.RGB.end(), rgbArray->GetPointer(0));
  pd->AddArray(rgbArray);
  AddScalar(output->GetFieldData(), "OpticalDepthPerPoint", image.OpticalDepthPerPoint);
}

} // namespace

const char* ModelName(RenderingModel model)
{
  switch (model)
  {
    case RenderingModel::Illuminant:
      return "Illuminant";
    case RenderingModel::AttenuatedIlluminant:
      return "AttenuatedIlluminant";
    case RenderingModel::EmissionAbsorption:
      return "EmissionAbsorption";
    default:
      return "XRay";
  }
}

void FinishEstimates(const ImagePlane& plane,
  const ImageSums& image,
  const ImageOptions& options,
  ImageBuffers& buffers)
{
  if (image.Emission)
  {
    FinishEmission(*image.Emission, options, buffers);
    return;
  }
  FinishImage(*image.Sums,
    image.Tally.Points,
    options.TotalMass,
    plane.Du * plane.Dv,
    options.MaximumIntensity,
    buffers.Estimate,
    buffers.Intensity);
}

void WriteImage(const ParticleImageExecution& e,
  const ImageSums& image,
  const ImageOptions& options,
  ImageBuffers& buffers,
  vtkImageData* output)
{
  const ImagePlane& plane = e.Plane;
  output->SetExtent(const_cast<int*>(e.Extent));
  output->SetOrigin(plane.U0 + 0.5 * plane.Du, plane.V0 + 0.5 * plane.Dv, 0.0);
  output->SetSpacing(plane.Du, plane.Dv, 1.0);
  vtkPointData* pd = output->GetPointData();
  pd->SetScalars(AddDoubles(buffers, pd, "Intensity", buffers.Intensity, 1));
  AddDoubles(buffers, pd, "Estimate", buffers.Estimate, 1);
  if (image.Emission)
  {
    WriteEmission(image, buffers, output);
  }
  else
  {
    WriteSums(e, image, options, buffers, output);
  }
  WriteFieldData(e, image, options, buffers.Estimate, output->GetFieldData());
}

} // namespace metropolis
