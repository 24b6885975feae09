// Specifications of vtkMetropolisPointSampler through the VTK pipeline: the points
// follow rho on regular, graded tetrahedral, disconnected, cell-data and mixed-cell
// inputs; the output is independent of the thread count; the image fast path gives the
// general path's densities; bad input is a clear error and the input is never touched.
#include "SamplerTestHelpers.h"

#include "Core/BuildSamplingTables.h"

#include <vtkIdList.h>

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

// The chains themselves on unequal cells (issue 29: Automatic draws independently on most
// grids, so the chains' bias had a single catcher, TestPower): forced Metropolis on the
// graded tetrahedra (cell volumes varying 12-fold along two axes), rho on two plateaus
// tenfold apart (0.1 and 1, a steep ramp between). The cells wholly on each plateau and
// those between are three groups whose counts must match their exact masses within the z
// limit, with the chains' measured correlation: a chain that targets rho^1.05 or rho^0.95
// moves the thin plateau's share by 0.1^(+-0.05), about 11%, several standard deviations.
TEST(MetropolisPointSampler, ChainsOnGradedTetrahedraFollowTheExactMasses)
{
  auto grid = testdata::MakeGradedTetrahedra(10, 12.0, Smooth);
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  double range[2];
  f->GetRange(range);
  const double mid = 0.5 * (range[0] + range[1]), step = 0.05 * (range[1] - range[0]);
  vtkNew<vtkPiecewiseFunction> plateaus;
  plateaus->AddPoint(range[0], 0.1);
  plateaus->AddPoint(mid - step, 0.1);
  plateaus->AddPoint(mid + step, 1.0);
  plateaus->AddPoint(range[1], 1.0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(plateaus);
  sampler->SetSamplingMethodToMetropolis();
  sampler->SetNumberOfPoints(1500000);
  sampler->SetSeed(9);
  auto out = Sample(grid, sampler);
  const auto masses = testdata::ExactCellMasses(
    grid, [&](vtkIdType i) { return plateaus->GetValue(f->GetComponent(i, 0)); }, false);
  // 0: every vertex on the thin plateau, 1: on the thick one, 2: between.
  auto plateauOf = [&](vtkIdType cell)
  {
    vtkNew<vtkIdList> ids;
    grid->GetCellPoints(cell, ids);
    bool thin = true, thick = true;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      const double v = f->GetComponent(ids->GetId(k), 0);
      thin = thin && v <= mid - step;
      thick = thick && v >= mid + step;
    }
    return thin ? 0 : (thick ? 1 : 2);
  };
  const auto check = testdata::CheckDistribution(out, 16, grid, masses, plateauOf, 3);
  EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
  std::cout << "chains on graded tetrahedra, two plateaus: " << check.Report() << "\n";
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

// A cell's bound is the largest of all its corners: single tetrahedra (0,0,0), (1,0,0),
// (0,1,0), (0,0,1) whose only non-zero corner is each of the four in turn (rho = f, the
// default ramp, so rho is that corner's barycentric coordinate). Exactly: TotalMass =
// V / 4 = 1/24, and the non-zero corner's coordinate t has density 12 t (1 - t)^2: mean
// 0.4, variance 0.04, so the mean of N independent draws lies within 4.5 sd of 0.4.
TEST(MetropolisPointSampler, ATetrahedronWithOneNonZeroCornerHasItsMass)
{
  const double corners[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  for (int hot = 0; hot < 4; ++hot)
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> f;
    f->SetName("f");
    for (int k = 0; k < 4; ++k)
    {
      points->InsertNextPoint(corners[k]);
      f->InsertNextValue(k == hot ? 1.0 : 0.0);
    }
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    const vtkIdType ids[4] = { 0, 1, 2, 3 };
    grid->InsertNextCell(VTK_TETRA, 4, ids);
    grid->GetPointData()->AddArray(f);
    for (const bool independent : { true, false })
    {
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetInputData(grid);
      sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
      sampler->SetNumberOfPoints(100000);
      if (independent)
      {
        sampler->SetSamplingMethodToIndependent();
      }
      sampler->Update();
      vtkPolyData* out = sampler->GetOutput();
      ASSERT_EQ(out->GetNumberOfPoints(), 100000) << "corner " << hot;
      EXPECT_NEAR(FieldValue(out, "TotalMass"), 1.0 / 24.0, 1e-15) << "corner " << hot;
      double mean = 0.0;
      for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
      {
        double x[3];
        out->GetPoint(i, x);
        mean += (hot == 0 ? 1.0 - x[0] - x[1] - x[2] : x[hot - 1]) / 100000.0;
      }
      const double tau = 100000.0 / FieldValue(out, "EffectiveSampleSize");
      EXPECT_NEAR(mean, 0.4, 4.5 * std::sqrt(0.04 * tau / 100000.0))
        << "corner " << hot << (independent ? " independent" : " Automatic");
    }
  }
}

// The independent draws by mass in a tetrahedron (issue 28: rho is linear there, so a
// point comes from rho itself): corners 1, 2, 3, 4 through the identity transfer function.
// Under rho = sum c_k lambda_k on the simplex, E[lambda_j] = (c_j + C) / (5 C), C = 10:
// 0.22, 0.24, 0.26, 0.28; each lambda's variance is below 0.04, so each mean of N draws
// lies within 4.5 sd of its value. TotalMass is V x the mean, 1/6 x 2.5.
TEST(MetropolisPointSampler, PointsInATetrahedronFollowItsLinearDensity)
{
  const double corners[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int k = 0; k < 4; ++k)
  {
    points->InsertNextPoint(corners[k]);
    f->InsertNextValue(k + 1.0);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  grid->GetPointData()->AddArray(f);
  vtkNew<vtkPiecewiseFunction> identity;
  identity->AddPoint(0.0, 0.0);
  identity->AddPoint(4.0, 4.0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(grid);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetTransferFunction(identity);
  sampler->SetSamplingMethodToIndependent();
  const vtkIdType n = 200000;
  sampler->SetNumberOfPoints(n);
  sampler->Update();
  vtkPolyData* out = sampler->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), n);
  EXPECT_NEAR(FieldValue(out, "TotalMass"), 2.5 / 6.0, 1e-15);
  EXPECT_NEAR(FieldValue(out, "AcceptanceRate"), 1.0, 1e-3); // drawn from rho: none rejected
  double mean[4] = { 0, 0, 0, 0 };
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    const double lambda[4] = { 1.0 - x[0] - x[1] - x[2], x[0], x[1], x[2] };
    for (int k = 0; k < 4; ++k)
    {
      mean[k] += lambda[k] / static_cast<double>(n);
    }
  }
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_NEAR(mean[k], (k + 1.0 + 10.0) / 50.0, 4.5 * std::sqrt(0.04 / static_cast<double>(n)))
      << "corner " << k;
  }
}

// Issue 28: the tetrahedral fast path's bin grid is built on all threads in runs of cells;
// on 1, 2 and 3 threads (1, 2 and 3 runs of 48,000 tetrahedra) every tetrahedron's
// centroid is found with its own rho (the mean of its corners: every cell is in the bins),
// and random points in and around the mesh get bit-identical answers.
TEST(MetropolisPointSampler, TetrahedralBinsAreTheSameOnAnyThreadCount)
{
  auto grid = testdata::MakeGradedTetrahedra(20, 5.0, Smooth);
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  const vtkIdType n = grid->GetNumberOfCells();
  std::vector<double> points(3 * grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    grid->GetPoint(i, points.data() + 3 * i);
  }
  std::vector<std::int64_t> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    vtkIdType count;
    const vtkIdType* cell;
    grid->GetCellPoints(c, count, cell);
    ids.insert(ids.end(), cell, cell + 4);
  }
  const metropolis::DensityField field = EquivalenceField(0, grid, f);
  std::vector<std::vector<double>> answers;
  for (int threads = 1; threads <= 3; ++threads)
  {
    const metropolis::TetrahedralMeshDensity fast(
      points.data(), grid->GetNumberOfPoints(), ids.data(), n, field, threads);
    auto cursor = fast.NewCursor();
    for (vtkIdType c = 0; c < n; ++c)
    {
      glm::dvec3 centre(0.0);
      double mean = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        const std::int64_t v = ids[static_cast<std::size_t>(4 * c + k)];
        centre += 0.25 * glm::dvec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]);
        mean += 0.25 * field.DensityAt(v);
      }
      metropolis::Evaluation e;
      ASSERT_TRUE(fast.Evaluate(centre, cursor, e)) << threads << " threads, cell " << c;
      ASSERT_NEAR(e.Density, mean, 1e-12) << threads << " threads, cell " << c;
    }
    std::vector<double> answer;
    metropolis::RandomStream rng(11);
    for (int i = 0; i < 20000; ++i)
    {
      const glm::dvec3 x(
        -0.1 + 1.2 * rng.Uniform(), -0.1 + 1.2 * rng.Uniform(), -0.1 + 1.2 * rng.Uniform());
      metropolis::Evaluation e;
      answer.push_back(fast.Evaluate(x, cursor, e) ? e.Density : -1.0);
    }
    answers.push_back(answer);
  }
  EXPECT_TRUE(answers[0] == answers[1]);
  EXPECT_TRUE(answers[0] == answers[2]);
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
