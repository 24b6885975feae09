// Unit tests of the image plane and the rendering models' sums, without a pipeline. The
// points are exact independent draws from a trilinear density on a regular grid, so the
// noise of each pixel is multinomial and the thresholds follow from it.
#include "Core/BuildSamplingTables.h"
#include "Core/ImagePlane.h"
#include "Core/MetropolisRandom.h"
#include "Core/ParticleAccumulator.h"
#include "Core/RegularGridDensity.h"
#include "Core/SamplingTables.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace metropolis;

// The default view maps world x and y to the plane and z to depth; the plane covers the
// bounds; a point on the far edge belongs to the last pixel.
TEST(ImagePlane, DefaultViewAndEdges)
{
  const double bounds[6] = { -1, 3, 0, 2, 5, 9 };
  ImagePlane plane;
  ASSERT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, 4, 2));
  EXPECT_EQ(plane.Right, glm::dvec3(1, 0, 0));
  EXPECT_EQ(plane.Up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(plane.Project({ 1, 2, 7 }), glm::dvec3(1, 2, 7));
  EXPECT_DOUBLE_EQ(plane.U0, -1.0);
  EXPECT_DOUBLE_EQ(plane.Du, 1.0);
  EXPECT_DOUBLE_EQ(plane.Dv, 1.0);
  EXPECT_EQ(plane.Pixel(plane.Project({ -1, 0, 5 })), 0);
  EXPECT_EQ(plane.Pixel(plane.Project({ 3, 2, 9 })), 7);
  EXPECT_EQ(plane.Pixel(plane.Project({ 0.5, 1.5, 6 })), 1 + 4 * 1);
  EXPECT_EQ(plane.Pixel(plane.Project({ 3.5, 1, 6 })), -1);
  EXPECT_FALSE(plane.Set({ 0, 1, 0 }, { 0, 1, 0 }, bounds, 4, 2));
  EXPECT_FALSE(plane.Set({ 0, 0, 0 }, { 0, 1, 0 }, bounds, 4, 2));
  EXPECT_FALSE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, 0, 2));
}

// Any view: the axes are orthonormal and right-handed (right x up = -direction), and every
// point of the bounding box lands in a pixel.
TEST(ImagePlane, ObliqueViewsCoverTheBounds)
{
  const double bounds[6] = { 0, 10, -2, 3, 1, 4 };
  RandomStream rng(8);
  for (int trial = 0; trial < 50; ++trial)
  {
    const glm::dvec3 d(rng.Symmetric(), rng.Symmetric(), rng.Symmetric());
    ImagePlane plane;
    ASSERT_TRUE(plane.Set(d, { 0.3, 1, 0.1 }, bounds, 37, 23));
    EXPECT_NEAR(glm::dot(plane.Right, plane.Up), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(plane.Right), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(plane.Up), 1.0, 1e-12);
    const glm::dvec3 back = glm::cross(plane.Right, plane.Up);
    EXPECT_NEAR(glm::dot(back, plane.Direction), -1.0, 1e-12);
    for (int i = 0; i < 2000; ++i)
    {
      const glm::dvec3 x(10 * rng.Uniform(), -2 + 5 * rng.Uniform(), 1 + 3 * rng.Uniform());
      ASSERT_GE(plane.Pixel(plane.Project(x)), 0);
    }
    for (int c = 0; c < 8; ++c)
    {
      const glm::dvec3 corner(
        bounds[c & 1], bounds[2 + ((c >> 1) & 1)], bounds[4 + ((c >> 2) & 1)]);
      ASSERT_GE(plane.Pixel(plane.Project(corner)), 0);
    }
  }
}

namespace
{
// rho on a 9x8x6-point unit grid, exact limits per voxel column (pixels = columns).
struct Scene
{
  int Dims[3] = { 9, 8, 6 };
  DensityField Field;
  std::vector<double> Column;     ///< integral of rho over each column / column area
  std::vector<double> Illuminant; ///< integral of rho^2 / integral of rho per column
  double Mass = 0.0;

  Scene()
  {
    for (int k = 0; k < Dims[2]; ++k)
    {
      for (int j = 0; j < Dims[1]; ++j)
      {
        for (int i = 0; i < Dims[0]; ++i)
        {
          const double v =
            std::max(0.0, std::sin(0.7 * i + 0.2) * std::cos(0.5 * j) + 0.3 * k / 5.0);
          this->Field.Scalar.push_back(v);
          this->Field.Density.push_back(v);
        }
      }
    }
    // Trilinear box of unit size: int w_a w_b = prod over axes (1/3 same bit, 1/6 else).
    const int nx = Dims[0] - 1;
    const int ny = Dims[1] - 1;
    std::vector<double> rho2(nx * ny, 0.0);
    this->Column.assign(nx * ny, 0.0);
    for (int k = 0; k + 1 < Dims[2]; ++k)
    {
      for (int j = 0; j < ny; ++j)
      {
        for (int i = 0; i < nx; ++i)
        {
          double r[8];
          for (int b = 0; b < 8; ++b)
          {
            r[b] = this->Field.Density[(i + (b & 1)) +
                                       Dims[0] * ((j + ((b >> 1) & 1)) + Dims[1] * (k + (b >> 2)))];
          }
          double sum = 0.0;
          double square = 0.0;
          for (int a = 0; a < 8; ++a)
          {
            sum += r[a] / 8.0;
            for (int b = 0; b < 8; ++b)
            {
              double w = 1.0;
              for (int axis = 0; axis < 3; ++axis)
              {
                w *= ((a >> axis) & 1) == ((b >> axis) & 1) ? 1.0 / 3.0 : 1.0 / 6.0;
              }
              square += w * r[a] * r[b];
            }
          }
          this->Column[i + nx * j] += sum;
          rho2[i + nx * j] += square;
          this->Mass += sum;
        }
      }
    }
    for (std::size_t p = 0; p < rho2.size(); ++p)
    {
      this->Illuminant.push_back(this->Column[p] > 0 ? rho2[p] / this->Column[p] : 0.0);
    }
  }
};

double RelativeError(const std::vector<double>& estimate, const std::vector<double>& exact)
{
  double num = 0.0;
  double den = 0.0;
  for (std::size_t p = 0; p < exact.size(); ++p)
  {
    num += (estimate[p] - exact[p]) * (estimate[p] - exact[p]);
    den += exact[p] * exact[p];
  }
  return std::sqrt(num / den);
}

std::vector<double> Render(const Scene& scene,
  RenderingModel model,
  std::uint64_t n,
  std::uint64_t seed,
  double attenuation = 50.0,
  PixelSums* out = nullptr)
{
  const RegularGridDensity density(scene.Dims, glm::dvec3(0.0), glm::dvec3(1.0), scene.Field);
  const SamplingTables tables = BuildSamplingTables(density, 1);
  RandomStream rng(seed);
  std::vector<glm::dvec3> x;
  std::vector<Evaluation> e;
  EXPECT_TRUE(DrawExact(density, tables, rng, n, x, e));
  std::vector<double> rho(n);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    rho[i] = e[i].Density;
  }
  const double bounds[6] = { 0, 8, 0, 7, 0, 5 };
  ImagePlane plane;
  EXPECT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, 8, 7));
  PixelSums sums;
  sums.Model = model;
  auto at = [&](std::uint64_t i) { return x[i]; };
  if (model == RenderingModel::AttenuatedIlluminant)
  {
    sums.ZMax = ZMaxFromPoints(plane, n, at);
  }
  Accumulate(plane, n, at, rho.data(), attenuation, sums);
  EXPECT_EQ(sums.Outside, 0u) << "every point lands in the image";
  std::uint64_t counted = 0;
  for (auto c : sums.Count)
  {
    counted += c;
  }
  EXPECT_EQ(counted, sums.Count.empty() ? 0 : n) << "the counts sum to N";
  EXPECT_NEAR(tables.TotalMass, scene.Mass, 1e-12 * scene.Mass);
  std::vector<double> estimate;
  std::vector<double> intensity;
  FinishImage(sums, n, tables.TotalMass, plane.Du * plane.Dv, 255.0, estimate, intensity);
  for (double c : intensity)
  {
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 255.0);
  }
  if (out)
  {
    *out = sums;
  }
  return estimate;
}
}

// The RMS relative error over 8 independent images, so that one lucky image cannot decide
// a convergence ratio (one image's squared error over 56 pixels scatters by ~20%; eight,
// by ~7%).
static double RmsError(const Scene& scene,
  RenderingModel model,
  std::uint64_t n,
  std::uint64_t seed,
  const std::vector<double>& exact)
{
  double squared = 0.0;
  for (int r = 0; r < 8; ++r)
  {
    const double e = RelativeError(Render(scene, model, n, seed + 1000 * r), exact);
    squared += e * e / 8.0;
  }
  return std::sqrt(squared);
}

// X-ray (eq. 4) converges to the column integral of rho: the relative error at 4N is at
// most 0.6 times the error at N (1/sqrt(N) predicts 0.5), and each error is below 1.25
// times the multinomial prediction sqrt(sum (M/A)^2 p (1-p) / N) / ||exact||.
TEST(RenderingModels, XRayConvergesToTheColumnIntegral)
{
  const Scene scene;
  double previous = 0.0;
  for (std::uint64_t n : { 20000u, 80000u, 320000u })
  {
    const double error = RmsError(scene, RenderingModel::XRay, n, 10 + n, scene.Column);
    double predicted = 0.0;
    double norm = 0.0;
    for (double c : scene.Column)
    {
      const double p = c / scene.Mass;
      predicted += scene.Mass * scene.Mass * p * (1 - p) / n;
      norm += c * c;
    }
    predicted = std::sqrt(predicted / norm);
    std::cout << "X-ray N " << n << ": relative error " << error << " (predicted " << predicted
              << ")\n";
    EXPECT_LT(error, 1.25 * predicted);
    if (previous > 0.0)
    {
      EXPECT_LT(error, 0.6 * previous);
    }
    previous = error;
  }
}

// Illuminant (eq. 5) converges to int rho^2 / int rho over the column (exact for trilinear
// boxes): RMS error over 8 images at 4N at most 0.6 times the error at N.
TEST(RenderingModels, IlluminantConvergesToItsLimit)
{
  const Scene scene;
  double previous = 0.0;
  for (std::uint64_t n : { 20000u, 80000u, 320000u })
  {
    const double error = RmsError(scene, RenderingModel::Illuminant, n, 20 + n, scene.Illuminant);
    std::cout << "Illuminant N " << n << ": relative error " << error << "\n";
    // Per-pixel variance of the mean of rho is at most Var(rho)/N_p; with N_p >= N/100
    // and rho <= 1.3 the relative error stays below 0.05 already at N = 20000.
    EXPECT_LT(error, 0.05);
    if (previous > 0.0)
    {
      EXPECT_LT(error, 0.6 * previous);
    }
    previous = error;
  }
}

// A very large attenuation constant makes every weight 1 - O(d^2 / a): the attenuated
// model reproduces the illuminant one.
TEST(RenderingModels, LargeAttenuationIsIlluminant)
{
  const Scene scene;
  const auto illuminant = Render(scene, RenderingModel::Illuminant, 50000, 3);
  const auto attenuated = Render(scene, RenderingModel::AttenuatedIlluminant, 50000, 3, 1e12);
  for (std::size_t p = 0; p < illuminant.size(); ++p)
  {
    EXPECT_NEAR(attenuated[p], illuminant[p], 1e-9 * std::max(1.0, illuminant[p]));
  }
  // A small a weights the front: the estimate moves away from the illuminant one.
  const auto front = Render(scene, RenderingModel::AttenuatedIlluminant, 50000, 3, 0.5);
  EXPECT_GT(RelativeError(front, illuminant), 0.01);
}

// More than 2^24 points in one pixel are counted exactly (64-bit counts; a float count
// would stop at 2^24), and a cloud that lands in one pixel gives one bright pixel.
TEST(ParticleAccumulator, CountsAreExactBeyondFloatPrecision)
{
  const double bounds[6] = { 0, 1, 0, 1, 0, 1 };
  ImagePlane plane;
  ASSERT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, 2, 1));
  const std::uint64_t n = (std::uint64_t(1) << 25) + 3;
  std::vector<double> density(1, 0.5);
  PixelSums sums;
  sums.Model = RenderingModel::XRay;
  // Every point at the same place in pixel 0; density is read at index 0 only by the
  // illuminant models, so the X-ray run needs no per-point array.
  Accumulate(
    plane, n, [](std::uint64_t) { return glm::dvec3(0.25, 0.5, 0.5); }, density.data(), 50.0, sums);
  EXPECT_EQ(sums.Count[0], n);
  EXPECT_EQ(sums.Count[1], 0u);
  std::vector<double> estimate, intensity;
  FinishImage(sums, n, 2.0, 0.5, 255.0, estimate, intensity);
  EXPECT_DOUBLE_EQ(estimate[0], 4.0); // mass 2 over area 0.5
  EXPECT_EQ(intensity[0], 255.0);
  EXPECT_EQ(intensity[1], 0.0);
}

// AttenuationA at 1e-12 and 1e12: finite weights and estimates; empty pixels 0.
TEST(ParticleAccumulator, ExtremeAttenuation)
{
  const double bounds[6] = { 0, 4, 0, 4, 0, 4 };
  ImagePlane plane;
  ASSERT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, 4, 4));
  RandomStream rng(3);
  std::vector<glm::dvec3> points;
  std::vector<double> density;
  for (int i = 0; i < 5000; ++i)
  {
    points.emplace_back(2.0 * rng.Uniform(), 4.0 * rng.Uniform(), 4.0 * rng.Uniform());
    density.push_back(0.1 + rng.Uniform());
  }
  for (double a : { 1e-12, 1e12 })
  {
    PixelSums sums;
    sums.Model = RenderingModel::AttenuatedIlluminant;
    sums.ZMax = ZMaxFromPoints(plane, points.size(), [&](std::uint64_t i) { return points[i]; });
    Accumulate(
      plane, points.size(), [&](std::uint64_t i) { return points[i]; }, density.data(), a, sums);
    std::vector<double> estimate, intensity;
    FinishImage(sums, points.size(), 1.0, 1.0, 255.0, estimate, intensity);
    for (std::size_t p = 0; p < estimate.size(); ++p)
    {
      ASSERT_TRUE(std::isfinite(estimate[p]) && std::isfinite(intensity[p])) << a;
      const bool empty = (p % 4) >= 2; // x in [2, 4): no points
      EXPECT_EQ(estimate[p] == 0.0, empty) << "a " << a << " pixel " << p;
      EXPECT_GE(intensity[p], 0.0);
      EXPECT_LE(intensity[p], 255.0);
    }
  }
}
