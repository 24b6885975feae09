// Specifications of what vtkMetropolisPointSampler reports: port 1's rho where it is
// defined, the Automatic method choice and its figures, PrintSelf.
#include "SamplerTestHelpers.h"

#include <vtkInformation.h>
#include <vtkMultiBlockDataSet.h>

#include <string>

// Port 1 carries rho where it is defined: at the points for pre-classified point data (the
// in-place floats themselves, with their range in VTK's cache, kept across a new Seed, or a
// copy for the other layouts),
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
    if (c.Type == VTK_FLOAT && c.Array == floats.GetPointer())
    {
      // The in-place floats come with their range in VTK's cache (found while they were
      // written), equal to the values' own.
      EXPECT_TRUE(rho->GetInformation()->Has(vtkDataArray::PER_COMPONENT())) << c.What;
      EXPECT_TRUE(rho->GetInformation()->Has(vtkDataArray::PER_FINITE_COMPONENT())) << c.What;
      double low = VTK_DOUBLE_MAX, high = -VTK_DOUBLE_MAX;
      for (vtkIdType i = 0; i < rho->GetNumberOfTuples(); ++i)
      {
        low = std::min(low, rho->GetTuple1(i));
        high = std::max(high, rho->GetTuple1(i));
      }
      EXPECT_EQ(rho->GetRange()[0], low) << c.What;
      EXPECT_EQ(rho->GetRange()[1], high) << c.What;
      EXPECT_EQ(rho->GetFiniteRange()[0], low) << c.What;
      EXPECT_EQ(rho->GetFiniteRange()[1], high) << c.What;
    }
    // A chain's knob reuses the set-up: port 1 keeps the same array (stored once).
    const void* memory = rho->GetVoidPointer(0);
    sampler->SetSeed(sampler->GetSeed() + 1);
    sampler->Update();
    EXPECT_EQ(field->GetPointData()->GetArray("Density")->GetVoidPointer(0), memory) << c.What;
    EXPECT_EQ(sampler->GetNumberOfSetUps(), 1) << c.What;
  }

  // An edit of the transfer function writes the same floats again (nobody else holds them):
  // the cached range is the new function's, not the old one's.
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->CopyStructure(base);
    image->GetPointData()->SetScalars(floats);
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(ramp);
    sampler->SetNumberOfPoints(2000);
    Sample(image, sampler);
    vtkNew<vtkPiecewiseFunction> half;
    half->AddPoint(0.3, 0.0);
    half->AddPoint(1.0, 0.5);
    sampler->SetTransferFunction(half);
    sampler->Update();
    vtkDataArray* rho = vtkImageData::SafeDownCast(sampler->GetOutputDataObject(1))
                          ->GetPointData()
                          ->GetArray("Density");
    double high = 0.0;
    for (vtkIdType i = 0; i < rho->GetNumberOfTuples(); ++i)
    {
      high = std::max(high, rho->GetTuple1(i));
    }
    EXPECT_EQ(rho->GetRange()[1], high);
    EXPECT_NEAR(high, half->GetValue(floats->GetRange()[1]), 1e-6);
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
/// Port 0's coordinates (per component), Density and scalar carry their ranges in VTK's
/// cache, equal to the values' own; the norm range and the bounds are VTK's on a copy.
void ExpectCachedRangesExact(vtkPolyData* out, const std::string& what)
{
  vtkDataArray* arrays[3] = { out->GetPoints()->GetData(),
    out->GetPointData()->GetArray("Density"),
    out->GetPointData()->GetArray("f") };
  for (vtkDataArray* a : arrays)
  {
    ASSERT_NE(a, nullptr) << what;
    ASSERT_TRUE(a->GetInformation()->Has(vtkDataArray::PER_COMPONENT())) << a->GetName();
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      double low = VTK_DOUBLE_MAX, high = -VTK_DOUBLE_MAX;
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      {
        low = std::min(low, a->GetComponent(i, c));
        high = std::max(high, a->GetComponent(i, c));
      }
      EXPECT_EQ(a->GetRange(c)[0], low) << a->GetName() << " " << c << ", " << what;
      EXPECT_EQ(a->GetRange(c)[1], high) << a->GetName() << " " << c << ", " << what;
      EXPECT_EQ(a->GetFiniteRange(c)[0], low) << a->GetName() << " " << c << ", " << what;
      EXPECT_EQ(a->GetFiniteRange(c)[1], high) << a->GetName() << " " << c << ", " << what;
    }
  }
  // The coordinates' norm range, as VTK computes it on a copy that has no cache.
  vtkSmartPointer<vtkDataArray> copy = vtk::TakeSmartPointer(arrays[0]->NewInstance());
  copy->DeepCopy(arrays[0]);
  copy->GetInformation()->Clear();
  copy->Modified();
  EXPECT_EQ(arrays[0]->GetRange(-1)[0], copy->GetRange(-1)[0]) << what;
  EXPECT_EQ(arrays[0]->GetRange(-1)[1], copy->GetRange(-1)[1]) << what;
  EXPECT_EQ(arrays[0]->GetFiniteRange(-1)[1], copy->GetFiniteRange(-1)[1]) << what;
  // The points' bounds (known from the same extremes: no pass of vtkPoints' own) are those
  // a plain vtkPoints computes on a copy, bit for bit.
  vtkNew<vtkPoints> plain;
  plain->SetData(copy);
  double bounds[6], expected[6];
  out->GetBounds(bounds);
  plain->GetBounds(expected);
  for (int k = 0; k < 6; ++k)
  {
    EXPECT_EQ(bounds[k], expected[k]) << "bound " << k << ", " << what;
  }
  EXPECT_TRUE(out->GetPoints()->IsA("vtkPoints"));
}
} // namespace

// The ranges and bounds are exact for each method (the independent draws, the chains and
// Automatic's choice) and for a composite input whose leaves share the arrays; also after a
// new Seed writes the kept arrays again.
TEST(MetropolisPointSampler, PortZeroRangesAreCachedAndExact)
{
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { -2, 1, 0.5 }, spacing[3] = { 0.5, 1, 0.25 };
  auto image = testdata::MakeImage(
    dims, origin, spacing, [](double x, double y, double z) { return 0.4 + 0.05 * (x + y - z); });
  for (const int method : { vtkMetropolisPointSampler::AUTOMATIC,
         vtkMetropolisPointSampler::INDEPENDENT,
         vtkMetropolisPointSampler::METROPOLIS })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetTransferFunction(Ramp());
    sampler->SetNumberOfPoints(5000);
    sampler->SetSamplingMethod(method);
    Sample(image, sampler);
    for (int round = 0; round < 2; ++round)
    {
      ExpectCachedRangesExact(sampler->GetOutput(),
        "method " + std::to_string(method) + ", round " + std::to_string(round));
      sampler->SetSeed(sampler->GetSeed() + 1); // the kept arrays written again
      sampler->Update();
    }
  }
  // Two leaves drawn independently into one cloud (the leaves' points share the arrays).
  const double shifted[3] = { 3, -1, 2 };
  auto second = testdata::MakeImage(
    dims, shifted, spacing, [](double x, double y, double z) { return 0.3 + 0.02 * (x - y + z); });
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, image);
  blocks->SetBlock(1, second);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(blocks);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetTransferFunction(Ramp());
  sampler->SetNumberOfPoints(6000);
  sampler->SetSamplingMethodToIndependent();
  sampler->Update();
  ASSERT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 6000);
  ExpectCachedRangesExact(sampler->GetOutput(), "two leaves");
}

TEST(MetropolisPointSampler, PortZeroBoundsFollowMovedPoints)
{
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { -2, 1, 0.5 }, spacing[3] = { 0.5, 1, 0.25 };
  auto image = testdata::MakeImage(
    dims, origin, spacing, [](double x, double y, double z) { return 0.4 + 0.05 * (x + y - z); });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(Ramp());
  sampler->SetNumberOfPoints(5000);
  Sample(image, sampler);
  // A point moved after the execution: the bounds follow it (known bounds are dropped once
  // the points are modified), through the points and through the data set.
  vtkPolyData* out = sampler->GetOutput();
  vtkSmartPointer<vtkPolyData> moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(out);
  double before[6];
  out->GetPoints()->GetBounds(before);
  const double far = static_cast<float>(before[1] + 7.0), low = static_cast<float>(before[2] - 1.0);
  out->GetPoints()->SetPoint(3, far, low, before[5]); // float coordinates: exact
  out->GetPoints()->Modified();
  double after[6];
  out->GetPoints()->GetBounds(after);
  EXPECT_EQ(after[1], far);
  EXPECT_EQ(after[2], low);
  out->GetBounds(after);
  EXPECT_EQ(after[1], far);
  // A deep copy (a points object of the same class) computes its own bounds.
  double copied[6];
  moved->GetBounds(copied);
  for (int k = 0; k < 6; ++k)
  {
    EXPECT_EQ(copied[k], before[k]) << "bound " << k;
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
