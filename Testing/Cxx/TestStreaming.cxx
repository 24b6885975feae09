// Specifications of streamed sampling (vtkParticleImageAccumulator::NumberOfPasses with
// vtkMetropolisPointSampler upstream): the image formed in K passes is the one-pass image
// (counts exactly, sums to rounding, z_max exactly) for every model, with and without the
// grid, on image data and tetrahedra, with colours; no pass holds more than its share of
// the points; the K passes of the sampler are the one-pass points, also when the passes
// are asked for out of order; after a streamed run other consumers get the whole output;
// a point set that is not the sampler's is refused.
#include "SamplerTestData.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"
#include "vtkTornadoSource.h"

#include <vtkCallbackCommand.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkIntArray.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

using testdata::ErrorCatcher;

namespace
{

// rho = max(0, g): the support ends inside the box, so z_max differs between columns and
// the edge columns need z_max from the points.
double G(double x, double y, double z)
{
  return testdata::SlopingField(x, y, z);
}

vtkSmartPointer<vtkPiecewiseFunction> Identity()
{
  return testdata::IdentityFunction();
}

vtkSmartPointer<vtkImageData> Scene()
{
  const int dims[3] = { 25, 21, 10 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  return testdata::MakeImage(dims, origin, spacing, G);
}

vtkSmartPointer<vtkUnstructuredGrid> SceneTetrahedra()
{
  return testdata::MakeTensorGrid(testdata::UniformCoordinates(12, 24),
    testdata::UniformCoordinates(10, 20),
    testdata::GradedCoordinates(6, 3.0, 9),
    G);
}

vtkSmartPointer<vtkColorTransferFunction> Ramp()
{
  auto ctf = vtkSmartPointer<vtkColorTransferFunction>::New();
  ctf->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
  ctf->AddRGBPoint(2.0, 1.0, 0.0, 0.0);
  return ctf;
}

struct Counter
{
  vtkNew<vtkCallbackCommand> Command;
  int Runs = 0;
  vtkIdType MostPoints = 0;
  vtkMetropolisPointSampler* Sampler;
  unsigned long Tag;
  ~Counter() { this->Sampler->RemoveObserver(this->Tag); }
  explicit Counter(vtkMetropolisPointSampler* sampler)
    : Sampler(sampler)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject* caller, unsigned long, void* self, void*)
      {
        auto* c = static_cast<Counter*>(self);
        ++c->Runs;
        auto* s = static_cast<vtkMetropolisPointSampler*>(caller);
        c->MostPoints = std::max(c->MostPoints, s->GetOutput()->GetNumberOfPoints());
      });
    this->Tag = sampler->AddObserver(vtkCommand::EndEvent, this->Command);
  }
};

struct Streamed
{
  vtkNew<vtkMetropolisPointSampler> Sampler;
  vtkNew<vtkParticleImageAccumulator> Accumulator;
  Streamed(vtkDataSet* data, int model, bool grid, bool colours, vtkIdType n, bool oblique = false)
  {
    this->Sampler->SetInputData(data);
    this->Sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
    this->Sampler->SetTransferFunction(Identity());
    if (colours)
    {
      this->Sampler->SetColorTransferFunction(Ramp());
    }
    this->Sampler->SetNumberOfPoints(n);
    this->Sampler->SetSeed(7);
    this->Accumulator->SetInputConnection(this->Sampler->GetOutputPort(0));
    if (grid)
    {
      this->Accumulator->SetSourceConnection(this->Sampler->GetOutputPort(1));
    }
    else
    {
      this->Accumulator->UseSamplerDensityFieldOff(); // z_max from the points
    }
    this->Accumulator->SetRenderingModel(model);
    this->Accumulator->SetAttenuationA(20.0);
    this->Accumulator->SetResolution(24, 20);
    if (oblique)
    {
      // The corners of the projected box: pixels whose centre line misses the data but
      // that hold points (their z_max comes from the points).
      this->Accumulator->SetViewDirection(1.0, 0.4, -1.0);
      this->Accumulator->SetViewUp(0.0, 0.0, 1.0);
    }
  }
  vtkSmartPointer<vtkImageData> Run(int passes)
  {
    this->Accumulator->SetNumberOfPasses(passes);
    this->Accumulator->Update();
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->DeepCopy(this->Accumulator->GetOutput());
    return image;
  }
};

// Every array of b equals a's: integer arrays exactly, the others to rounding.
void ExpectSameImage(vtkImageData* a, vtkImageData* b, const std::string& what)
{
  ASSERT_GT(a->GetPointData()->GetNumberOfArrays(), 1) << what;
  ASSERT_EQ(a->GetPointData()->GetNumberOfArrays(), b->GetPointData()->GetNumberOfArrays()) << what;
  for (int k = 0; k < a->GetPointData()->GetNumberOfArrays(); ++k)
  {
    vtkDataArray* x = a->GetPointData()->GetArray(k);
    vtkDataArray* y = b->GetPointData()->GetArray(x->GetName());
    ASSERT_NE(y, nullptr) << what << " " << x->GetName();
    ASSERT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues()) << what << " " << x->GetName();
    const bool integral = x->GetDataType() != VTK_DOUBLE && x->GetDataType() != VTK_FLOAT;
    const bool exact = integral || std::string(x->GetName()) == "ZMax";
    double largest = 0.0;
    for (vtkIdType i = 0; i < x->GetNumberOfValues(); ++i)
    {
      largest = std::max(largest, std::abs(x->GetVariantValue(i).ToDouble()));
    }
    ASSERT_GT(largest, 0.0) << what << " " << x->GetName();
    for (vtkIdType i = 0; i < x->GetNumberOfValues(); ++i)
    {
      const double u = x->GetVariantValue(i).ToDouble();
      const double v = y->GetVariantValue(i).ToDouble();
      if (exact && std::string(x->GetName()) != "RGB")
      {
        ASSERT_EQ(u, v) << what << " " << x->GetName() << " value " << i;
      }
      else if (std::string(x->GetName()) == "RGB" || std::string(x->GetName()) == "Intensity")
      {
        // Bytes and I_max-scaled values follow the rounding of the sums.
        ASSERT_NEAR(u, v, 1e-9 * 255 + (exact ? 1.0 : 0.0)) << what << " " << x->GetName();
      }
      else
      {
        ASSERT_NEAR(u, v, 1e-12 * largest) << what << " " << x->GetName() << " value " << i;
      }
    }
  }
  const char* fields[] = { "NumberOfPoints", "OutsidePoints", "TotalMass", "MaximumEstimate" };
  for (const char* name : fields)
  {
    ASSERT_NEAR(a->GetFieldData()->GetArray(name)->GetComponent(0, 0),
      b->GetFieldData()->GetArray(name)->GetComponent(0, 0),
      1e-12 * std::abs(a->GetFieldData()->GetArray(name)->GetComponent(0, 0)))
      << what << " " << name;
  }
}

const char* ModelName(int model)
{
  return model == 0 ? "XRay" : (model == 1 ? "Illuminant" : "AttenuatedIlluminant");
}

void CheckStreamingIsExact(vtkDataSet* data, const char* mesh)
{
  const vtkIdType n = 60001; // not a multiple of the chains or the passes
  for (int model = 0; model < 3; ++model)
  {
    const bool attenuated = model == vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT;
    for (int variant = 0; variant < 3; ++variant)
    {
      // 0: the grid, axis view; 1: the grid, oblique view; 2: no grid (attenuated only).
      const bool grid = variant != 2;
      const bool oblique = variant == 1;
      if (!attenuated && variant == 2)
      {
        continue; // z_max is the attenuated model's only use of the grid
      }
      Streamed pipeline(data, model, grid, /*colours=*/true, n, oblique);
      const auto whole = pipeline.Run(1);
      for (int passes : { 2, 7 })
      {
        Counter counter(pipeline.Sampler);
        const vtkIdType setUps = pipeline.Sampler->GetNumberOfSetUps();
        const auto streamed = pipeline.Run(passes);
        const std::string what = std::string(mesh) + " " + ModelName(model) +
                                 (grid ? " grid" : " points") + (oblique ? " oblique" : "") +
                                 " passes " + std::to_string(passes);
        ExpectSameImage(whole, streamed, what);
        // The attenuated model sweeps twice when pixels need z_max from the points: always
        // without the grid, with it only for pixels whose centre line misses the support
        // (none along the axis here: the support covers the whole base; some at the
        // corners of the oblique view).
        const int sweeps = attenuated && (!grid || oblique) ? 2 : 1;
        EXPECT_EQ(counter.Runs, sweeps * passes) << what;
        // The one-pass run's set-up is kept for every pass of both sweeps: the number of
        // passes is a chain knob, not the set-up's.
        EXPECT_EQ(pipeline.Sampler->GetNumberOfSetUps() - setUps, 0) << what;
        // 16 chains, each split into `passes` parts: at most one extra point per chain.
        EXPECT_LE(counter.MostPoints, n / passes + 16) << what;
        EXPECT_GE(counter.MostPoints, n / passes - 16) << what;
      }
    }
  }
}

// The sampler's points of pass k of K, asked for directly (as the accumulator does).
vtkSmartPointer<vtkPolyData> SamplePass(vtkMetropolisPointSampler* sampler, int pass, int passes)
{
  sampler->UpdateInformation();
  vtkInformation* info = sampler->GetOutputInformation(0);
  const int request[2] = { pass, passes };
  info->Set(vtkMetropolisPointSampler::PASS(), request, 2);
  sampler->Update(0);
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(sampler->GetOutput());
  return copy;
}

std::vector<std::array<double, 4>> Sorted(const std::vector<vtkPolyData*>& parts)
{
  std::vector<std::array<double, 4>> all;
  for (vtkPolyData* p : parts)
  {
    vtkDataArray* rho = p->GetPointData()->GetArray("Density");
    for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i)
    {
      double x[3];
      p->GetPoint(i, x);
      all.push_back({ x[0], x[1], x[2], rho->GetComponent(i, 0) });
    }
  }
  std::sort(all.begin(), all.end());
  return all;
}

} // namespace

TEST(Streaming, ImageEqualsTheOnePassImageOnImageData)
{
  auto image = Scene();
  CheckStreamingIsExact(image, "image");
}

TEST(Streaming, ImageEqualsTheOnePassImageOnTetrahedra)
{
  auto tetrahedra = SceneTetrahedra();
  CheckStreamingIsExact(tetrahedra, "tetrahedra");
}

// The passes are the one-pass points, point for point, in any order they are asked for
// (out of order, the sampler replays the passes before the one asked for), for the
// Metropolis chains and the independent sampler. A sampler that restarted its chains at
// every pass, or dropped the points of a pass, fails this.
TEST(Streaming, PassesAreTheOnePassPointsInAnyOrder)
{
  auto image = Scene();
  for (int method :
    { vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::INDEPENDENT })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetInputData(image);
    sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
    sampler->SetTransferFunction(Identity());
    sampler->SetNumberOfPoints(20003);
    sampler->SetNumberOfChains(5);
    sampler->SetBurnIn(10);
    sampler->SetSamplingMethod(method);
    auto whole = SamplePass(sampler, 0, 1);
    ASSERT_EQ(whole->GetNumberOfPoints(), 20003);
    std::vector<vtkSmartPointer<vtkPolyData>> parts(4);
    vtkIdType total = 0;
    for (int pass : { 2, 0, 3, 1 })
    {
      parts[pass] = SamplePass(sampler, pass, 4);
      vtkIntArray* held = vtkIntArray::SafeDownCast(parts[pass]->GetFieldData()->GetArray("Pass"));
      ASSERT_NE(held, nullptr);
      EXPECT_EQ(held->GetValue(0), pass);
      EXPECT_EQ(held->GetValue(1), 4);
      total += parts[pass]->GetNumberOfPoints();
    }
    EXPECT_EQ(total, 20003);
    const auto expected = Sorted({ whole });
    const auto got = Sorted({ parts[0], parts[1], parts[2], parts[3] });
    ASSERT_EQ(expected.size(), got.size());
    EXPECT_TRUE(expected == got) << "method " << method;
    // In order, pass by pass, the chains carry on: pass 1 follows pass 0 in chain 0.
    auto p0 = SamplePass(sampler, 0, 4);
    auto p1 = SamplePass(sampler, 1, 4);
    double first[3], next[3], last[3];
    whole->GetPoint(0, first);
    p0->GetPoint(0, last);
    EXPECT_EQ(first[0], last[0]);
    // Chain 0 draws 4001 points in one pass; pass 1 starts at its point 1000.
    whole->GetPoint(1000, first);
    p1->GetPoint(0, next);
    EXPECT_EQ(first[0], next[0]);
    EXPECT_EQ(first[1], next[1]);
    EXPECT_EQ(first[2], next[2]);
  }
}

// After a streamed run, a consumer that does not stream gets the whole cloud, not the
// last pass.
TEST(Streaming, OtherConsumersGetTheWholeOutputAfterwards)
{
  auto image = Scene();
  Streamed pipeline(image, vtkParticleImageAccumulator::XRAY, true, false, 30000);
  pipeline.Run(5);
  pipeline.Sampler->Update();
  EXPECT_EQ(pipeline.Sampler->GetOutput()->GetNumberOfPoints(), 30000);
  EXPECT_EQ(pipeline.Sampler->GetOutput()->GetFieldData()->GetArray("Pass"), nullptr);
  // A second, non-streaming accumulator on the same sampler.
  vtkNew<vtkParticleImageAccumulator> other;
  other->SetInputConnection(pipeline.Sampler->GetOutputPort(0));
  other->SetResolution(24, 20);
  pipeline.Run(3);
  other->Update();
  EXPECT_EQ(
    other->GetOutput()->GetFieldData()->GetArray("NumberOfPoints")->GetComponent(0, 0), 30000.0);
  // And streaming again after that gives the same image as the first streamed run.
  const auto again = pipeline.Run(5);
  const auto once = pipeline.Run(1);
  ExpectSameImage(once, again, "again");
}

// Streaming needs the sampler upstream: any other point set would be counted K times.
TEST(Streaming, PointsThatAreNotTheSamplersAreRefused)
{
  auto image = Scene();
  vtkNew<vtkMetropolisPointSampler> sampler;
  auto points = testdata::Sample(image, sampler);
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputData(points);
  accumulator->SetResolution(24, 20);
  accumulator->SetNumberOfPasses(3);
  ErrorCatcher errors(accumulator);
  accumulator->Update();
  EXPECT_EQ(errors.Errors, 1);
  EXPECT_NE(errors.Messages.find("NumberOfPasses 3 streams the points of a Metropolis Point "
                                 "Sampler"),
    std::string::npos)
    << errors.Messages;
  EXPECT_EQ(accumulator->GetOutput()->GetPointData()->GetNumberOfArrays(), 0);
  // The same accumulator with one pass works on them.
  accumulator->SetNumberOfPasses(1);
  accumulator->Update();
  EXPECT_EQ(
    accumulator->GetOutput()->GetFieldData()->GetArray("NumberOfPoints")->GetComponent(0, 0),
    static_cast<double>(points->GetNumberOfPoints()));
}

// The pass request is the sampler's: a source upstream executes once for the whole run.
TEST(Streaming, TheSourceUpstreamExecutesOnce)
{
  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(24, 24, 24);
  int runs = 0;
  vtkNew<vtkCallbackCommand> count;
  count->SetClientData(&runs);
  count->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  tornado->AddObserver(vtkCommand::EndEvent, count);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(tornado->GetOutputPort());
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
  sampler->SetNumberOfPoints(40000);
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort(0));
  accumulator->SetSourceConnection(sampler->GetOutputPort(1));
  accumulator->SetNumberOfPasses(6);
  accumulator->Update();
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 1);
  EXPECT_EQ(
    accumulator->GetOutput()->GetFieldData()->GetArray("NumberOfPoints")->GetComponent(0, 0),
    40000.0);
}
