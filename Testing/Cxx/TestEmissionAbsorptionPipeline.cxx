// Specifications of the EmissionAbsorption model through the pipeline:
// vtkMetropolisPointSampler (TransferFunctionMode OPACITY, PostClassification, independent
// draws) and vtkParticleImageAccumulator (EMISSION_ABSORPTION), against the exact integral
// of the same medium (Testing/Reference/RayIntegration.h): the extinction
// sigma = -ln(1 - min(alpha(s), alpha_max)) / u of a linear scalar on image data (trilinear
// interpolation reproduces it, so sigma is known in closed form at every point) and a
// colour linear in s, seen along an axis and obliquely. The reference is the exact mean of
// the points' estimate: the pixel's medium averaged across its footprint
// (IntegrateFootprintEmissionAbsorption), with the colours quantised to bytes as the
// points carry them.
#include "RayIntegration.h"
#include "TransferFunction.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkColorTransferFunction.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace
{

// The unit cube on 33^3 points; s = x + y / 2 + z in [0, 2.5].
constexpr int Side = 33;
constexpr double UnitDistance = 0.5;
constexpr double MaximumOpacity = 0.999;
const double OpacityNodes[4][2] = { { 0.0, 0.0 }, { 0.8, 0.1 }, { 1.6, 0.6 }, { 2.5, 0.95 } };
const glm::dvec3 Blue(0.1, 0.2, 0.9), Red(0.9, 0.3, 0.1);

double ScalarAt(const glm::dvec3& x)
{
  return x.x + 0.5 * x.y + x.z;
}

vtkSmartPointer<vtkImageData> Volume()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(Side, Side, Side);
  image->SetSpacing(1.0 / (Side - 1), 1.0 / (Side - 1), 1.0 / (Side - 1));
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    s->SetValue(i, ScalarAt({ x[0], x[1], x[2] }));
  }
  image->GetPointData()->AddArray(s);
  return image;
}

/// The colour map's colour, as the points carry it: the map's bytes (RGB space, linear
/// between the two nodes).
glm::dvec3 LinearColor(double s)
{
  const double t = std::min(std::max(s / 2.5, 0.0), 1.0);
  return Blue + t * (Red - Blue);
}
glm::dvec3 QuantisedColor(double s)
{
  const glm::dvec3 c = LinearColor(s);
  return glm::floor(255.0 * c + 0.5) / 255.0;
}

/// sigma(x) = Sigma(scalarOf(x)) in closed form on the unit cube, as a density for the ray
/// integration.
struct Medium
{
  struct Cursor
  {
  };
  metropolis::TransferFunction Sigma;
  double (*ScalarOf)(const glm::dvec3&) = ScalarAt;
  Cursor NewCursor() const { return {}; }
  bool Evaluate(const glm::dvec3& x, Cursor&, metropolis::Evaluation& e) const
  {
    for (int a = 0; a < 3; ++a)
    {
      if (x[a] < 0.0 || x[a] > 1.0)
      {
        return false;
      }
    }
    e.Scalar = this->ScalarOf(x);
    e.Density = this->Sigma(e.Scalar);
    return true;
  }
};

Medium MakeMedium(double unitDistance, bool linear = false)
{
  std::vector<metropolis::TransferFunctionNode> nodes;
  for (const auto& n : OpacityNodes)
  {
    nodes.push_back({ n[0], n[1], 0.5, 0.0 });
  }
  metropolis::TransferFunction opacity(nodes, true);
  return Medium{ linear ? metropolis::TransferFunction::LinearExtinction(opacity, unitDistance)
                        : metropolis::TransferFunction::Extinction(
                            opacity, unitDistance, MaximumOpacity) };
}

struct Scene
{
  vtkSmartPointer<vtkImageData> Data = Volume();
  vtkNew<vtkPiecewiseFunction> Opacity;
  vtkNew<vtkColorTransferFunction> Colors;
  vtkNew<vtkMetropolisPointSampler> Sampler;
  vtkNew<vtkParticleImageAccumulator> Accumulator;

  Scene()
  {
    for (const auto& n : OpacityNodes)
    {
      this->Opacity->AddPoint(n[0], n[1]);
    }
    this->Colors->SetColorSpaceToRGB();
    this->Colors->AddRGBPoint(0.0, Blue.x, Blue.y, Blue.z);
    this->Colors->AddRGBPoint(2.5, Red.x, Red.y, Red.z);
    vtkMetropolisPointSampler* s = this->Sampler;
    s->SetInputData(this->Data);
    s->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "s");
    s->SetTransferFunction(this->Opacity);
    s->SetColorTransferFunction(this->Colors);
    s->SetTransferFunctionModeToOpacity();
    s->SetScalarOpacityUnitDistance(UnitDistance);
    s->SetMaximumOpacity(MaximumOpacity);
    s->SetClassificationToPost();
    s->SetSamplingMethodToIndependent();
    this->Accumulator->SetInputConnection(s->GetOutputPort());
    this->Accumulator->SetRenderingModelToEmissionAbsorption();
  }

  vtkImageData* Run(vtkIdType n, int seed, const glm::dvec3& direction, int side)
  {
    this->Sampler->SetNumberOfPoints(n);
    this->Sampler->SetSeed(seed);
    this->Accumulator->SetViewDirection(direction.x, direction.y, direction.z);
    this->Accumulator->SetViewUp(0.0, 1.0, 0.0);
    this->Accumulator->SetResolution(side, side);
    this->Accumulator->Update();
    return this->Accumulator->GetOutput();
  }
};

std::vector<double> Values(vtkImageData* image, const char* name)
{
  vtkDataArray* a = image->GetPointData()->GetArray(name);
  std::vector<double> v;
  if (a)
  {
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    {
      v.push_back(a->GetComponent(i / a->GetNumberOfComponents(), i % a->GetNumberOfComponents()));
    }
  }
  return v;
}

metropolis::EmissionAbsorption Reference(const glm::dvec3& direction,
  int side,
  double unitDistance = UnitDistance,
  bool linear = false)
{
  metropolis::ImagePlane plane;
  const double bounds[6] = { 0, 1, 0, 1, 0, 1 };
  plane.Set(direction, { 0, 1, 0 }, bounds, side, side);
  metropolis::RaySettings settings;
  settings.RaysPerSide = 6;
  settings.Step = 1.0 / 512.0;
  return metropolis::IntegrateFootprintEmissionAbsorption(
    MakeMedium(unitDistance, linear), plane, bounds, settings, QuantisedColor);
}

const glm::dvec3 Views[2] = { { 0.0, 0.0, -1.0 }, { 0.6, -0.3, -1.0 } };

} // namespace

// The colours the points carry are the map's bytes, which the reference's quantised linear
// colour reproduces.
TEST(EmissionAbsorptionPipeline, ReferenceColoursAreTheMapsBytes)
{
  Scene scene;
  int differ = 0;
  for (int i = 0; i <= 250; ++i)
  {
    const double s = 0.01 * i;
    const unsigned char* rgba = scene.Colors->MapValue(s);
    const glm::dvec3 q = QuantisedColor(s) * 255.0;
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(rgba[k], q[k], 1.0) << "s " << s;
      differ += std::abs(rgba[k] - q[k]) > 0.5 ? 1 : 0;
    }
  }
  EXPECT_LE(differ, 8); // of 753: rounding at a half-level only
}

// Pixel by pixel at 3 million points on 24 x 24 pixels: the standardised error of Alpha,
// z = (Alpha - Alpha_ref) / sd with the derived sd = T sqrt(exp(tau Delta) - 1), has mean
// square 1 within 0.35 (576 pixels: the mean of z^2 has a spread of sqrt(2 / 576) = 0.06),
// axis-aligned and oblique. The colour's error is compared with the noise measured between
// two seeds: the mean square error about the reference over the mean square half-difference
// of the seeds is 1 within 0.35 for each channel. A bias of a tenth of the noise would
// raise either by 1%; the wrong medium fails (see below).
TEST(EmissionAbsorptionPipeline, PicturesAgreeWithTheExactIntegralWithinTheDerivedNoise)
{
  Scene scene;
  const int side = 24;
  const vtkIdType n = 3000000;
  for (const glm::dvec3& view : Views)
  {
    const metropolis::EmissionAbsorption ref = Reference(view, side);
    std::vector<double> alpha[2], color[2];
    double delta = 0.0;
    for (int seed = 0; seed < 2; ++seed)
    {
      vtkImageData* image = scene.Run(n, 1 + seed, view, side);
      alpha[seed] = Values(image, "Opacity");
      color[seed] = Values(image, "ColorEstimate");
      delta = image->GetFieldData()->GetArray("OpticalDepthPerPoint")->GetComponent(0, 0);
      ASSERT_EQ(alpha[seed].size(), ref.Alpha.size());
      EXPECT_EQ(image->GetFieldData()->GetArray("OutsidePoints")->GetComponent(0, 0), 0.0);
    }
    EXPECT_GT(delta, 0.0);
    EXPECT_LT(delta, 0.01);
    double z2 = 0.0, worstAlpha = 0.0;
    int used = 0;
    double squares[3] = { 0, 0, 0 }, halves[3] = { 0, 0, 0 };
    for (std::size_t p = 0; p < ref.Alpha.size(); ++p)
    {
      const double t = 1.0 - ref.Alpha[p];
      const double tau = -std::log(t);
      const double sd = t * std::sqrt(std::expm1(tau * delta));
      worstAlpha = std::max(worstAlpha, std::abs(alpha[0][p] - ref.Alpha[p]));
      if (sd > 0.0)
      {
        const double z = (alpha[0][p] - ref.Alpha[p]) / sd;
        z2 += z * z;
        ++used;
      }
      for (int k = 0; k < 3; ++k)
      {
        const std::size_t i = 3 * p + static_cast<std::size_t>(k);
        squares[k] +=
          0.5 * (std::pow(color[0][i] - ref.Color[i], 2) + std::pow(color[1][i] - ref.Color[i], 2));
        halves[k] += 0.5 * std::pow(color[0][i] - color[1][i], 2);
      }
    }
    z2 /= used;
    std::cout << "view (" << view.x << ", " << view.y << ", " << view.z << "): Delta " << delta
              << ", mean z^2 of Alpha " << z2 << " over " << used << " pixels, worst |dAlpha| "
              << worstAlpha << "; colour error / seed noise";
    for (int k = 0; k < 3; ++k)
    {
      std::cout << " " << squares[k] / halves[k];
      EXPECT_NEAR(squares[k] / halves[k], 1.0, 0.35) << "channel " << k;
    }
    std::cout << std::endl;
    EXPECT_GT(used, 500);
    EXPECT_NEAR(z2, 1.0, 0.35);
  }
}

// The bias is what the derivation says, measured where it would show: 60,000 points on
// 64 x 64 pixels (Delta about 0.1, a few points a column), seen along the axis. The mean
// over the pixels of Alpha - Alpha_ref is within 4 of its standard errors of 0; the slices'
// own absorption (1 - e^-Delta a point) would have biased it by about -T tau Delta / 2 on
// average, many standard errors away (printed). And the wrong medium: the sampler in
// Density mode (sigma = alpha), or the unit distance doubled, is far outside the noise.
TEST(EmissionAbsorptionPipeline, TheMeanIsUnbiasedAndTheMediumIsTheCastersOne)
{
  Scene scene;
  const int side = 64;
  const glm::dvec3 view = Views[0];
  const metropolis::EmissionAbsorption ref = Reference(view, side);
  double sum = 0.0, squares = 0.0, sliced = 0.0;
  int count = 0;
  const int seeds = 6;
  double delta = 0.0;
  for (int seed = 0; seed < seeds; ++seed)
  {
    vtkImageData* image = scene.Run(60000, 10 + seed, view, side);
    delta = image->GetFieldData()->GetArray("OpticalDepthPerPoint")->GetComponent(0, 0);
    const std::vector<double> alpha = Values(image, "Opacity");
    for (std::size_t p = 0; p < ref.Alpha.size(); ++p)
    {
      const double d = alpha[p] - ref.Alpha[p];
      sum += d;
      squares += d * d;
      ++count;
      const double t = 1.0 - ref.Alpha[p], tau = -std::log(t);
      sliced += -t * tau * delta / 2.0;
    }
  }
  const double mean = sum / count;
  const double se = std::sqrt((squares / count - mean * mean) / (count - 1));
  std::cout << "Delta " << delta << ": mean Alpha error " << mean << " (standard error " << se
            << "); the sliced absorption's bias would be " << sliced / count << std::endl;
  EXPECT_GT(delta, 0.05);
  EXPECT_LT(std::abs(mean), 4.0 * se);
  EXPECT_GT(std::abs(sliced / count), 8.0 * se);

  // The wrong media, at the first test's size: the RMS difference from the reference is
  // many times the derived noise.
  const int small = 24;
  const metropolis::EmissionAbsorption exact = Reference(view, small);
  auto rmsOverNoise = [&](vtkImageData* image)
  {
    const std::vector<double> alpha = Values(image, "Opacity");
    const double d = image->GetFieldData()->GetArray("OpticalDepthPerPoint")->GetComponent(0, 0);
    double ratio = 0.0;
    for (std::size_t p = 0; p < exact.Alpha.size(); ++p)
    {
      const double t = 1.0 - exact.Alpha[p];
      const double sd = t * std::sqrt(std::expm1(-std::log(t) * d)) + 1e-12;
      ratio += std::pow((alpha[p] - exact.Alpha[p]) / sd, 2);
    }
    return std::sqrt(ratio / exact.Alpha.size());
  };
  scene.Sampler->SetTransferFunctionModeToDensity();
  const double density = rmsOverNoise(scene.Run(1000000, 3, view, small));
  scene.Sampler->SetTransferFunctionModeToOpacity();
  scene.Sampler->SetScalarOpacityUnitDistance(2.0 * UnitDistance);
  const double doubled = rmsOverNoise(scene.Run(1000000, 3, view, small));
  scene.Sampler->SetScalarOpacityUnitDistance(UnitDistance);
  const double right = rmsOverNoise(scene.Run(1000000, 3, view, small));
  // The unstructured mappers' reading, sigma = alpha / u: its own medium, not the other.
  scene.Sampler->SetTransferFunctionModeToUnstructuredOpacity();
  vtkImageData* linear = scene.Run(1000000, 3, view, small);
  const double linearAgainstLog = rmsOverNoise(linear);
  const metropolis::EmissionAbsorption linearExact = Reference(view, small, UnitDistance, true);
  const std::vector<double> linearAlpha = Values(linear, "Opacity");
  const double d = linear->GetFieldData()->GetArray("OpticalDepthPerPoint")->GetComponent(0, 0);
  double linearZ2 = 0.0;
  int linearPixels = 0;
  for (std::size_t p = 0; p < linearExact.Alpha.size(); ++p)
  {
    const double t = 1.0 - linearExact.Alpha[p];
    const double sd = t * std::sqrt(std::expm1(-std::log(t) * d));
    if (sd > 0.0)
    {
      linearZ2 += std::pow((linearAlpha[p] - linearExact.Alpha[p]) / sd, 2);
      ++linearPixels;
    }
  }
  linearZ2 /= linearPixels;
  scene.Sampler->SetTransferFunctionModeToOpacity();
  std::cout << "UnstructuredOpacity: mean z^2 against its medium " << linearZ2
            << ", RMS over the noise against the ray casters' " << linearAgainstLog << std::endl;
  EXPECT_NEAR(linearZ2, 1.0, 0.35);
  EXPECT_GT(linearAgainstLog, 10.0);
  std::cout << "RMS error over the derived noise: Opacity mode " << right << ", Density mode "
            << density << ", unit distance doubled " << doubled << std::endl;
  EXPECT_LT(right, 1.5);
  EXPECT_GT(density, 10.0);
  EXPECT_GT(doubled, 10.0);
}

// Streamed: four passes averaged have the same mean (within the derived noise, pixel by
// pixel) as one pass; Metropolis chains are reported in the notes, not specified here.
TEST(EmissionAbsorptionPipeline, StreamedPassesAgreeWithTheExactIntegral)
{
  Scene scene;
  const int side = 24;
  const glm::dvec3 view = Views[1];
  const metropolis::EmissionAbsorption ref = Reference(view, side);
  scene.Accumulator->SetNumberOfPasses(4);
  vtkImageData* image = scene.Run(3000000, 7, view, side);
  const std::vector<double> alpha = Values(image, "Opacity");
  const double delta = image->GetFieldData()->GetArray("OpticalDepthPerPoint")->GetComponent(0, 0);
  EXPECT_EQ(image->GetFieldData()->GetArray("NumberOfPoints")->GetComponent(0, 0), 3000000.0);
  double z2 = 0.0;
  int used = 0;
  for (std::size_t p = 0; p < ref.Alpha.size(); ++p)
  {
    const double t = 1.0 - ref.Alpha[p];
    // Each pass's Delta is 4 times one pass's: the variance of their mean is
    // T^2 (exp(tau Delta_pass) - 1) / 4.
    const double sd = t * std::sqrt(std::expm1(-std::log(t) * delta) / 4.0);
    if (sd > 0.0)
    {
      z2 += std::pow((alpha[p] - ref.Alpha[p]) / sd, 2);
      ++used;
    }
  }
  z2 /= used;
  std::cout << "4 passes: Delta per pass " << delta << ", mean z^2 of Alpha " << z2 << std::endl;
  EXPECT_NEAR(z2, 1.0, 0.35);
}

namespace
{
/// p = (x + 1/2)(y + 1/2)(z + 1/2): trilinear, so the grid's interpolant and its gradient
/// are p's own.
double Product(const glm::dvec3& x)
{
  return (x.x + 0.5) * (x.y + 0.5) * (x.z + 0.5);
}

} // namespace

// Shading: white points lit by a headlight, c = 0.2 + 0.8 |n . l| (n = -grad p / |grad p|,
// the sampler's Normals, l minus the view direction), as bytes like the points' colours,
// against the exact integral of the same shaded medium, pixel by pixel: the colour's mean
// square error over the two seeds' noise is 1 within 0.35, oblique view. Shading off, or
// lit from the side, is far outside.
TEST(EmissionAbsorptionPipeline, ShadedPicturesAgreeWithTheShadedIntegral)
{
  auto image = Volume();
  vtkNew<vtkDoubleArray> p;
  p->SetName("p");
  p->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    p->SetValue(i, Product({ x[0], x[1], x[2] }));
  }
  image->GetPointData()->AddArray(p);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.125, 0.0);
  opacity->AddPoint(0.8, 0.4);
  opacity->AddPoint(3.375, 0.9);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(image);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "p");
  sampler->SetTransferFunction(opacity);
  sampler->SetTransferFunctionModeToOpacity();
  sampler->SetScalarOpacityUnitDistance(0.5);
  sampler->SetClassificationToPost();
  sampler->SetSamplingMethodToIndependent();
  sampler->SetGenerateNormals(true);
  sampler->SetNumberOfPoints(3000000);
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort());
  accumulator->SetRenderingModelToEmissionAbsorption();
  const glm::dvec3 view = glm::normalize(Views[1]);
  accumulator->SetViewDirection(view.x, view.y, view.z);
  accumulator->SetViewUp(0.0, 1.0, 0.0);
  const int side = 24;
  accumulator->SetResolution(side, side);
  accumulator->ShadeOn();
  accumulator->SetAmbient(0.2);
  accumulator->SetDiffuse(0.8);

  std::vector<metropolis::TransferFunctionNode> nodes = {
    { 0.125, 0.0, 0.5, 0.0 }, { 0.8, 0.4, 0.5, 0.0 }, { 3.375, 0.9, 0.5, 0.0 }
  };
  const Medium medium{ metropolis::TransferFunction::Extinction(
                         metropolis::TransferFunction(nodes, true), 0.5, MaximumOpacity),
    Product };
  auto shadedReference = [&](const glm::dvec3& light)
  {
    metropolis::ImagePlane plane;
    const double bounds[6] = { 0, 1, 0, 1, 0, 1 };
    plane.Set(view, { 0, 1, 0 }, bounds, side, side);
    metropolis::RaySettings settings;
    settings.RaysPerSide = 6;
    settings.Step = 1.0 / 512.0;
    return metropolis::IntegrateFootprintEmissionAbsorption(medium,
      plane,
      bounds,
      settings,
      [&light](double, const glm::dvec3& x)
      {
        const glm::dvec3 g(
          (x.y + 0.5) * (x.z + 0.5), (x.x + 0.5) * (x.z + 0.5), (x.x + 0.5) * (x.y + 0.5));
        const double d = std::abs(glm::dot(-glm::normalize(g), light));
        return glm::dvec3(std::floor(255.0 * (0.2 + 0.8 * d) + 0.5) / 255.0);
      });
  };
  const metropolis::EmissionAbsorption ref = shadedReference(-view);
  const metropolis::EmissionAbsorption side_lit =
    shadedReference(glm::normalize(glm::cross(view, glm::dvec3(0, 1, 0))));
  std::vector<double> color[2];
  for (int seed = 0; seed < 2; ++seed)
  {
    sampler->SetSeed(20 + seed);
    accumulator->Update();
    color[seed] = Values(accumulator->GetOutput(), "ColorEstimate");
  }
  accumulator->ShadeOff();
  accumulator->Update();
  const std::vector<double> unshaded = Values(accumulator->GetOutput(), "ColorEstimate");
  double squares = 0.0, halves = 0.0, off = 0.0, sideways = 0.0;
  for (std::size_t i = 0; i < ref.Color.size(); ++i)
  {
    squares +=
      0.5 * (std::pow(color[0][i] - ref.Color[i], 2) + std::pow(color[1][i] - ref.Color[i], 2));
    halves += 0.5 * std::pow(color[0][i] - color[1][i], 2);
    off += std::pow(unshaded[i] - ref.Color[i], 2);
    sideways += 0.5 * (std::pow(color[0][i] - side_lit.Color[i], 2) +
                        std::pow(color[1][i] - side_lit.Color[i], 2));
  }
  std::cout << "shaded colour error / seed noise " << squares / halves << "; unshaded "
            << off / halves << ", lit from the side " << sideways / halves << std::endl;
  EXPECT_NEAR(squares / halves, 1.0, 0.35);
  EXPECT_GT(off / halves, 10.0);
  EXPECT_GT(sideways / halves, 10.0);
}
