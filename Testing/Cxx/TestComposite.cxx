// Specifications of composite inputs: a vtkMultiBlockDataSet, partitioned collection or
// AMR is one volume. One budget is shared over the leaves by mass (the rule MPI ranks use,
// metropolis::ShareByMass), cells hidden by a finer AMR level carry no density, and the
// accumulator reduces over leaves exactly as it reduces over ranks.
#include "PointShare.h"
#include "SamplerTestData.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkAMRBox.h>
#include <vtkAMRUtilities.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCompositeDataPipeline.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExtractVOI.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkGroupDataSetsFilter.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNonOverlappingAMR.h>
#include <vtkOverlappingAMR.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRTAnalyticSource.h>
#include <vtkTable.h>
#include <vtkTrivialProducer.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUniformGrid.h>
#include <vtkUnsignedIntArray.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <set>

namespace
{

using testdata::ErrorCatcher;

constexpr double ZLimit = 4.5; // the suite's threshold: two-sided 6.8e-6 per group

// The pipeline ParaView uses: composite inputs reach filters that accept them whole.
struct CompositeExecutive
{
  CompositeExecutive()
  {
    vtkNew<vtkCompositeDataPipeline> prototype;
    vtkAlgorithm::SetDefaultExecutivePrototype(prototype);
  }
  ~CompositeExecutive() { vtkAlgorithm::SetDefaultExecutivePrototype(nullptr); }
};

// rho = f, between 0.25 and 1.75 on each block below.
double Ramp(double x, double y, double z)
{
  return 0.25 + 0.5 * std::fabs(std::sin(0.7 * x + 0.3 * y)) + 0.1 * z * z;
}

vtkSmartPointer<vtkImageData> Block(const double origin[3], int cells, double spacing)
{
  const int dims[3] = { cells + 1, cells + 1, cells + 1 };
  const double h[3] = { spacing, spacing, spacing };
  return testdata::MakeImage(dims, origin, h, Ramp);
}

double Sum(const std::vector<double>& v)
{
  return std::accumulate(v.begin(), v.end(), 0.0);
}

std::vector<double> PointMasses(vtkDataSet* data)
{
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  return testdata::ExactCellMasses(
    data, [f](vtkIdType i) { return f->GetComponent(i, 0); }, false);
}

double Field(vtkDataObject* data, const char* name, int i = 0)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > i ? a->GetComponent(i, 0) : std::nan("");
}

// The sampler on any data object through a trivial producer (composite executive).
struct SamplerRun
{
  vtkNew<vtkTrivialProducer> Producer;
  vtkNew<vtkMetropolisPointSampler> Sampler;
  ErrorCatcher Catcher{ Sampler };

  explicit SamplerRun(vtkDataObject* input, vtkIdType points, const char* array = "f")
  {
    this->Producer->SetOutput(input);
    this->Sampler->SetInputConnection(this->Producer->GetOutputPort());
    this->Sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, array);
    this->Sampler->SetTransferFunction(testdata::IdentityFunction());
    this->Sampler->SetNumberOfPoints(points);
    this->Sampler->SetNumberOfChains(16);
    this->Sampler->SetSeed(7);
    this->Sampler->Update();
  }
  vtkPolyData* Points() { return vtkPolyData::SafeDownCast(this->Sampler->GetOutputDataObject(0)); }
};

// The points that came from one leaf (contiguous, in chain order), with their Density.
vtkSmartPointer<vtkPolyData> LeafPoints(vtkPolyData* all, unsigned int flat)
{
  auto* index = vtkUnsignedIntArray::SafeDownCast(all->GetPointData()->GetArray("CompositeIndex"));
  vtkDataArray* rho = all->GetPointData()->GetArray("Density");
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> density;
  density->SetName("Density");
  for (vtkIdType i = 0; i < all->GetNumberOfPoints(); ++i)
  {
    if (index->GetValue(i) == flat)
    {
      points->InsertNextPoint(all->GetPoint(i));
      density->InsertNextValue(rho->GetComponent(i, 0));
    }
  }
  auto leaf = vtkSmartPointer<vtkPolyData>::New();
  leaf->SetPoints(points);
  leaf->GetPointData()->AddArray(density);
  return leaf;
}

std::map<unsigned int, vtkIdType> CountsPerLeaf(vtkPolyData* points)
{
  std::map<unsigned int, vtkIdType> counts;
  auto* index =
    vtkUnsignedIntArray::SafeDownCast(points->GetPointData()->GetArray("CompositeIndex"));
  EXPECT_NE(index, nullptr);
  for (vtkIdType i = 0; index && i < index->GetNumberOfTuples(); ++i)
  {
    ++counts[index->GetValue(i)];
  }
  return counts;
}

} // namespace

TEST(PointShare, LargestRemainderSumsToTheBudgetWithinOnePointOfTheExactShare)
{
  const std::vector<double> masses = { 1.0, 2.0, 3.0, 0.5, 7.25 };
  for (std::uint64_t n : { 0ULL, 1ULL, 2ULL, 7ULL, 1000ULL, 999999937ULL })
  {
    const std::vector<std::uint64_t> counts = metropolis::ShareByMass(masses, n);
    ASSERT_EQ(counts.size(), masses.size());
    EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), std::uint64_t(0)), n);
    for (std::size_t i = 0; i < masses.size(); ++i)
    {
      const double exact = static_cast<double>(n) * masses[i] / Sum(masses);
      EXPECT_LT(std::fabs(static_cast<double>(counts[i]) - exact), 1.0) << n << " " << i;
    }
  }
  // 10 points over three equal masses: 3.33 each; the leftover point to the first.
  EXPECT_EQ(
    metropolis::ShareByMass({ 1.0, 1.0, 1.0 }, 10), (std::vector<std::uint64_t>{ 4, 3, 3 }));
  // The largest fraction wins: 0.6 of 1 point beats 0.4.
  EXPECT_EQ(metropolis::ShareByMass({ 0.4, 0.6 }, 1), (std::vector<std::uint64_t>{ 0, 1 }));
}

TEST(PointShare, MassesThatAreNotPositiveAndFiniteGetNoPoints)
{
  EXPECT_EQ(metropolis::ShareByMass({ 0.0, -1.0, std::nan(""), INFINITY, 2.0 }, 5),
    (std::vector<std::uint64_t>{ 0, 0, 0, 0, 5 }));
  EXPECT_EQ(metropolis::ShareByMass({ 0.0, 0.0 }, 5), (std::vector<std::uint64_t>{ 0, 0 }));
  EXPECT_EQ(metropolis::ShareByMass({}, 5), (std::vector<std::uint64_t>{}));
  // A leaf whose exact share is 1e-9 of a point still gets none.
  EXPECT_EQ(metropolis::ShareByMass({ 1.0, 1e-12 }, 1000), (std::vector<std::uint64_t>{ 1000, 0 }));
}

TEST(PointShare, SeedsArePerPartAndDeterministic)
{
  EXPECT_EQ(metropolis::PartSeed(7, 3), metropolis::PartSeed(7, 3));
  EXPECT_NE(metropolis::PartSeed(7, 3), metropolis::PartSeed(7, 4));
  EXPECT_NE(metropolis::PartSeed(7, 3), metropolis::PartSeed(8, 3));
}

TEST(CompositeSampler, OneBudgetSharedOverTheBlocksByMass)
{
  CompositeExecutive executive;
  // Three disjoint blocks whose masses differ (about 1 : 8 : 3.4): a per-block budget, or
  // N / blocks each, is far from the share.
  const double o0[3] = { 0, 0, 0 }, o1[3] = { 3, 0, 0 }, o2[3] = { 0, 3, 0 };
  vtkSmartPointer<vtkImageData> blocks[3] = {
    Block(o0, 8, 0.125), Block(o1, 8, 0.25), Block(o2, 6, 0.25)
  };
  vtkNew<vtkMultiBlockDataSet> input;
  for (int b = 0; b < 3; ++b)
  {
    input->SetBlock(b, blocks[b]);
  }
  const vtkMTimeType inputTime = input->GetMTime();
  std::vector<double> masses;
  for (auto& block : blocks)
  {
    masses.push_back(Sum(PointMasses(block)));
  }
  const vtkIdType n = 300000;
  SamplerRun run(input, n);
  ASSERT_EQ(run.Catcher.Errors, 0) << run.Catcher.Messages;
  EXPECT_EQ(run.Catcher.Warnings, 0) << run.Catcher.Messages;
  vtkPolyData* points = run.Points();
  ASSERT_EQ(points->GetNumberOfPoints(), n);
  EXPECT_EQ(points->GetNumberOfVerts(), n);
  EXPECT_NEAR(Field(points, "TotalMass"), Sum(masses), 1e-12 * Sum(masses));
  EXPECT_EQ(input->GetMTime(), inputTime);

  // Flat indices 1, 2, 3 (0 is the root). The share is deterministic: within one point of
  // N m_b / M (a sampler running each block with its own budget gives 3N points; one with
  // N/3 each misses block 1 by 0.1 N).
  const std::map<unsigned int, vtkIdType> counts = CountsPerLeaf(points);
  ASSERT_EQ(counts.size(), 3u);
  for (int b = 0; b < 3; ++b)
  {
    const double exact = static_cast<double>(n) * masses[b] / Sum(masses);
    EXPECT_LE(std::fabs(static_cast<double>(counts.at(b + 1)) - exact), 1.0) << b;
    EXPECT_NEAR(Field(points, "LeafMass", b), masses[b], 1e-12 * masses[b]);
    EXPECT_EQ(Field(points, "LeafNumberOfPoints", b), counts.at(b + 1));
  }
  // Automatic (the default) chooses per leaf; each leaf's method is named, and the whole's
  // is that method when they agree, else "Mixed".
  vtkAbstractArray* methods = points->GetFieldData()->GetAbstractArray("LeafSamplingMethod");
  vtkAbstractArray* whole = points->GetFieldData()->GetAbstractArray("SamplingMethod");
  ASSERT_NE(methods, nullptr);
  ASSERT_NE(whole, nullptr);
  ASSERT_EQ(methods->GetNumberOfTuples(), 3);
  std::set<std::string> used;
  for (int b = 0; b < 3; ++b)
  {
    const std::string m = methods->GetVariantValue(b).ToString();
    EXPECT_TRUE(m == "Metropolis" || m == "Independent") << m;
    used.insert(m);
  }
  EXPECT_EQ(whole->GetVariantValue(0).ToString(), used.size() == 1 ? *used.begin() : "Mixed");

  // Within each block the points follow its density (histogram over 4^3 groups of cells,
  // z-scores with the chains' measured tau).
  for (int b = 0; b < 3; ++b)
  {
    vtkSmartPointer<vtkPolyData> leaf = LeafPoints(points, b + 1);
    const testdata::DistributionCheck check = testdata::CheckDistribution(
      leaf, 16, blocks[b], PointMasses(blocks[b]), testdata::SpatialGroups(blocks[b], 4, 4, 4), 64);
    EXPECT_LT(check.MaxAbsZ, ZLimit) << "block " << b << "\n" << check.Report();
  }

  // Port 1: the same structure, each block with rho at its points (Density), whose mean
  // over a cell's corners is the cell's mass / volume.
  auto* field = vtkMultiBlockDataSet::SafeDownCast(run.Sampler->GetOutputDataObject(1));
  ASSERT_NE(field, nullptr);
  ASSERT_EQ(field->GetNumberOfBlocks(), 3u);
  for (int b = 0; b < 3; ++b)
  {
    auto* leaf = vtkImageData::SafeDownCast(field->GetBlock(b));
    ASSERT_NE(leaf, nullptr);
    EXPECT_EQ(leaf->GetCellData()->GetArray("Density"), nullptr);
    vtkDataArray* rho = leaf->GetPointData()->GetArray("Density");
    ASSERT_NE(rho, nullptr);
    ASSERT_EQ(rho->GetNumberOfTuples(), leaf->GetNumberOfPoints());
    const std::vector<double> exact = PointMasses(blocks[b]);
    const double volume = std::pow(leaf->GetSpacing()[0], 3);
    vtkNew<vtkIdList> corners;
    for (vtkIdType c = 0; c < leaf->GetNumberOfCells(); c += 37)
    {
      leaf->GetCellPoints(c, corners);
      double mean = 0.0;
      for (vtkIdType k = 0; k < corners->GetNumberOfIds(); ++k)
      {
        mean += rho->GetComponent(corners->GetId(k), 0) / corners->GetNumberOfIds();
      }
      EXPECT_NEAR(mean, exact[c] / volume, 1e-6 * exact[c] / volume);
    }
  }
  EXPECT_NEAR(Field(field, "TotalMass"), Sum(masses), 1e-12 * Sum(masses));
}

TEST(CompositeSampler, NestedBlocksWithEmptyNullAndUnusableLeaves)
{
  CompositeExecutive executive;
  const double o0[3] = { 0, 0, 0 }, o1[3] = { 5, 0, 0 };
  vtkSmartPointer<vtkImageData> good = Block(o0, 6, 0.2);
  vtkSmartPointer<vtkImageData> other = Block(o1, 6, 0.2);
  vtkSmartPointer<vtkImageData> noArray = Block(o1, 4, 0.2);
  noArray->GetPointData()->GetArray("f")->SetName("g");
  vtkNew<vtkMultiBlockDataSet> inner;
  inner->SetBlock(0, nullptr);
  inner->SetBlock(1, vtkSmartPointer<vtkUnstructuredGrid>::New()); // no cells
  inner->SetBlock(2, noArray);
  inner->SetBlock(3, other);
  vtkNew<vtkPolyData> surface; // no 3-D cells
  surface->SetPoints(vtkSmartPointer<vtkPoints>::New());
  vtkNew<vtkMultiBlockDataSet> input;
  input->SetBlock(0, good);
  input->SetBlock(1, inner);
  input->SetBlock(2, vtkSmartPointer<vtkMultiBlockDataSet>::New()); // empty
  input->SetBlock(3, surface);
  const double mGood = Sum(PointMasses(good));
  const double mOther = Sum(PointMasses(other));
  SamplerRun run(input, 50000);
  ASSERT_EQ(run.Catcher.Errors, 0) << run.Catcher.Messages;
  // One warning naming the skipped leaves (the array-less image); empty leaves are silent.
  EXPECT_EQ(run.Catcher.Warnings, 1) << run.Catcher.Messages;
  EXPECT_NE(run.Catcher.Messages.find("no scalar array"), std::string::npos);
  vtkPolyData* points = run.Points();
  ASSERT_EQ(points->GetNumberOfPoints(), 50000);
  EXPECT_NEAR(Field(points, "TotalMass"), mGood + mOther, 1e-12 * (mGood + mOther));
  const std::map<unsigned int, vtkIdType> counts = CountsPerLeaf(points);
  ASSERT_EQ(counts.size(), 2u);
  // Flat indices: root 0, good 1, inner 2, its children 3..6 (other is 6).
  EXPECT_LE(std::fabs(counts.at(1) - 50000.0 * mGood / (mGood + mOther)), 1.0);
  EXPECT_LE(std::fabs(counts.at(6) - 50000.0 * mOther / (mGood + mOther)), 1.0);
  // Port 1 keeps the structure: the skipped image is there with Density 0.
  auto* field = vtkMultiBlockDataSet::SafeDownCast(run.Sampler->GetOutputDataObject(1));
  ASSERT_NE(field, nullptr);
  auto* fieldInner = vtkMultiBlockDataSet::SafeDownCast(field->GetBlock(1));
  ASSERT_NE(fieldInner, nullptr);
  ASSERT_EQ(fieldInner->GetNumberOfBlocks(), 4u);
  EXPECT_EQ(fieldInner->GetBlock(0), nullptr);
  auto* skipped = vtkDataSet::SafeDownCast(fieldInner->GetBlock(2));
  ASSERT_NE(skipped, nullptr);
  vtkDataArray* zero = skipped->GetPointData()->GetArray("Density");
  ASSERT_NE(zero, nullptr);
  EXPECT_EQ(zero->GetNumberOfTuples(), skipped->GetNumberOfPoints());
  EXPECT_EQ(zero->GetRange()[1], 0.0);
  // The user's blocks are untouched.
  EXPECT_EQ(good->GetCellData()->GetArray("Density"), nullptr);
  EXPECT_EQ(good->GetPointData()->GetArray("Density"), nullptr);
  EXPECT_EQ(noArray->GetCellData()->GetNumberOfArrays(), 0);
}

TEST(CompositeSampler, ACompositeWithoutAVolumeIsAClearError)
{
  CompositeExecutive executive;
  vtkNew<vtkMultiBlockDataSet> input;
  vtkNew<vtkPolyData> surface;
  input->SetBlock(0, surface);
  input->SetBlock(1, vtkSmartPointer<vtkTable>::New());
  input->SetBlock(2, nullptr);
  SamplerRun run(input, 1000);
  EXPECT_GE(run.Catcher.Errors, 1);
  EXPECT_NE(run.Catcher.Messages.find("holds no volume"), std::string::npos)
    << run.Catcher.Messages;
  EXPECT_EQ(run.Points()->GetNumberOfPoints(), 0);
  vtkNew<vtkMultiBlockDataSet> empty;
  SamplerRun none(empty, 1000);
  EXPECT_GE(none.Catcher.Errors, 1);
  EXPECT_EQ(none.Points()->GetNumberOfPoints(), 0);
}

TEST(CompositeSampler, PartitionedCollectionIsTheVolumeItPartitions)
{
  CompositeExecutive executive;
  // One image split into four partitions along x (shared faces), in two partitioned sets.
  const double origin[3] = { 0, 0, 0 };
  vtkSmartPointer<vtkImageData> whole = Block(origin, 8, 0.25);
  vtkNew<vtkPartitionedDataSetCollection> input;
  for (int set = 0; set < 2; ++set)
  {
    vtkNew<vtkPartitionedDataSet> partitions;
    for (int part = 0; part < 2; ++part)
    {
      const int x0 = 2 * (2 * set + part);
      vtkNew<vtkExtractVOI> voi;
      voi->SetInputData(whole);
      voi->SetVOI(x0, x0 + 2, 0, 8, 0, 8);
      voi->Update();
      partitions->SetPartition(part, voi->GetOutput());
    }
    input->SetPartitionedDataSet(set, partitions);
  }
  const double mass = Sum(PointMasses(whole));
  SamplerRun run(input, 100000);
  ASSERT_EQ(run.Catcher.Errors, 0) << run.Catcher.Messages;
  vtkPolyData* points = run.Points();
  ASSERT_EQ(points->GetNumberOfPoints(), 100000);
  EXPECT_NEAR(Field(points, "TotalMass"), mass, 1e-12 * mass);
  EXPECT_EQ(CountsPerLeaf(points).size(), 4u);
  // The cloud as a whole follows the whole image's density (the points are in leaf order,
  // each leaf in chain order: 4 leaves x 16 chains).
  const testdata::DistributionCheck check = testdata::CheckDistribution(
    points, 64, whole, PointMasses(whole), testdata::SpatialGroups(whole, 4, 4, 4), 64);
  EXPECT_LT(check.MaxAbsZ, ZLimit) << check.Report();
  EXPECT_NE(
    vtkPartitionedDataSetCollection::SafeDownCast(run.Sampler->GetOutputDataObject(1)), nullptr);
}

namespace
{

// Two levels over [0,1]^3: level 0 one 8^3 grid (h 1/8), level 1 one 8^3 grid (h 1/16)
// refining [0, 1/2]^3. rho = f = 1 + x (trilinear exactly), so the exact mass of the
// region is 3/2; counting the refined region twice would give 3/2 + 5/32.
vtkSmartPointer<vtkOverlappingAMR> TwoLevelAmr()
{
  return testdata::MakeTwoLevelAmr([](double x, double, double) { return 1.0 + x; });
}

} // namespace

TEST(CompositeSampler, OverlappingAmrCountsEachRegionOnce)
{
  CompositeExecutive executive;
  vtkSmartPointer<vtkOverlappingAMR> amr = TwoLevelAmr();
  ASSERT_NE(amr->GetDataSet(0, 0)->GetCellGhostArray(), nullptr) << "BlankCells hid nothing";
  const vtkIdType n = 200000;
  SamplerRun run(amr, n);
  ASSERT_EQ(run.Catcher.Errors, 0) << run.Catcher.Messages;
  vtkPolyData* points = run.Points();
  ASSERT_EQ(points->GetNumberOfPoints(), n);
  EXPECT_NEAR(Field(points, "TotalMass"), 1.5, 1e-12);
  // The refined octant holds 5/32 of 3/2: its points come from level 1 only, in the share.
  const std::map<unsigned int, vtkIdType> counts = CountsPerLeaf(points);
  ASSERT_EQ(counts.size(), 2u);
  const double fine = static_cast<double>(n) * (5.0 / 32.0) / 1.5;
  vtkIdType inOctantFromCoarse = 0;
  auto* index =
    vtkUnsignedIntArray::SafeDownCast(points->GetPointData()->GetArray("CompositeIndex"));
  const unsigned int coarse = index->GetValue(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double* x = points->GetPoint(i);
    if (index->GetValue(i) == coarse && x[0] < 0.5 - 1e-9 && x[1] < 0.5 - 1e-9 && x[2] < 0.5 - 1e-9)
    {
      ++inOctantFromCoarse;
    }
  }
  EXPECT_EQ(inOctantFromCoarse, 0);
  vtkIdType fromFine = 0;
  for (const auto& c : counts)
  {
    fromFine = c.first == coarse ? fromFine : c.second;
  }
  EXPECT_LE(std::fabs(static_cast<double>(fromFine) - fine), 1.0);
  EXPECT_NE(vtkOverlappingAMR::SafeDownCast(run.Sampler->GetOutputDataObject(1)), nullptr);
}

TEST(CompositeSampler, NonOverlappingAmrAddsItsBlocks)
{
  CompositeExecutive executive;
  auto amr = vtkSmartPointer<vtkNonOverlappingAMR>::New();
  const int blocks[2] = { 1, 1 };
  amr->Initialize(2, blocks);
  const double o0[3] = { 0, 0, 0 }, o1[3] = { 1, 0, 0 };
  vtkSmartPointer<vtkImageData> a = Block(o0, 4, 0.25), b = Block(o1, 8, 0.125);
  auto ua = vtkSmartPointer<vtkUniformGrid>::New(), ub = vtkSmartPointer<vtkUniformGrid>::New();
  ua->ShallowCopy(a);
  ub->ShallowCopy(b);
  amr->SetDataSet(0, 0, ua);
  amr->SetDataSet(1, 0, ub);
  const double mass = Sum(PointMasses(a)) + Sum(PointMasses(b));
  SamplerRun run(amr, 20000);
  ASSERT_EQ(run.Catcher.Errors, 0) << run.Catcher.Messages;
  EXPECT_EQ(run.Points()->GetNumberOfPoints(), 20000);
  EXPECT_NEAR(Field(run.Points(), "TotalMass"), mass, 1e-12 * mass);
}

namespace
{

// The accumulator on `points` (and `source`), one model; returns a copy of its image.
vtkSmartPointer<vtkImageData> Accumulate(vtkDataObject* points,
  vtkDataObject* source,
  int model,
  int passes = 1,
  vtkAlgorithm* sampler = nullptr)
{
  vtkNew<vtkTrivialProducer> p, s;
  vtkNew<vtkParticleImageAccumulator> accumulator;
  if (sampler)
  {
    accumulator->SetInputConnection(0, sampler->GetOutputPort(0));
    accumulator->SetInputConnection(1, sampler->GetOutputPort(1));
  }
  else
  {
    p->SetOutput(points);
    accumulator->SetInputConnection(0, p->GetOutputPort());
    if (source)
    {
      s->SetOutput(source);
      accumulator->SetInputConnection(1, s->GetOutputPort());
    }
  }
  accumulator->SetRenderingModel(model);
  accumulator->SetAttenuationA(0.05);
  accumulator->SetResolution(24, 20);
  accumulator->SetViewDirection(0.3, -0.2, -1.0);
  accumulator->SetNumberOfPasses(passes);
  ErrorCatcher catcher(accumulator);
  accumulator->Update();
  EXPECT_EQ(catcher.Errors, 0) << catcher.Messages;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(accumulator->GetOutput());
  return image;
}

// The same point cloud cut into consecutive pieces: a multiblock of point sets.
vtkSmartPointer<vtkMultiBlockDataSet> Cut(vtkPolyData* all, int pieces)
{
  auto blocks = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  const vtkIdType n = all->GetNumberOfPoints();
  for (int k = 0; k < pieces; ++k)
  {
    const vtkIdType begin = n * k / pieces, end = n * (k + 1) / pieces;
    vtkNew<vtkPoints> points;
    points->SetDataType(all->GetPoints()->GetDataType());
    vtkNew<vtkDoubleArray> rho;
    rho->SetName("Density");
    for (vtkIdType i = begin; i < end; ++i)
    {
      points->InsertNextPoint(all->GetPoint(i));
      rho->InsertNextValue(all->GetPointData()->GetArray("Density")->GetComponent(i, 0));
    }
    vtkNew<vtkPolyData> piece;
    piece->SetPoints(points);
    piece->GetPointData()->AddArray(rho);
    piece->GetFieldData()->ShallowCopy(all->GetFieldData());
    blocks->SetBlock(k, piece);
  }
  blocks->SetBlock(pieces, nullptr);                                 // a null leaf
  blocks->SetBlock(pieces + 1, vtkSmartPointer<vtkPolyData>::New()); // an empty one
  return blocks;
}

void ExpectSameImage(vtkImageData* a, vtkImageData* b, const char* what)
{
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints()) << what;
  for (const char* name :
    { "Count", "DensitySum", "WeightSum", "WeightedDensitySum", "ZMax", "Estimate" })
  {
    vtkDataArray* x = a->GetPointData()->GetArray(name);
    vtkDataArray* y = b->GetPointData()->GetArray(name);
    ASSERT_EQ(x == nullptr, y == nullptr) << what << " " << name;
    for (vtkIdType i = 0; x && i < x->GetNumberOfTuples(); ++i)
    {
      const double u = x->GetComponent(i, 0), v = y->GetComponent(i, 0);
      ASSERT_NEAR(u, v, 1e-12 * std::max(1.0, std::fabs(u))) << what << " " << name << " " << i;
    }
  }
  EXPECT_EQ(Field(a, "NumberOfPoints"), Field(b, "NumberOfPoints")) << what;
  EXPECT_EQ(Field(a, "TotalMass"), Field(b, "TotalMass")) << what;
}

} // namespace

TEST(CompositeAccumulator, LeavesReduceExactlyAsOnePointSetAndOneGrid)
{
  CompositeExecutive executive;
  const double origin[3] = { 0, 0, 0 };
  const int dims[3] = { 13, 11, 15 };
  const double h[3] = { 1, 1, 1 };
  vtkSmartPointer<vtkImageData> grid = testdata::MakeImage(dims, origin, h, testdata::SlopingField);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(grid);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetTransferFunction(testdata::IdentityFunction());
  sampler->SetNumberOfPoints(60000);
  sampler->Update();
  vtkPolyData* cloud = sampler->GetOutput();
  auto* field = vtkImageData::SafeDownCast(sampler->GetOutputDataObject(1));
  // The grid cut in three slabs along z (shared faces): z_max is the largest over them.
  vtkNew<vtkMultiBlockDataSet> slabs;
  for (int k = 0; k < 3; ++k)
  {
    vtkNew<vtkExtractVOI> voi;
    voi->SetInputData(field);
    voi->SetVOI(0, 12, 0, 10, 5 * k - (k > 0 ? 1 : 0), std::min(14, 5 * k + 4));
    voi->Update();
    slabs->SetBlock(k, voi->GetOutput());
  }
  vtkSmartPointer<vtkMultiBlockDataSet> pieces = Cut(cloud, 3);
  for (int model : { vtkParticleImageAccumulator::XRAY,
         vtkParticleImageAccumulator::ILLUMINANT,
         vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT })
  {
    vtkSmartPointer<vtkImageData> one = Accumulate(cloud, field, model);
    ExpectSameImage(one, Accumulate(pieces, field, model), "cut points");
    ExpectSameImage(one, Accumulate(cloud, slabs, model), "slabs of the grid");
    ExpectSameImage(one, Accumulate(pieces, slabs, model), "both");
  }
}

TEST(CompositeAccumulator, ACompositeInputStreamsLikeOneDataSet)
{
  CompositeExecutive executive;
  const double o0[3] = { 0, 0, 0 };
  vtkNew<vtkMultiBlockDataSet> input;
  input->SetBlock(0, Block(o0, 8, 0.25));
  input->SetBlock(1,
    testdata::MakeTensorGrid(testdata::UniformCoordinates(6, 2.0, 2.5),
      testdata::UniformCoordinates(6, 2.0),
      testdata::UniformCoordinates(6, 2.0),
      Ramp));
  for (int model :
    { vtkParticleImageAccumulator::XRAY, vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT })
  {
    vtkImageData* images[2];
    vtkSmartPointer<vtkImageData> kept[2];
    for (int passes : { 1, 4 })
    {
      vtkNew<vtkTrivialProducer> producer;
      producer->SetOutput(input);
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetInputConnection(producer->GetOutputPort());
      sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
      sampler->SetTransferFunction(testdata::IdentityFunction());
      sampler->SetNumberOfPoints(40000);
      kept[passes == 1 ? 0 : 1] = Accumulate(nullptr, nullptr, model, passes, sampler);
      // Streamed: the set-up of every leaf is built once for all passes.
      // (the attenuated model's second sweep restarts at pass 0 on the same set-up).
      EXPECT_EQ(sampler->GetNumberOfSetUps(), 1) << passes;
    }
    images[0] = kept[0];
    images[1] = kept[1];
    const char* sums = model == vtkParticleImageAccumulator::XRAY ? "Count" : "WeightSum";
    vtkDataArray* c0 = images[0]->GetPointData()->GetArray(sums);
    vtkDataArray* c1 = images[1]->GetPointData()->GetArray(sums);
    ASSERT_NE(c0, nullptr);
    ASSERT_NE(c1, nullptr);
    for (vtkIdType i = 0; i < c0->GetNumberOfTuples(); ++i)
    {
      ASSERT_NEAR(c0->GetComponent(i, 0),
        c1->GetComponent(i, 0),
        1e-12 * std::max(1.0, c0->GetComponent(i, 0)))
        << i;
    }
    EXPECT_EQ(Field(images[0], "NumberOfPoints"), 40000);
  }
}

TEST(CompositeAccumulator, EmptyCompositesAndForeignLeavesAreErrors)
{
  CompositeExecutive executive;
  for (int c = 0; c < 3; ++c)
  {
    vtkNew<vtkMultiBlockDataSet> input;
    if (c == 1)
    {
      input->SetBlock(0, nullptr);
    }
    if (c == 2)
    {
      const double origin[3] = { 0, 0, 0 };
      input->SetBlock(0, Block(origin, 4, 0.25)); // image data is not a point set
    }
    vtkNew<vtkTrivialProducer> producer;
    producer->SetOutput(input);
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputConnection(producer->GetOutputPort());
    ErrorCatcher catcher(accumulator);
    accumulator->Update();
    EXPECT_GE(catcher.Errors, 1) << c;
  }
}

TEST(CompositeAccumulator, TheImageExtentNeverReachesStructuredLeavesUpstream)
{
  CompositeExecutive executive;
  // A group of two image sources below the sampler, the accumulator updated first (as a
  // user's pipeline does). The image's extent (0..7, 0..5, 0..0) lies inside the sources'
  // whole extents: passed upstream, each leaf would shrink to a flat slab.
  double masses[2];
  for (int accumulatorFirst = 0; accumulatorFirst < 2; ++accumulatorFirst)
  {
    vtkNew<vtkRTAnalyticSource> a, b;
    a->SetWholeExtent(-10, 10, -10, 10, -10, 10);
    b->SetWholeExtent(0, 12, 0, 12, 0, 12);
    b->SetCenter(6, 6, 6);
    vtkNew<vtkGroupDataSetsFilter> group; // ParaView's GroupDatasets
    group->SetOutputTypeToMultiBlockDataSet();
    group->AddInputConnection(a->GetOutputPort());
    group->AddInputConnection(b->GetOutputPort());
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetInputConnection(group->GetOutputPort());
    sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "RTData");
    sampler->SetNumberOfPoints(20000);
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputConnection(0, sampler->GetOutputPort(0));
    accumulator->SetInputConnection(1, sampler->GetOutputPort(1));
    accumulator->SetResolution(8, 6);
    ErrorCatcher samplerErrors(sampler);
    ErrorCatcher accumulatorErrors(accumulator);
    if (accumulatorFirst)
    {
      accumulator->Update();
    }
    else
    {
      sampler->Update();
      accumulator->Update();
    }
    EXPECT_EQ(samplerErrors.Errors + samplerErrors.Warnings, 0) << samplerErrors.Messages;
    EXPECT_EQ(accumulatorErrors.Errors, 0) << accumulatorErrors.Messages;
    masses[accumulatorFirst] = Field(sampler->GetOutput(), "TotalMass");
    EXPECT_EQ(CountsPerLeaf(sampler->GetOutput()).size(), 2u);
  }
  EXPECT_GT(masses[0], 0.0);
  EXPECT_EQ(masses[0], masses[1]);
}

TEST(CompositeSampler, ColoursAndPrecisionCoverEveryLeaf)
{
  CompositeExecutive executive;
  // A block at the origin and one far from it with fine cells: float cannot resolve a
  // thousandth of those cells there, so the whole cloud is double; every point has its
  // colour, mapped once for all leaves.
  const double near[3] = { 0, 0, 0 }, far[3] = { 1e5, 0, 0 };
  vtkNew<vtkMultiBlockDataSet> input;
  input->SetBlock(0, Block(near, 4, 0.1));
  input->SetBlock(1, Block(far, 40, 0.01));
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(input);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(producer->GetOutputPort());
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetTransferFunction(testdata::IdentityFunction());
  vtkNew<vtkColorTransferFunction> lut;
  lut->AddRGBPoint(0.25, 0, 0, 1);
  lut->AddRGBPoint(1.75, 1, 0, 0);
  sampler->SetColorTransferFunction(lut);
  sampler->SetNumberOfPoints(5000);
  sampler->Update();
  vtkPolyData* points = sampler->GetOutput();
  ASSERT_EQ(points->GetNumberOfPoints(), 5000);
  EXPECT_EQ(points->GetPoints()->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(CountsPerLeaf(points).size(), 2u);
  vtkDataArray* colors = points->GetPointData()->GetArray("Colors");
  vtkDataArray* scalars = points->GetPointData()->GetArray("f");
  ASSERT_NE(colors, nullptr);
  ASSERT_NE(scalars, nullptr);
  ASSERT_EQ(colors->GetNumberOfTuples(), 5000);
  for (vtkIdType i = 0; i < 5000; i += 97)
  {
    double rgb[3];
    lut->GetColor(scalars->GetComponent(i, 0), rgb);
    EXPECT_NEAR(colors->GetComponent(i, 0), 255.0 * rgb[0], 1.0) << i;
    EXPECT_NEAR(colors->GetComponent(i, 2), 255.0 * rgb[2], 1.0) << i;
  }
}
