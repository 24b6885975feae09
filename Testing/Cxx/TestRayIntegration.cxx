// Specifications of metropolis::IntegrateRays (Testing/Reference/RayIntegration.h), the
// deterministic integrator of the three rendering models' per-pixel limits: at high order
// it equals the exact column limits (computed here cell by cell, independently of the
// density classes) on the accumulator tests' scene; it is exact for polynomials in closed
// form; one ray per pixel with the midpoint rule converges at second order in the step;
// tetrahedra split from the voxels give the voxels' limits where the interpolants agree;
// and metropolis::IntegrateEmissionAbsorption, the emission-absorption integral of a volume
// ray caster, matches its closed form through a slab at second order in the step.
#include "SamplerTestData.h"

#include "DensityField.h"
#include "ImagePlane.h"
#include "RayIntegration.h"
#include "RegularGridDensity.h"
#include "TetrahedralMeshDensity.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

namespace
{

using metropolis::RayIntegrals;
using metropolis::RayRule;
using metropolis::RaySettings;

// The accumulator tests' scene (TestAccumulator.cxx): rho = max(0, g) at the vertices of
// 24 x 20 x 9 unit voxels, trilinear in each; g falls to zero between z = 3 and z = 9.
constexpr int NX = 24;
constexpr int NY = 20;
constexpr int NZ = 9;
constexpr double A = 50.0;

double G(double x, double y, double z)
{
  return std::max(0.0, 1.0 + 0.5 * std::sin(x / 4.0) * std::cos(y / 5.0) - z / 6.0);
}

vtkSmartPointer<vtkImageData> Image(const testdata::Field& f,
  const int dims[3],
  const double origin[3],
  const double spacing[3])
{
  return testdata::MakeImage(dims, origin, spacing, f);
}

vtkSmartPointer<vtkImageData> SceneImage(const testdata::Field& f = G)
{
  const int dims[3] = { NX + 1, NY + 1, NZ + 1 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  return Image(f, dims, origin, spacing);
}

// Pre-classified field with rho = the point array "f" (an identity transfer function).
metropolis::DensityField FieldOf(vtkDataSet* data)
{
  metropolis::DensityField field;
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
  {
    field.Scalar.push_back(f->GetComponent(i, 0));
    field.Density.push_back(f->GetComponent(i, 0));
  }
  return field;
}

metropolis::RegularGridDensity GridOf(vtkImageData* image, const metropolis::DensityField& field)
{
  const double* o = image->GetOrigin();
  const double* s = image->GetSpacing();
  return metropolis::RegularGridDensity(
    image->GetDimensions(), glm::dvec3(o[0], o[1], o[2]), glm::dvec3(s[0], s[1], s[2]), field);
}

metropolis::ImagePlane Plane(vtkDataSet* data,
  int w,
  int h,
  const glm::dvec3& direction = glm::dvec3(0, 0, -1),
  const glm::dvec3& up = glm::dvec3(0, 1, 0))
{
  metropolis::ImagePlane plane;
  EXPECT_TRUE(plane.Set(direction, up, data->GetBounds(), w, h));
  return plane;
}

RaySettings Settings(int side, double step, RayRule rule, int q = 1, int threads = 0)
{
  RaySettings s;
  s.RaysPerSide = side;
  s.Step = step;
  s.Rule = rule;
  s.GaussNodes = q;
  s.AttenuationA = A;
  s.NumberOfThreads = threads;
  return s;
}

// ---------------------------------------------------------------------------------------
// The exact limits of the scene, cell by cell as in TestAccumulator.cxx: trilinear rho
// from the eight vertex values, 3 x 3 x 10 Gauss points per voxel.
struct Column
{
  double I1 = 0, I2 = 0, W1 = 0, W2 = 0, ZMax = -INFINITY;
};

std::vector<Column> ExactColumns(vtkImageData* image)
{
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  std::vector<double> gx, wx, gz, wz;
  metropolis::GaussLegendre01(3, gx, wx);
  metropolis::GaussLegendre01(10, gz, wz);
  std::vector<Column> columns(NX * NY);
  for (int j = 0; j < NY; ++j)
  {
    for (int i = 0; i < NX; ++i)
    {
      Column& col = columns[i + NX * j];
      double v[NZ][8];
      for (int k = 0; k < NZ; ++k)
      {
        bool positive = false;
        for (int b = 0; b < 8; ++b)
        {
          int ijk[3] = { i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1) };
          v[k][b] = f->GetComponent(image->ComputePointId(ijk), 0);
          positive = positive || v[k][b] > 0.0;
        }
        // z_max: the top face of the highest voxel with a positive vertex.
        col.ZMax = positive ? k + 1.0 : col.ZMax;
      }
      for (int k = 0; k < NZ; ++k)
      {
        for (int a = 0; a < 3; ++a)
        {
          for (int b = 0; b < 3; ++b)
          {
            for (int c = 0; c < 10; ++c)
            {
              const double s = gx[a], t = gx[b], u = gz[c];
              double rho = 0.0;
              for (int q = 0; q < 8; ++q)
              {
                rho += v[k][q] * ((q & 1) ? s : 1 - s) * (((q >> 1) & 1) ? t : 1 - t) *
                       (((q >> 2) & 1) ? u : 1 - u);
              }
              const double weight = wx[a] * wx[b] * wz[c];
              const double d = col.ZMax - (k + u);
              const double w = A / (d * d + A);
              col.I1 += weight * rho;
              col.I2 += weight * rho * rho;
              col.W1 += weight * w * rho;
              col.W2 += weight * w * rho * rho;
            }
          }
        }
      }
    }
  }
  return columns;
}

std::vector<double> ZMaxOf(const std::vector<Column>& columns)
{
  std::vector<double> z;
  for (const Column& c : columns)
  {
    z.push_back(c.ZMax);
  }
  return z;
}

double Relative(double value, double exact)
{
  return std::abs(value - exact) / std::abs(exact);
}

// int_a^b (1 + x / c) dx and int_a^b (1 + x / c)^2 dx.
double Linear1(double a, double b, double c)
{
  return (b - a) + (b * b - a * a) / (2 * c);
}
double Linear2(double a, double b, double c)
{
  return c / 3.0 * (std::pow(1 + b / c, 3) - std::pow(1 + a / c, 3));
}

} // namespace

// (a) Pixels = voxel columns, segments = cells, Gauss 3 x 3 x 10: the integrator equals the
// cell-by-cell exact limits (the same nodes; only the summation order and the density
// class's interpolation differ), and its result does not depend on the thread count.
TEST(RayIntegration, HighOrderEqualsTheExactLimits)
{
  auto image = SceneImage();
  const std::vector<Column> exact = ExactColumns(image);
  const std::vector<double> zmax = ZMaxOf(exact);
  const metropolis::DensityField field = FieldOf(image);
  const auto density = GridOf(image, field);
  const metropolis::ImagePlane plane = Plane(image, NX, NY);
  const RayIntegrals r = metropolis::IntegrateRays(
    density, plane, image->GetBounds(), zmax.data(), Settings(3, 1.0, RayRule::Gauss, 10));
  ASSERT_EQ(r.I1.size(), exact.size());
  EXPECT_EQ(r.PixelArea, 1.0);
  EXPECT_EQ(r.Samples, static_cast<std::uint64_t>(NX * NY * 9 * NZ * 10));
  double worst = 0.0;
  for (std::size_t p = 0; p < exact.size(); ++p)
  {
    const Column& c = exact[p];
    worst = std::max({ worst,
      Relative(r.I1[p], c.I1),
      Relative(r.I2[p], c.I2),
      Relative(r.W1[p], c.W1),
      Relative(r.W2[p], c.W2) });
    EXPECT_NEAR(r.XRay(p), c.I1, 1e-10 * c.I1);
    EXPECT_NEAR(r.Illuminant(p), c.I2 / c.I1, 1e-10 * c.I2 / c.I1);
    EXPECT_NEAR(r.Attenuated(p), c.W2 / c.W1, 1e-10 * c.W2 / c.W1);
  }
  std::cout << "largest relative difference to the exact limits: " << worst << "\n";
  EXPECT_LT(worst, 1e-10);
  // Deterministic: one thread and two give the same bits.
  const RayIntegrals one = metropolis::IntegrateRays(
    density, plane, image->GetBounds(), zmax.data(), Settings(3, 1.0, RayRule::Gauss, 10, 1));
  const RayIntegrals two = metropolis::IntegrateRays(
    density, plane, image->GetBounds(), zmax.data(), Settings(3, 1.0, RayRule::Gauss, 10, 2));
  EXPECT_EQ(one.I1, two.I1);
  EXPECT_EQ(one.I2, two.I2);
  EXPECT_EQ(one.W1, two.W1);
  EXPECT_EQ(one.W2, two.W2);
}

// (b) rho = (1 + x/4)(1 + y/5)(1 + z/3) is trilinear, so the grid's interpolant is rho
// itself, on a grid with non-unit spacing and pixels that do not match the cells.
// One ray at the pixel centre with the midpoint rule at any step gives the X-ray limit
// exactly (rho is linear along each axis); 2 x 2 rays with 2 Gauss nodes per segment give
// int rho^2 (degree 2 per axis) and so the illuminant limit exactly. Along z and along x.
TEST(RayIntegration, ExactForAPolynomialDensity)
{
  const double cx = 4, cy = 5, cz = 3;
  const auto f = [=](double x, double y, double z)
  { return (1 + x / cx) * (1 + y / cy) * (1 + z / cz); };
  const int dims[3] = { 13, 11, 7 };
  const double origin[3] = { -1.0, 2.0, 0.5 };
  const double spacing[3] = { 0.5, 0.75, 1.25 };
  auto image = Image(f, dims, origin, spacing);
  const double* b = image->GetBounds();
  const metropolis::DensityField field = FieldOf(image);
  const auto density = GridOf(image, field);
  struct View
  {
    glm::dvec3 Direction, Up;
    int U, V, Depth; // the world axes of u, v and depth
  };
  const View views[2] = { { { 0, 0, -1 }, { 0, 1, 0 }, 0, 1, 2 },
    { { -1, 0, 0 }, { 0, 0, 1 }, 1, 2, 0 } };
  const double c[3] = { cx, cy, cz };
  for (const View& view : views)
  {
    const int w = 5, h = 3;
    const metropolis::ImagePlane plane = Plane(image, w, h, view.Direction, view.Up);
    const RayIntegrals mid =
      metropolis::IntegrateRays(density, plane, b, nullptr, Settings(1, 0.7, RayRule::Midpoint));
    const RayIntegrals gauss =
      metropolis::IntegrateRays(density, plane, b, nullptr, Settings(2, 0.9, RayRule::Gauss, 2));
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        const std::size_t p = static_cast<std::size_t>(i + w * j);
        const double u0 = b[2 * view.U] + i * plane.Du, u1 = u0 + plane.Du;
        const double v0 = b[2 * view.V] + j * plane.Dv, v1 = v0 + plane.Dv;
        const double z0 = b[2 * view.Depth], z1 = b[2 * view.Depth + 1];
        const double i1 =
          Linear1(u0, u1, c[view.U]) * Linear1(v0, v1, c[view.V]) * Linear1(z0, z1, c[view.Depth]);
        const double i2 =
          Linear2(u0, u1, c[view.U]) * Linear2(v0, v1, c[view.V]) * Linear2(z0, z1, c[view.Depth]);
        const double area = plane.Du * plane.Dv;
        EXPECT_NEAR(mid.XRay(p), i1 / area, 1e-12 * i1 / area) << "pixel " << p;
        EXPECT_NEAR(gauss.XRay(p), i1 / area, 1e-12 * i1 / area) << "pixel " << p;
        EXPECT_NEAR(gauss.Illuminant(p), i2 / i1, 1e-12 * i2 / i1) << "pixel " << p;
        // The midpoint rule is not exact for rho^2: the test above is not vacuous.
        EXPECT_GT(Relative(mid.I2[p], i2), 1e-6) << "pixel " << p;
      }
    }
  }
}

// (c) One ray per pixel, midpoint (and trapezoid) rule with steps h = 1, 1/2, 1/4 on the
// scene, against the same ray integrated exactly (10 Gauss nodes per cell). Along the ray
// rho is linear in each cell, so rho is integrated exactly at every step that divides the
// cells; rho^2 is quadratic in each cell, so the error is exactly -(h^2/24) sum f'' (the
// trapezoid rule: +h^2/12 sum f''): the ratio of errors when h halves is 4 to rounding.
// w rho and w rho^2 are smooth in each cell; Euler-Maclaurin gives the ratio
// 4 (1 + c h^2) / (1 + c h^2 / 4) with c = -(7/240) [g''']/[g'], and w varies on the
// scale sqrt(a) ~ 7 cells, rho on 6: |c| < 0.01, so the ratio is 4 within 0.05 at h <= 1.
TEST(RayIntegration, OneRayMidpointIsSecondOrder)
{
  auto image = SceneImage();
  const std::vector<double> zmax = ZMaxOf(ExactColumns(image));
  const metropolis::DensityField field = FieldOf(image);
  const auto density = GridOf(image, field);
  const metropolis::ImagePlane plane = Plane(image, NX, NY);
  const double* b = image->GetBounds();
  const RayIntegrals ref =
    metropolis::IntegrateRays(density, plane, b, zmax.data(), Settings(1, 1.0, RayRule::Gauss, 10));
  for (RayRule rule : { RayRule::Midpoint, RayRule::Trapezoid })
  {
    const char* name = rule == RayRule::Midpoint ? "midpoint" : "trapezoid";
    double previous[3] = { 0, 0, 0 };
    for (int level = 0; level < 3; ++level)
    {
      const double h = 1.0 / (1 << level);
      const RayIntegrals r =
        metropolis::IntegrateRays(density, plane, b, zmax.data(), Settings(1, h, rule));
      double e[3] = { 0, 0, 0 }; // signed error sums of I2, W1, W2
      double x = 0.0;            // largest relative X-ray error
      for (std::size_t p = 0; p < ref.I1.size(); ++p)
      {
        x = std::max(x, Relative(r.I1[p], ref.I1[p]));
        e[0] += r.I2[p] - ref.I2[p];
        e[1] += r.W1[p] - ref.W1[p];
        e[2] += r.W2[p] - ref.W2[p];
      }
      EXPECT_LT(x, 1e-12) << name << " h=" << h;
      std::cout << name << " h=" << h << ": X-ray " << x << ", error sums I2 " << e[0] << " W1 "
                << e[1] << " W2 " << e[2];
      if (level > 0)
      {
        const double ratios[3] = { previous[0] / e[0], previous[1] / e[1], previous[2] / e[2] };
        std::cout << ", ratios " << ratios[0] << " " << ratios[1] << " " << ratios[2];
        EXPECT_NEAR(ratios[0], 4.0, 1e-6) << name << " h=" << h;
        EXPECT_NEAR(ratios[1], 4.0, 0.05) << name << " h=" << h;
        EXPECT_NEAR(ratios[2], 4.0, 0.05) << name << " h=" << h;
      }
      std::cout << "\n";
      // The midpoint rule under-, the trapezoid rule over-estimates int rho^2 (convex).
      EXPECT_TRUE(rule == RayRule::Midpoint ? e[0] < 0 : e[0] > 0) << name;
      std::copy(e, e + 3, previous);
    }
  }
}

// (d) The voxels split into six Kuhn tetrahedra each: the tetrahedra's interpolant is
// linear per tetrahedron, the voxels' trilinear, so they agree where the vertex values
// come from a linear field. Then every limit is the same (and X-ray is the closed form:
// the column's volume times rho at its centroid). For the scene's g they differ.
TEST(RayIntegration, TetrahedraGiveTheVoxelsLimits)
{
  const auto linear = [](double x, double y, double z) { return 1 + x / 10 + y / 20 - z / 12; };
  for (int pass = 0; pass < 2; ++pass)
  {
    const testdata::Field f = pass == 0 ? testdata::Field(linear) : testdata::Field(G);
    auto image = SceneImage(f);
    auto tets = testdata::MakeTensorGrid(testdata::UniformCoordinates(NX, NX),
      testdata::UniformCoordinates(NY, NY),
      testdata::UniformCoordinates(NZ, NZ),
      f);
    std::vector<double> points(3 * tets->GetNumberOfPoints());
    for (vtkIdType i = 0; i < tets->GetNumberOfPoints(); ++i)
    {
      tets->GetPoint(i, points.data() + 3 * i);
    }
    std::vector<std::int64_t> ids;
    for (vtkIdType c = 0; c < tets->GetNumberOfCells(); ++c)
    {
      const vtkIdType* cell;
      vtkIdType n;
      tets->GetCellPoints(c, n, cell);
      ids.insert(ids.end(), cell, cell + n);
    }
    const metropolis::DensityField imageField = FieldOf(image);
    const metropolis::DensityField tetField = FieldOf(tets);
    const auto grid = GridOf(image, imageField);
    const metropolis::TetrahedralMeshDensity mesh(
      points.data(), tets->GetNumberOfPoints(), ids.data(), tets->GetNumberOfCells(), tetField);
    const std::vector<double> zmax(NX * NY, NZ);
    const metropolis::ImagePlane plane = Plane(image, NX, NY);
    const RaySettings s = Settings(3, 1.0, RayRule::Gauss, 10);
    const RayIntegrals rv =
      metropolis::IntegrateRays(grid, plane, image->GetBounds(), zmax.data(), s);
    const RayIntegrals rt =
      metropolis::IntegrateRays(mesh, plane, tets->GetBounds(), zmax.data(), s);
    double worst = 0.0;
    for (std::size_t p = 0; p < rv.I1.size(); ++p)
    {
      for (int model = 0; model < 3; ++model)
      {
        worst = std::max(worst, Relative(rt.Estimate(model, p), rv.Estimate(model, p)));
      }
      if (pass == 0)
      {
        const double x = (p % NX) + 0.5, y = (p / NX) + 0.5;
        EXPECT_NEAR(rv.XRay(p), NZ * linear(x, y, 0.5 * NZ), 1e-12 * rv.XRay(p));
      }
    }
    std::cout << (pass == 0 ? "linear field" : "scene g") << ": tetrahedra vs voxels, largest "
              << "relative difference " << worst << "\n";
    if (pass == 0)
    {
      EXPECT_LT(worst, 1e-10);
    }
    else
    {
      // Different interpolants: the comparison above is not vacuous.
      EXPECT_GT(worst, 1e-4);
    }
  }
}

namespace
{
// A box of constant extinction sigma whose scalar is the world z: its colour, linear in the
// scalar, is linear in depth.
struct Slab
{
  struct Cursor
  {
  };
  double Sigma = 1.0;
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  Cursor NewCursor() const { return {}; }
  bool Evaluate(const glm::dvec3& x, Cursor&, metropolis::Evaluation& e) const
  {
    for (int a = 0; a < 3; ++a)
    {
      if (x[a] < this->Bounds[2 * a] || x[a] > this->Bounds[2 * a + 1])
      {
        return false;
      }
    }
    e.Density = this->Sigma;
    e.Scalar = x.z;
    return true;
  }
};
} // namespace

// (e) The emission-absorption integral of a ray caster: through a slab of constant sigma
// with a colour c = c0 + c1 z, seen down -z (t = zhi - z from the front, L = 3 deep),
//   C = a (1 - e^{-sigma L}) + b (1 - e^{-sigma L} (1 + sigma L)) / sigma,
//   a = c0 + c1 zhi, b = -c1, and Alpha = 1 - e^{-sigma L}.
// Alpha is exact at any step (sigma is constant on every slice); C converges at second
// order with the midpoint rule: each slice's error is -c1 sigma^2 h^3 / 12 times its
// transmittance, so the error falls 4-fold when the step halves (3.9995 to 4.0000 at the
// steps below, where sigma h <= 0.1). Optical depths 0.1 (thin), 1 and 10 (nearly opaque).
TEST(RayIntegration, EmissionAbsorptionMatchesTheClosedForm)
{
  Slab slab;
  const double bounds[6] = { 0, 4, 0, 3, -1, 2 };
  std::copy(bounds, bounds + 6, slab.Bounds);
  const double L = 3.0, zhi = 2.0;
  const glm::dvec3 c0(0.2, 0.9, 0.5), c1(0.1, -0.2, 0.0);
  const auto colorOf = [&](double s) { return c0 + c1 * s; };
  metropolis::ImagePlane plane;
  ASSERT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, 4, 3));
  for (double tau : { 0.1, 1.0, 10.0 })
  {
    slab.Sigma = tau / L;
    const double s = slab.Sigma;
    const double transmitted = std::exp(-s * L);
    const glm::dvec3 a = c0 + c1 * zhi, b = -c1;
    const glm::dvec3 exact =
      a * (1.0 - transmitted) + b * ((1.0 - transmitted * (1.0 + s * L)) / s);
    const int n0 = std::max(16, static_cast<int>(std::ceil(10.0 * tau)));
    double errors[3][2];
    for (int level = 0; level < 3; ++level)
    {
      const RaySettings settings = Settings(1, L / (n0 << level), RayRule::Midpoint);
      const metropolis::EmissionAbsorption ea =
        metropolis::IntegrateEmissionAbsorption(slab, plane, bounds, settings, colorOf);
      for (std::size_t p = 0; p < ea.Alpha.size(); ++p)
      {
        EXPECT_NEAR(ea.Alpha[p], 1.0 - transmitted, 1e-13) << "tau " << tau << " pixel " << p;
        EXPECT_EQ(ea.Color[3 * p], ea.Color[0]); // every pixel sees the same slab
      }
      for (int channel = 0; channel < 2; ++channel)
      {
        errors[level][channel] = ea.Color[static_cast<std::size_t>(channel)] - exact[channel];
      }
      // The blue channel is constant: exact at any step.
      EXPECT_NEAR(ea.Color[2], exact[2], 1e-13) << "tau " << tau;
    }
    for (int channel = 0; channel < 2; ++channel)
    {
      for (int level = 0; level + 1 < 3; ++level)
      {
        const double ratio = errors[level][channel] / errors[level + 1][channel];
        EXPECT_NEAR(ratio, 4.0, 0.01) << "tau " << tau << " channel " << channel;
      }
      // And the error is small: below 1e-3 of the colour at the coarsest step.
      EXPECT_LT(std::abs(errors[0][channel]), 1e-3 * std::abs(exact[channel])) << "tau " << tau;
    }
  }
}
