// The extremes, each with the behaviour it specifies: huge and zero point counts,
// a tiny support, masses far apart, a dynamic range of 1e-300 and scalars near 1e30,
// every VTK array type, NaN and Inf, degenerate and inverted tetrahedra, data far from the
// origin, extreme anisotropy, one cell, and two samplers running at once.
#include "SamplerTestData.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkCellData.h>
#include <vtkCharArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkStaticCellLocator.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedIntArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <thread>

using testdata::ErrorCatcher;
using testdata::Sample;

namespace
{

double Smooth(double x, double y, double z)
{
  return 0.5 + 0.45 * std::sin(3.0 * x + 1.0) * std::cos(2.0 * y - 0.5) * std::cos(1.5 * z);
}

vtkSmartPointer<vtkPiecewiseFunction> Linear(double x0, double y0, double x1, double y1)
{
  auto tf = vtkSmartPointer<vtkPiecewiseFunction>::New();
  tf->AddPoint(x0, y0);
  tf->AddPoint(x1, y1);
  return tf;
}

double Field(vtkPolyData* out, const char* name)
{
  vtkDataArray* a = out->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(0, 0) : std::nan("");
}

// Exact cell masses of rho = tf(f) for a linear transfer function rho = a f + b >= 0.
std::vector<double> Masses(vtkDataSet* data, double a, double b)
{
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  return testdata::ExactCellMasses(
    data, [f, a, b](vtkIdType i) { return std::max(0.0, a * f->GetComponent(i, 0) + b); }, false);
}

// Cells binned by centre on a 3 x 3 x 3 lattice over the bounds.
std::function<int(vtkIdType)> Groups(vtkDataSet* data)
{
  return testdata::SpatialGroups(data, 3, 3, 3);
}

void ExpectFinite(vtkPolyData* out)
{
  for (const char* name : { "Density", "f" })
  {
    vtkDataArray* a = out->GetPointData()->GetArray(name);
    ASSERT_NE(a, nullptr) << name;
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      ASSERT_TRUE(std::isfinite(a->GetComponent(i, 0))) << name << " " << i;
    }
  }
  vtkDataArray* rho = out->GetPointData()->GetArray("Density");
  double range[2];
  rho->GetRange(range);
  EXPECT_GT(range[0], 0.0) << "every point has positive density";
}

} // namespace

// NumberOfPoints 0: an empty output without error; 1e12: a clear error at once, before
// allocating anything.
TEST(Extremes, PointCounts)
{
  const int dims[3] = { 6, 6, 6 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetNumberOfPoints(0);
  ErrorCatcher zero(sampler);
  EXPECT_EQ(Sample(image, sampler)->GetNumberOfPoints(), 0);
  EXPECT_EQ(zero.Errors, 0) << zero.Messages;
  vtkNew<vtkMetropolisPointSampler> huge;
  huge->SetNumberOfPoints(1000000000000LL);
  ErrorCatcher errors(huge);
  ErrorCatcher executive(huge->GetExecutive());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(Sample(image, huge)->GetNumberOfPoints(), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_NE(errors.Messages.find("Lower NumberOfPoints"), std::string::npos) << errors.Messages;
}

// A support of one vertex in a 101^3 grid (8 of 10^6 cells): the points stay in those
// cells and split between them as their exact masses say; the total mass is exact.
TEST(Extremes, TinySupport)
{
  const int dims[3] = { 101, 101, 101 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto image = testdata::MakeImage(dims,
    origin,
    spacing,
    [](double x, double y, double z) {
      return (x == 37 && y == 52 && z == 61) ? 1.0 : (x == 38 && y == 52 && z == 61 ? 0.5 : 0.0);
    });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
  sampler->SetNumberOfPoints(100000);
  auto out = Sample(image, sampler);
  ASSERT_EQ(out->GetNumberOfPoints(), 100000);
  const std::vector<double> masses = Masses(image, 1.0, 0.0);
  double total = 0.0;
  for (double m : masses)
  {
    total += m;
  }
  EXPECT_NEAR(Field(out, "TotalMass"), total, 1e-12 * total);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    ASSERT_TRUE(x[0] >= 36 && x[0] <= 39 && x[1] >= 51 && x[1] <= 53 && x[2] >= 60 && x[2] <= 62);
  }
  // Groups: the 12 cells with a positive vertex, one group each; the rest in one group.
  auto group = [&](vtkIdType c)
  {
    const vtkIdType i = c % 100, j = (c / 100) % 100, k = c / 10000;
    if (i >= 36 && i <= 38 && j >= 51 && j <= 52 && k >= 60 && k <= 61)
    {
      return static_cast<int>((i - 36) + 3 * ((j - 51) + 2 * (k - 60)));
    }
    return 12;
  };
  const auto check = testdata::CheckDistribution(out, 16, image, masses, group, 13);
  EXPECT_LT(check.MaxAbsZ, 4.5) << check.Report();
}

// Two blobs 10^4 and 10^6 apart in mass, far apart in space: the small one gets its
// share (for 10^6, about 4 of 4M points: the z-score with the measured tau still holds),
// with the chains (crossing by their jumps) and with the independent draws (the default
// draws independently here, so both are named).
TEST(Extremes, MassesFarApart)
{
  const int dims[3] = { 41, 11, 11 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  for (int method :
    { vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::INDEPENDENT })
    for (double ratio : { 1e-4, 1e-6 })
    {
      auto image = testdata::MakeImage(dims,
        origin,
        spacing,
        [ratio](double x, double y, double z)
        {
          const double r2 = (y - 5) * (y - 5) + (z - 5) * (z - 5);
          const double big = std::max(0.0, 9.0 - (x - 6) * (x - 6) - r2);
          const double small = std::max(0.0, 9.0 - (x - 34) * (x - 34) - r2) * ratio;
          return big + small;
        });
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetTransferFunction(Linear(0.0, 0.0, 10.0, 10.0));
      sampler->SetNumberOfPoints(ratio > 1e-5 ? 2000000 : 4000000);
      sampler->SetJumpInterval(5);
      sampler->SetSamplingMethod(method);
      auto out = Sample(image, sampler);
      const std::vector<double> masses = Masses(image, 1.0, 0.0);
      auto side = [](vtkIdType c) { return (c % 40) >= 20 ? 1 : 0; };
      const auto check = testdata::CheckDistribution(out, 16, image, masses, side, 2);
      EXPECT_LT(check.MaxAbsZ, 4.5)
        << "method " << method << ", " << ratio << " " << check.Report();
      EXPECT_NEAR(check.Expected[1] / ratio, 1.0, 0.2);
      if (ratio > 1e-5)
      {
        EXPECT_GT(check.Observed[1] * out->GetNumberOfPoints(), 50) << "the small blob is visited";
      }
    }
}

// One data set whose density spans 1e-300 to 1 (rho = 10^(-300 t) along x): the
// distribution follows the exact masses; nothing underflows in the ratios or the tables.
TEST(Extremes, DensityFrom1e300To1)
{
  const int dims[3] = { 31, 5, 5 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1.0 / 30.0, 0.25, 0.25 };
  auto image = testdata::MakeImage(dims,
    origin,
    spacing,
    [](double x, double, double) { return std::pow(10.0, -300.0 * (1.0 - x)); });
  // Both methods (the default draws independently here).
  for (int method :
    { vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::INDEPENDENT })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
    sampler->SetNumberOfPoints(300000);
    sampler->SetSamplingMethod(method);
    auto out = Sample(image, sampler);
    ASSERT_EQ(out->GetNumberOfPoints(), 300000);
    ExpectFinite(out);
    const std::vector<double> masses = Masses(image, 1.0, 0.0);
    // Groups: the last three slabs of cells along x, and the rest.
    auto slab = [](vtkIdType c) { return std::max(0, static_cast<int>(c % 30) - 26); };
    const auto check = testdata::CheckDistribution(out, 16, image, masses, slab, 4);
    EXPECT_LT(check.MaxAbsZ, 4.5) << "method " << method << " " << check.Report();
  }
}

// Densities of 1e-300 and scalars near 1e30 or 1e-30 give the same distribution as the
// same shapes near 1: nothing underflows or overflows (ratios, masses, bounds).
TEST(Extremes, DynamicRange)
{
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  // Both methods (the default draws independently here).
  for (int method :
    { vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::INDEPENDENT })
    for (double scale : { 1e-300, 1e-30, 1e30 })
    {
      auto image = testdata::MakeImage(dims,
        origin,
        spacing,
        [scale](double x, double y, double z) { return scale * Smooth(x, y, z); });
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetSamplingMethod(method);
      // rho = f for the tiny scales (rho down to 1e-300), rho = f / 1e30 for the large.
      const double slope = scale > 1 ? 1.0 / scale : 1.0;
      sampler->SetTransferFunction(Linear(0.0, 0.0, 2.0 * scale, 2.0 * scale * slope));
      sampler->SetNumberOfPoints(200000);
      auto out = Sample(image, sampler);
      ASSERT_EQ(out->GetNumberOfPoints(), 200000) << scale;
      ExpectFinite(out);
      const std::vector<double> masses = Masses(image, slope, 0.0);
      const auto check = testdata::CheckDistribution(out, 16, image, masses, Groups(image), 27);
      EXPECT_LT(check.MaxAbsZ, 4.5)
        << "method " << method << ", scale " << scale << " " << check.Report();
      double total = 0.0;
      for (double m : masses)
      {
        total += m;
      }
      EXPECT_NEAR(Field(out, "TotalMass") / total, 1.0, 1e-12) << scale;
    }
}

// Every VTK numeric array type gives the points the double array gives (same values, same
// seed): the scalar is read exactly whatever its type.
TEST(Extremes, EveryArrayType)
{
  const int dims[3] = { 7, 6, 5 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto reference = testdata::MakeImage(dims,
    origin,
    spacing,
    [](double x, double y, double z) { return std::floor(20 + 30 * Smooth(x / 4, y / 4, z / 4)); });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Linear(0.0, 0.0, 60.0, 1.0));
  sampler->SetNumberOfPoints(5000);
  sampler->SetSeed(3);
  // The chains: Automatic may choose differently when rho differs in its last bits (the
  // double array's rho is not the floats' rho), which this test is not about.
  sampler->SetSamplingMethodToMetropolis();
  auto expected = Sample(reference, sampler);
  std::vector<vtkSmartPointer<vtkDataArray>> arrays = { vtkSmartPointer<vtkCharArray>::New(),
    vtkSmartPointer<vtkUnsignedCharArray>::New(),
    vtkSmartPointer<vtkShortArray>::New(),
    vtkSmartPointer<vtkUnsignedShortArray>::New(),
    vtkSmartPointer<vtkIntArray>::New(),
    vtkSmartPointer<vtkUnsignedIntArray>::New(),
    vtkSmartPointer<vtkLongLongArray>::New(),
    vtkSmartPointer<vtkFloatArray>::New() };
  vtkDataArray* values = reference->GetPointData()->GetArray("f");
  for (auto& array : arrays)
  {
    array->SetName("f");
    array->SetNumberOfTuples(values->GetNumberOfTuples());
    for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
    {
      array->SetComponent(i, 0, values->GetComponent(i, 0));
    }
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->ShallowCopy(reference);
    image->GetPointData()->RemoveArray("f");
    image->GetPointData()->AddArray(array);
    auto out = Sample(image, sampler);
    ASSERT_EQ(out->GetNumberOfPoints(), 5000) << array->GetClassName();
    for (vtkIdType i = 0; i < 5000; i += 7)
    {
      double a[3], b[3];
      out->GetPoint(i, a);
      expected->GetPoint(i, b);
      ASSERT_TRUE(a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) << array->GetClassName();
    }
  }
}

// NaN and Inf scalars: density 0 there, one warning that counts them, nothing non-finite in
// the output, and the rest follows the exact masses (computed with rho = 0 at those
// vertices). In a double array, and in a float array, whose range pass (for reading it in
// place) finds them before the compact copy: counted once.
TEST(Extremes, NaNAndInfScalars)
{
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  for (bool asFloat : { false, true })
  {
    auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
    vtkDataArray* f = image->GetPointData()->GetArray("f");
    int bad = 0;
    for (vtkIdType i = 0; i < f->GetNumberOfTuples(); i += 11)
    {
      f->SetComponent(i, 0, i % 2 ? std::nan("") : INFINITY);
      ++bad;
    }
    if (asFloat)
    {
      vtkNew<vtkFloatArray> floats;
      floats->DeepCopy(f);
      floats->SetName("f");
      image->GetPointData()->AddArray(floats); // replaces the double "f"
      f = image->GetPointData()->GetArray("f");
      ASSERT_EQ(f->GetDataType(), VTK_FLOAT);
    }
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
    sampler->SetNumberOfPoints(200000);
    ErrorCatcher messages(sampler);
    auto out = Sample(image, sampler);
    EXPECT_EQ(messages.Warnings, 1) << messages.Messages;
    EXPECT_NE(
      messages.Messages.find(std::to_string(bad) + " non-finite scalar values"), std::string::npos)
      << (asFloat ? "float: " : "double: ") << messages.Messages;
    ExpectFinite(out);
    const std::vector<double> masses = testdata::ExactCellMasses(
      image,
      [f](vtkIdType i)
      {
        const double v = f->GetComponent(i, 0);
        return std::isfinite(v) ? std::min(1.0, std::max(0.0, v)) : 0.0;
      },
      false);
    const auto check = testdata::CheckDistribution(out, 16, image, masses, Groups(image), 27);
    EXPECT_LT(check.MaxAbsZ, 4.5) << check.Report();
  }
}

// Zero-volume tetrahedra (flat, duplicate points) are skipped with a warning; inverted
// ones (negative orientation) are ordinary cells; the rest follows the exact masses.
TEST(Extremes, DegenerateAndInvertedTetrahedra)
{
  auto grid = testdata::MakeGradedTetrahedra(6, 3.0, Smooth);
  // Invert every third tetrahedron (swap two vertices) and add flat ones.
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); c += 3)
  {
    vtkNew<vtkIdList> ids;
    grid->GetCellPoints(c, ids);
    const vtkIdType swapped[4] = { ids->GetId(1), ids->GetId(0), ids->GetId(2), ids->GetId(3) };
    grid->ReplaceCell(c, 4, swapped);
  }
  const vtkIdType flat[4] = { 0, 1, 1, 2 };
  const vtkIdType planar[4] = { 0, 1, 2, 3 }; // four points of the first row: collinear
  grid->InsertNextCell(VTK_TETRA, 4, flat);
  grid->InsertNextCell(VTK_TETRA, 4, planar);
  for (bool fast : { true, false })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
    sampler->SetNumberOfPoints(200000);
    sampler->SetUseTetrahedralFastPath(fast);
    ErrorCatcher messages(sampler);
    auto out = Sample(grid, sampler);
    EXPECT_NE(messages.Messages.find("2 cells with zero or non-finite volume"), std::string::npos)
      << messages.Messages;
    ExpectFinite(out);
    std::vector<double> masses = Masses(grid, 1.0, 0.0);
    const auto check = testdata::CheckDistribution(out, 16, grid, masses, Groups(grid), 27);
    EXPECT_LT(check.MaxAbsZ, 4.5) << "fast " << fast << " " << check.Report();
  }
}

// Data 1e7 from the origin with 1e-3 cells: exact at the cell scale (groups of single
// cells), and the points keep sub-cell precision (double coordinates).
TEST(Extremes, FarFromTheOrigin)
{
  const int dims[3] = { 5, 4, 4 };
  const double origin[3] = { 1e7, -1e7, 1e7 }, spacing[3] = { 1e-3, 1e-3, 1e-3 };
  auto image = testdata::MakeImage(dims,
    origin,
    spacing,
    [&](double x, double y, double z)
    { return Smooth((x - origin[0]) * 400, (y - origin[1]) * 400, (z - origin[2]) * 400); });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
  sampler->SetNumberOfPoints(200000);
  auto out = Sample(image, sampler);
  EXPECT_EQ(out->GetPoints()->GetDataType(), VTK_DOUBLE);
  const std::vector<double> masses = Masses(image, 1.0, 0.0);
  const auto check = testdata::CheckDistribution(
    out,
    16,
    image,
    masses,
    [](vtkIdType c) { return static_cast<int>(c); },
    image->GetNumberOfCells());
  EXPECT_LT(check.MaxAbsZ, 4.5) << check.Report();
}

// Spacing 1e4 times larger along x than along z: the step (a multiple of the cube root of
// the cell volume) is huge along z and small along x, and the jumps still mix.
TEST(Extremes, ExtremeAnisotropy)
{
  const int dims[3] = { 9, 7, 6 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 10.0, 0.1, 1e-3 };
  auto image = testdata::MakeImage(dims,
    origin,
    spacing,
    [](double x, double y, double z) { return Smooth(x / 40.0, y * 2.0, z * 400.0); });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
  sampler->SetNumberOfPoints(300000);
  auto out = Sample(image, sampler);
  const std::vector<double> masses = Masses(image, 1.0, 0.0);
  const auto check = testdata::CheckDistribution(out, 16, image, masses, Groups(image), 27);
  EXPECT_LT(check.MaxAbsZ, 4.5) << check.Report();
}

// One cell, and one voxel thick: sampled correctly (uniform density: the points fill
// the cell uniformly, each half with half of them).
TEST(Extremes, OneCell)
{
  const int dims[3] = { 2, 2, 2 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 2, 3 };
  auto image =
    testdata::MakeImage(dims, origin, spacing, [](double, double, double) { return 1.0; });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Linear(0.0, 1.0, 2.0, 1.0));
  sampler->SetNumberOfPoints(100000);
  auto out = Sample(image, sampler);
  ASSERT_EQ(out->GetNumberOfPoints(), 100000);
  double low = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    ASSERT_TRUE(x[0] >= 0 && x[0] <= 1 && x[1] >= 0 && x[1] <= 2 && x[2] >= 0 && x[2] <= 3);
    low += x[2] < 1.5 ? 1.0 : 0.0;
  }
  const double tau = 100000.0 / Field(out, "EffectiveSampleSize");
  EXPECT_NEAR(low / 100000.0, 0.5, 4.5 * std::sqrt(0.25 * tau / 100000.0));
  EXPECT_NEAR(Field(out, "TotalMass"), 6.0, 1e-12);
}

// Two samplers (each feeding an accumulator) executing at once in two threads give what
// each gives alone.
TEST(Extremes, TwoSamplersAtOnce)
{
  const int dims[3] = { 12, 11, 10 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  auto grid = testdata::MakeGradedTetrahedra(6, 3.0, Smooth);
  auto run = [](vtkDataSet* data, vtkSmartPointer<vtkPolyData>& out, std::vector<double>& image)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
    sampler->SetNumberOfPoints(100000);
    sampler->SetNumberOfThreads(1);
    out = Sample(data, sampler);
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputConnection(sampler->GetOutputPort(0));
    accumulator->SetSourceConnection(sampler->GetOutputPort(1));
    accumulator->SetRenderingModelToAttenuatedIlluminant();
    accumulator->SetResolution(64, 64);
    accumulator->SetNumberOfThreads(1);
    accumulator->Update();
    vtkDataArray* estimate = accumulator->GetOutput()->GetPointData()->GetArray("Estimate");
    image.clear();
    for (vtkIdType p = 0; estimate && p < estimate->GetNumberOfTuples(); ++p)
    {
      image.push_back(estimate->GetComponent(p, 0));
    }
  };
  vtkSmartPointer<vtkPolyData> alone[2], together[2];
  std::vector<double> aloneImage[2], togetherImage[2];
  run(image, alone[0], aloneImage[0]);
  run(grid, alone[1], aloneImage[1]);
  std::thread a([&] { run(image, together[0], togetherImage[0]); });
  std::thread b([&] { run(grid, together[1], togetherImage[1]); });
  a.join();
  b.join();
  for (int k = 0; k < 2; ++k)
  {
    ASSERT_EQ(alone[k]->GetNumberOfPoints(), together[k]->GetNumberOfPoints());
    for (vtkIdType i = 0; i < alone[k]->GetNumberOfPoints(); i += 13)
    {
      double p[3], q[3];
      alone[k]->GetPoint(i, p);
      together[k]->GetPoint(i, q);
      ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << k << " " << i;
    }
    EXPECT_FALSE(aloneImage[k].empty());
    EXPECT_EQ(aloneImage[k], togetherImage[k]) << k;
  }
}

// A support of measure zero (a post-classified spike 2e-10 wide that no cell's scalar
// range holds mass in) is a clear error at once; a StepLength a billion times the cell
// makes every walk leave the data (rejections) while jumps still give the right
// distribution; an empty data set, and a string array as the scalars, are clear errors.
TEST(Extremes, DegenerateRequests)
{
  const int dims[3] = { 8, 7, 6 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  {
    vtkNew<vtkPiecewiseFunction> spike;
    spike->AddPoint(0.0, 0.0);
    spike->AddPoint(0.3, 0.0);
    spike->AddPoint(0.3 + 1e-10, 1.0);
    spike->AddPoint(0.3 + 2e-10, 0.0);
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(spike);
    sampler->SetClassificationToPost();
    sampler->SetNumberOfPoints(1000);
    ErrorCatcher errors(sampler);
    ErrorCatcher executive(sampler->GetExecutive());
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(Sample(image, sampler)->GetNumberOfPoints(), 0);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
    EXPECT_GE(errors.Errors, 1) << errors.Messages;
  }
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
    sampler->SetNumberOfPoints(200000);
    sampler->SetStepLength(1e9);
    auto out = Sample(image, sampler);
    ASSERT_EQ(out->GetNumberOfPoints(), 200000);
    const auto check =
      testdata::CheckDistribution(out, 16, image, Masses(image, 1.0, 0.0), Groups(image), 27);
    EXPECT_LT(check.MaxAbsZ, 4.5) << check.Report();
  }
  {
    vtkNew<vtkImageData> empty;
    vtkNew<vtkMetropolisPointSampler> sampler;
    ErrorCatcher errors(sampler);
    ErrorCatcher executive(sampler->GetExecutive());
    EXPECT_EQ(Sample(empty, sampler)->GetNumberOfPoints(), 0);
    EXPECT_GE(errors.Errors, 1);
  }
  {
    auto strings = vtkSmartPointer<vtkImageData>::New();
    strings->ShallowCopy(image);
    strings->GetPointData()->RemoveArray("f");
    vtkNew<vtkStringArray> names;
    names->SetName("f");
    names->SetNumberOfValues(strings->GetNumberOfPoints());
    strings->GetPointData()->AddArray(names);
    vtkNew<vtkMetropolisPointSampler> sampler;
    ErrorCatcher errors(sampler);
    ErrorCatcher executive(sampler->GetExecutive());
    EXPECT_EQ(Sample(strings, sampler)->GetNumberOfPoints(), 0);
    EXPECT_NE(errors.Messages.find("No input scalar array"), std::string::npos) << errors.Messages;
  }
}

// Ghost cells (DUPLICATECELL: another rank's) are neither sampled nor counted: on image
// data and on tetrahedra with half the cells marked, every point lies in an owned cell,
// TotalMass is the owned cells' mass, and the owned cells follow their exact masses.
TEST(Extremes, GhostCellsAreNotSampled)
{
  const int dims[3] = { 12, 10, 8 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  auto grid = testdata::MakeGradedTetrahedra(6, 3.0, Smooth);
  for (vtkDataSet* data : { static_cast<vtkDataSet*>(image), static_cast<vtkDataSet*>(grid) })
  {
    double b[6];
    data->GetBounds(b);
    const double split = 0.5 * (b[0] + b[1]); // owned: cells whose centre is below
    vtkNew<vtkUnsignedCharArray> ghosts;
    ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
    ghosts->SetNumberOfTuples(data->GetNumberOfCells());
    std::vector<bool> owned(data->GetNumberOfCells());
    for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
    {
      double cb[6];
      data->GetCellBounds(c, cb);
      owned[c] = 0.5 * (cb[0] + cb[1]) < split;
      ghosts->SetValue(c, owned[c] ? 0 : vtkDataSetAttributes::DUPLICATECELL);
    }
    data->GetCellData()->AddArray(ghosts);
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Linear(0.0, 0.0, 1.0, 1.0));
    sampler->SetNumberOfPoints(200000);
    auto out = Sample(data, sampler);
    ASSERT_EQ(out->GetNumberOfPoints(), 200000);
    std::vector<double> masses = Masses(data, 1.0, 0.0);
    double total = 0.0;
    for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
    {
      masses[c] = owned[c] ? masses[c] : 0.0;
      total += masses[c];
    }
    EXPECT_NEAR(Field(out, "TotalMass"), total, 1e-12 * total) << data->GetClassName();
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(data);
    locator->BuildLocator();
    vtkNew<vtkGenericCell> cell;
    double pc[3], w[8];
    int subId, inGhosts = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      const vtkIdType c = locator->FindCell(out->GetPoint(i), 0.0, cell, subId, pc, w);
      inGhosts += (c >= 0 && !owned[c]) ? 1 : 0;
    }
    EXPECT_EQ(inGhosts, 0) << data->GetClassName();
    const auto check = testdata::CheckDistribution(out, 16, data, masses, Groups(data), 27);
    EXPECT_LT(check.MaxAbsZ, 4.5) << data->GetClassName() << " " << check.Report();
    data->GetCellData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  }
}
