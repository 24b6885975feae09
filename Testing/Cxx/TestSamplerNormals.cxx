// Specifications of GenerateNormals: each point carries the gradient of the sampled scalar
// from the interpolant of the cell it lies in, as Normals = -grad s / |grad s| and
// GradientMagnitude = |grad s|. Fields whose gradients are known exactly (linear ones, which
// every cell type reproduces, and s = x y z, which the voxel's trilinear interpolant
// reproduces) are checked at every point to float rounding (the arrays are floats: a
// relative 6e-8 each; 1e-6 leaves room for the sums). A quadratic field on tetrahedra has a
// different gradient in every cell: there a point must get the gradient of a cell that
// holds it, measured by finite differences of VTK's own interpolation.
#include "SamplerTestHelpers.h"

#include <vtkGenericCell.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkUnsignedIntArray.h>

#include <cstring>
#include <limits>

namespace
{

constexpr double Relative = 1e-6;

vtkFloatArray* NormalsOf(vtkPolyData* out)
{
  return vtkFloatArray::SafeDownCast(out->GetPointData()->GetNormals());
}

vtkFloatArray* MagnitudesOf(vtkPolyData* out)
{
  return vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("GradientMagnitude"));
}

glm::dvec3 PointOf(vtkPolyData* out, vtkIdType i)
{
  double x[3];
  out->GetPoint(i, x);
  return glm::dvec3(x[0], x[1], x[2]);
}

glm::dvec3 NormalOf(vtkFloatArray* normals, vtkIdType i)
{
  const float* n = normals->GetPointer(3 * i);
  return glm::dvec3(n[0], n[1], n[2]);
}

// Every point's normal is -g(x) / |g(x)| and its magnitude |g(x)|, to Relative.
void ExpectGradients(vtkPolyData* out,
  const std::function<glm::dvec3(const glm::dvec3&)>& g,
  const std::string& what)
{
  vtkFloatArray* normals = NormalsOf(out);
  vtkFloatArray* magnitudes = MagnitudesOf(out);
  ASSERT_NE(normals, nullptr) << what;
  ASSERT_NE(magnitudes, nullptr) << what;
  ASSERT_STREQ(normals->GetName(), "Normals") << what;
  ASSERT_EQ(normals->GetNumberOfComponents(), 3) << what;
  ASSERT_GT(out->GetNumberOfPoints(), 1000) << what;
  ASSERT_EQ(normals->GetNumberOfTuples(), out->GetNumberOfPoints()) << what;
  double worstNormal = 0.0, worstMagnitude = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const glm::dvec3 exact = g(PointOf(out, i));
    const double length = glm::length(exact);
    worstNormal = std::max(worstNormal, glm::length(NormalOf(normals, i) + exact / length));
    worstMagnitude = std::max(worstMagnitude, std::abs(magnitudes->GetValue(i) - length) / length);
  }
  EXPECT_LT(worstNormal, Relative) << what;
  EXPECT_LT(worstMagnitude, Relative) << what;
}

vtkSmartPointer<vtkPolyData> SampleWithNormals(vtkDataSet* data,
  vtkIdType points,
  int threads = 0,
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS,
  const char* array = "f")
{
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetNumberOfPoints(points);
  sampler->SetNumberOfThreads(threads);
  sampler->GenerateNormalsOn();
  return testdata::Sample(data, sampler, array, association);
}

// A linear field and its gradient.
const glm::dvec3 A(0.7, -1.3, 0.4);
double Linear(double x, double y, double z)
{
  return 2.0 + glm::dot(A, glm::dvec3(x, y, z));
}

// A rotation about an oblique axis (an image's direction matrix, a grid's transform).
glm::dmat3 Rotation()
{
  const glm::dvec3 axis = glm::normalize(glm::dvec3(1.0, 2.0, 3.0));
  const double c = std::cos(0.7), s = std::sin(0.7);
  const glm::dmat3 k(0.0, axis.z, -axis.y, -axis.z, 0.0, axis.x, axis.y, -axis.x, 0.0);
  return glm::dmat3(1.0) + s * k + (1.0 - c) * k * k;
}

// Image data with a direction matrix (rows of r) and f = field(world position).
vtkSmartPointer<vtkImageData> OrientedImage(const glm::dmat3& r,
  const testdata::Field& field,
  bool cellData = false)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(9, 7, 6);
  image->SetOrigin(0.3, -0.2, 1.1);
  image->SetSpacing(0.25, 0.4, 0.3);
  image->SetDirectionMatrix(
    r[0][0], r[1][0], r[2][0], r[0][1], r[1][1], r[2][1], r[0][2], r[1][2], r[2][2]);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  const vtkIdType n = cellData ? image->GetNumberOfCells() : image->GetNumberOfPoints();
  f->SetNumberOfTuples(n);
  vtkNew<vtkGenericCell> cell;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    if (cellData)
    {
      double b[6];
      image->GetCell(i, cell);
      cell->GetBounds(b);
      // The voxel's centre: the mean of its corners.
      x[0] = x[1] = x[2] = 0.0;
      for (int k = 0; k < 8; ++k)
      {
        double p[3];
        cell->GetPoints()->GetPoint(k, p);
        for (int a = 0; a < 3; ++a)
        {
          x[a] += p[a] / 8.0;
        }
      }
    }
    else
    {
      image->GetPoint(i, x);
    }
    f->SetValue(i, field(x[0], x[1], x[2]));
  }
  if (cellData)
  {
    image->GetCellData()->AddArray(f);
  }
  else
  {
    image->GetPointData()->AddArray(f);
  }
  return image;
}

// The cells of data (tetrahedra or any linear cells) that hold x up to slack, by brute
// force: the smallest interpolation weight of x at least the best one's minus slack.
std::vector<vtkIdType> CellsHolding(vtkDataSet* data, const glm::dvec3& x, double slack)
{
  vtkNew<vtkGenericCell> cell;
  std::vector<std::pair<double, vtkIdType>> least;
  double best = -std::numeric_limits<double>::infinity();
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    data->GetCell(c, cell);
    double p[3] = { x.x, x.y, x.z }, pc[3], dist2, w[8];
    int subId;
    cell->EvaluatePosition(p, nullptr, subId, pc, dist2, w);
    const double m = *std::min_element(w, w + cell->GetNumberOfPoints());
    least.push_back({ m, c });
    best = std::max(best, m);
  }
  std::vector<vtkIdType> holding;
  for (const auto& l : least)
  {
    if (l.first >= best - slack)
    {
      holding.push_back(l.second);
    }
  }
  return holding;
}

// The gradient of VTK's interpolation of point array f in the cell at x, by central
// differences of step d (exact for a linear interpolant, to rounding).
glm::dvec3 DifferencedGradient(vtkDataSet* data, vtkIdType c, const glm::dvec3& x, double d)
{
  vtkNew<vtkGenericCell> cell;
  data->GetCell(c, cell);
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  auto interpolate = [&](const glm::dvec3& y)
  {
    double p[3] = { y.x, y.y, y.z }, pc[3], dist2, w[8];
    int subId;
    cell->EvaluatePosition(p, nullptr, subId, pc, dist2, w);
    double s = 0.0;
    for (vtkIdType k = 0; k < cell->GetNumberOfPoints(); ++k)
    {
      s += w[k] * f->GetTuple1(cell->GetPointId(k));
    }
    return s;
  };
  glm::dvec3 g;
  for (int a = 0; a < 3; ++a)
  {
    glm::dvec3 e(0.0);
    e[a] = d;
    g[a] = (interpolate(x + e) - interpolate(x - e)) / (2.0 * d);
  }
  return g;
}

// The points of out for which keep(x) holds, with their Normals and GradientMagnitude.
vtkSmartPointer<vtkPolyData> Subset(vtkPolyData* out,
  const std::function<bool(const glm::dvec3&)>& keep)
{
  auto subset = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkFloatArray> normals, magnitudes;
  normals->SetNumberOfComponents(3);
  normals->SetName("Normals");
  magnitudes->SetName("GradientMagnitude");
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    if (keep(PointOf(out, i)))
    {
      points->InsertNextPoint(out->GetPoint(i));
      normals->InsertNextTuple(NormalsOf(out)->GetTuple3(i));
      magnitudes->InsertNextValue(MagnitudesOf(out)->GetValue(i));
    }
  }
  subset->SetPoints(points);
  subset->GetPointData()->SetNormals(normals);
  subset->GetPointData()->AddArray(magnitudes);
  return subset;
}

bool SameFloats(vtkFloatArray* a, vtkFloatArray* b)
{
  return a && b && a->GetNumberOfValues() == b->GetNumberOfValues() &&
         std::memcmp(a->GetPointer(0), b->GetPointer(0), sizeof(float) * a->GetNumberOfValues()) ==
           0;
}

} // namespace

// Off by default, the output is what it was: no Normals, no GradientMagnitude, and turning
// the option on adds the two arrays to the very same points.
TEST(SamplerNormals, OffByDefaultAndTheSamePointsWhenOn)
{
  const int dims[3] = { 8, 7, 6 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto image = testdata::MakeImage(dims, origin, spacing, Linear);
  vtkNew<vtkMetropolisPointSampler> sampler;
  EXPECT_FALSE(sampler->GetGenerateNormals());
  sampler->SetNumberOfPoints(5000);
  auto off = Sample(image, sampler);
  EXPECT_EQ(off->GetPointData()->GetNormals(), nullptr);
  EXPECT_EQ(off->GetPointData()->GetArray("Normals"), nullptr);
  EXPECT_EQ(off->GetPointData()->GetArray("GradientMagnitude"), nullptr);
  EXPECT_EQ(off->GetPointData()->GetNumberOfArrays(), 2); // Density, f
  sampler->GenerateNormalsOn();
  auto on = Sample(image, sampler);
  ASSERT_EQ(on->GetNumberOfPoints(), off->GetNumberOfPoints());
  EXPECT_TRUE(SameFloats(vtkFloatArray::SafeDownCast(on->GetPoints()->GetData()),
    vtkFloatArray::SafeDownCast(off->GetPoints()->GetData())));
  EXPECT_EQ(on->GetPointData()->GetNumberOfArrays(), 4);
  EXPECT_NE(NormalsOf(on), nullptr);
  std::ostringstream printed;
  sampler->Print(printed);
  EXPECT_NE(printed.str().find("GenerateNormals: 1"), std::string::npos);
}

// A linear field on axis-aligned image data (the fast path, and the general one through
// voxels), with anisotropic spacing and an origin off zero: a swapped axis or a missing
// spacing would show in every point.
TEST(SamplerNormals, LinearFieldOnImageData)
{
  const int dims[3] = { 9, 7, 6 };
  const double origin[3] = { -0.5, 0.25, 1.0 }, spacing[3] = { 0.25, 0.4, 0.3 };
  auto image = testdata::MakeImage(dims, origin, spacing, Linear);
  for (bool fast : { true, false })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetNumberOfPoints(20000);
    sampler->SetUseImageFastPath(fast);
    sampler->GenerateNormalsOn();
    auto out = Sample(image, sampler);
    ExpectGradients(
      out, [](const glm::dvec3&) { return A; }, fast ? "fast path" : "general");
  }
}

// Image data with a direction matrix (a turn about z, a rotation about an oblique axis):
// the gradient in world coordinates, a linear field and s = x y z in index space (the
// voxel's own interpolant, so a swapped axis or the transpose of the direction shows).
// vtkVoxel's own functions would get the second wrong: they assume axis-aligned voxels.
TEST(SamplerNormals, ImageDataWithADirectionMatrix)
{
  const glm::dmat3 turn(std::cos(0.5), std::sin(0.5), 0, -std::sin(0.5), std::cos(0.5), 0, 0, 0, 1);
  for (const glm::dmat3& r : { turn, Rotation() })
  {
    auto image = OrientedImage(r, Linear);
    ExpectGradients(
      SampleWithNormals(image, 20000), [](const glm::dvec3&) { return A; }, "linear, rotated");
    // s = i j k of the continuous index (i, j, k) = M^-1 (x - origin), M = r diag(spacing).
    const glm::dvec3 spacing(
      image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2]);
    const glm::dvec3 origin(image->GetOrigin()[0], image->GetOrigin()[1], image->GetOrigin()[2]);
    const glm::dmat3 toIndex = glm::inverse(
      r * glm::dmat3(
            glm::dvec3(spacing.x, 0, 0), glm::dvec3(0, spacing.y, 0), glm::dvec3(0, 0, spacing.z)));
    auto trilinear = OrientedImage(r,
      [&](double x, double y, double z)
      {
        const glm::dvec3 t = toIndex * (glm::dvec3(x, y, z) - origin);
        return 1.0 + t.x * t.y * t.z;
      });
    // Only the points inside the image: the general path locates through vtkVoxel, which
    // assumes axis-aligned voxels, and puts a few percent of the points outside a rotated
    // image (where the normals extrapolate the nearest voxel's).
    auto out = Subset(SampleWithNormals(trilinear, 20000),
      [&](const glm::dvec3& x)
      {
        const glm::dvec3 t = toIndex * (x - origin);
        const int* dims = trilinear->GetDimensions();
        return t.x >= 0 && t.y >= 0 && t.z >= 0 && t.x <= dims[0] - 1 && t.y <= dims[1] - 1 &&
               t.z <= dims[2] - 1;
      });
    // The gradient of i j k in index space, to world: M^-T (j k, i k, i j).
    ExpectGradients(
      out,
      [&](const glm::dvec3& x)
      {
        const glm::dvec3 t = toIndex * (x - origin);
        return glm::transpose(toIndex) * glm::dvec3(t.y * t.z, t.x * t.z, t.x * t.y);
      },
      "trilinear, rotated");
  }
}

// s = x y z is trilinear, so the voxel's interpolant is s itself: at every point the
// gradient is (y z, x z, x y) at that point.
TEST(SamplerNormals, TrilinearFieldOnImageData)
{
  const int dims[3] = { 7, 8, 6 };
  const double origin[3] = { 0.5, 0.75, 1.0 }, spacing[3] = { 0.3, 0.2, 0.35 };
  auto image = testdata::MakeImage(
    dims, origin, spacing, [](double x, double y, double z) { return x * y * z; });
  auto out = SampleWithNormals(image, 20000);
  ExpectGradients(
    out,
    [](const glm::dvec3& x) { return glm::dvec3(x.y * x.z, x.x * x.z, x.x * x.y); },
    "s = x y z");
}

// A linear field on tetrahedra (the fast path and the locator), on rotated hexahedra and
// on the mixed grid's hexahedron, wedges, pyramids and tetrahedra: every interpolant
// reproduces a linear field, so every point has its gradient.
TEST(SamplerNormals, LinearFieldOnTetrahedraHexahedraWedgesAndPyramids)
{
  auto tetrahedra = testdata::MakeGradedTetrahedra(6, 3.0, Linear);
  for (bool fast : { true, false })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetNumberOfPoints(20000);
    sampler->SetUseTetrahedralFastPath(fast);
    sampler->GenerateNormalsOn();
    ExpectGradients(
      Sample(tetrahedra, sampler),
      [](const glm::dvec3&) { return A; },
      fast ? "tetrahedra, fast path" : "tetrahedra, locator");
  }
  const glm::dmat3 r = Rotation();
  // f at the untransformed position u, the points at r u: grad = r A in world coordinates.
  auto hexahedra = testdata::MakeTensorGrid(testdata::GradedCoordinates(5, 2.0),
    testdata::UniformCoordinates(4),
    testdata::GradedCoordinates(4, 0.5),
    Linear,
    false,
    [r](double x[3])
    {
      const glm::dvec3 y = r * glm::dvec3(x[0], x[1], x[2]);
      x[0] = y.x;
      x[1] = y.y;
      x[2] = y.z;
    });
  ExpectGradients(
    SampleWithNormals(hexahedra, 20000),
    [r](const glm::dvec3&) { return r * A; },
    "rotated hexahedra");
  auto mixed = testdata::MakeMixedCells(Linear);
  ExpectGradients(
    SampleWithNormals(mixed, 20000), [](const glm::dvec3&) { return A; }, "mixed cells");
}

// A quadratic field on tetrahedra: the linear interpolant's gradient differs from cell to
// cell, so a point must get that of a cell holding it (taking the neighbour at a face, as
// VTK's cell tolerance allows, fails here), by finite differences of VTK's own
// interpolation in that cell. Both the fast path and the locator.
TEST(SamplerNormals, QuadraticFieldOnTetrahedraTakesTheCellHoldingThePoint)
{
  auto grid = testdata::MakeGradedTetrahedra(
    5, 3.0, [](double x, double y, double z) { return 1.0 + x * x + 2.0 * y * y - z * z + x * z; });
  for (bool fast : { true, false })
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetNumberOfPoints(3000);
    sampler->SetUseTetrahedralFastPath(fast);
    sampler->GenerateNormalsOn();
    auto out = Sample(grid, sampler);
    vtkFloatArray* normals = NormalsOf(out);
    vtkFloatArray* magnitudes = MagnitudesOf(out);
    ASSERT_NE(normals, nullptr);
    int distinct = 0;
    double worst = 0.0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      const glm::dvec3 x = PointOf(out, i);
      const glm::dvec3 got = -NormalOf(normals, i) * static_cast<double>(magnitudes->GetValue(i));
      double nearest = std::numeric_limits<double>::infinity();
      // Within rounding of a face, either cell holds the point.
      for (vtkIdType c : CellsHolding(grid, x, 1e-9))
      {
        const glm::dvec3 g = DifferencedGradient(grid, c, x, 1e-3);
        nearest = std::min(nearest, glm::length(got - g) / glm::length(g));
      }
      worst = std::max(worst, nearest);
      distinct += i > 0 && NormalOf(normals, i) != NormalOf(normals, 0) ? 1 : 0;
    }
    EXPECT_LT(worst, 1e-5) << (fast ? "fast path" : "locator");
    EXPECT_GT(distinct, out->GetNumberOfPoints() / 2); // the field does vary
  }
}

// Cell data is piecewise constant: the gradient is that of the point data
// vtkCellDataToPointData gives, which for a linear cell field is exact at points inside
// the grid (the mean of the cell centres around a point is the point). Points in the cells
// along the boundary see the one-sided mean and are left out.
TEST(SamplerNormals, CellDataUsesThePointDataCellDataToPointDataGives)
{
  for (const glm::dmat3& r : { glm::dmat3(1.0), Rotation() })
  {
    auto image = OrientedImage(r, Linear, true);
    auto out = SampleWithNormals(image, 20000, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS);
    const int* dims = image->GetDimensions();
    auto inner = Subset(out,
      [&](const glm::dvec3& x)
      {
        double p[3] = { x.x, x.y, x.z }, ijk[3];
        image->TransformPhysicalPointToContinuousIndex(p, ijk);
        bool interior = true;
        for (int a = 0; a < 3; ++a)
        {
          interior = interior && ijk[a] > 1.0 && ijk[a] < dims[a] - 2.0;
        }
        return interior;
      });
    ExpectGradients(
      inner, [](const glm::dvec3&) { return A; }, "cell data, interior");
  }
}

// The pass is a function of each point alone: one thread and two give the same bits, on
// each kind of grid.
TEST(SamplerNormals, OneThreadAndTwoGiveTheSameNormals)
{
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto smooth = [](double x, double y, double z) { return Smooth(x / 4, y / 4, z / 4); };
  std::vector<vtkSmartPointer<vtkDataSet>> grids = { testdata::MakeImage(
                                                       dims, origin, spacing, smooth),
    testdata::MakeGradedTetrahedra(5, 2.0, smooth),
    testdata::MakeMixedCells(smooth),
    OrientedImage(Rotation(), smooth) };
  for (vtkDataSet* grid : grids)
  {
    auto one = SampleWithNormals(grid, 20000, 1);
    auto two = SampleWithNormals(grid, 20000, 2);
    EXPECT_TRUE(SameFloats(NormalsOf(one), NormalsOf(two))) << grid->GetClassName();
    EXPECT_TRUE(SameFloats(MagnitudesOf(one), MagnitudesOf(two))) << grid->GetClassName();
  }
}

// A zero gradient gives the normal (0, 0, 0) and magnitude 0.
TEST(SamplerNormals, AConstantFieldHasNoNormal)
{
  const int dims[3] = { 5, 5, 5 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto image =
    testdata::MakeImage(dims, origin, spacing, [](double, double, double) { return 1.0; });
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(testdata::IdentityFunction());
  sampler->SetNumberOfPoints(2000);
  sampler->GenerateNormalsOn();
  auto out = Sample(image, sampler);
  ASSERT_EQ(out->GetNumberOfPoints(), 2000);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(NormalOf(NormalsOf(out), i), glm::dvec3(0.0));
    ASSERT_EQ(MagnitudesOf(out)->GetValue(i), 0.0f);
  }
}

// A composite's leaves overlap here, each with its own linear field: each point gets the
// gradient of its own leaf (CompositeIndex), never the other's.
TEST(SamplerNormals, EachLeafsPointsFromTheirOwnLeaf)
{
  const int dims[3] = { 6, 6, 6 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 0.2, 0.2, 0.2 };
  const glm::dvec3 b(-0.5, 0.2, 1.1);
  auto first = testdata::MakeImage(dims, origin, spacing, Linear);
  auto second = testdata::MakeGradedTetrahedra(
    4, 1.0, [b](double x, double y, double z) { return 2.0 + glm::dot(b, glm::dvec3(x, y, z)); });
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetBlock(0, first);
  blocks->SetBlock(1, second);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(blocks);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  sampler->SetNumberOfPoints(20000);
  sampler->GenerateNormalsOn();
  sampler->Update();
  vtkPolyData* out = sampler->GetOutput();
  auto* leaf = vtkUnsignedIntArray::SafeDownCast(out->GetPointData()->GetArray("CompositeIndex"));
  ASSERT_NE(leaf, nullptr);
  const unsigned int firstIndex = leaf->GetValue(0);
  int seen[2] = { 0, 0 };
  double worst = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const bool isFirst = leaf->GetValue(i) == firstIndex;
    ++seen[isFirst ? 0 : 1];
    const glm::dvec3 g = isFirst ? A : b;
    worst = std::max(worst, glm::length(NormalOf(NormalsOf(out), i) + g / glm::length(g)));
  }
  EXPECT_GT(seen[0], 1000);
  EXPECT_GT(seen[1], 1000);
  EXPECT_LT(worst, Relative);
}
