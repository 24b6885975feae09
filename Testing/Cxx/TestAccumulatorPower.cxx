// Power tests of the accumulator: each is aimed at one
// plausible bug and fails on it. The accumulator is fed exact independent points whose
// positions and densities this file draws itself, from a density with closed-form
// marginals, so the expected values are exact (closed forms and this file's own
// Gauss-Legendre quadrature, not the code under test) and the noise is iid.
//
//   ExactScene.AllModelsMatchTheirLimitsToOnePercentOverFive  (X-ray area, sum-not-mean,
//       attenuation form a/(d+a); noise floor: a 1% per-pixel bias fails)
//   ExactScene.ConstantColumnsGiveTheExactMean                (Count + 1, sum-not-mean, area)
//   ExactScene.AttenuationWeightIsTheClosedForm               (a/(d+a), sign of d)
//   ExactScene.ZMaxIsTheExactFrontFace                        (z_max at the back face)
#include "Core/ImagePlane.h"
#include "Core/MetropolisRandom.h"
#include "Core/ParticleAccumulator.h"
#include "MetropolisSupportDepth.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace metropolis;

namespace
{
// Non-unit, non-square pixels: a pixel-area bug (x A instead of / A) changes X-ray by A^2.
constexpr double Du = 0.37;
constexpr double Dv = 1.9;
constexpr int W = 8;
constexpr int H = 5;
constexpr double L = 8.0; // column length along z; the viewer is at +z, z_max = L
constexpr double A = 2.25; // attenuation constant: sqrt(a) = 1.5, the column spans 5.3 sqrt(a)

// A linear factor c0 + c1 t on [0, T] (positive): its power integrals in closed form and
// its inverse CDF.
struct Linear
{
  double C0, C1, T;
  double operator()(double t) const { return this->C0 + this->C1 * t; }
  /// int_lo^hi f^k dt
  double Power(double lo, double hi, int k) const
  {
    return (std::pow((*this)(hi), k + 1) - std::pow((*this)(lo), k + 1)) / ((k + 1) * this->C1);
  }
  /// The t in [0, T] with int_0^t f = u int_0^T f.
  double Inverse(double u) const
  {
    const double f = u * (this->C0 * this->T + 0.5 * this->C1 * this->T * this->T);
    return 2.0 * f / (this->C0 + std::sqrt(this->C0 * this->C0 + 2.0 * this->C1 * f));
  }
};

// rho(x, y, z) = X(x) Y(y) Z(z) on [0, W Du] x [0, H Dv] x [0, L]; Z rises towards the
// viewer, so the attenuated model (which weighs the front) differs from the illuminant.
const Linear FX{ 1.0, 0.5 / (W * Du), W * Du };
const Linear FY{ 1.5, -0.5 / (H * Dv), H * Dv };
const Linear FZ{ 0.25, 1.0 / L, L };

double Weight(double z)
{
  const double d = L - z;
  return A / (d * d + A);
}

// int_0^L w(z)^m Z(z)^k dz by composite 5-point Gauss-Legendre on 400 panels (w varies on
// the scale sqrt(a) = 1.5 = 75 panels: the rule is exact to rounding).
double ZIntegral(int m, int k)
{
  static const double x[5] = { -0.9061798459386640, -0.5384693101056831, 0.0,
    0.5384693101056831, 0.9061798459386640 };
  static const double g[5] = { 0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
    0.4786286704993665, 0.2369268850561891 };
  const int panels = 400;
  const double h = L / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p)
  {
    for (int q = 0; q < 5; ++q)
    {
      const double z = h * (p + 0.5 + 0.5 * x[q]);
      sum += 0.5 * h * g[q] * std::pow(Weight(z), m) * std::pow(FZ(z), k);
    }
  }
  return sum;
}

struct Limits
{
  double Mass = 0.0;
  std::vector<double> Fraction;           ///< p: the pixel's share of the mass
  std::vector<double> XRay, XRaySigma;    ///< column integral / area; its sd at N
  std::vector<double> Illum, IllumSigma;  ///< int rho^2 / int rho; sd of the mean at N
  std::vector<double> Atten, AttenSigma;  ///< int w rho^2 / int w rho; delta-method sd at N
};

Limits ExactLimits(double n)
{
  Limits l;
  // The quadrature against the closed form int_0^L a / ((L - z)^2 + a) = sqrt(a) atan(L / sqrt(a)).
  EXPECT_NEAR(ZIntegral(1, 0), std::sqrt(A) * std::atan(L / std::sqrt(A)), 1e-12);
  double zk[4], zw[4], zw2[4];
  for (int k = 0; k < 4; ++k)
  {
    zk[k] = FZ.Power(0.0, L, k);
    zw[k] = ZIntegral(1, k);
    zw2[k] = ZIntegral(2, k);
  }
  l.Mass = FX.Power(0, FX.T, 1) * FY.Power(0, FY.T, 1) * zk[1];
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      double xy[4];
      for (int k = 1; k < 4; ++k)
      {
        xy[k] = FX.Power(i * Du, (i + 1) * Du, k) * FY.Power(j * Dv, (j + 1) * Dv, k);
      }
      const double mass = xy[1] * zk[1];
      const double p = mass / l.Mass;
      const double np = n * p;
      l.Fraction.push_back(p);
      l.XRay.push_back(mass / (Du * Dv));
      l.XRaySigma.push_back(l.Mass / (Du * Dv) * std::sqrt(p * (1 - p) / n));
      // Moments of a point of this pixel (density rho / mass): E[rho^k-1] = int rho^k / mass.
      const double mu = xy[2] * zk[2] / mass;
      const double second = xy[3] * zk[3] / mass;
      l.Illum.push_back(mu);
      l.IllumSigma.push_back(std::sqrt((second - mu * mu) / np));
      // Ratio estimator sum w rho / sum w: R = E[w rho] / E[w], and
      // Var ~ E[w^2 (rho - R)^2] / (N_p E[w]^2).
      const double ew = xy[1] * zw[1] / mass;
      const double ewr = xy[2] * zw[2] / mass;
      const double r = ewr / ew;
      const double e2 =
        (xy[3] * zw2[3] - 2.0 * r * xy[2] * zw2[2] + r * r * xy[1] * zw2[1]) / mass;
      l.Atten.push_back(r);
      l.AttenSigma.push_back(std::sqrt(e2 / np) / ew);
    }
  }
  return l;
}

ImagePlane ScenePlane()
{
  const double bounds[6] = { 0, W * Du, 0, H * Dv, 0, L };
  ImagePlane plane;
  EXPECT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, W, H));
  EXPECT_NEAR(plane.Du, Du, 1e-14);
  EXPECT_NEAR(plane.Dv, Dv, 1e-14);
  return plane;
}
}

// All three models at N = 2^25 exact iid points against their exact limits, pixel by pixel,
// with z = (estimate - limit) / sd, sd from the exact moments (X-ray: multinomial; Illuminant:
// the mean of N p iid densities; Attenuated: the ratio estimator's delta method).
// Threshold |z| < 5: two-sided P = 5.7e-7 per pixel, x 40 pixels x 3 models = 6.9e-5 < 1e-4
// per test. Noise floor (asserted): every pixel's relative sd is below 0.01 / 7.5, so a 1%
// bias of any pixel is a shift of at least 7.5 sd and fails |z| < 5 with probability
// above P(Z > 2.5) = 99.4% per pixel.
TEST(ExactScene, AllModelsMatchTheirLimitsToOnePercentOverFive)
{
  const std::uint64_t n = std::uint64_t(1) << 25;
  const Limits limits = ExactLimits(static_cast<double>(n));
  const ImagePlane plane = ScenePlane();
  PixelSums xray, illum, atten;
  xray.Model = RenderingModel::XRay;
  illum.Model = RenderingModel::Illuminant;
  atten.Model = RenderingModel::AttenuatedIlluminant;
  atten.ZMax.assign(W * H, L); // the support's front face, exact
  for (PixelSums* s : { &xray, &illum, &atten })
  {
    ResetSums(plane, *s, false);
  }
  RandomStream rng(20261216);
  const std::uint64_t batch = std::uint64_t(1) << 20;
  std::vector<glm::dvec3> x(batch);
  std::vector<double> rho(batch);
  for (std::uint64_t done = 0; done < n; done += batch)
  {
    for (std::uint64_t i = 0; i < batch; ++i)
    {
      const double px = FX.Inverse(rng.Uniform());
      const double py = FY.Inverse(rng.Uniform());
      const double pz = FZ.Inverse(rng.Uniform());
      x[i] = glm::dvec3(px, py, pz);
      rho[i] = FX(px) * FY(py) * FZ(pz);
    }
    auto at = [&](std::uint64_t i) { return x[i]; };
    AccumulateMore(plane, batch, at, rho.data(), 0.0, xray);
    AccumulateMore(plane, batch, at, rho.data(), 0.0, illum);
    AccumulateMore(plane, batch, at, rho.data(), A, atten);
  }
  EXPECT_EQ(xray.Outside, 0u);
  const char* names[3] = { "X-ray", "Illuminant", "Attenuated" };
  const PixelSums* sums[3] = { &xray, &illum, &atten };
  const std::vector<double>* exact[3] = { &limits.XRay, &limits.Illum, &limits.Atten };
  const std::vector<double>* sigma[3] = { &limits.XRaySigma, &limits.IllumSigma,
    &limits.AttenSigma };
  for (int m = 0; m < 3; ++m)
  {
    std::vector<double> estimate, intensity;
    FinishImage(*sums[m], n, limits.Mass, plane.Du * plane.Dv, 255.0, estimate, intensity);
    ASSERT_EQ(estimate.size(), exact[m]->size());
    double worst = 0.0, floor = 0.0, meanRel = 0.0;
    for (std::size_t p = 0; p < estimate.size(); ++p)
    {
      const double e = (*exact[m])[p];
      const double s = (*sigma[m])[p];
      const double z = (estimate[p] - e) / s;
      worst = std::max(worst, std::abs(z));
      floor = std::max(floor, s / e);
      meanRel += (estimate[p] - e) / e / static_cast<double>(estimate.size());
      EXPECT_LT(std::abs(z), 5.0) << names[m] << " pixel " << p << ": " << estimate[p]
                                  << " vs exact " << e << " (sd " << s << ")";
    }
    std::cout << names[m] << ": max |z| " << worst << ", largest relative sd " << floor
              << ", mean relative error " << meanRel << "\n";
    EXPECT_LT(floor, 0.01 / 7.5) << names[m] << ": the noise floor must resolve a 1% bias";
  }
  // Measured on mutations: w = a / (d + a) moves the attenuated limit by -9.7% on average
  // (max |z| 640); X-ray x A instead of / A by -51% (max |z| 549); a uniform or
  // checkerboard 1% bias of any one model fails all 40 of its pixels (min shift 7.7 sd).
}

// Columns of constant density: the Illuminant mean and the Attenuated weighted mean are
// then exactly that density for any number of points (1 to 6 per pixel here, where a
// DensitySum / (Count + 1) is off by 1/(N_p + 1) >= 14% and a sum by a factor N_p); X-ray
// is exactly (N_p / N) M / A. Deterministic: tolerance 1e-12 relative (rounding only).
TEST(ExactScene, ConstantColumnsGiveTheExactMean)
{
  const ImagePlane plane = ScenePlane();
  RandomStream rng(77);
  std::vector<glm::dvec3> x;
  std::vector<double> rho;
  std::vector<int> count(W * H, 0);
  std::vector<double> value(W * H, 0.0);
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      const int p = i + W * j;
      value[p] = 0.3 + 0.17 * i + 0.41 * j;
      count[p] = p == 13 ? 0 : 1 + (i + 2 * j) % 6;
      for (int k = 0; k < count[p]; ++k)
      {
        x.emplace_back((i + 0.01 + 0.98 * rng.Uniform()) * Du,
          (j + 0.01 + 0.98 * rng.Uniform()) * Dv, L * rng.Uniform());
        rho.push_back(value[p]);
      }
    }
  }
  const std::uint64_t n = x.size();
  const double mass = 3.7; // any total mass: X-ray is (N_p / N) M / A
  auto at = [&](std::uint64_t i) { return x[i]; };
  for (RenderingModel model :
    { RenderingModel::XRay, RenderingModel::Illuminant, RenderingModel::AttenuatedIlluminant })
  {
    PixelSums sums;
    sums.Model = model;
    sums.ZMax.assign(W * H, L);
    Accumulate(plane, n, at, rho.data(), A, sums);
    std::vector<double> estimate, intensity;
    FinishImage(sums, n, mass, plane.Du * plane.Dv, 255.0, estimate, intensity);
    for (int p = 0; p < W * H; ++p)
    {
      double expected = value[p];
      if (model == RenderingModel::XRay)
      {
        expected = static_cast<double>(count[p]) / static_cast<double>(n) * mass / (Du * Dv);
      }
      if (count[p] == 0)
      {
        expected = 0.0;
      }
      EXPECT_NEAR(estimate[p], expected, 1e-12 * value[p])
        << "model " << static_cast<int>(model) << " pixel " << p << " with " << count[p]
        << " points";
    }
  }
}

// The weight itself: pixel i holds a point at z_max (d = 0, rho = 1) and one at depth
// d_i = 0.2 i (rho = 2), d from 0 to 8 = 5.3 sqrt(a), with z_max different per pixel; the
// estimate (1 + 2 w) / (1 + w) gives w = (E - 1) / (2 - E), which must be a / (d^2 + a) to
// 1e-10 (deterministic: rounding only).
TEST(ExactScene, AttenuationWeightIsTheClosedForm)
{
  const int pixels = 41;
  const double bounds[6] = { 0, pixels * Du, 0, Dv, -20, 20 };
  ImagePlane plane;
  ASSERT_TRUE(plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, bounds, pixels, 1));
  std::vector<glm::dvec3> x;
  std::vector<double> rho;
  PixelSums sums;
  sums.Model = RenderingModel::AttenuatedIlluminant;
  for (int i = 0; i < pixels; ++i)
  {
    const double zmax = 3.0 + 0.1 * i;
    sums.ZMax.push_back(zmax);
    x.emplace_back((i + 0.5) * Du, 0.5 * Dv, zmax);
    rho.push_back(1.0);
    x.emplace_back((i + 0.3) * Du, 0.7 * Dv, zmax - 0.2 * i);
    rho.push_back(2.0);
  }
  ResetSums(plane, sums, false);
  AccumulateMore(
    plane, x.size(), [&](std::uint64_t k) { return x[k]; }, rho.data(), A, sums);
  std::vector<double> estimate, intensity;
  FinishImage(sums, x.size(), 1.0, plane.Du * plane.Dv, 255.0, estimate, intensity);
  double worst = 0.0;
  for (int i = 0; i < pixels; ++i)
  {
    const double d = 0.2 * i;
    const double w = (estimate[i] - 1.0) / (2.0 - estimate[i]);
    const double expected = A / (d * d + A);
    worst = std::max(worst, std::abs(w - expected));
    EXPECT_NEAR(w, expected, 1e-10) << "depth " << d;
  }
  std::cout << "largest weight error " << worst << "\n";
}

// z_max from the grid against exact depths: image data with non-unit, non-square spacing and
// a cell array "Density" positive exactly on a band of cells k in [lo, hi) of each column
// (some columns empty). Seen from +z, z_max is the top face of cell hi - 1; from -z (depth
// -z), minus the bottom face of cell lo; empty columns NaN. Fast (image columns) and general
// (IntersectWithLine) paths, tolerance 1e-9 (cells are 0.7 deep: a 1.4e-9 fraction of a cell).
TEST(ExactScene, ZMaxIsTheExactFrontFace)
{
  const int cells[3] = { 8, 5, 11 };
  const double origin[3] = { 0.3, -1.1, 2.0 };
  const double spacing[3] = { 0.37, 1.9, 0.7 };
  vtkNew<vtkImageData> image;
  image->SetDimensions(cells[0] + 1, cells[1] + 1, cells[2] + 1);
  image->SetOrigin(origin);
  image->SetSpacing(spacing);
  auto band = [&](int i, int j, int& lo, int& hi)
  {
    lo = (2 * i + j) % 5;
    hi = lo + 1 + (3 * i + 5 * j) % (cells[2] - lo);
    if ((i + j) % 7 == 3)
    {
      lo = hi = 0; // empty column
    }
  };
  vtkNew<vtkDoubleArray> density;
  density->SetName("Density");
  density->SetNumberOfTuples(static_cast<vtkIdType>(cells[0]) * cells[1] * cells[2]);
  for (int k = 0; k < cells[2]; ++k)
  {
    for (int j = 0; j < cells[1]; ++j)
    {
      for (int i = 0; i < cells[0]; ++i)
      {
        int lo, hi;
        band(i, j, lo, hi);
        density->SetValue(i + cells[0] * (j + cells[1] * k), k >= lo && k < hi ? 0.5 + 0.1 * k : 0.0);
      }
    }
  }
  image->GetCellData()->AddArray(density);
  double bounds[6];
  image->GetBounds(bounds);
  for (int side = 0; side < 2; ++side)
  {
    const glm::dvec3 direction(0, 0, side == 0 ? -1.0 : 1.0);
    ImagePlane plane;
    ASSERT_TRUE(plane.Set(direction, { 0, 1, 0 }, bounds, cells[0], cells[1]));
    for (bool fast : { true, false })
    {
      SupportDepthResult result;
      std::string error;
      ASSERT_TRUE(ComputeSupportDepth({ image, &plane, fast, 2 }, result, error)) << error;
      ASSERT_EQ(result.ZMax.size(), static_cast<std::size_t>(cells[0] * cells[1]));
      double worst = 0.0;
      for (int pj = 0; pj < cells[1]; ++pj)
      {
        for (int pi = 0; pi < cells[0]; ++pi)
        {
          // The pixel centre back in world coordinates, and the cell column under it.
          const double u = plane.U0 + (pi + 0.5) * plane.Du;
          const double v = plane.V0 + (pj + 0.5) * plane.Dv;
          const glm::dvec3 world = u * plane.Right + v * plane.Up;
          const int i = static_cast<int>(std::floor((world.x - origin[0]) / spacing[0]));
          const int j = static_cast<int>(std::floor((world.y - origin[1]) / spacing[1]));
          ASSERT_TRUE(i >= 0 && i < cells[0] && j >= 0 && j < cells[1]);
          int lo, hi;
          band(i, j, lo, hi);
          const double z = result.ZMax[pi + cells[0] * pj];
          if (lo == hi)
          {
            EXPECT_TRUE(std::isnan(z)) << "empty column " << i << "," << j << ": " << z;
            continue;
          }
          const double expected =
            side == 0 ? origin[2] + hi * spacing[2] : -(origin[2] + lo * spacing[2]);
          worst = std::max(worst, std::abs(z - expected));
          EXPECT_NEAR(z, expected, 1e-9)
            << (side ? "from -z" : "from +z") << (fast ? " fast" : " general") << " column "
            << i << "," << j << " band [" << lo << ", " << hi << ")";
        }
      }
      std::cout << (side ? "from -z " : "from +z ") << result.Method << ": largest error "
                << worst << "\n";
    }
  }
}
