// Specifications of vtkMetropolisPointSampler through the VTK pipeline: the points
// follow rho on regular, graded tetrahedral, disconnected, cell-data and mixed-cell
// inputs; the output is independent of the thread count; the image fast path gives the
// general path's densities; bad input is a clear error and the input is never touched.
#include "SamplerTestData.h"

#include "Core/MetropolisChain.h"
#include "Core/RegularGridDensity.h"
#include "Core/TetrahedralMeshDensity.h"
#include "MetropolisDataSetDensity.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDiscretizableColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkShortArray.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

namespace
{

using testdata::ErrorCatcher;

double FieldValue(vtkPolyData* output, const char* name, int i = 0)
{
  vtkDataArray* a = output->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(i, 0) : std::nan("");
}

// rho = f through a ramp with a flat zero part: the transfer function below sends
// f <= 0.2 to zero, so the support is a strict subset of the data.
vtkSmartPointer<vtkPiecewiseFunction> Ramp()
{
  auto tf = vtkSmartPointer<vtkPiecewiseFunction>::New();
  tf->AddPoint(0.0, 0.0);
  tf->AddPoint(0.2, 0.0);
  tf->AddPoint(1.0, 1.0);
  return tf;
}

double RampValue(double f)
{
  return f <= 0.2 ? 0.0 : (f >= 1.0 ? 1.0 : (f - 0.2) / 0.8);
}

double Smooth(double x, double y, double z)
{
  return 0.5 + 0.45 * std::sin(3.0 * x + 1.0) * std::cos(2.0 * y - 0.5) * std::cos(1.5 * z);
}

// Unit-spacing image data at the origin with f = Smooth(x / scale, y / scale, z / scale).
vtkSmartPointer<vtkImageData> SmoothImage(int nx, int ny, int nz, double scale)
{
  const int dims[3] = { nx, ny, nz };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  return testdata::MakeImage(dims,
    origin,
    spacing,
    [scale](double x, double y, double z) { return Smooth(x / scale, y / scale, z / scale); });
}

using testdata::Sample;
using testdata::SpatialGroups;

// The fields the fast-path equivalence tests compare: mode 0 pre-classified and 1
// post-classified point data f, mode 2 cell data; one transfer function with a flat zero.
metropolis::DensityField EquivalenceField(int mode, vtkDataSet* data, vtkDataArray* f)
{
  metropolis::DensityField field;
  field.Function = metropolis::TransferFunction({ { 0.0, 0.0, 0.5, 0.0 },
                                                  { 0.4, 0.0, 0.5, 0.0 },
                                                  { 0.6, 1.0, 0.3, 0.4 },
                                                  { 1.0, 0.2, 0.5, 0.0 } },
    true);
  field.CellCentred = mode == 2;
  field.Mode = mode == 1 ? metropolis::Classification::Post : metropolis::Classification::Pre;
  const vtkIdType values = field.CellCentred ? data->GetNumberOfCells() : data->GetNumberOfPoints();
  for (vtkIdType i = 0; i < values; ++i)
  {
    field.Scalar.push_back(field.CellCentred ? 0.01 * (i % 97) : f->GetComponent(i, 0));
    field.Density.push_back(field.Function(field.Scalar.back()));
  }
  return field;
}

std::vector<double> PointMasses(vtkDataSet* data, const char* array = "f")
{
  vtkDataArray* f = data->GetPointData()->GetArray(array);
  return testdata::ExactCellMasses(
    data, [f](vtkIdType i) { return RampValue(f->GetComponent(i, 0)); }, false);
}

double Sum(const std::vector<double>& v)
{
  double s = 0.0;
  for (double x : v)
  {
    s += x;
  }
  return s;
}

// The threshold: every group within 4.5 standard deviations, tau measured from the
// chains (a false alarm about once in 10^4 runs for ~30 groups; seeds are fixed).
constexpr double ZLimit = 4.5;

} // namespace

// A procedural regular grid (anisotropic spacing, origin off zero): 27 groups of cells
// get the fraction of points their exact mass predicts; TotalMass equals the exact
// integral (closed form per voxel) to rounding; SourceBounds are the input's bounds.
TEST(MetropolisPointSampler, RegularGridFollowsTheExactMasses)
{
  const int dims[3] = { 13, 11, 9 };
  const double origin[3] = { -1.0, 2.0, 0.5 };
  const double spacing[3] = { 0.25, 0.3, 0.4 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Ramp());
  sampler->SetNumberOfPoints(400000);
  sampler->SetSeed(5);
  sampler->SetSamplingMethodToMetropolis(); // the chains (Automatic draws independently here)
  auto out = Sample(image, sampler);
  ASSERT_EQ(out->GetNumberOfPoints(), 400000);
  ASSERT_EQ(out->GetNumberOfVerts(), 400000);
  const auto masses = PointMasses(image);
  EXPECT_NEAR(FieldValue(out, "TotalMass"), Sum(masses), 1e-12 * Sum(masses));
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_DOUBLE_EQ(FieldValue(out, "SourceBounds", i), image->GetBounds()[i]);
  }
  const auto check =
    testdata::CheckDistribution(out, 16, image, masses, SpatialGroups(image, 3, 3, 3), 27);
  EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
  const double acceptance = FieldValue(out, "AcceptanceRate");
  const double ess = FieldValue(out, "EffectiveSampleSize");
  EXPECT_GT(acceptance, 0.2);
  EXPECT_LT(acceptance, 1.0);
  EXPECT_GT(ess, 1000.0);
  EXPECT_LE(ess, 400000.0);
  std::cout << "regular grid: acceptance " << acceptance << ", ESS " << ess << "\n"
            << check.Report();
  // Every point has positive density and lies inside the data set.
  vtkDataArray* rho = out->GetPointData()->GetArray("Density");
  ASSERT_NE(rho, nullptr);
  ASSERT_NE(out->GetPointData()->GetArray("f"), nullptr);
  double range[2];
  rho->GetRange(range);
  EXPECT_GT(range[0], 0.0);
}

// Tetrahedra whose widths grow 12x along x and y (volumes vary by more than 100x): the
// groups' fractions match the exact masses (volume x mean vertex density).
TEST(MetropolisPointSampler, GradedTetrahedraFollowTheExactMasses)
{
  auto grid = testdata::MakeGradedTetrahedra(10, 12.0, Smooth);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Ramp());
  sampler->SetNumberOfPoints(300000);
  sampler->SetSeed(8);
  auto out = Sample(grid, sampler);
  const auto masses = PointMasses(grid);
  EXPECT_NEAR(FieldValue(out, "TotalMass"), Sum(masses), 1e-12 * Sum(masses));
  const auto check =
    testdata::CheckDistribution(out, 16, grid, masses, SpatialGroups(grid, 3, 3, 3), 27);
  EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
  std::cout << "tetrahedra: acceptance " << FieldValue(out, "AcceptanceRate") << ", ESS "
            << FieldValue(out, "EffectiveSampleSize") << ", h "
            << FieldValue(out, "CharacteristicCellSize") << "\n";
}

// The independent method draws exactly from rho with no correlation: on the regular grid
// and the graded tetrahedra every group of cells gets its exact mass within 4.5 sd, with
// the measured correlation time near 1 (tau is at least 1 by construction; mean < 1.3);
// the acceptance of the rejection step is TotalMass / sum(volume x bound).
TEST(MetropolisPointSampler, IndependentMethodIsExactAndUncorrelated)
{
  const int dims[3] = { 13, 11, 9 };
  const double origin[3] = { -1.0, 2.0, 0.5 };
  const double spacing[3] = { 0.25, 0.3, 0.4 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  auto grid = testdata::MakeGradedTetrahedra(8, 6.0, Smooth);
  for (vtkDataSet* data : { static_cast<vtkDataSet*>(image), static_cast<vtkDataSet*>(grid) })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Ramp());
    sampler->SetNumberOfPoints(200000);
    sampler->SetSeed(5);
    sampler->SetSamplingMethodToIndependent();
    auto out = Sample(data, sampler);
    ASSERT_EQ(out->GetNumberOfPoints(), 200000);
    const auto masses = PointMasses(data);
    const auto check =
      testdata::CheckDistribution(out, 16, data, masses, SpatialGroups(data, 3, 3, 3), 27);
    EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
    double meanTau = 0.0;
    for (double t : check.Tau)
    {
      meanTau += t / check.Tau.size();
    }
    EXPECT_LT(meanTau, 1.3);
    EXPECT_GT(FieldValue(out, "EffectiveSampleSize"), 0.5 * 200000);
    std::cout << data->GetClassName() << " independent: acceptance "
              << FieldValue(out, "AcceptanceRate") << ", mean tau " << meanTau << ", ESS "
              << FieldValue(out, "EffectiveSampleSize") << "\n";
  }
}

// Two blobs separated by a gap of zero density wider than a walk step, with masses 1:3.
// Jumps carry the chains across: the fraction in the small blob is 1/4 within the noise.
// Without jumps the chains cannot cross and the same check fails.
TEST(MetropolisPointSampler, DisconnectedRegionsKeepTheirMassRatio)
{
  const int dims[3] = { 41, 11, 11 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  // Left box x in [2, 8], height 1; right box x in [22, 40), height 1 scaled to 3x mass.
  auto image = testdata::MakeImage(dims,
    origin,
    spacing,
    [](double x, double, double)
    { return (x >= 2 && x <= 8) ? 1.0 : ((x >= 22 && x <= 40) ? 1.0 : 0.0); });
  vtkNew<vtkPiecewiseFunction> tf;
  tf->AddPoint(0.0, 0.0);
  tf->AddPoint(1.0, 1.0);
  const auto masses = testdata::ExactCellMasses(
    image,
    [&](vtkIdType i) { return image->GetPointData()->GetArray("f")->GetComponent(i, 0); },
    false);
  auto left = [image](vtkIdType c)
  {
    double b[6];
    image->GetCellBounds(c, b);
    return b[0] < 15 ? 0 : 1;
  };
  double leftMass = 0.0;
  for (vtkIdType c = 0; c < image->GetNumberOfCells(); ++c)
  {
    leftMass += left(c) == 0 ? masses[c] : 0.0;
  }
  const double leftFraction = leftMass / Sum(masses);
  // Left: 6 full cells and two half-ramp cells (mean 1/2); right: 18 full cells and one
  // half-ramp cell (x = 40 is the grid's last plane).
  EXPECT_NEAR(leftFraction, 7.0 / 25.5, 1e-12);
  for (int jumps : { 30, 0 })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(tf);
    sampler->SetNumberOfPoints(200000);
    sampler->SetJumpInterval(jumps);
    sampler->SetSeed(2);
    sampler->SetSamplingMethodToMetropolis(); // the chains' behaviour is what is tested
    auto out = Sample(image, sampler);
    const auto check = testdata::CheckDistribution(out, 16, image, masses, left, 2);
    std::cout << "disconnected, JumpInterval " << jumps << ": " << check.Report();
    if (jumps)
    {
      EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
    }
    else
    {
      // Chains never cross; with 16 chains the fraction is k/16 for a binomial k.
      double frac = check.Observed[0] * 16.0;
      EXPECT_NEAR(frac, std::round(frac), 1e-9);
    }
  }
}

// Cell data: rho is constant over each cell, mass = volume x value; also on an
// unstructured grid (the general path).
TEST(MetropolisPointSampler, CellDataFollowsTheExactMasses)
{
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 0.5, 2 };
  auto image = testdata::MakeCellImage(dims, origin, spacing, Smooth);
  vtkDataArray* c = image->GetCellData()->GetArray("c");
  const auto masses = testdata::ExactCellMasses(
    image, [c](vtkIdType i) { return RampValue(c->GetComponent(i, 0)); }, true);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Ramp());
  sampler->SetNumberOfPoints(300000);
  auto out = Sample(image, sampler, "c", vtkDataObject::FIELD_ASSOCIATION_CELLS);
  EXPECT_NEAR(FieldValue(out, "TotalMass"), Sum(masses), 1e-12 * Sum(masses));
  const auto check =
    testdata::CheckDistribution(out, 16, image, masses, SpatialGroups(image, 3, 3, 3), 27);
  EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();

  auto grid = testdata::MakeGradedTetrahedra(6, 10.0, Smooth);
  vtkNew<vtkDoubleArray> cells;
  cells->SetName("c");
  for (vtkIdType i = 0; i < grid->GetNumberOfCells(); ++i)
  {
    cells->InsertNextValue(0.1 + 0.9 * ((i * 7919) % 13) / 12.0);
  }
  grid->GetCellData()->AddArray(cells);
  const auto gridMasses = testdata::ExactCellMasses(
    grid, [&](vtkIdType i) { return RampValue(cells->GetValue(i)); }, true);
  auto gridOut = Sample(grid, sampler, "c", vtkDataObject::FIELD_ASSOCIATION_CELLS);
  EXPECT_NEAR(FieldValue(gridOut, "TotalMass"), Sum(gridMasses), 1e-12 * Sum(gridMasses));
  const auto gridCheck =
    testdata::CheckDistribution(gridOut, 16, grid, gridMasses, SpatialGroups(grid, 3, 3, 3), 27);
  EXPECT_LT(gridCheck.MaxAbsZ, ZLimit) << gridCheck.Report();
}

// One grid with a hexahedron, wedges, pyramids and tetrahedra: each of the 20 cells gets
// the fraction its exact mass predicts, and TotalMass is exact (to quadrature rounding).
TEST(MetropolisPointSampler, MixedCellsFollowTheExactMasses)
{
  auto grid = testdata::MakeMixedCells(
    [](double x, double y, double z) { return 0.3 + 0.15 * x + 0.2 * y * z + 0.1 * z; });
  vtkNew<vtkPiecewiseFunction> identity;
  identity->AddPoint(0.0, 0.0);
  identity->AddPoint(2.0, 2.0);
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  const auto masses = testdata::ExactCellMasses(
    grid, [f](vtkIdType i) { return f->GetComponent(i, 0); }, false);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(identity);
  sampler->SetNumberOfPoints(400000);
  sampler->SetStepLength(1.0);
  auto out = Sample(grid, sampler);
  EXPECT_NEAR(FieldValue(out, "TotalMass"), Sum(masses), 1e-10 * Sum(masses));
  const auto check = testdata::CheckDistribution(
    out,
    16,
    grid,
    masses,
    [](vtkIdType c) { return static_cast<int>(c); },
    static_cast<int>(grid->GetNumberOfCells()));
  EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
}

// The same check, on the same density, fails for a chain that keeps only accepted moves.
TEST(MetropolisPointSampler, DroppingRejectedStepsFailsTheCheck)
{
  auto grid = testdata::MakeGradedTetrahedra(6, 12.0, Smooth);
  metropolis::DensityField field;
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  field.Function = metropolis::TransferFunction(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.2, 0.0, 0.5, 0.0 }, { 1.0, 1.0, 0.5, 0.0 } }, true);
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    field.Scalar.push_back(f->GetComponent(i, 0));
    field.Density.push_back(field.Function(field.Scalar.back()));
  }
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  const metropolis::DataSetDensity density(grid, locator, field);
  const auto tables = metropolis::BuildSamplingTables(density, 2);
  const auto masses = PointMasses(grid);
  for (bool repeat : { true, false })
  {
    metropolis::SamplerSettings settings;
    settings.NumberOfPoints = 200000;
    settings.NumberOfChains = 16;
    settings.Chain.StepLength = 5.0 * tables.CharacteristicCellSize();
    settings.Chain.RepeatRejected = repeat;
    vtkNew<vtkPoints> points;
    points->SetNumberOfPoints(200000);
    metropolis::RunSampler(
      density,
      tables,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation&)
      { points->SetPoint(static_cast<vtkIdType>(i), x.x, x.y, x.z); },
      nullptr);
    vtkNew<vtkPolyData> out;
    out->SetPoints(points);
    const auto check =
      testdata::CheckDistribution(out, 16, grid, masses, SpatialGroups(grid, 3, 3, 3), 27);
    if (repeat)
    {
      EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
    }
    else
    {
      EXPECT_GT(check.MaxAbsZ, 3.0 * ZLimit) << check.Report();
      std::cout << "accepted moves only: max |z| = " << check.MaxAbsZ << "\n";
    }
  }
}

// The Paper rules: jumps and boundary escapes go to non-zero grid vertices, so a
// measurable share of the points sits exactly on vertices (an atom the exact rules
// never produce), while coarse groups stay close to the masses. The measured bias is
// reported in Docs/.
TEST(MetropolisPointSampler, PaperRulesPutAtomsOnVertices)
{
  auto image = SmoothImage(13, 11, 9, 4);
  for (int rules : { vtkMetropolisPointSampler::EXACT, vtkMetropolisPointSampler::PAPER })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Ramp());
    sampler->SetNumberOfPoints(200000);
    sampler->SetProposalRules(rules);
    sampler->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
    auto out = Sample(image, sampler);
    vtkIdType onVertex = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      double x[3];
      out->GetPoint(i, x);
      onVertex +=
        (x[0] == std::floor(x[0]) && x[1] == std::floor(x[1]) && x[2] == std::floor(x[2]));
    }
    const double share = double(onVertex) / out->GetNumberOfPoints();
    const auto check = testdata::CheckDistribution(
      out, 16, image, PointMasses(image), SpatialGroups(image, 3, 3, 3), 27);
    std::cout << (rules == vtkMetropolisPointSampler::PAPER ? "Paper" : "Exact")
              << " rules: share of points on vertices " << share << ", max |z| over 27 groups "
              << check.MaxAbsZ << "\n"
              << check.Report();
    if (rules == vtkMetropolisPointSampler::EXACT)
    {
      EXPECT_EQ(onVertex, 0);
      EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
    }
    else
    {
      // Every jump and every walk that leaves the grid proposes a vertex; on this small
      // grid (12 cells across, steps of 5) that is frequent and the chain keeps returning
      // to vertices: the atom is large, not a rounding accident.
      EXPECT_GT(share, 0.005);
    }
  }
}

// Same Seed and NumberOfChains: bit-identical points with 1 and 2 threads, on the image
// fast path and on the general path.
TEST(MetropolisPointSampler, ThreadCountDoesNotChangeTheOutput)
{
  auto image = SmoothImage(12, 12, 12, 4);
  auto grid = testdata::MakeGradedTetrahedra(5, 4.0, Smooth);
  for (vtkDataSet* data : { static_cast<vtkDataSet*>(image), static_cast<vtkDataSet*>(grid) })
  {
    vtkSmartPointer<vtkPolyData> outputs[2];
    for (int threads : { 1, 2 })
    {
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetTransferFunction(Ramp());
      sampler->SetNumberOfPoints(50001);
      sampler->SetNumberOfChains(7);
      sampler->SetSeed(99);
      sampler->SetNumberOfThreads(threads);
      outputs[threads - 1] = Sample(data, sampler);
    }
    ASSERT_EQ(outputs[0]->GetNumberOfPoints(), 50001);
    for (vtkIdType i = 0; i < 50001; ++i)
    {
      double a[3], b[3];
      outputs[0]->GetPoint(i, a);
      outputs[1]->GetPoint(i, b);
      ASSERT_TRUE(a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) << "point " << i;
    }
  }
}

// The arithmetic image path and the cell-locator path give the same rho (to 1e-12) and
// the same inside/outside answer at random points in and around the grid, for pre- and
// post-classification and cell data.
// The tetrahedral path (barycentric maps and bins) and the cell-locator path give the
// same rho (to 1e-12) and the same inside/outside answer at random points in and around a
// graded mesh, for pre- and post-classification and cell data; the same uniform draw in a
// cell from the same random numbers; and the sampler's output follows the exact masses
// with either (GradedTetrahedraFollowTheExactMasses runs the fast path).
TEST(MetropolisPointSampler, TetrahedralFastPathEqualsGeneralPath)
{
  auto grid = testdata::MakeGradedTetrahedra(6, 5.0, Smooth);
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  std::vector<double> points(3 * grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    grid->GetPoint(i, points.data() + 3 * i);
  }
  std::vector<std::int64_t> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* cell;
    grid->GetCellPoints(c, n, cell);
    ids.insert(ids.end(), cell, cell + 4);
  }
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  for (int mode = 0; mode < 3; ++mode)
  {
    const metropolis::DensityField field = EquivalenceField(mode, grid, f);
    const metropolis::TetrahedralMeshDensity fast(
      points.data(), grid->GetNumberOfPoints(), ids.data(), grid->GetNumberOfCells(), field);
    const metropolis::DataSetDensity general(grid, locator, field);
    auto fc = fast.NewCursor();
    auto gc = general.NewCursor();
    metropolis::RandomStream rng(6);
    int inside = 0;
    int nearFaces = 0;
    for (int i = 0; i < 20000; ++i)
    {
      const glm::dvec3 x(
        -0.1 + 1.2 * rng.Uniform(), -0.1 + 1.2 * rng.Uniform(), -0.1 + 1.2 * rng.Uniform());
      metropolis::Evaluation ef, eg;
      const bool inF = fast.Evaluate(x, fc, ef);
      const bool inG = general.Evaluate(x, gc, eg);
      ASSERT_EQ(inF, inG) << "mode " << mode << " at " << x.x << " " << x.y << " " << x.z;
      if (inF)
      {
        ++inside;
        // VTK's cells count a point up to 1e-3 (parametric) outside as inside, so next
        // to a face the locator may extrapolate a neighbour's rho; the fast path takes
        // the cell that contains the point (with cell data the values jump there).
        const double gap =
          std::max(std::abs(ef.Density - eg.Density), std::abs(ef.Scalar - eg.Scalar));
        if (gap > 1e-12)
        {
          ++nearFaces;
          if (!field.CellCentred)
          {
            ASSERT_LT(gap, 1e-3) << "mode " << mode;
          }
        }
      }
    }
    EXPECT_GT(inside, 10000);
    EXPECT_LT(nearFaces, inside / 100) << "mode " << mode;
    for (std::int64_t c = 0; c < fast.NumberOfCells(); c += 37)
    {
      metropolis::RandomStream a(c), b(c);
      const glm::dvec3 pf = fast.UniformPointInCell(c, a, fc);
      const glm::dvec3 pg = general.UniformPointInCell(c, b, gc);
      ASSERT_NEAR(glm::length(pf - pg), 0.0, 1e-12) << "cell " << c;
    }
    EXPECT_EQ(fast.NumberOfSites(), general.NumberOfSites());
  }
}

TEST(MetropolisPointSampler, ImageFastPathEqualsGeneralPath)
{
  const int dims[3] = { 9, 7, 6 };
  const double origin[3] = { -2.0, 1.0, 3.0 };
  const double spacing[3] = { 0.5, 0.75, 1.25 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  for (int mode = 0; mode < 3; ++mode)
  {
    const metropolis::DensityField field = EquivalenceField(mode, image, f);
    const metropolis::RegularGridDensity fast(dims,
      glm::dvec3(origin[0], origin[1], origin[2]),
      glm::dvec3(spacing[0], spacing[1], spacing[2]),
      field);
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(image);
    locator->BuildLocator();
    const metropolis::DataSetDensity general(image, locator, field);
    auto fc = fast.NewCursor();
    auto gc = general.NewCursor();
    metropolis::RandomStream rng(4);
    const double* b = image->GetBounds();
    int inside = 0;
    for (int i = 0; i < 20000; ++i)
    {
      const glm::dvec3 x(b[0] - 0.3 + (b[1] - b[0] + 0.6) * rng.Uniform(),
        b[2] - 0.3 + (b[3] - b[2] + 0.6) * rng.Uniform(),
        b[4] - 0.3 + (b[5] - b[4] + 0.6) * rng.Uniform());
      metropolis::Evaluation ef, eg;
      const bool inF = fast.Evaluate(x, fc, ef);
      const bool inG = general.Evaluate(x, gc, eg);
      ASSERT_EQ(inF, inG) << "mode " << mode << " at " << x.x << " " << x.y << " " << x.z;
      if (inF)
      {
        ++inside;
        ASSERT_NEAR(ef.Density, eg.Density, 1e-12) << "mode " << mode;
        ASSERT_NEAR(ef.Scalar, eg.Scalar, 1e-12) << "mode " << mode;
      }
    }
    EXPECT_GT(inside, 5000);
    // The tables agree too: the same non-zero cells, volumes, bounds and total mass.
    auto tf = metropolis::BuildSamplingTables(fast, 2);
    auto tg = metropolis::BuildSamplingTables(general, 2);
    ASSERT_EQ(tf.Cells, tg.Cells);
    EXPECT_NEAR(tf.TotalMass, tg.TotalMass, 1e-6 * tf.TotalMass);
    // The paper rules' sites, built on demand: the same, in the same order with 1 or 2
    // threads.
    metropolis::BuildSites(fast, tf, 2);
    metropolis::BuildSites(general, tg, 1);
    EXPECT_FALSE(tf.Sites.empty());
    EXPECT_EQ(tf.Sites, tg.Sites);
  }
}

// Bad input gives a clear error through VTK's error mechanism and an empty output.
TEST(MetropolisPointSampler, BadInputIsAClearError)
{
  const int dims[3] = { 5, 5, 5 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  struct Case
  {
    const char* Expect;
    std::function<void(vtkMetropolisPointSampler*)> Setup;
    vtkSmartPointer<vtkDataSet> Data;
  };
  const int flat[3] = { 5, 5, 1 };
  auto negative = vtkSmartPointer<vtkPiecewiseFunction>::New();
  negative->AddPoint(0.0, -1.0);
  negative->AddPoint(1.0, 1.0);
  auto zero = vtkSmartPointer<vtkPiecewiseFunction>::New();
  zero->AddPoint(0.0, 0.0);
  zero->AddPoint(10.0, 0.0);
  std::vector<Case> cases = {
    { "no 3-D cells", nullptr, testdata::MakeImage(flat, origin, spacing, Smooth) },
    { "negative", [&](vtkMetropolisPointSampler* s) { s->SetTransferFunction(negative); }, image },
    { "zero density", [&](vtkMetropolisPointSampler* s) { s->SetTransferFunction(zero); }, image },
    { "StepLength", [](vtkMetropolisPointSampler* s) { s->SetStepLength(-1.0); }, image },
    { "No input scalar array",
      [](vtkMetropolisPointSampler* s)
      { s->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "missing"); },
      image },
    { "ScalarComponent", [](vtkMetropolisPointSampler* s) { s->SetScalarComponent(3); }, image },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    ErrorCatcher catcher(sampler);
    sampler->SetNumberOfPoints(1000);
    sampler->SetInputData(c.Data);
    sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
    if (c.Setup)
    {
      c.Setup(sampler);
    }
    sampler->Update();
    EXPECT_GE(catcher.Errors, 1) << c.Expect;
    EXPECT_NE(catcher.Messages.find(c.Expect), std::string::npos)
      << "expected '" << c.Expect << "' in: " << catcher.Messages;
    EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 0) << c.Expect;
  }
}

// Executing never changes the input: its modification time and its arrays are the same.
TEST(MetropolisPointSampler, InputIsUnchanged)
{
  auto grid = testdata::MakeGradedTetrahedra(4, 3.0, Smooth);
  const vtkMTimeType before = grid->GetMTime();
  const vtkMTimeType pointsBefore = grid->GetPoints()->GetMTime();
  const int arrays = grid->GetPointData()->GetNumberOfArrays();
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetNumberOfPoints(10000);
  Sample(grid, sampler);
  EXPECT_EQ(grid->GetMTime(), before);
  EXPECT_EQ(grid->GetPoints()->GetMTime(), pointsBefore);
  EXPECT_EQ(grid->GetPointData()->GetNumberOfArrays(), arrays);
}

// Multi-component arrays use the magnitude unless a component is chosen; the default
// transfer function is the ramp from the array's minimum to its maximum.
TEST(MetropolisPointSampler, VectorMagnitudeAndDefaultRamp)
{
  const int dims[3] = { 6, 6, 6 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  auto image = testdata::MakeImage(dims, origin, spacing, Smooth);
  vtkNew<vtkDoubleArray> v;
  v->SetName("v");
  v->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    v->InsertNextTuple3(3.0 * x[0], 4.0 * x[0], x[1]);
  }
  image->GetPointData()->AddArray(v);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetNumberOfPoints(20000);
  auto out = Sample(image, sampler, "v");
  vtkDataArray* s = out->GetPointData()->GetArray("v");
  vtkDataArray* rho = out->GetPointData()->GetArray("Density");
  ASSERT_NE(s, nullptr);
  double range[2];
  v->GetRange(range, -1);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); i += 97)
  {
    // Pre-classification: rho interpolates the ramp of the vertex magnitudes, which is
    // the ramp of the interpolated magnitude because the ramp is linear.
    EXPECT_NEAR(
      rho->GetComponent(i, 0), (s->GetComponent(i, 0) - range[0]) / (range[1] - range[0]), 1e-9);
  }
  sampler->SetScalarComponent(2);
  out = Sample(image, sampler, "v");
  double x[3];
  out->GetPoint(0, x);
  EXPECT_NEAR(out->GetPointData()->GetArray("v")->GetComponent(0, 0), x[1], 1e-5);
}

// Progress reaches observers from inside the chains, and an abort request made there stops
// the run within a fraction of a second, leaving an empty output.
TEST(MetropolisPointSampler, AbortStopsQuickly)
{
  auto image = SmoothImage(32, 32, 32, 8);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Ramp());
  // Far more points than the test lets it draw: several seconds of chains.
  sampler->SetNumberOfPoints(30000000);
  sampler->SetGenerateVertices(false);
  struct State
  {
    vtkMetropolisPointSampler* Sampler = nullptr;
    std::chrono::steady_clock::time_point AbortedAt;
    bool Aborted = false;
    double Progress = 0.0;
  } state;
  state.Sampler = sampler;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&state);
  onProgress->SetCallback(
    [](vtkObject*, unsigned long, void* client, void* data)
    {
      auto* s = static_cast<State*>(client);
      s->Progress = *static_cast<double*>(data);
      // The executive reports 1.0 when RequestData returns; abort early in the chains.
      if (!s->Aborted && s->Progress > 0.06 && s->Progress < 0.2)
      {
        s->Aborted = true;
        s->AbortedAt = std::chrono::steady_clock::now();
        s->Sampler->SetAbortExecuteAndUpdateTime();
      }
    });
  sampler->AddObserver(vtkCommand::ProgressEvent, onProgress);
  Sample(image, sampler);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - state.AbortedAt).count();
  ASSERT_TRUE(state.Aborted) << "no progress from inside the chains";
  EXPECT_LT(seconds, 0.5);
  EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 0);
  std::cout << "abort honoured after " << seconds << " s\n";
}

namespace
{
// A rectilinear grid of n[0] x n[1] x n[2] points graded along each axis (spacings 0.1,
// 0.2, 0.3 in turn) with the point array f = Smooth, and the structured grid of the same
// points and array.
struct GradedGrids
{
  vtkNew<vtkRectilinearGrid> Rectilinear;
  vtkNew<vtkStructuredGrid> Structured;

  explicit GradedGrids(const int n[3])
  {
    this->Rectilinear->SetDimensions(n[0], n[1], n[2]);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkSmartPointer<vtkDoubleArray> axes[3];
    for (int a = 0; a < 3; ++a)
    {
      axes[a] = vtkSmartPointer<vtkDoubleArray>::New();
      double x = 0.0;
      for (int i = 0; i < n[a]; ++i)
      {
        axes[a]->InsertNextValue(x);
        x += 0.1 * (1.0 + i % 3);
      }
    }
    this->Rectilinear->SetXCoordinates(axes[0]);
    this->Rectilinear->SetYCoordinates(axes[1]);
    this->Rectilinear->SetZCoordinates(axes[2]);
    vtkNew<vtkDoubleArray> f;
    f->SetName("f");
    for (vtkIdType i = 0; i < this->Rectilinear->GetNumberOfPoints(); ++i)
    {
      double x[3];
      this->Rectilinear->GetPoint(i, x);
      points->InsertNextPoint(x);
      f->InsertNextValue(Smooth(x[0], x[1], x[2]));
    }
    this->Rectilinear->GetPointData()->SetScalars(f);
    this->Structured->SetDimensions(n[0], n[1], n[2]);
    this->Structured->SetPoints(points);
    this->Structured->GetPointData()->SetScalars(f);
  }
};
} // namespace

// Rectilinear grids (voxels, graded spacing) and structured grids (hexahedra) take the
// general path and follow the exact masses like image data.
TEST(MetropolisPointSampler, RectilinearAndStructuredGridsFollowTheExactMasses)
{
  const int n[3] = { 12, 10, 8 };
  GradedGrids grids(n);
  vtkRectilinearGrid* rectilinear = grids.Rectilinear;
  vtkStructuredGrid* structured = grids.Structured;
  for (vtkDataSet* data :
    { static_cast<vtkDataSet*>(rectilinear), static_cast<vtkDataSet*>(structured) })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Ramp());
    sampler->SetNumberOfPoints(200000);
    auto out = Sample(data, sampler);
    const auto masses = PointMasses(data);
    EXPECT_NEAR(FieldValue(out, "TotalMass"), Sum(masses), 1e-10 * Sum(masses))
      << data->GetClassName();
    const auto check =
      testdata::CheckDistribution(out, 16, data, masses, SpatialGroups(data, 3, 3, 3), 27);
    EXPECT_LT(check.MaxAbsZ, ZLimit) << data->GetClassName() << "\n" << check.Report();
  }
}

// Default precision: single precision near the origin; double for millimetre cells ten
// kilometres away, where single precision would collapse the points onto a few planes.
TEST(MetropolisPointSampler, DefaultPrecisionKeepsSubCellPrecision)
{
  const int dims[3] = { 6, 6, 6 };
  const double spacing[3] = { 1e-3, 1e-3, 1e-3 };
  const double near[3] = { 0, 0, 0 };
  const double far[3] = { 1e4, 1e4, 0.0 };
  for (const double* origin : { near, far })
  {
    auto image = testdata::MakeImage(dims,
      origin,
      spacing,
      [origin](double x, double y, double z)
      { return Smooth((x - origin[0]) * 500, (y - origin[1]) * 500, (z - origin[2]) * 500); });
    std::size_t distinct[3];
    std::size_t roundedToFloat = 0; // distinct x of the double run, rounded to float
    int types[3];
    for (int precision : { vtkAlgorithm::SINGLE_PRECISION,
           vtkAlgorithm::DOUBLE_PRECISION,
           vtkAlgorithm::DEFAULT_PRECISION })
    {
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetTransferFunction(Ramp());
      sampler->SetNumberOfPoints(5000);
      sampler->SetOutputPointsPrecision(precision);
      auto out = Sample(image, sampler);
      types[precision] = out->GetPoints()->GetDataType();
      std::set<double> xs;
      std::set<float> rounded;
      for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
      {
        double x[3];
        out->GetPoint(i, x);
        xs.insert(x[0]);
        rounded.insert(static_cast<float>(x[0]));
      }
      distinct[precision] = xs.size();
      roundedToFloat =
        precision == vtkAlgorithm::DOUBLE_PRECISION ? rounded.size() : roundedToFloat;
    }
    EXPECT_EQ(types[vtkAlgorithm::DEFAULT_PRECISION], origin == near ? VTK_FLOAT : VTK_DOUBLE);
    // Default keeps every distinct position that double precision has, up to float
    // rounding near the origin (where floats resolve 1e-9 of the 1e-3 cells: two of 5000
    // independent x may still share a float), all of them far away.
    EXPECT_EQ(distinct[vtkAlgorithm::DEFAULT_PRECISION],
      origin == near ? roundedToFloat : distinct[vtkAlgorithm::DOUBLE_PRECISION]);
    if (origin == far)
    {
      // Float at 1e4 resolves 1e-3: the 5e-3 wide grid has at most 6 representable x.
      EXPECT_LE(distinct[vtkAlgorithm::SINGLE_PRECISION], 6u);
      EXPECT_GT(distinct[vtkAlgorithm::DOUBLE_PRECISION], 100u);
    }
  }
}

TEST(MetropolisPointSampler, AColourMapTouchedWithoutAChangeDoesNotReSample)
{
  // ParaView's colour maps call Modified() when a mapper builds them to render, with
  // nothing changed: the sampler compares what the map maps, not its modification time.
  const int dims[3] = { 9, 9, 9 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  vtkSmartPointer<vtkImageData> image = testdata::MakeImage(
    dims, origin, spacing, [](double x, double, double) { return 0.5 + x / 16; });
  vtkNew<vtkDiscretizableColorTransferFunction> lut;
  lut->AddRGBPoint(0.5, 0, 0, 1);
  lut->AddRGBPoint(1.0, 1, 0, 0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(image);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetColorTransferFunction(lut);
  sampler->SetNumberOfPoints(1000);
  sampler->Update();
  const vtkMTimeType executed = sampler->GetOutput()->GetMTime();
  const vtkIdType setUps = sampler->GetNumberOfSetUps();
  lut->Modified();
  lut->Build();
  sampler->Update();
  EXPECT_EQ(sampler->GetOutput()->GetMTime(), executed);
  EXPECT_EQ(sampler->GetNumberOfSetUps(), setUps);
  // A real change re-samples, with the new colours.
  lut->AddRGBPoint(0.75, 0, 1, 0);
  sampler->Update();
  EXPECT_GT(sampler->GetOutput()->GetMTime(), executed);
  vtkDataArray* colors = sampler->GetOutput()->GetPointData()->GetArray("Colors");
  ASSERT_NE(colors, nullptr);
  double green = 0.0;
  for (vtkIdType i = 0; i < colors->GetNumberOfTuples(); ++i)
  {
    green = std::max(green, colors->GetComponent(i, 1));
  }
  EXPECT_GT(green, 200.0);
}

// The set-up (density field, tables, locator) depends on the data and the transfer
// function, never on the chains' knobs: changing Seed, NumberOfPoints, NumberOfChains,
// BurnIn, the method or the threads re-runs the chains on the kept set-up, and the output is
// the one a fresh sampler with the same knobs gives, point for point (so the chains really
// restart). Changing the transfer function, the classification or a fast path rebuilds it.
TEST(MetropolisPointSampler, ChainKnobsReuseTheSetUpAndGiveAFreshSamplersOutput)
{
  auto image = SmoothImage(10, 9, 8, 3);
  auto grid = testdata::MakeGradedTetrahedra(4, 3.0, Smooth);
  for (vtkDataSet* data : { static_cast<vtkDataSet*>(image), static_cast<vtkDataSet*>(grid) })
  {
    vtkNew<vtkMetropolisPointSampler> kept;
    kept->SetTransferFunction(Ramp());
    kept->SetNumberOfPoints(3001);
    kept->SetNumberOfThreads(2);
    Sample(data, kept);
    ASSERT_EQ(kept->GetNumberOfSetUps(), 1);
    using Knob = std::function<void(vtkMetropolisPointSampler*)>;
    const std::vector<std::pair<std::string, Knob>> knobs = {
      { "seed", [](vtkMetropolisPointSampler* s) { s->SetSeed(4242); } },
      { "points", [](vtkMetropolisPointSampler* s) { s->SetNumberOfPoints(5003); } },
      { "chains", [](vtkMetropolisPointSampler* s) { s->SetNumberOfChains(5); } },
      { "burn-in", [](vtkMetropolisPointSampler* s) { s->SetBurnIn(17); } },
      { "step", [](vtkMetropolisPointSampler* s) { s->SetStepLength(0.7); } },
      { "threads", [](vtkMetropolisPointSampler* s) { s->SetNumberOfThreads(1); } },
      { "independent", [](vtkMetropolisPointSampler* s) { s->SetSamplingMethodToIndependent(); } },
      { "metropolis", [](vtkMetropolisPointSampler* s) { s->SetSamplingMethodToMetropolis(); } },
    };
    vtkNew<vtkMetropolisPointSampler> fresh;
    fresh->SetTransferFunction(Ramp());
    fresh->SetNumberOfPoints(3001);
    fresh->SetNumberOfThreads(2);
    for (const auto& knob : knobs)
    {
      knob.second(kept);
      const vtkSmartPointer<vtkPolyData> a = Sample(data, kept);
      EXPECT_EQ(kept->GetNumberOfSetUps(), 1) << knob.first;
      // The same knobs on a sampler that has never run.
      knob.second(fresh);
      vtkNew<vtkMetropolisPointSampler> once;
      once->SetTransferFunction(Ramp());
      once->SetNumberOfPoints(fresh->GetNumberOfPoints());
      once->SetNumberOfThreads(fresh->GetNumberOfThreads());
      once->SetSeed(fresh->GetSeed());
      once->SetNumberOfChains(fresh->GetNumberOfChains());
      once->SetBurnIn(fresh->GetBurnIn());
      once->SetStepLength(fresh->GetStepLength());
      once->SetSamplingMethod(fresh->GetSamplingMethod());
      const vtkSmartPointer<vtkPolyData> b = Sample(data, once);
      ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints()) << knob.first;
      for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
      {
        double p[3], q[3];
        a->GetPoint(i, p);
        b->GetPoint(i, q);
        ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << knob.first << " point " << i;
      }
    }
    // What the set-up depends on: each change builds a new one.
    vtkNew<vtkPiecewiseFunction> other;
    other->AddPoint(0.0, 0.0);
    other->AddPoint(4.0, 2.0);
    kept->SetTransferFunction(other);
    Sample(data, kept);
    EXPECT_EQ(kept->GetNumberOfSetUps(), 2) << "a new transfer function";
    other->AddPoint(2.0, 0.5); // an edit of the same object
    Sample(data, kept);
    EXPECT_EQ(kept->GetNumberOfSetUps(), 3) << "an edited transfer function";
    // A node dragged (the Color Map Editor's usual edit: the same number of nodes) rebuilds
    // too, and the output is the new density's: the one a fresh sampler gives.
    double moved[4] = { 2.0, 1.5, 0.5, 0.0 };
    other->SetNodeValue(1, moved);
    const vtkSmartPointer<vtkPolyData> dragged = Sample(data, kept);
    EXPECT_EQ(kept->GetNumberOfSetUps(), 4) << "a node moved";
    {
      vtkNew<vtkMetropolisPointSampler> once;
      once->SetTransferFunction(other);
      once->SetNumberOfPoints(kept->GetNumberOfPoints());
      once->SetNumberOfThreads(kept->GetNumberOfThreads());
      once->SetSeed(kept->GetSeed());
      once->SetNumberOfChains(kept->GetNumberOfChains());
      once->SetBurnIn(kept->GetBurnIn());
      once->SetStepLength(kept->GetStepLength());
      once->SetSamplingMethod(kept->GetSamplingMethod());
      const vtkSmartPointer<vtkPolyData> b = Sample(data, once);
      ASSERT_EQ(dragged->GetNumberOfPoints(), b->GetNumberOfPoints());
      vtkDataArray* ra = dragged->GetPointData()->GetArray("Density");
      vtkDataArray* rb = b->GetPointData()->GetArray("Density");
      for (vtkIdType i = 0; i < b->GetNumberOfPoints(); ++i)
      {
        ASSERT_EQ(ra->GetTuple1(i), rb->GetTuple1(i)) << "a node moved: point " << i;
      }
    }
    kept->SetClassificationToPost();
    Sample(data, kept);
    EXPECT_EQ(kept->GetNumberOfSetUps(), 5) << "post-classification";
    kept->SetUseImageFastPath(false);
    kept->SetUseTetrahedralFastPath(false);
    Sample(data, kept);
    EXPECT_EQ(kept->GetNumberOfSetUps(), 6) << "the general path";
    // Touching the transfer function without a change keeps the set-up.
    other->Modified();
    Sample(data, kept);
    EXPECT_EQ(kept->GetNumberOfSetUps(), 6) << "a transfer function touched, unchanged";
  }
}

// The storage a field gets follows its values, and never changes what is sampled beyond a
// float's rounding of rho: a finite float array is read in place (rho as floats); the same
// values with a NaN where rho is 0 anyway take the compact copy, and give the same points;
// a transfer function down to 1e-300 takes exact double pairs, the same points as a double
// array of the same values. The input is never changed.
TEST(MetropolisPointSampler, FloatInputsAreReadInPlaceOrCopiedAsTheirValuesRequire)
{
  const int dims[3] = { 11, 9, 8 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto base = testdata::MakeImage(
    dims, origin, spacing, [](double x, double y, double z) { return 0.2 + (x + y + z) / 30.0; });
  vtkDataArray* f = base->GetPointData()->GetArray("f");
  auto withArray = [&](vtkDataArray* a)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->CopyStructure(base);
    image->GetPointData()->SetScalars(a);
    return image;
  };
  vtkNew<vtkFloatArray> floats, floatsNaN;
  vtkNew<vtkDoubleArray> doubles;
  for (vtkDataArray* a : { static_cast<vtkDataArray*>(floats),
         static_cast<vtkDataArray*>(floatsNaN),
         static_cast<vtkDataArray*>(doubles) })
  {
    a->SetName("f");
    a->SetNumberOfTuples(f->GetNumberOfTuples());
    for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
    {
      a->SetTuple1(i, static_cast<float>(f->GetTuple1(i)));
    }
  }
  // Vertex 0 (scalar 0.2, below the ramp): 0 in one copy, NaN in the other; rho 0 in both.
  floats->SetValue(0, 0.0f);
  doubles->SetValue(0, 0.0);
  floatsNaN->SetValue(0, std::nanf(""));
  auto sample = [&](vtkDataArray* a, vtkPiecewiseFunction* tf, int threads = 2)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(tf);
    sampler->SetNumberOfPoints(20000);
    sampler->SetSeed(5);
    sampler->SetNumberOfThreads(threads);
    return Sample(withArray(a), sampler);
  };
  auto same = [](vtkPolyData* a, vtkPolyData* b, const char* what)
  {
    ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints()) << what;
    vtkDataArray* ra = a->GetPointData()->GetArray("Density");
    vtkDataArray* rb = b->GetPointData()->GetArray("Density");
    for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
    {
      double p[3], q[3];
      a->GetPoint(i, p);
      b->GetPoint(i, q);
      ASSERT_TRUE(
        p[0] == q[0] && p[1] == q[1] && p[2] == q[2] && ra->GetTuple1(i) == rb->GetTuple1(i))
        << what << " point " << i;
    }
  };
  vtkNew<vtkPiecewiseFunction> ramp;
  ramp->AddPoint(0.3, 0.0);
  ramp->AddPoint(1.0, 1.0);
  const vtkMTimeType before = floats->GetMTime();
  auto inPlace = sample(floats, ramp);
  auto copied = sample(floatsNaN, ramp);
  same(inPlace, copied, "in place vs the compact copy");
  same(inPlace, sample(floats, ramp, 1), "in place, 1 thread vs 2");
  EXPECT_EQ(floats->GetMTime(), before);
  EXPECT_EQ(floats->GetValue(0), 0.0f);
  EXPECT_TRUE(std::isnan(floatsNaN->GetValue(0)));
  // 8- and 16-bit integer arrays are read in place too: the same points as a float array
  // of the same (integer) values.
  {
    vtkNew<vtkFloatArray> levels;
    vtkNew<vtkUnsignedCharArray> bytes;
    vtkNew<vtkShortArray> shorts;
    for (vtkDataArray* a : { static_cast<vtkDataArray*>(levels),
           static_cast<vtkDataArray*>(bytes),
           static_cast<vtkDataArray*>(shorts) })
    {
      a->SetName("f");
      a->SetNumberOfTuples(f->GetNumberOfTuples());
      for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
      {
        a->SetTuple1(i, std::floor(200.0 * f->GetTuple1(i)));
      }
    }
    vtkNew<vtkPiecewiseFunction> levelRamp;
    levelRamp->AddPoint(60.0, 0.0);
    levelRamp->AddPoint(200.0, 1.0);
    const auto reference = sample(levels, levelRamp);
    same(reference, sample(bytes, levelRamp), "unsigned char in place vs float");
    same(reference, sample(shorts, levelRamp), "short in place vs float");
    EXPECT_EQ(bytes->GetValue(7), static_cast<unsigned char>(std::floor(200.0 * f->GetTuple1(7))));
  }
  // rho from 1e-300: doubles for both, whatever the input type.
  vtkNew<vtkPiecewiseFunction> deep;
  deep->AddPoint(0.0, 1e-300);
  deep->AddPoint(1.0, 1.0);
  same(sample(floats, deep), sample(doubles, deep), "float vs double input, rho to 1e-300");
}

// Port 1 carries rho where it is defined: at the points for pre-classified point data (the
// in-place floats themselves, kept across a new Seed, or a copy for the other layouts),
// and each cell's mean when post-classified, where rho = TF(interpolated scalar) is
// positive inside cells whose corners are all zero.
TEST(MetropolisPointSampler, PortOneCarriesRhoWhereItIsDefined)
{
  const int dims[3] = { 7, 6, 5 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto base = testdata::MakeImage(
    dims, origin, spacing, [](double x, double y, double z) { return 0.2 + (x + y + z) / 30.0; });
  vtkDataArray* f = base->GetPointData()->GetArray("f");
  vtkNew<vtkFloatArray> floats, floatsNaN;
  vtkNew<vtkDoubleArray> doubles;
  for (vtkDataArray* a : { static_cast<vtkDataArray*>(floats),
         static_cast<vtkDataArray*>(floatsNaN),
         static_cast<vtkDataArray*>(doubles) })
  {
    a->SetName("f");
    a->SetNumberOfTuples(f->GetNumberOfTuples());
    for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
    {
      a->SetTuple1(i, f->GetTuple1(i));
    }
  }
  floatsNaN->SetValue(3, std::nanf(""));
  vtkNew<vtkPiecewiseFunction> ramp;
  ramp->AddPoint(0.3, 0.0);
  ramp->AddPoint(1.0, 1.0);
  vtkNew<vtkPiecewiseFunction> deep; // rho 1e-300 below s = 0.25: not a float
  deep->AddPoint(0.0, 1e-300);
  deep->AddPoint(0.25, 1e-300);
  deep->AddPoint(1.0, 1.0);
  struct Case
  {
    vtkDataArray* Array;
    vtkPiecewiseFunction* Function;
    int Type; ///< of port 1's Density
    const char* What;
  };
  for (const Case& c : { Case{ floats, ramp, VTK_FLOAT, "float, in place" },
         Case{ floatsNaN, ramp, VTK_FLOAT, "float with a NaN, compact copy" },
         Case{ doubles, ramp, VTK_DOUBLE, "double, double pairs" },
         Case{ floats, deep, VTK_DOUBLE, "rho to 1e-300, double pairs" } })
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->CopyStructure(base);
    image->GetPointData()->SetScalars(c.Array);
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(c.Function);
    sampler->SetNumberOfPoints(2000);
    Sample(image, sampler);
    auto* field = vtkImageData::SafeDownCast(sampler->GetOutputDataObject(1));
    ASSERT_NE(field, nullptr) << c.What;
    EXPECT_EQ(field->GetCellData()->GetArray("Density"), nullptr) << c.What;
    vtkDataArray* rho = field->GetPointData()->GetArray("Density");
    ASSERT_NE(rho, nullptr) << c.What;
    ASSERT_EQ(rho->GetNumberOfTuples(), image->GetNumberOfPoints()) << c.What;
    EXPECT_EQ(rho->GetDataType(), c.Type) << c.What;
    for (vtkIdType i = 0; i < rho->GetNumberOfTuples(); ++i)
    {
      const double s = c.Array->GetTuple1(i);
      const double exact = std::isnan(s) ? 0.0 : c.Function->GetValue(s);
      const double stored = c.Type == VTK_FLOAT ? static_cast<float>(exact) : exact;
      ASSERT_EQ(rho->GetTuple1(i), stored) << c.What << " vertex " << i;
    }
    // A chain's knob reuses the set-up: port 1 keeps the same array (stored once).
    const void* memory = rho->GetVoidPointer(0);
    sampler->SetSeed(sampler->GetSeed() + 1);
    sampler->Update();
    EXPECT_EQ(field->GetPointData()->GetArray("Density")->GetVoidPointer(0), memory) << c.What;
    EXPECT_EQ(sampler->GetNumberOfSetUps(), 1) << c.What;
  }

  // Post-classified: s = x on 3 vertices a row, a transfer function that is zero at every
  // vertex value (0, 1, 2) but 1 at s = 0.5. The cells over 0 <= x <= 1 carry mass, those
  // over 1 <= x <= 2 none. The mass is the documented 27-point Gauss estimate: of the
  // three nodes along x (0.5, 0.5 -+ sqrt(3/5) / 2) only the middle one, weight 4/9, sees
  // the bump, so the mean is 4/9 (the exact integral is 0.1).
  const int d3[3] = { 3, 3, 3 };
  auto linear =
    testdata::MakeImage(d3, origin, spacing, [](double x, double, double) { return x; });
  vtkNew<vtkPiecewiseFunction> bump;
  bump->AddPoint(0.4, 0.0);
  bump->AddPoint(0.5, 1.0);
  bump->AddPoint(0.6, 0.0);
  vtkNew<vtkMetropolisPointSampler> post;
  post->SetTransferFunction(bump);
  post->SetClassificationToPost();
  post->SetNumberOfPoints(2000);
  auto points = Sample(linear, post);
  EXPECT_EQ(points->GetNumberOfPoints(), 2000);
  auto* field = vtkImageData::SafeDownCast(post->GetOutputDataObject(1));
  ASSERT_NE(field, nullptr);
  EXPECT_EQ(field->GetPointData()->GetArray("Density"), nullptr);
  vtkDataArray* means = field->GetCellData()->GetArray("Density");
  ASSERT_NE(means, nullptr);
  ASSERT_EQ(means->GetNumberOfTuples(), 8);
  for (vtkIdType cell = 0; cell < 8; ++cell)
  {
    EXPECT_NEAR(means->GetTuple1(cell), (cell % 2 == 0) ? 4.0 / 9.0 : 0.0, 1e-7) << "cell " << cell;
  }
}

namespace
{
std::string MethodUsed(vtkPolyData* out)
{
  vtkAbstractArray* a = out->GetFieldData()->GetAbstractArray("SamplingMethod");
  return a ? a->GetVariantValue(0).ToString() : std::string("none");
}
bool SamePoints(vtkPolyData* a, vtkPolyData* b)
{
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return false;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2])
    {
      return false;
    }
  }
  return true;
}
} // namespace

// SamplingMethod Automatic (the default) runs a pilot of each method and draws with the one
// whose effort to a given image error is smaller: the chains' measured image tau against
// the independent draws' candidate cost / acceptance. The choice and its figures are in the
// field data, the points are exactly the chosen method's, and neither Seed nor the threads
// change the choice. Two scenes where each method must win:
//  - two boxes the chains cannot cross (JumpInterval 0): each chain's image is one box, tau
//    is of the order of the number of points per chain, the independent draws win;
//  - rho 1 at every other vertex along each axis, 0 elsewhere, post-classified (the ramp is
//    the identity, so rho is the same trilinear field, but the independent draws cannot
//    take it as trilinear and draw by cell bounds): every cell holds one non-zero corner,
//    so its mean is 1/8 of its bound and a point costs the independent draws 8 candidates
//    of a step each, while the chains roam the connected support: the chains win.
//    (Pre-classified, the independent draws take each cell by its exact mass and a point
//    from rho itself, nothing rejected, and win here too.)
TEST(MetropolisPointSampler, AutomaticChoosesTheMethodOfLeastEffort)
{
  const int dims[3] = { 41, 11, 11 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto boxes = testdata::MakeImage(dims,
    origin,
    spacing,
    [](double x, double, double)
    { return (x >= 2 && x <= 8) || (x >= 22 && x <= 40) ? 1.0 : 0.0; });
  const int cube[3] = { 48, 48, 48 };
  auto spikes = testdata::MakeImage(cube,
    origin,
    spacing,
    [](double x, double y, double z)
    {
      auto even = [](double v) { return static_cast<long>(v) % 2 == 0; };
      return even(x) && even(y) && even(z) ? 1.0 : 0.0;
    });
  vtkNew<vtkPiecewiseFunction> tf;
  tf->AddPoint(0.0, 0.0);
  tf->AddPoint(2.0, 2.0);
  struct Scene
  {
    vtkImageData* Data;
    int Jumps;
    bool Post;
    const char* Expected;
  };
  for (const Scene& scene :
    { Scene{ boxes, 0, false, "Independent" }, Scene{ spikes, 30, true, "Metropolis" } })
  {
    auto run = [&](int method, vtkTypeUInt32 seed, int threads)
    {
      vtkNew<vtkMetropolisPointSampler> sampler;
      EXPECT_EQ(sampler->GetSamplingMethod(), vtkMetropolisPointSampler::AUTOMATIC);
      if (method >= 0)
      {
        sampler->SetSamplingMethod(method);
      }
      sampler->SetTransferFunction(tf);
      sampler->SetNumberOfPoints(150000);
      sampler->SetJumpInterval(scene.Jumps);
      sampler->SetClassification(scene.Post ? vtkMetropolisPointSampler::POST_CLASSIFICATION
                                            : vtkMetropolisPointSampler::PRE_CLASSIFICATION);
      sampler->SetSeed(seed);
      sampler->SetNumberOfThreads(threads);
      return Sample(scene.Data, sampler);
    };
    auto automatic = run(-1, 4, 2);
    const double tau = FieldValue(automatic, "AutomaticChainTau");
    const double acceptance = FieldValue(automatic, "AutomaticIndependentAcceptance");
    const double cost = FieldValue(automatic, "AutomaticCandidateCost");
    std::cout << scene.Expected << " scene: chain tau " << tau << ", independent acceptance "
              << acceptance << ", candidate cost " << cost << ": " << MethodUsed(automatic)
              << std::endl;
    EXPECT_EQ(cost, 1.0);
    EXPECT_GT(acceptance, 0.0);
    EXPECT_LE(acceptance, 1.0);
    EXPECT_EQ(MethodUsed(automatic), (cost / acceptance < tau) ? "Independent" : "Metropolis");
    EXPECT_EQ(MethodUsed(automatic), scene.Expected);
    const int chosen = MethodUsed(automatic) == "Independent"
                         ? vtkMetropolisPointSampler::INDEPENDENT
                         : vtkMetropolisPointSampler::METROPOLIS;
    auto explicitRun = run(chosen, 4, 2);
    EXPECT_TRUE(SamePoints(automatic, explicitRun)) << scene.Expected;
    EXPECT_EQ(MethodUsed(explicitRun), MethodUsed(automatic));
    EXPECT_EQ(explicitRun->GetFieldData()->GetArray("AutomaticChainTau"), nullptr);
    auto other = run(-1, 9, 1);
    EXPECT_EQ(MethodUsed(other), MethodUsed(automatic)) << "a new Seed, 1 thread";
    EXPECT_EQ(FieldValue(other, "AutomaticChainTau"), tau) << "the pilots' fixed seed";
    EXPECT_TRUE(SamePoints(other, run(chosen, 9, 2)));
  }
}

// PrintSelf names every property's value as the API spells it: the default method is
// Automatic, and each method prints as its own name (a two-way ternary once printed the
// default as "Metropolis").
TEST(MetropolisPointSampler, PrintSelfNamesTheSamplingMethod)
{
  vtkNew<vtkMetropolisPointSampler> sampler;
  auto printed = [&sampler]()
  {
    std::ostringstream os;
    sampler->Print(os);
    const std::string text = os.str();
    const std::size_t at = text.find("SamplingMethod: ");
    EXPECT_NE(at, std::string::npos) << text;
    return at == std::string::npos ? std::string()
                                   : text.substr(at + 16, text.find('\n', at) - at - 16);
  };
  EXPECT_EQ(sampler->GetSamplingMethod(), vtkMetropolisPointSampler::AUTOMATIC);
  EXPECT_EQ(printed(), "Automatic");
  sampler->SetSamplingMethod(vtkMetropolisPointSampler::INDEPENDENT);
  EXPECT_EQ(printed(), "Independent");
  sampler->SetSamplingMethod(vtkMetropolisPointSampler::METROPOLIS);
  EXPECT_EQ(printed(), "Metropolis");
}

// A set-up that nothing changed is reused: on structured and rectilinear grids, as on
// images and unstructured grids, a re-execution after a chain's knob keeps the set-up
// although the input's attributes were touched (a pass-through filter upstream, as
// ParaView puts before every filter, shallow-copies them on every execution, which moves
// the data object's MTime); a change to what the set-up reads (the coordinates) builds a
// new one. The kept set-up's points equal a fresh sampler's.
TEST(MetropolisPointSampler, StructuredGridsKeepTheirSetUpWhenOnlyTheirAttributesAreTouched)
{
  const int n[3] = { 7, 6, 5 };
  GradedGrids grids(n);
  vtkRectilinearGrid* rectilinear = grids.Rectilinear;
  vtkStructuredGrid* structured = grids.Structured;
  for (vtkDataSet* data :
    { static_cast<vtkDataSet*>(rectilinear), static_cast<vtkDataSet*>(structured) })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Ramp());
    sampler->SetNumberOfPoints(2001);
    Sample(data, sampler);
    ASSERT_EQ(sampler->GetNumberOfSetUps(), 1) << data->GetClassName();
    // What a pass-through filter's shallow copy does to the input's attributes.
    data->GetPointData()->Modified();
    data->GetCellData()->Modified();
    data->Modified();
    sampler->SetSeed(77);
    const vtkSmartPointer<vtkPolyData> kept = Sample(data, sampler);
    EXPECT_EQ(sampler->GetNumberOfSetUps(), 1) << data->GetClassName();
    vtkNew<vtkMetropolisPointSampler> fresh;
    fresh->SetTransferFunction(Ramp());
    fresh->SetNumberOfPoints(2001);
    fresh->SetSeed(77);
    const vtkSmartPointer<vtkPolyData> once = Sample(data, fresh);
    ASSERT_EQ(kept->GetNumberOfPoints(), once->GetNumberOfPoints());
    for (vtkIdType i = 0; i < kept->GetNumberOfPoints(); i += 97)
    {
      double a[3], b[3];
      kept->GetPoint(i, a);
      once->GetPoint(i, b);
      EXPECT_EQ(a[0], b[0]);
      EXPECT_EQ(a[1], b[1]);
      EXPECT_EQ(a[2], b[2]);
    }
    // The coordinates changed (and the data object with them, as a producer's output
    // does): a new set-up.
    if (auto* grid = vtkRectilinearGrid::SafeDownCast(data))
    {
      grid->GetXCoordinates()->Modified();
    }
    else
    {
      vtkStructuredGrid::SafeDownCast(data)->GetPoints()->GetData()->Modified();
    }
    data->Modified();
    Sample(data, sampler);
    EXPECT_EQ(sampler->GetNumberOfSetUps(), 2) << data->GetClassName();
  }
}
