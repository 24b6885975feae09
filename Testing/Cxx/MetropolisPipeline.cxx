// The C++ route: a VTK pipeline built with the module (tornado source -> sampler -> XML
// writer, and sampler -> accumulator -> PNG writer for each rendering model), then the
// written files read back and checked against the numbers: each image's arrays against a
// reference image formed here, in plain C++, from the points read back from the .vtp
// (the models' formulas of Docs/Accumulator.md), and each PNG against that reference.
// Then the same references formed from the points' positions alone, their Density
// re-evaluated by VTK's own interpolation of the sampler's density field (vtkProbeFilter;
// issue 29's oracle), so that a wrong Density on the points fails here too.
//   MetropolisPipeline <output.vtp> [points] [dimension]
// writes <output.vtp>, <output.vtp>.png (attenuated), <output.vtp>.xray.png and
// <output.vtp>.illuminant.png.
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"
#include "vtkTornadoSource.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageCast.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkProbeFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace
{

constexpr double Attenuation = 50.0;
constexpr double MaximumIntensity = 255.0;

enum class Model
{
  XRay,
  Illuminant,
  AttenuatedIlluminant
};

/// What the accumulator should give, formed from the points alone.
struct Reference
{
  std::vector<std::uint64_t> Count;
  std::vector<double> DensitySum, WeightSum, WeightedDensitySum, ZMax, Estimate, Intensity;
  std::uint64_t MostPoints = 0; ///< the most points in a pixel
};

/// The reference image (Docs/Accumulator.md). The default view: right, up and depth are
/// world x, y and z; the plane covers the sampler's SourceBounds cut into W x H pixels,
/// pixel (i, j) holding x0 + i du <= x < x0 + (i + 1) du (the far edge to the last
/// pixel). X-ray: Estimate = Count / N x TotalMass / (du dv); illuminant: the mean of the
/// points' Density in the pixel; attenuated: sum w rho / sum w, w = a / ((z_max - z)^2 + a),
/// z_max the top face of the highest cell of positive Density in the grid's cell column
/// under the pixel centre (the larger of two columns for a centre on a cell face; an edge
/// pixel, whose column has none: its points' largest z).
/// Intensity = Estimate x I_max / max Estimate. Empty pixels 0. False with a message if
/// the reference cannot be formed.
bool ReferenceImage(vtkPolyData* cloud,
  vtkImageData* grid,
  Model model,
  int width,
  int height,
  Reference& ref)
{
  vtkDataArray* bounds = cloud->GetFieldData()->GetArray("SourceBounds");
  vtkDataArray* mass = cloud->GetFieldData()->GetArray("TotalMass");
  vtkDataArray* rho = cloud->GetPointData()->GetArray("Density");
  if (!bounds || bounds->GetNumberOfValues() != 6 || !mass || !rho)
  {
    std::cerr << "the cloud lacks SourceBounds, TotalMass or Density\n";
    return false;
  }
  double b[6];
  for (int k = 0; k < 6; ++k)
  {
    b[k] = bounds->GetComponent(0, k);
  }
  const double du = (b[1] - b[0]) / width;
  const double dv = (b[3] - b[2]) / height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const vtkIdType n = cloud->GetNumberOfPoints();
  std::vector<std::size_t> pixelOf(static_cast<std::size_t>(n));
  ref.Count.assign(pixels, 0);
  for (vtkIdType k = 0; k < n; ++k)
  {
    double x[3];
    cloud->GetPoint(k, x);
    const double fi = std::clamp(std::floor((x[0] - b[0]) / du), 0.0, width - 1.0);
    const double fj = std::clamp(std::floor((x[1] - b[2]) / dv), 0.0, height - 1.0);
    pixelOf[k] =
      static_cast<std::size_t>(fi) + static_cast<std::size_t>(width) * static_cast<std::size_t>(fj);
    ++ref.Count[pixelOf[k]];
  }
  ref.MostPoints = *std::max_element(ref.Count.begin(), ref.Count.end());
  ref.Estimate.assign(pixels, 0.0);
  if (model == Model::XRay)
  {
    for (std::size_t p = 0; p < pixels; ++p)
    {
      ref.Estimate[p] = static_cast<double>(ref.Count[p]) / static_cast<double>(n) *
                        mass->GetComponent(0, 0) / (du * dv);
    }
  }
  else if (model == Model::Illuminant)
  {
    ref.DensitySum.assign(pixels, 0.0);
    for (vtkIdType k = 0; k < n; ++k)
    {
      ref.DensitySum[pixelOf[k]] += rho->GetComponent(k, 0);
    }
    for (std::size_t p = 0; p < pixels; ++p)
    {
      ref.Estimate[p] = ref.Count[p] ? ref.DensitySum[p] / static_cast<double>(ref.Count[p]) : 0.0;
    }
  }
  else
  {
    vtkDataArray* points = grid ? grid->GetPointData()->GetArray("Density") : nullptr;
    if (!points)
    {
      std::cerr << "the density field has no point array Density\n";
      return false;
    }
    const int* dims = grid->GetDimensions();
    // rho > 0 somewhere in a cell: at one of its 8 corners (trilinear, rho >= 0).
    const auto positive = [&](int ci, int cj, int ck)
    {
      for (int c = 0; c < 8; ++c)
      {
        const vtkIdType id =
          (ci + (c & 1)) +
          static_cast<vtkIdType>(dims[0]) *
            ((cj + ((c >> 1) & 1)) + static_cast<vtkIdType>(dims[1]) * (ck + (c >> 2)));
        if (points->GetComponent(id, 0) > 0.0)
        {
          return true;
        }
      }
      return false;
    };
    const double* origin = grid->GetOrigin();
    const double* spacing = grid->GetSpacing();
    const int cx = dims[0] - 1, cy = dims[1] - 1, cz = dims[2] - 1;
    // The top face of each cell column's highest cell of positive Density (-inf: none).
    std::vector<double> front(static_cast<std::size_t>(cx) * cy, -INFINITY);
    for (int cj = 0; cj < cy; ++cj)
    {
      for (int ci = 0; ci < cx; ++ci)
      {
        for (int k = cz - 1; k >= 0; --k)
        {
          if (positive(ci, cj, k))
          {
            front[ci + static_cast<std::size_t>(cx) * cj] = origin[2] + (k + 1) * spacing[2];
            break;
          }
        }
      }
    }
    // The columns under a pixel centre: one, or both beside a cell face (within 1e-9 cell).
    const auto columns = [](double centre, double low, double step, int n, int& lo, int& hi)
    {
      const double f = (centre - low) / step;
      lo = std::clamp(static_cast<int>(std::ceil(f - 1.0 - 1e-9)), 0, n - 1);
      hi = std::clamp(static_cast<int>(std::floor(f + 1e-9)), 0, n - 1);
    };
    ref.ZMax.assign(pixels, std::numeric_limits<double>::quiet_NaN());
    for (int j = 0; j < height; ++j)
    {
      for (int i = 0; i < width; ++i)
      {
        int i0, i1, j0, j1;
        columns(b[0] + (i + 0.5) * du, origin[0], spacing[0], cx, i0, i1);
        columns(b[2] + (j + 0.5) * dv, origin[1], spacing[1], cy, j0, j1);
        double best = -INFINITY;
        for (int cj = j0; cj <= j1; ++cj)
        {
          for (int ci = i0; ci <= i1; ++ci)
          {
            best = std::max(best, front[ci + static_cast<std::size_t>(cx) * cj]);
          }
        }
        if (std::isfinite(best))
        {
          ref.ZMax[i + static_cast<std::size_t>(width) * j] = best;
        }
      }
    }
    std::vector<double> nearest(pixels, -INFINITY);
    for (vtkIdType k = 0; k < n; ++k)
    {
      nearest[pixelOf[k]] = std::max(nearest[pixelOf[k]], cloud->GetPoint(k)[2]);
    }
    for (std::size_t p = 0; p < pixels; ++p)
    {
      if (std::isnan(ref.ZMax[p]) && ref.Count[p] > 0)
      {
        ref.ZMax[p] = nearest[p];
      }
    }
    ref.WeightSum.assign(pixels, 0.0);
    ref.WeightedDensitySum.assign(pixels, 0.0);
    for (vtkIdType k = 0; k < n; ++k)
    {
      const double d = ref.ZMax[pixelOf[k]] - cloud->GetPoint(k)[2];
      const double w = Attenuation / (d * d + Attenuation);
      ref.WeightSum[pixelOf[k]] += w;
      ref.WeightedDensitySum[pixelOf[k]] += w * rho->GetComponent(k, 0);
    }
    for (std::size_t p = 0; p < pixels; ++p)
    {
      ref.Estimate[p] = ref.WeightSum[p] > 0.0 ? ref.WeightedDensitySum[p] / ref.WeightSum[p] : 0.0;
    }
  }
  const double peak = *std::max_element(ref.Estimate.begin(), ref.Estimate.end());
  ref.Intensity.assign(pixels, 0.0);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    ref.Intensity[p] = std::min(MaximumIntensity, ref.Estimate[p] * MaximumIntensity / peak);
  }
  return peak > 0.0;
}

/// The largest |actual - expected| over the pixels where expected is not NaN, relative to
/// the largest |expected|; infinity if the array is missing or has another size.
double RelativeDifference(vtkImageData* image,
  const char* name,
  const std::vector<double>& expected)
{
  vtkDataArray* actual = image->GetPointData()->GetArray(name);
  if (!actual || actual->GetNumberOfTuples() != static_cast<vtkIdType>(expected.size()))
  {
    return INFINITY;
  }
  double diff = 0.0, scale = 0.0;
  for (std::size_t p = 0; p < expected.size(); ++p)
  {
    if (!std::isnan(expected[p]))
    {
      diff =
        std::max(diff, std::abs(actual->GetComponent(static_cast<vtkIdType>(p), 0) - expected[p]));
      scale = std::max(scale, std::abs(expected[p]));
    }
  }
  return scale > 0.0 ? diff / scale : diff;
}

/// Each array the reference holds against the image's: the largest difference relative to
/// its largest value within `bound`, printed after `separator`.
bool CheckArrays(vtkImageData* image, const Reference& ref, double bound, const char* separator)
{
  const std::pair<const char*, const std::vector<double>*> arrays[] = { { "DensitySum",
                                                                          &ref.DensitySum },
    { "WeightSum", &ref.WeightSum },
    { "WeightedDensitySum", &ref.WeightedDensitySum },
    { "ZMax", &ref.ZMax },
    { "Estimate", &ref.Estimate },
    { "Intensity", &ref.Intensity } };
  bool good = true;
  for (const auto& [name, expected] : arrays)
  {
    if (expected->empty())
    {
      continue;
    }
    const double diff = RelativeDifference(image, name, *expected);
    std::cout << separator << name << " " << diff;
    separator = ", ";
    good = good && diff <= bound;
  }
  return good;
}

/// The accumulator's image against the reference from the same points. The reference does
/// the accumulator's floating-point operations on the same numbers in the same order (one
/// point at a time, in the points' order), so it agrees to the last bit (measured: 0).
/// The bound allows any order of the sums: a sum of n positive terms is off by at most
/// (n - 1) eps relative in any order, so two orders differ by < 2 n eps, and the
/// quotients by a few eps more: 4 (n + 1) eps of the largest value, n the most points in
/// a pixel (1.6e-13 here). The illuminant image as a sum instead of a mean is off by a
/// factor Count >= 2 wherever two points share a pixel (measured: Estimate 139 relative,
/// Intensity 0.82, and 2747 of the PNG's 2748 lit pixels wrong).
bool CheckImage(const char* label, vtkImageData* image, const Reference& ref, vtkIdType points)
{
  const double tolerance =
    4.0 * (static_cast<double>(ref.MostPoints) + 1.0) * std::numeric_limits<double>::epsilon();
  bool good = true;
  vtkFieldData* fd = image->GetFieldData();
  vtkDataArray* used = fd->GetArray("NumberOfPoints");
  vtkDataArray* outside = fd->GetArray("OutsidePoints");
  if (!used || used->GetComponent(0, 0) != static_cast<double>(points) || !outside ||
      outside->GetComponent(0, 0) != 0.0)
  {
    std::cerr << label << ": not formed from the " << points << " points, or some outside\n";
    good = false;
  }
  std::cout << label << ": max relative difference from the reference (bound " << tolerance << "):";
  const char* separator = " ";
  if (!ref.DensitySum.empty() || ref.WeightSum.empty())
  {
    vtkDataArray* count = image->GetPointData()->GetArray("Count");
    bool equal = count && count->GetNumberOfTuples() == static_cast<vtkIdType>(ref.Count.size());
    for (std::size_t p = 0; equal && p < ref.Count.size(); ++p)
    {
      equal =
        count->GetComponent(static_cast<vtkIdType>(p), 0) == static_cast<double>(ref.Count[p]);
    }
    std::cout << separator << "Count " << (equal ? "equal" : "DIFFERENT");
    separator = ", ";
    good = good && equal;
  }
  good = CheckArrays(image, ref, tolerance, separator) && good;
  std::cout << (good ? "" : "  FAILED") << "\n";
  return good;
}

/// The PNG holds Intensity cast to 8 bits (vtkImageCast truncates): each pixel is
/// floor(reference Intensity), or one level off where the reference lies within 1e-9 of a
/// whole number (a tie the rounding of the sums may break either way).
bool CheckPNG(const std::string& png, const Reference& ref, int width, int height)
{
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* grey = reader->GetOutput();
  const int* dims = grey->GetDimensions();
  if (dims[0] != width || dims[1] != height || !grey->GetPointData()->GetScalars())
  {
    std::cerr << png << ": unexpected image " << dims[0] << " x " << dims[1] << "\n";
    return false;
  }
  vtkDataArray* scalars = grey->GetPointData()->GetScalars();
  std::size_t wrong = 0, lit = 0;
  for (std::size_t p = 0; p < ref.Intensity.size(); ++p)
  {
    const double value = scalars->GetComponent(static_cast<vtkIdType>(p), 0);
    const double expected = std::floor(ref.Intensity[p]);
    const bool tie = std::abs(ref.Intensity[p] - std::round(ref.Intensity[p])) < 1e-9;
    wrong += !(value == expected || (tie && std::abs(value - expected) <= 1.0));
    lit += value > 0.0;
  }
  std::cout << png << ": " << lit << " lit pixels, " << wrong
            << " differ from floor(reference Intensity)\n";
  return wrong == 0;
}

/// A copy of the cloud whose Density is re-evaluated at each point's position by VTK's
/// trilinear interpolation of the sampler's density field (port 1's pre-classified
/// Density), not read from the points.
vtkSmartPointer<vtkPolyData> Reevaluated(vtkPolyData* cloud, vtkImageData* grid)
{
  vtkNew<vtkProbeFilter> probe;
  probe->SetInputData(cloud);
  probe->SetSourceData(grid);
  probe->Update();
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(cloud);
  copy->GetPointData()->RemoveArray("Density");
  copy->GetPointData()->AddArray(probe->GetOutput()->GetPointData()->GetArray("Density"));
  return copy;
}

/// The largest difference between the points' own Density and the re-evaluated one, as a
/// fraction of the largest Density.
double LargestDensityDifference(vtkPolyData* cloud, vtkPolyData* reevaluated)
{
  vtkDataArray* own = cloud->GetPointData()->GetArray("Density");
  vtkDataArray* probed = reevaluated->GetPointData()->GetArray("Density");
  double diff = 0.0, scale = 0.0;
  for (vtkIdType k = 0; k < cloud->GetNumberOfPoints(); ++k)
  {
    diff = std::max(diff, std::abs(own->GetComponent(k, 0) - probed->GetComponent(k, 0)));
    scale = std::max(scale, std::abs(probed->GetComponent(k, 0)));
  }
  return scale > 0.0 ? diff / scale : diff;
}

/// The image against the reference from the re-evaluated points: their Density differs
/// from the points' own by the field's change over a float rounding of the position (the
/// points are floats), a relative 1e-6 of the largest (measured below); every array of the
/// image within 1e-5 of its largest value. A point's Density off by a wrong interpolation
/// weight is off by up to the field's range.
bool CheckReevaluated(const char* label, vtkImageData* image, const Reference& ref)
{
  constexpr double Bound = 1e-5;
  bool good = true;
  std::cout << label << ", re-evaluated points: max difference relative to the largest value "
            << "(bound " << Bound << "):";
  good = CheckArrays(image, ref, Bound, " ");
  std::cout << (good ? "" : "  FAILED") << "\n";
  return good;
}

} // namespace

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " output.vtp [points] [dimension]\n";
    return 2;
  }
  const vtkIdType points = argc > 2 ? std::atoll(argv[2]) : 100000;
  const int dimension = argc > 3 ? std::atoi(argv[3]) : 64;

  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);

  // The funnel: the top tenth of the velocity magnitude.
  vtkNew<vtkPiecewiseFunction> core;
  core->AddPoint(0.0, 0.0);
  core->AddPoint(0.2, 0.0);
  core->AddPoint(0.32, 1.0);

  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(tornado->GetOutputPort());
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
  sampler->SetTransferFunction(core);
  sampler->SetNumberOfPoints(points);

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputConnection(sampler->GetOutputPort());
  writer->SetFileName(argv[1]);
  // Inline binary: the appended section trips the XML reader with expat >= 2.6 (Debian 12
  // updates), so write what every ParaView reads back.
  writer->SetDataModeToBinary();
  if (!writer->Write())
  {
    std::cerr << "writing failed\n";
    return 1;
  }

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(argv[1]);
  reader->Update();
  vtkPolyData* cloud = reader->GetOutput();
  vtkDataArray* rho = cloud->GetPointData()->GetArray("Density");
  vtkDataArray* mass = cloud->GetFieldData()->GetArray("TotalMass");
  if (cloud->GetNumberOfPoints() != points || !rho || !mass || mass->GetComponent(0, 0) <= 0)
  {
    std::cerr << "unexpected output: " << cloud->GetNumberOfPoints() << " points\n";
    return 1;
  }
  double range[2];
  rho->GetRange(range);
  if (range[0] <= 0.0)
  {
    std::cerr << "a point with zero density\n";
    return 1;
  }
  std::cout << cloud->GetNumberOfPoints() << " points written to " << argv[1] << ", TotalMass "
            << mass->GetComponent(0, 0) << ", acceptance "
            << cloud->GetFieldData()->GetArray("AcceptanceRate")->GetComponent(0, 0) << "\n";

  // The same points as images, one accumulator per model, z_max from the sampler's
  // density field (its second output); changing the view re-runs only the accumulator.
  // Each image (and its PNG) against the reference from the points read back.
  vtkImageData* grid = vtkImageData::SafeDownCast(sampler->GetOutputDataObject(1));
  const struct
  {
    Model model;
    int code;
    const char* name;
    std::string png;
  } models[] = {
    { Model::XRay, vtkParticleImageAccumulator::XRAY, "XRay", std::string(argv[1]) + ".xray.png" },
    { Model::Illuminant,
      vtkParticleImageAccumulator::ILLUMINANT,
      "Illuminant",
      std::string(argv[1]) + ".illuminant.png" },
    { Model::AttenuatedIlluminant,
      vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT,
      "AttenuatedIlluminant",
      std::string(argv[1]) + ".png" }
  };
  bool good = true;
  const vtkSmartPointer<vtkPolyData> reevaluated = Reevaluated(cloud, grid);
  const double off = LargestDensityDifference(cloud, reevaluated);
  std::cout << "the points' Density against VTK's interpolation at their positions: at most " << off
            << " of the largest\n";
  // The points are floats: a point's own Density is the field at its position before the
  // rounding to float, off by the field's change over a rounding (measured 3.1e-6 of the
  // largest, where the funnel is steepest); a wrong interpolation weight is off by up to
  // the whole range.
  if (!(off <= 1e-4))
  {
    std::cerr << "a point's Density is not the field at its position\n";
    good = false;
  }
  for (const auto& m : models)
  {
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputConnection(sampler->GetOutputPort(0));
    accumulator->SetSourceConnection(sampler->GetOutputPort(1));
    accumulator->SetRenderingModel(m.code);
    accumulator->SetAttenuationA(Attenuation);
    accumulator->SetMaximumIntensity(MaximumIntensity);
    vtkNew<vtkImageCast> cast;
    cast->SetInputConnection(accumulator->GetOutputPort());
    cast->SetOutputScalarTypeToUnsignedChar();
    cast->ClampOverflowOn();
    vtkNew<vtkPNGWriter> pngWriter;
    pngWriter->SetInputConnection(cast->GetOutputPort());
    pngWriter->SetFileName(m.png.c_str());
    pngWriter->Write();
    vtkImageData* image = accumulator->GetOutput();
    const int* dims = image->GetDimensions();
    if (dims[0] != dimension || dims[1] != dimension)
    {
      std::cerr << m.name << ": unexpected image " << dims[0] << " x " << dims[1] << "\n";
      return 1;
    }
    Reference ref;
    if (!ReferenceImage(cloud, grid, m.model, dims[0], dims[1], ref))
    {
      return 1;
    }
    good = CheckImage(m.name, image, ref, points) && good;
    good = CheckPNG(m.png, ref, dims[0], dims[1]) && good;
    Reference fromPositions;
    if (!ReferenceImage(reevaluated, grid, m.model, dims[0], dims[1], fromPositions))
    {
      return 1;
    }
    good = CheckReevaluated(m.name, image, fromPositions) && good;
  }
  if (!good)
  {
    std::cerr << "an image differs from its reference\n";
    return 1;
  }
  std::cout << "the three images and their PNGs equal the references from the points, and "
               "the references from the points' positions with their Density re-evaluated\n";
  return 0;
}
