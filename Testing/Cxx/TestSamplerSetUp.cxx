// Specifications of vtkMetropolisPointSampler's set-up (the density field, the tables, the
// locator), kept between executions: a touched colour map or a chain's knob re-runs only
// the chains and gives a fresh sampler's points; what the set-up stores follows the
// scalars' values; structured grids keep theirs across a pass-through's shallow copy.
#include "SamplerTestHelpers.h"

#include <vtkCellArray.h>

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

namespace
{
/// Whether the cells are one vertex per point, 0..n-1, in order.
bool IdentityVertices(vtkCellArray* verts, vtkIdType n)
{
  if (!verts || verts->GetNumberOfCells() != n || verts->GetNumberOfConnectivityIds() != n)
  {
    return false;
  }
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (verts->GetCellSize(c) != 1 || verts->GetConnectivityArray()->GetComponent(c, 0) != c)
    {
      return false;
    }
  }
  return true;
}
} // namespace

// The vertex cells (one a point, 0..n-1) never change for a number of points: a
// re-execution with as many points hands out the same cells again (no new pages, issue 28),
// an output held downstream keeps correct cells, and another number of points gets new ones.
TEST(MetropolisPointSampler, VertexCellsAreKeptWhileTheNumberOfPointsStays)
{
  const int dims[3] = { 9, 9, 9 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  vtkSmartPointer<vtkImageData> image = testdata::MakeImage(
    dims, origin, spacing, [](double x, double, double) { return 0.5 + x / 16; });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(image);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetNumberOfPoints(5000);
  sampler->Update();
  vtkCellArray* first = sampler->GetOutput()->GetVerts();
  ASSERT_TRUE(IdentityVertices(first, 5000));
  vtkNew<vtkPolyData> downstream; // as a downstream filter holds its input
  downstream->ShallowCopy(sampler->GetOutput());
  sampler->SetSeed(9);
  sampler->Update();
  EXPECT_EQ(sampler->GetOutput()->GetVerts(), first);
  EXPECT_TRUE(IdentityVertices(sampler->GetOutput()->GetVerts(), 5000));
  sampler->SetNumberOfPoints(6000);
  sampler->Update();
  EXPECT_TRUE(IdentityVertices(sampler->GetOutput()->GetVerts(), 6000));
  EXPECT_TRUE(IdentityVertices(downstream->GetVerts(), 5000));
  EXPECT_EQ(downstream->GetNumberOfPoints(), 5000);
  sampler->SetGenerateVertices(false);
  sampler->Update();
  EXPECT_EQ(sampler->GetOutput()->GetNumberOfVerts(), 0);
}
