// A randomised sweep (fixed seeds): small random meshes, random transfer functions and
// random parameters of both filters. Every case must either report an error through VTK
// (and leave empty outputs) or satisfy the invariants: N points, each inside the data set
// with Density > 0 and finite arrays; counts summing to N; intensities in [0, I_max]; no
// NaN. Nothing may crash or hang.
#include "SamplerTestData.h"

#include "Core/MetropolisRandom.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkGenericCell.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using testdata::ErrorCatcher;

namespace
{

double Wave(double x, double y, double z)
{
  return std::sin(2.0 * x) * std::cos(3.0 * y + z) + 0.3 * z;
}

} // namespace

TEST(Sweep, RandomCasesKeepTheInvariants)
{
  metropolis::RandomStream rng(2026);
  int sampled = 0, refused = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    // A mesh: image data (sometimes one cell thick) or graded tetrahedra.
    vtkSmartPointer<vtkDataSet> data;
    if (rng.Uniform() < 0.6)
    {
      const int dims[3] = { 2 + static_cast<int>(rng.Below(6)),
        2 + static_cast<int>(rng.Below(6)),
        2 + static_cast<int>(rng.Below(4)) };
      const double origin[3] = { rng.Symmetric() * 10, rng.Symmetric() * 10, rng.Symmetric() * 10 };
      const double spacing[3] = { 0.1 + rng.Uniform(), 0.1 + rng.Uniform(), 0.01 + rng.Uniform() };
      data = testdata::MakeImage(dims, origin, spacing, Wave);
    }
    else
    {
      data = testdata::MakeGradedTetrahedra(
        2 + static_cast<int>(rng.Below(4)), 1.0 + 5.0 * rng.Uniform(), Wave);
    }
    // A transfer function: 2-5 nodes over [-1.5, 1.5], values in [0, 1], some zero.
    vtkNew<vtkPiecewiseFunction> tf;
    const int nodes = 2 + static_cast<int>(rng.Below(4));
    for (int k = 0; k < nodes; ++k)
    {
      tf->AddPoint(-1.5 + 3.0 * k / (nodes - 1), rng.Uniform() < 0.3 ? 0.0 : rng.Uniform());
    }
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetInputData(data);
    sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
    sampler->SetTransferFunction(tf);
    const vtkIdType n = static_cast<vtkIdType>(rng.Below(3000));
    sampler->SetNumberOfPoints(n);
    sampler->SetStepLength(0.05 + 20.0 * rng.Uniform());
    sampler->SetJumpInterval(static_cast<int>(rng.Below(40)));
    sampler->SetNumberOfChains(1 + static_cast<int>(rng.Below(20)));
    sampler->SetBurnIn(static_cast<vtkIdType>(rng.Below(50)));
    sampler->SetSeed(static_cast<vtkTypeUInt32>(trial));
    sampler->SetProposalRules(static_cast<int>(rng.Below(2)));
    sampler->SetClassification(static_cast<int>(rng.Below(2)));
    sampler->SetSamplingMethod(rng.Uniform() < 0.2 ? 1 : 0);
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputConnection(sampler->GetOutputPort(0));
    if (rng.Uniform() < 0.7)
    {
      accumulator->SetSourceConnection(sampler->GetOutputPort(1));
    }
    accumulator->SetRenderingModel(static_cast<int>(rng.Below(3)));
    accumulator->SetResolution(
      1 + static_cast<int>(rng.Below(20)), 1 + static_cast<int>(rng.Below(20)));
    accumulator->SetViewDirection(rng.Symmetric(), rng.Symmetric(), rng.Symmetric() - 0.01);
    accumulator->SetViewUp(0.0, 1.0, 0.3);
    accumulator->SetAttenuationA(std::pow(10.0, -6.0 + 12.0 * rng.Uniform()));
    ErrorCatcher samplerErrors(sampler);
    ErrorCatcher accumulatorErrors(accumulator);
    ErrorCatcher executive(accumulator->GetExecutive());
    ErrorCatcher samplerExecutive(sampler->GetExecutive());
    accumulator->Update();
    vtkPolyData* points = sampler->GetOutput();
    vtkImageData* image = accumulator->GetOutput();
    if (samplerErrors.Errors > 0)
    {
      // Refused: a zero transfer function over the data, or similar; outputs empty.
      ++refused;
      // Only the documented refusals: nothing to sample, or no start found.
      EXPECT_TRUE(
        samplerErrors.Messages.find("zero density") != std::string::npos ||
        samplerErrors.Messages.find("Could not draw starting points") != std::string::npos)
        << "trial " << trial << ": " << samplerErrors.Messages;
      EXPECT_EQ(points->GetNumberOfPoints(), 0)
        << "trial " << trial << ": " << samplerErrors.Messages;
      continue;
    }
    ++sampled;
    ASSERT_EQ(points->GetNumberOfPoints(), n) << "trial " << trial;
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(data);
    locator->BuildLocator();
    vtkNew<vtkGenericCell> cell;
    std::vector<double> weights(8);
    vtkDataArray* rho = points->GetPointData()->GetArray("Density");
    for (vtkIdType i = 0; i < n; ++i)
    {
      double x[3], pc[3];
      points->GetPoint(i, x);
      int subId;
      ASSERT_GE(locator->FindCell(x, 1e-10, cell, subId, pc, weights.data()), 0)
        << "trial " << trial << " point " << i << " outside the data set: " << x[0] << " " << x[1]
        << " " << x[2] << " bounds " << data->GetBounds()[0] << " " << data->GetBounds()[1] << " "
        << data->GetBounds()[2] << " " << data->GetBounds()[3] << " " << data->GetBounds()[4] << " "
        << data->GetBounds()[5] << " " << data->GetClassName() << " n " << n;
      const double r = rho->GetComponent(i, 0);
      ASSERT_TRUE(r > 0.0 && std::isfinite(r)) << "trial " << trial;
    }
    ASSERT_EQ(accumulatorErrors.Errors, 0)
      << "trial " << trial << ": " << accumulatorErrors.Messages;
    vtkDataArray* intensity = image->GetPointData()->GetArray("Intensity");
    ASSERT_NE(intensity, nullptr) << "trial " << trial;
    for (vtkIdType p = 0; p < intensity->GetNumberOfTuples(); ++p)
    {
      const double v = intensity->GetComponent(p, 0);
      ASSERT_TRUE(v >= 0.0 && v <= 255.0) << "trial " << trial << " pixel " << p << " " << v;
      const double e = image->GetPointData()->GetArray("Estimate")->GetComponent(p, 0);
      ASSERT_TRUE(std::isfinite(e) && e >= 0.0) << "trial " << trial;
    }
    if (vtkDataArray* count = image->GetPointData()->GetArray("Count"))
    {
      double total = 0.0;
      for (vtkIdType p = 0; p < count->GetNumberOfTuples(); ++p)
      {
        total += count->GetComponent(p, 0);
      }
      ASSERT_EQ(total, static_cast<double>(n)) << "trial " << trial;
    }
  }
  std::cout << sampled << " cases sampled, " << refused << " refused with an error\n";
  EXPECT_GT(sampled, 250);
}
