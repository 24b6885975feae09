// The preview (PreviewPoints): exact independent draws from rho without a set-up, for the
// first picture of a large image volume.
//  - Core (PreviewBlocks.h, BlockSampler.h): every block's bound is at least rho at each of its vertices
//    and is the transfer function's supremum over its scalars; the draws' cell frequencies
//    follow the exact trilinear masses (chi-square at 1e-5), their mean position within the
//    cells is the exact one, the mass estimate lies within 4.5 standard errors of the exact
//    mass, rho at each point is the trilinear one; NaN scalars count as rho 0; the output
//    is the same on 1 and 3 threads.
//  - The sampler: a preview first (Preview = 1, no set-up, port 1 without Density), the
//    full run after RefinePreview, bit for bit a fresh sampler's; a kept set-up is reused
//    without a preview; a new transfer function previews again; inputs it cannot preview
//    run in full at once.
#include "BlockTestData.h"
#include "SamplerTestData.h"

#include "Core/PreviewBlocks.h"
#include "CoreTestFields.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace
{
using coretest::ChiSquare;
using coretest::ChiSquareBound;
using namespace blocktest;
} // namespace

// The preview's blocks have 8 cells along each edge, more on large volumes
// (PreviewBlockEdge); the core tests run with 8, 16 (one block and a partial one along x,
// one partial block along y and z) and 3 (an edge that divides no axis).
class PreviewEdge : public ::testing::TestWithParam<std::int64_t>
{
};
INSTANTIATE_TEST_SUITE_P(PreviewCore, PreviewEdge, ::testing::Values(8, 16, 3));

TEST_P(PreviewEdge, EveryBlockBoundsRhoAtItsVerticesWithTheFunctionsSupremum)
{
  const std::int64_t edge = GetParam();
  BlockField field;
  field.S[static_cast<std::size_t>(field.Vertex(3, 4, 5))] =
    std::numeric_limits<float>::quiet_NaN();
  const metropolis::SamplingBlocks blocks =
    metropolis::BuildPreviewBlocks(field.S.data(), field.Grid, field.F, 3, edge);
  ASSERT_TRUE(blocks.Ok());
  EXPECT_EQ(blocks.Edge, edge);
  for (int a = 0; a < 3; ++a)
  {
    // 20 x 13 x 10 cells: the blocks cover every cell, the last one partial where the edge
    // does not divide the axis.
    EXPECT_EQ(blocks.Count[a], (field.Cells(a) + edge - 1) / edge) << "axis " << a;
  }
  std::int64_t covered = 0;
  double weight = 0.0;
  for (std::size_t b = 0; b < blocks.Bound.size(); ++b)
  {
    std::int64_t first[3], cells[3];
    blocks.Cells(field.Grid, b, first, cells);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, rho = 0.0;
    for (std::int64_t k = first[2]; k <= first[2] + cells[2]; ++k)
      for (std::int64_t j = first[1]; j <= first[1] + cells[1]; ++j)
        for (std::int64_t i = first[0]; i <= first[0] + cells[0]; ++i)
        {
          const double s = field.S[static_cast<std::size_t>(field.Vertex(i, j, k))];
          if (std::isfinite(s))
          {
            lo = std::min(lo, s);
            hi = std::max(hi, s);
          }
          rho = std::max(rho, field.Rho(field.Vertex(i, j, k)));
        }
    EXPECT_GE(blocks.Bound[b], rho) << "block " << b;
    EXPECT_EQ(blocks.Bound[b], field.F.Maximum(lo, hi)) << "block " << b;
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_LE(cells[a], edge);
      EXPECT_EQ(first[a] % edge, 0);
    }
    covered += cells[0] * cells[1] * cells[2];
    weight += blocks.Bound[b] * static_cast<double>(cells[0] * cells[1] * cells[2]) *
              field.Grid.Spacing.x * field.Grid.Spacing.y * field.Grid.Spacing.z;
  }
  EXPECT_EQ(covered, field.Cells(0) * field.Cells(1) * field.Cells(2));
  EXPECT_NEAR(blocks.Weight, weight, 1e-12 * weight);
  // The field is not trivial for this test: the bounds differ between blocks (except for
  // the two blocks of 16, which both reach the function's peak).
  if (edge != 16)
  {
    EXPECT_GT(*std::max_element(blocks.Bound.begin(), blocks.Bound.end()),
      1.2 * *std::min_element(blocks.Bound.begin(), blocks.Bound.end()));
  }
}

// 300,000 draws: the cells' counts against the exact trilinear masses (chi-square at 1e-5),
// the mean x against the exact first moment (4.5 standard deviations of the sample mean),
// the mass estimate against the exact mass (4.5 of its standard errors), rho at every point
// the trilinear interpolation of the corners' rho.
TEST_P(PreviewEdge, DrawsFollowTheExactDensity)
{
  BlockField field;
  field.S[static_cast<std::size_t>(field.Vertex(10, 6, 4))] =
    std::numeric_limits<float>::quiet_NaN();
  const metropolis::SamplingBlocks blocks =
    metropolis::BuildPreviewBlocks(field.S.data(), field.Grid, field.F, 2, GetParam());
  const std::uint64_t n = 300000;
  metropolis::BlockDrawResult result;
  const Drawn d = Draw(field, blocks, n, 11, 2, result);
  ASSERT_TRUE(result.Ok);
  double total = 0.0, momentX = 0.0;
  const std::vector<double> masses = field.Masses(total, momentX);
  std::vector<double> p(masses.size()), counts(masses.size(), 0.0);
  int dof = -1;
  for (std::size_t c = 0; c < masses.size(); ++c)
  {
    p[c] = masses[c] / total;
    dof += p[c] > 0 ? 1 : 0;
  }
  double sumX = 0.0, sumX2 = 0.0;
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const glm::dvec3& x = d.X[i];
    const std::size_t c = field.CellOf(x);
    counts[c] += 1;
    sumX += x.x;
    sumX2 += x.x * x.x;
    // rho at the point: the corners' trilinear interpolation.
    const std::int64_t ci = static_cast<std::int64_t>(c) % field.Cells(0);
    const std::int64_t cj = (static_cast<std::int64_t>(c) / field.Cells(0)) % field.Cells(1);
    const std::int64_t ck = static_cast<std::int64_t>(c) / (field.Cells(0) * field.Cells(1));
    double corners[8];
    field.Corners(ci, cj, ck, corners);
    const double f[3] = { (x.x - field.Grid.Origin.x) / field.Grid.Spacing.x - ci,
      (x.y - field.Grid.Origin.y) / field.Grid.Spacing.y - cj,
      (x.z - field.Grid.Origin.z) / field.Grid.Spacing.z - ck };
    double rho = 0.0;
    for (int m = 0; m < 8; ++m)
    {
      rho += corners[m] * ((m & 1) ? f[0] : 1 - f[0]) * ((m & 2) ? f[1] : 1 - f[1]) *
             ((m & 4) ? f[2] : 1 - f[2]);
    }
    ASSERT_GT(d.E[i].Density, 0.0);
    ASSERT_NEAR(d.E[i].Density, rho, 1e-12);
  }
  EXPECT_LT(ChiSquare(counts, p, static_cast<double>(n)), ChiSquareBound(dof));
  const double meanX = sumX / n, varX = sumX2 / n - meanX * meanX;
  EXPECT_NEAR(meanX, momentX / total, 4.5 * std::sqrt(varX / n));
  EXPECT_GE(result.Accepted, n);
  EXPECT_EQ(result.Candidates % metropolis::BlockChunk, 0u);
  EXPECT_NEAR(result.Mass, total, 4.5 * result.MassError);
  EXPECT_LT(result.MassError, 0.01 * total);
}

// The preview's points depend on the seed only: 1 and 3 threads give the same points.
TEST_P(PreviewEdge, TheSameDrawsOnAnyThreadCount)
{
  BlockField field;
  const metropolis::SamplingBlocks one =
    metropolis::BuildPreviewBlocks(field.S.data(), field.Grid, field.F, 1, GetParam());
  const metropolis::SamplingBlocks three =
    metropolis::BuildPreviewBlocks(field.S.data(), field.Grid, field.F, 3, GetParam());
  ASSERT_EQ(one.Bound, three.Bound);
  metropolis::BlockDrawResult r1, r3;
  const Drawn a = Draw(field, one, 100000, 3, 1, r1);
  const Drawn b = Draw(field, three, 100000, 3, 3, r3);
  EXPECT_EQ(r1.Mass, r3.Mass);
  EXPECT_EQ(r1.Candidates, r3.Candidates);
  for (std::size_t i = 0; i < a.X.size(); ++i)
  {
    ASSERT_EQ(a.X[i], b.X[i]) << i;
    ASSERT_EQ(a.E[i].Scalar, b.E[i].Scalar) << i;
  }
}

// rho = 0 everywhere: no table, nothing drawn.
TEST(PreviewCore, NothingToDrawWhereRhoVanishes)
{
  BlockField field;
  for (float& v : field.S)
  {
    v = 0.1f; // below the function's support
  }
  const metropolis::SamplingBlocks blocks =
    metropolis::BuildPreviewBlocks(field.S.data(), field.Grid, field.F, 2, metropolis::BlockCells);
  EXPECT_FALSE(blocks.Ok());
  metropolis::BlockDrawResult result;
  Draw(field, blocks, 10, 1, 2, result);
  EXPECT_FALSE(result.Ok);
}

// Rows so long that the pass takes one block row at a time (a task's ranges stay near 256
// KiB: 40,001 floats a row), so that the rows on the boundaries between its tasks are read
// by two of them: every block's bound is still the function's supremum over exactly its
// vertices' scalars.
TEST(PreviewCore, LongRowsAreFoldedOneBlockRowAtATime)
{
  metropolis::BlockGrid g;
  g.Dims[0] = 40001;
  g.Dims[1] = 20;
  g.Dims[2] = 4;
  const metropolis::TransferFunction f(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.5, 1.0, 0.5, 0.0 }, { 1.0, 0.2, 0.5, 0.0 } }, true);
  std::vector<float> s(static_cast<std::size_t>(g.Dims[0] * g.Dims[1] * g.Dims[2]));
  metropolis::RandomStream rng(17);
  for (float& v : s)
  {
    v = static_cast<float>(0.3 * rng.Uniform());
  }
  // One vertex on each boundary row between block rows (y = 8 and 16) and planes (z = 0..3
  // are one layer of 3 cells) reaches the function's peak; nothing else does.
  auto at = [&g](std::int64_t i, std::int64_t j, std::int64_t k)
  { return static_cast<std::size_t>(i + g.Dims[0] * (j + g.Dims[1] * k)); };
  s[at(100, 8, 1)] = 0.5f;
  s[at(39990, 16, 3)] = 0.5f;
  const metropolis::SamplingBlocks blocks = metropolis::BuildPreviewBlocks(s.data(), g, f, 2, 8);
  ASSERT_TRUE(blocks.Ok());
  ASSERT_EQ(blocks.Count[1], 3);
  for (std::size_t b = 0; b < blocks.Bound.size(); ++b)
  {
    std::int64_t first[3], cells[3];
    blocks.Cells(g, b, first, cells);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::int64_t k = first[2]; k <= first[2] + cells[2]; ++k)
      for (std::int64_t j = first[1]; j <= first[1] + cells[1]; ++j)
        for (std::int64_t i = first[0]; i <= first[0] + cells[0]; ++i)
        {
          lo = std::min(lo, static_cast<double>(s[at(i, j, k)]));
          hi = std::max(hi, static_cast<double>(s[at(i, j, k)]));
        }
    ASSERT_EQ(blocks.Bound[b], f.Maximum(lo, hi)) << "block " << b;
  }
  // The peaks are in the blocks on both sides of their boundary rows.
  auto bound = [&blocks](std::int64_t bx, std::int64_t by)
  { return blocks.Bound[static_cast<std::size_t>(bx + blocks.Count[0] * by)]; };
  EXPECT_EQ(bound(12, 0), 1.0);
  EXPECT_EQ(bound(12, 1), 1.0);
  EXPECT_EQ(bound(4998, 1), 1.0);
  EXPECT_EQ(bound(4998, 2), 1.0);
  EXPECT_LT(bound(12, 2), 1.0);
}

// The preview's edge: 8 cells while that makes at most PreviewMaximumBlocks (2^18) blocks
// (up to 513^3 vertices), doubled beyond, 64 at most; flat and degenerate grids.
TEST(PreviewCore, LargeVolumesTakeLargerBlocks)
{
  auto edgeOf = [](std::int64_t nx, std::int64_t ny, std::int64_t nz)
  {
    metropolis::BlockGrid g;
    g.Dims[0] = nx;
    g.Dims[1] = ny;
    g.Dims[2] = nz;
    return metropolis::PreviewBlockEdge(g);
  };
  EXPECT_EQ(edgeOf(330, 330, 330), 8);
  EXPECT_EQ(edgeOf(513, 513, 513), 8); // 64^3 blocks, exactly the most
  EXPECT_EQ(edgeOf(514, 513, 513), 16);
  EXPECT_EQ(edgeOf(1024, 1024, 1024), 16);
  EXPECT_EQ(edgeOf(1025, 1025, 1025), 16);
  EXPECT_EQ(edgeOf(1026, 1025, 1025), 32);
  EXPECT_EQ(edgeOf(2048, 2048, 2048), 32);
  EXPECT_EQ(edgeOf(100000, 100000, 100000), 64); // the largest, however many blocks
  EXPECT_EQ(edgeOf(8193, 8193, 2), 16);          // a flat grid: 512^2 blocks
  EXPECT_EQ(edgeOf(8194, 8193, 2), 32);
  EXPECT_EQ(edgeOf(1, 5000, 5000), 8); // no cells: nothing to enlarge
  for (std::int64_t n : { 600, 1024, 1500, 2049, 3000 })
  {
    metropolis::BlockGrid g;
    g.Dims[0] = g.Dims[1] = g.Dims[2] = n;
    const std::int64_t edge = metropolis::PreviewBlockEdge(g);
    const double blocks = std::pow(static_cast<double>(metropolis::BlocksAlong(n, edge)), 3);
    const double half = std::pow(static_cast<double>(metropolis::BlocksAlong(n, edge / 2)), 3);
    EXPECT_LE(blocks, static_cast<double>(metropolis::PreviewMaximumBlocks)) << n;
    EXPECT_GT(half, static_cast<double>(metropolis::PreviewMaximumBlocks)) << n;
  }
}

// A preview, then the full run after RefinePreview, equal to a fresh sampler's; a kept
// set-up is reused without one; a new transfer function previews again.
TEST(PreviewSampler, PreviewThenTheFullRun)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(24);
  const float before =
    vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("s"))->GetValue(777);
  vtkNew<vtkMetropolisPointSampler> sampler;
  Configure(sampler, image);
  sampler->SetPreviewPoints(15000);
  sampler->SetPreviewMinimumVertices(0);
  sampler->Update();
  ASSERT_TRUE(sampler->GetPreviewShown());
  vtkPolyData* preview = sampler->GetOutput();
  EXPECT_EQ(preview->GetNumberOfPoints(), 15000);
  EXPECT_EQ(FieldValue(preview, "Preview"), 1.0);
  EXPECT_EQ(Method(preview), "Preview");
  EXPECT_EQ(preview->GetNumberOfVerts(), 15000);
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 0);
  const double estimate = FieldValue(preview, "TotalMass");
  const double error = FieldValue(preview, "TotalMassStandardError");
  auto* field = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1));
  ASSERT_NE(field, nullptr);
  EXPECT_EQ(field->GetPointData()->GetArray("Density"), nullptr);
  EXPECT_NE(field->GetPointData()->GetArray("s"), nullptr);
  EXPECT_EQ(FieldValue(field, "Preview"), 1.0);
  vtkDataArray* rho = preview->GetPointData()->GetArray("Density");
  ASSERT_NE(rho, nullptr);
  EXPECT_GT(rho->GetRange()[0], 0.0);

  // Nothing changed: no execution. Then RefinePreview: the full run.
  sampler->Update();
  EXPECT_TRUE(sampler->GetPreviewShown());
  sampler->RefinePreview();
  sampler->Update();
  EXPECT_FALSE(sampler->GetPreviewShown());
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 1);
  vtkPolyData* full = sampler->GetOutput();
  EXPECT_EQ(full->GetNumberOfPoints(), 40000);
  EXPECT_NE(Method(full), "Preview");
  EXPECT_TRUE(std::isnan(FieldValue(full, "Preview")));
  const double exact = FieldValue(full, "TotalMass");
  EXPECT_NEAR(estimate, exact, 4.5 * error);
  EXPECT_LT(error, 0.02 * exact);
  EXPECT_NE(
    vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1))->GetPointData()->GetArray("Density"),
    nullptr);

  vtkNew<vtkMetropolisPointSampler> fresh;
  Configure(fresh, image);
  fresh->Update();
  EXPECT_TRUE(SamePoints(full, fresh->GetOutput()));

  // A new Seed reuses the set-up: no preview.
  sampler->SetSeed(5);
  sampler->Update();
  EXPECT_FALSE(sampler->GetPreviewShown());
  EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 40000);
  // A new transfer function needs a new set-up: a preview again, then the full run.
  vtkSmartPointer<vtkPiecewiseFunction> edited = Funnel();
  edited->AddPoint(0.95, 0.5);
  sampler->SetTransferFunction(edited);
  sampler->Update();
  EXPECT_TRUE(sampler->GetPreviewShown());
  sampler->RefinePreview();
  sampler->Update();
  EXPECT_FALSE(sampler->GetPreviewShown());
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 2);
  // RefinePreview after a full run changes nothing.
  const vtkMTimeType time = sampler->GetMTime();
  sampler->RefinePreview();
  EXPECT_EQ(sampler->GetMTime(), time);
  EXPECT_EQ(
    vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("s"))->GetValue(777), before);
}

// The X-ray image of a preview integrates to its estimated TotalMass, as the full run's
// does to its exact one: the accumulator takes a preview like any cloud.
TEST(PreviewSampler, TheAccumulatorImagesAPreview)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(20);
  vtkNew<vtkMetropolisPointSampler> sampler;
  Configure(sampler, image);
  sampler->SetPreviewPoints(10000);
  sampler->SetPreviewMinimumVertices(0);
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort());
  accumulator->SetResolution(32, 32);
  accumulator->Update();
  ASSERT_TRUE(sampler->GetPreviewShown());
  vtkImageData* picture = accumulator->GetOutput();
  vtkDataArray* estimate = picture->GetPointData()->GetArray("Estimate");
  ASSERT_NE(estimate, nullptr);
  double sum = 0.0;
  for (vtkIdType i = 0; i < estimate->GetNumberOfTuples(); ++i)
  {
    sum += estimate->GetTuple1(i);
  }
  double spacing[3];
  picture->GetSpacing(spacing);
  const double mass = FieldValue(sampler->GetOutput(), "TotalMass");
  EXPECT_EQ(FieldValue(picture, "TotalMass"), mass);
  EXPECT_NEAR(sum * spacing[0] * spacing[1], mass, 1e-6 * mass);
}

// Inputs the preview cannot take run in full at once: below the minimum size, a
// three-component array, post-classified, with normals, an 8-bit array under the minimum,
// a composite, tetrahedra.
TEST(PreviewSampler, WhatItCannotPreviewRunsInFull)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(12);
  vtkNew<vtkFloatArray> vectors;
  vectors->SetName("v");
  vectors->SetNumberOfComponents(3);
  vectors->SetNumberOfTuples(image->GetNumberOfPoints());
  vectors->Fill(0.5);
  image->GetPointData()->AddArray(vectors);
  struct Case
  {
    const char* Name;
    std::function<void(vtkMetropolisPointSampler*)> Set;
  };
  const std::vector<Case> cases = {
    { "below the minimum",
      [](vtkMetropolisPointSampler* s) { s->SetPreviewMinimumVertices(2000); } },
    { "three components",
      [](vtkMetropolisPointSampler* s)
      {
        s->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "v");
        s->SetScalarComponent(1);
      } },
    { "post-classified",
      [](vtkMetropolisPointSampler* s)
      { s->SetClassification(vtkMetropolisPointSampler::POST_CLASSIFICATION); } },
    { "normals", [](vtkMetropolisPointSampler* s) { s->SetGenerateNormals(true); } },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    Configure(sampler, image);
    sampler->SetPreviewPoints(1000);
    sampler->SetPreviewMinimumVertices(0);
    c.Set(sampler);
    sampler->Update();
    EXPECT_FALSE(sampler->GetPreviewShown()) << c.Name;
    EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 40000) << c.Name;
    EXPECT_EQ(sampler->GetNumberOfSetUps(), 1) << c.Name;
  }
  const int cells = 3;
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = testdata::MakeGradedTetrahedra(
    cells, 2.0, [](double x, double y, double z) { return 0.5 + 0.4 * x * y * z; });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(tetrahedra);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetTransferFunction(Funnel());
  sampler->SetNumberOfPoints(1000);
  sampler->SetPreviewPoints(100);
  sampler->SetPreviewMinimumVertices(0);
  sampler->Update();
  EXPECT_FALSE(sampler->GetPreviewShown());
  EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 1000);
}

// An 8-bit array previews too (read in place), and its estimate agrees with the full run.
TEST(PreviewSampler, EightBitScalars)
{
  const int d = 20;
  vtkNew<vtkImageData> image;
  image->SetDimensions(d, d, d);
  vtkNew<vtkUnsignedCharArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(d * d * d);
  for (vtkIdType i = 0; i < d * d * d; ++i)
  {
    s->SetValue(i, static_cast<unsigned char>((i * 37) % 251));
  }
  image->GetPointData()->SetScalars(s);
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  f->AddPoint(0.0, 0.0);
  f->AddPoint(100.0, 0.0);
  f->AddPoint(200.0, 1.0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(image);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "s");
  sampler->SetTransferFunction(f);
  sampler->SetNumberOfPoints(20000);
  sampler->SetPreviewPoints(20000);
  sampler->SetPreviewMinimumVertices(0);
  sampler->Update();
  ASSERT_TRUE(sampler->GetPreviewShown());
  const double estimate = FieldValue(sampler->GetOutput(), "TotalMass");
  const double error = FieldValue(sampler->GetOutput(), "TotalMassStandardError");
  sampler->RefinePreview();
  sampler->Update();
  EXPECT_NEAR(estimate, FieldValue(sampler->GetOutput(), "TotalMass"), 4.5 * error);
}
