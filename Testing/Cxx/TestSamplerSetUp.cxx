// Specifications of vtkMetropolisPointSampler's set-up (the density field, the tables, the
// locator), kept between executions: a touched colour map or a chain's knob re-runs only
// the chains and gives a fresh sampler's points; what the set-up stores follows the
// scalars' values; structured grids keep theirs across a pass-through's shallow copy.
#include "SamplerTestHelpers.h"

#include <vtkCellArray.h>
#include <vtkMultiBlockDataSet.h>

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

/// 9^3 unit voxels with f = 0.5 + x / 16.
vtkSmartPointer<vtkImageData> RampImage()
{
  const int dims[3] = { 9, 9, 9 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  return testdata::MakeImage(
    dims, origin, spacing, [](double x, double, double) { return 0.5 + x / 16; });
}

/// A sampler of `points` points of the point array "f" of data, not yet updated.
vtkSmartPointer<vtkMetropolisPointSampler> SamplerOf(vtkDataObject* data, vtkIdType points)
{
  auto sampler = vtkSmartPointer<vtkMetropolisPointSampler>::New();
  sampler->SetInputData(data);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetNumberOfPoints(points);
  return sampler;
}
} // namespace

// The vertex cells (one a point, 0..n-1) never change for a number of points: a
// re-execution with as many points hands out the same cells again (no new pages, issue 28),
// an output held downstream keeps correct cells, and another number of points gets new ones.
TEST(MetropolisPointSampler, VertexCellsAreKeptWhileTheNumberOfPointsStays)
{
  vtkSmartPointer<vtkMetropolisPointSampler> sampler = SamplerOf(RampImage(), 5000);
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

namespace
{
/// The output's coordinates, Density and scalar "f", copied.
std::vector<double> Values(vtkPolyData* out)
{
  std::vector<double> v;
  vtkDataArray* arrays[3] = { out->GetPoints()->GetData(),
    out->GetPointData()->GetArray("Density"),
    out->GetPointData()->GetArray("f") };
  for (vtkDataArray* a : arrays)
  {
    for (vtkIdType i = 0; a && i < a->GetNumberOfValues(); ++i)
    {
      v.push_back(a->GetComponent(i / a->GetNumberOfComponents(), i % a->GetNumberOfComponents()));
    }
  }
  return v;
}

/// A fresh sampler's output on `data` with `seed` (and `points`).
std::vector<double> FreshValues(vtkDataObject* data, std::uint64_t seed, vtkIdType points)
{
  vtkSmartPointer<vtkMetropolisPointSampler> fresh = SamplerOf(data, points);
  fresh->SetSeed(seed);
  fresh->Update();
  return Values(vtkPolyData::SafeDownCast(fresh->GetOutputDataObject(0)));
}
} // namespace

// Issue 28: a re-execution writes its points into the last output's arrays where nobody
// else holds them (no fresh pages), with exactly a fresh sampler's values and their cached
// ranges gone; an output, its points or an array that a downstream filter or a script
// still holds is left as it was, and the new output gets new arrays for what is held.
TEST(MetropolisPointSampler, OutputArraysAreWrittenAgainOnlyWhereNobodyHoldsThem)
{
  const int dims[3] = { 9, 9, 9 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  vtkSmartPointer<vtkImageData> image = RampImage();
  vtkSmartPointer<vtkMetropolisPointSampler> sampler = SamplerOf(image, 5000);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 0);
  double before[2];
  sampler->GetOutput()->GetPointData()->GetArray("Density")->GetRange(before); // cached
  vtkDataArray* density = sampler->GetOutput()->GetPointData()->GetArray("Density");

  // Nobody holds the output: all three arrays are written again.
  sampler->SetSeed(9);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 3);
  EXPECT_EQ(sampler->GetOutput()->GetPointData()->GetArray("Density"), density);
  const std::vector<double> nine = FreshValues(image, 9, 5000);
  EXPECT_TRUE(Values(sampler->GetOutput()) == nine);
  double after[2], expected[2] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MIN };
  density->GetRange(after);
  for (vtkIdType i = 0; i < 5000; ++i)
  {
    expected[0] = std::min(expected[0], nine[3 * 5000 + i]);
    expected[1] = std::max(expected[1], nine[3 * 5000 + i]);
  }
  EXPECT_EQ(after[0], expected[0]);
  EXPECT_EQ(after[1], expected[1]);
  EXPECT_TRUE(before[0] != after[0] || before[1] != after[1]); // the old range is gone

  // A downstream filter holds the output: it keeps seed 9's points; nothing is reused.
  vtkNew<vtkPolyData> downstream;
  downstream->ShallowCopy(sampler->GetOutput());
  sampler->SetSeed(10);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 3);
  EXPECT_TRUE(Values(downstream) == nine);
  EXPECT_TRUE(Values(sampler->GetOutput()) == FreshValues(image, 10, 5000));
  downstream->Initialize();

  // A script holds seed 10's Density alone: the coordinates and the scalar are reused.
  vtkSmartPointer<vtkDataArray> held = sampler->GetOutput()->GetPointData()->GetArray("Density");
  const std::vector<double> ten = FreshValues(image, 10, 5000);
  sampler->SetSeed(11);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 5);
  EXPECT_NE(sampler->GetOutput()->GetPointData()->GetArray("Density"), held.GetPointer());
  for (vtkIdType i = 0; i < 5000; ++i)
  {
    ASSERT_EQ(held->GetComponent(i, 0), ten[3 * 5000 + i]);
  }
  EXPECT_TRUE(Values(sampler->GetOutput()) == FreshValues(image, 11, 5000));

  // Another number of points, or double coordinates: new arrays of the new size or type.
  sampler->SetNumberOfPoints(6000);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 5);
  EXPECT_TRUE(Values(sampler->GetOutput()) == FreshValues(image, 11, 6000));
  sampler->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 7); // Density and the scalar
  EXPECT_EQ(sampler->GetOutput()->GetPoints()->GetDataType(), VTK_DOUBLE);

  // A composite input's one set of arrays is reused the same way.
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, image);
  vtkSmartPointer<vtkImageData> shifted = testdata::MakeImage(
    dims, origin, spacing, [](double, double y, double) { return 0.5 + y / 16; });
  blocks->SetBlock(1, shifted);
  vtkSmartPointer<vtkMetropolisPointSampler> composite = SamplerOf(blocks, 4000);
  composite->Update();
  composite->SetSeed(5);
  composite->Update();
  EXPECT_EQ(composite->GetNumberOfOutputArraysReused(), 3);
  EXPECT_TRUE(Values(vtkPolyData::SafeDownCast(composite->GetOutputDataObject(0))) ==
              FreshValues(blocks, 5, 4000));
}

namespace
{
/// The memory of port 0's coordinates, Density and scalar, sorted.
std::vector<void*> PointMemory(vtkPolyData* out)
{
  std::vector<void*> m = { out->GetPoints()->GetData()->GetVoidPointer(0),
    out->GetPointData()->GetArray("Density")->GetVoidPointer(0),
    out->GetPointData()->GetArray("f")->GetVoidPointer(0) };
  std::sort(m.begin(), m.end());
  return m;
}
} // namespace

// Issue 28: while a representation shows the last output, the next execution needs new
// arrays; when the representation takes that one and lets the old one go, the old arrays'
// memory goes to the execution after (RecycledMemory: no fresh pages for the kernel to
// zero), which writes exactly a fresh sampler's values into it. What is still held is never
// written, another size gets new memory, and arrays outlive a deleted sampler.
TEST(MetropolisPointSampler, ReleasedOutputsMemoryIsWrittenByTheNextExecution)
{
  constexpr vtkIdType n = 600000; // 4.8 MB of Density: pooled (RecycledMemory::PooledMinimum)
  vtkSmartPointer<vtkImageData> image = RampImage();
  vtkSmartPointer<vtkMetropolisPointSampler> sampler = SamplerOf(image, n);
  sampler->SetSeed(3);
  sampler->Update();
  vtkNew<vtkPolyData> shown; // as a representation holds what it shows
  shown->ShallowCopy(sampler->GetOutput());
  const std::vector<void*> third = PointMemory(sampler->GetOutput());
  const std::vector<double> three = Values(sampler->GetOutput());

  sampler->SetSeed(4);
  sampler->Update(); // seed 3's output is held: new arrays, and nothing was let go yet
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 0);
  EXPECT_EQ(sampler->GetNumberOfOutputArraysRecycled(), 0);
  EXPECT_TRUE(Values(shown) == three);
  const std::vector<double> four = Values(sampler->GetOutput());
  EXPECT_TRUE(four == FreshValues(image, 4, n));

  shown->ShallowCopy(sampler->GetOutput()); // seed 3's arrays let go: their memory waits
  sampler->SetSeed(5);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), 0);
  EXPECT_EQ(sampler->GetNumberOfOutputArraysRecycled(), 3);
  EXPECT_TRUE(PointMemory(sampler->GetOutput()) == third);
  EXPECT_TRUE(Values(sampler->GetOutput()) == FreshValues(image, 5, n));
  EXPECT_TRUE(Values(shown) == four); // still held: untouched

  // A larger size (24 and 16 MiB blocks against 8 and 6): new memory, none of the smaller
  // blocks that wait (they are freed).
  shown->ShallowCopy(sampler->GetOutput());
  sampler->SetNumberOfPoints(2000000);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfOutputArraysRecycled(), 3);
  const std::vector<double> larger = Values(sampler->GetOutput());
  EXPECT_TRUE(larger == FreshValues(image, 5, 2000000));

  // The sampler deleted while its output is shown: the arrays stay valid, and are freed
  // when let go (the pool is gone).
  shown->ShallowCopy(sampler->GetOutput());
  sampler = nullptr;
  EXPECT_TRUE(Values(shown) == larger);
  // A script may grow an array it holds: VTK moves it to memory of its own (the block goes
  // back through the free function) and keeps its values.
  vtkSmartPointer<vtkDataArray> density = shown->GetPointData()->GetArray("Density");
  const double last = density->GetComponent(2000000 - 1, 0);
  density->InsertNextTuple1(0.25);
  ASSERT_EQ(density->GetNumberOfTuples(), 2000001);
  EXPECT_EQ(density->GetComponent(2000000 - 1, 0), last);
  EXPECT_EQ(density->GetComponent(2000000, 0), 0.25);
  shown->Initialize();
}

namespace
{
/// Port 1's Density of a sampler, copied.
std::vector<double> PortOneDensity(vtkMetropolisPointSampler* sampler)
{
  std::vector<double> v;
  vtkDataSet* field = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1));
  vtkDataArray* a = field ? field->GetPointData()->GetArray("Density") : nullptr;
  a = a || !field ? a : field->GetCellData()->GetArray("Density"); // post-classified
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
  {
    v.push_back(a->GetComponent(i, 0));
  }
  return v;
}
} // namespace

// Issue 28: a set-up rebuilt after an edit of the transfer function writes its tables and
// port 1's Density floats into the replaced set-up's buffers (no fresh pages where the
// sizes did not grow), with exactly a fresh sampler's points and port 1, whether the edit
// widens or narrows the support; port 1's Density held downstream is left as it was.
// Pre-classified floats (read in place: port 1's floats are recycled too), doubles (double
// pairs), and post-classified floats drawn independently (the tables' bounds drive the
// draws there).
TEST(MetropolisPointSampler, ATransferFunctionEditWritesIntoTheReplacedSetUpsBuffers)
{
  const int dims[3] = { 17, 17, 17 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  struct Case
  {
    bool Floats, Post;
  };
  for (const Case c : { Case{ true, false }, Case{ false, false }, Case{ true, true } })
  {
    const bool floats = c.Floats;
    auto configure = [&](vtkMetropolisPointSampler* s)
    {
      if (c.Post)
      {
        s->SetClassificationToPost();
        s->SetSamplingMethodToIndependent();
      }
    };
    vtkSmartPointer<vtkImageData> image = testdata::MakeImage(dims,
      origin,
      spacing,
      [](double x, double y, double z) { return std::sin(x / 3) * std::cos(y / 4) + z / 32; });
    if (floats)
    {
      vtkNew<vtkFloatArray> f;
      f->DeepCopy(image->GetPointData()->GetArray("f"));
      f->SetName("f");
      image->GetPointData()->RemoveArray("f");
      image->GetPointData()->SetScalars(f);
    }
    auto funnel = [](vtkPiecewiseFunction* tf, double low)
    {
      tf->RemoveAllPoints();
      tf->AddPoint(-2.0, 0.0);
      tf->AddPoint(low, 0.0);
      tf->AddPoint(1.5, 1.0);
    };
    auto fresh = [&](double low, vtkIdType n)
    {
      vtkNew<vtkPiecewiseFunction> tf;
      funnel(tf, low);
      vtkSmartPointer<vtkMetropolisPointSampler> s = SamplerOf(image, n);
      s->SetTransferFunction(tf);
      configure(s);
      s->Update();
      return std::make_pair(
        Values(vtkPolyData::SafeDownCast(s->GetOutputDataObject(0))), PortOneDensity(s));
    };
    vtkNew<vtkPiecewiseFunction> tf;
    funnel(tf, 0.0);
    vtkSmartPointer<vtkMetropolisPointSampler> sampler = SamplerOf(image, 3000);
    sampler->SetTransferFunction(tf);
    configure(sampler);
    sampler->Update();
    vtkDataSet* field = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1));
    ASSERT_NE(field, nullptr);
    ASSERT_FALSE(PortOneDensity(sampler).empty());
    const vtkIdType reused = sampler->GetNumberOfOutputArraysReused();
    // Widen the support, then narrow it below the first: each a new set-up in the old
    // buffers, point for point a fresh sampler's.
    const double lows[3] = { -0.5, 0.4, 0.0 };
    vtkIdType expected = reused;
    // Each array's range, cached by VTK on the array, must follow its new values.
    auto cacheRange = [&]()
    {
      double r[2];
      vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1))
        ->GetPointData()
        ->GetArray("Density")
        ->GetRange(r);
      sampler->GetOutput()->GetPointData()->GetArray("Density")->GetRange(r);
    };
    auto checkRange = [&](vtkDataArray* a)
    {
      double r[2];
      a->GetRange(r);
      double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
      {
        lo = std::min(lo, a->GetComponent(i, 0));
        hi = std::max(hi, a->GetComponent(i, 0));
      }
      EXPECT_EQ(r[0], lo);
      EXPECT_EQ(r[1], hi);
    };
    auto portOne = [&]() // port 1's Density: on the points, or the cells when post-classified
    {
      vtkDataSet* data = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1));
      vtkDataArray* points = data->GetPointData()->GetArray("Density");
      return points ? points : data->GetCellData()->GetArray("Density");
    };
    for (int k = 0; k < 3; ++k)
    {
      vtkDataArray* before = portOne();
      ASSERT_NE(before, nullptr);
      const vtkMTimeType beforeTime = before->GetMTime();
      if (!c.Post)
      {
        cacheRange();
      }
      funnel(tf, lows[k]);
      sampler->Update();
      if (portOne() == before) // written again: modified, so that what reads it knows
      {
        EXPECT_GT(portOne()->GetMTime(), beforeTime) << floats << " " << k;
      }
      if (!c.Post)
      {
        checkRange(vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1))
                     ->GetPointData()
                     ->GetArray("Density"));
        checkRange(sampler->GetOutput()->GetPointData()->GetArray("Density"));
      }
      EXPECT_EQ(sampler->GetNumberOfSetUps(), k + 2);
      expected += 3 + (floats && !c.Post ? 1 : 0); // port 0's three; port 1's floats in place
      EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), expected) << floats << " " << k;
      const auto want = fresh(lows[k], 3000);
      EXPECT_TRUE(Values(sampler->GetOutput()) == want.first) << floats << " " << k;
      EXPECT_TRUE(PortOneDensity(sampler) == want.second) << floats << " " << k;
    }
    if (c.Post)
    {
      continue; // port 1's cell means are new arrays each time
    }
    double range[2];
    field = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1));
    field->GetPointData()->GetArray("Density")->GetRange(range);
    const std::vector<double> now = PortOneDensity(sampler);
    EXPECT_EQ(range[0], *std::min_element(now.begin(), now.end()));
    EXPECT_EQ(range[1], *std::max_element(now.begin(), now.end()));

    // Port 1's Density held (as a representation showing port 1 holds it): kept as it was,
    // the new set-up gets new floats.
    vtkSmartPointer<vtkDataArray> held = field->GetPointData()->GetArray("Density");
    funnel(tf, 0.7);
    sampler->Update();
    expected += 3;
    EXPECT_EQ(sampler->GetNumberOfOutputArraysReused(), expected) << floats;
    for (vtkIdType i = 0; i < held->GetNumberOfTuples(); ++i)
    {
      ASSERT_EQ(held->GetComponent(i, 0), now[static_cast<std::size_t>(i)]);
    }
    const auto want = fresh(0.7, 3000);
    EXPECT_TRUE(Values(sampler->GetOutput()) == want.first) << floats;
    EXPECT_TRUE(PortOneDensity(sampler) == want.second) << floats;
  }
}
