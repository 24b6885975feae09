// Specifications of metropolis::CompositePoints (Filters/Core/EmissionAbsorption.h), the
// emission-absorption picture from points drawn with density proportional to the
// extinction: through a slab of constant sigma, its mean is the closed form of the same
// slab with sigma scaled by s(Delta) = (1 - e^-Delta) / Delta (the derived bias), its
// noise falls as 1/sqrt(N), and the colour of a uniformly coloured medium is exactly its
// colour times the opacity; at optical depths 0.1, 1 and 10.
#include "EmissionAbsorption.h"
#include "ImagePlane.h"
#include "MetropolisRandom.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

namespace
{

// The slab [0, 4] x [0, 3] x [-1, 2] seen down -z on 8 x 6 pixels of 0.5 x 0.5: every
// pixel's column is L = 3 deep; the colour is linear in z.
constexpr double L = 3.0;
constexpr double Top = 2.0;
const double Bounds[6] = { 0, 4, 0, 3, -1, 2 };
const glm::dvec3 C0(0.2, 0.9, 0.5), C1(0.1, -0.2, 0.0);

glm::dvec3 ColorAt(double z)
{
  return C0 + C1 * z;
}

/// The closed form through the slab: t = Top - z from the front,
///   C = a (1 - e^{-sigma L}) + b (1 - e^{-sigma L} (1 + sigma L)) / sigma,
/// a = C0 + C1 Top, b = -C1, Alpha = 1 - e^{-sigma L}.
struct Exact
{
  glm::dvec3 Color;
  double Alpha;
};

Exact ClosedForm(double sigma)
{
  const double transmitted = std::exp(-sigma * L);
  const glm::dvec3 a = C0 + C1 * Top, b = -C1;
  return { a * (1.0 - transmitted) + b * ((1.0 - transmitted * (1.0 + sigma * L)) / sigma),
    1.0 - transmitted };
}

metropolis::ImagePlane Plane()
{
  metropolis::ImagePlane plane;
  plane.Set({ 0, 0, -1 }, { 0, 1, 0 }, Bounds, 8, 6);
  return plane;
}

/// n exact independent draws from the slab's (uniform) density.
std::vector<glm::dvec3> Draws(std::uint64_t n, std::uint64_t seed)
{
  metropolis::RandomStream rng(seed);
  std::vector<glm::dvec3> x(n);
  for (glm::dvec3& p : x)
  {
    for (int a = 0; a < 3; ++a)
    {
      p[a] = Bounds[2 * a] + rng.Uniform() * (Bounds[2 * a + 1] - Bounds[2 * a]);
    }
  }
  return x;
}

/// The picture of n draws of the slab of extinction sigma.
metropolis::EmissionAbsorptionImage Picture(double sigma, std::uint64_t n, std::uint64_t seed)
{
  const std::vector<glm::dvec3> x = Draws(n, seed);
  const double mass = sigma * 4.0 * 3.0 * L;
  return metropolis::CompositePoints(
    Plane(),
    n,
    [&x](std::uint64_t i) { return x[i]; },
    [&x](std::uint64_t i) { return ColorAt(x[i].z); },
    mass);
}

double ScaledExtinction(double sigma, double delta)
{
  return sigma * -std::expm1(-delta) / delta;
}

struct PixelStatistics
{
  double Mean = 0.0;
  double StandardError = 0.0; ///< of the mean, from the spread over the pixels
  double RmsAbout = 0.0;      ///< about a given value
};

template<class ValueOf>
PixelStatistics Statistics(std::size_t pixels, ValueOf&& valueOf, double about)
{
  PixelStatistics s;
  double sum = 0.0, squares = 0.0, deviations = 0.0;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const double v = valueOf(p);
    sum += v;
    squares += v * v;
    deviations += (v - about) * (v - about);
  }
  const double n = static_cast<double>(pixels);
  s.Mean = sum / n;
  s.StandardError = std::sqrt(std::max(0.0, squares / n - s.Mean * s.Mean) / (n - 1.0));
  s.RmsAbout = std::sqrt(deviations / n);
  return s;
}

} // namespace

// The mean is the closed form of the slab with sigma scaled by s(Delta). At 20 points a
// pixel (Delta = tau / 20) the scaling is large; 160 pictures of 48 pixels give 7680
// independent columns, whose mean is compared within 5 standard errors (the standard error
// from their own spread; 5 keeps a false alarm below 1e-6 per check). At tau = 1 and 10 the
// unscaled closed form lies more than 5 standard errors away, so the check can tell the
// derived mean from the naive one. At 200 points a pixel the derived bias of Alpha is
// within its first-order bound exp(-tau) tau Delta.
TEST(EmissionAbsorption, MeanIsTheScaledMediumsClosedForm)
{
  const metropolis::ImagePlane plane = Plane();
  const std::uint64_t n = 48 * 20;
  const int pictures = 160;
  for (double tau : { 0.1, 1.0, 10.0 })
  {
    const double sigma = tau / L;
    const double delta = metropolis::OpticalDepthPerPoint(plane, sigma * 36.0, n);
    EXPECT_NEAR(delta, tau / 20.0, 1e-12);
    const Exact scaled = ClosedForm(ScaledExtinction(sigma, delta));
    const Exact exact = ClosedForm(sigma);
    const double fine = tau / 200.0;
    EXPECT_LE(std::abs(ClosedForm(ScaledExtinction(sigma, fine)).Alpha - exact.Alpha),
      std::exp(-tau) * tau * fine);
    std::vector<double> values[4]; // alpha, red, green, blue per column
    for (int k = 0; k < pictures; ++k)
    {
      const metropolis::EmissionAbsorptionImage image = Picture(sigma, n, 100 + k);
      EXPECT_EQ(image.Outside, 0u);
      for (std::size_t p = 0; p < image.Alpha.size(); ++p)
      {
        values[0].push_back(image.Alpha[p]);
        for (int a = 0; a < 3; ++a)
        {
          values[1 + a].push_back(image.Color[3 * p + static_cast<std::size_t>(a)]);
        }
      }
    }
    const double expected[4] = { scaled.Alpha, scaled.Color[0], scaled.Color[1], scaled.Color[2] };
    const double naive[4] = { exact.Alpha, exact.Color[0], exact.Color[1], exact.Color[2] };
    const char* names[4] = { "Alpha", "red", "green", "blue" };
    for (int q = 0; q < 4; ++q)
    {
      const PixelStatistics st = Statistics(
        values[q].size(), [&](std::size_t i) { return values[q][i]; }, naive[q]);
      std::cout << "tau " << tau << " " << names[q] << ": mean " << st.Mean << ", derived "
                << expected[q] << ", unscaled " << naive[q] << ", standard error "
                << st.StandardError << std::endl;
      EXPECT_NEAR(st.Mean, expected[q], 5.0 * st.StandardError + 1e-15)
        << "tau " << tau << " " << names[q];
      if (tau >= 1.0 && q < 3)
      {
        EXPECT_GT(std::abs(naive[q] - expected[q]), 5.0 * st.StandardError)
          << "tau " << tau << " " << names[q];
      }
    }
  }
}

// The noise falls as 1/sqrt(N): the RMS over the pixels about the derived mean (the scaled
// medium's closed form at that N) at N and at 16 N differ 4-fold. With 48 pixels an RMS
// has a relative spread of about 1/sqrt(96) = 0.1, so the ratio of two is 4 within
// 3 x 0.14 x 4 = 1.7.
TEST(EmissionAbsorption, NoiseFallsAsOneOverTheSquareRootOfN)
{
  for (double tau : { 0.1, 1.0, 10.0 })
  {
    const double sigma = tau / L;
    double rms[2];
    for (int level = 0; level < 2; ++level)
    {
      const std::uint64_t n = 48 * 100 * (level ? 16 : 1);
      const double delta = metropolis::OpticalDepthPerPoint(Plane(), sigma * 36.0, n);
      const Exact mean = ClosedForm(ScaledExtinction(sigma, delta));
      const metropolis::EmissionAbsorptionImage image = Picture(sigma, n, 11 + level);
      rms[level] = Statistics(
        image.Alpha.size(), [&](std::size_t p) { return image.Color[3 * p]; }, mean.Color[0])
                     .RmsAbout;
    }
    std::cout << "tau " << tau << ": RMS error of red at N and 16 N " << rms[0] << ", " << rms[1]
              << ", ratio " << rms[0] / rms[1] << std::endl;
    EXPECT_NEAR(rms[0] / rms[1], 4.0, 1.7) << "tau " << tau;
  }
}

// A medium of one colour c: every slice adds c (1 - e^-Delta) T, so C = c Alpha exactly,
// pixel by pixel, whatever the points; and Alpha = 1 - exp(-n Delta) for the n points of
// the pixel (counted here independently of the compositing).
TEST(EmissionAbsorption, OneColourGivesItsColourTimesTheOpacity)
{
  const metropolis::ImagePlane plane = Plane();
  const std::uint64_t n = 4800;
  const std::vector<glm::dvec3> x = Draws(n, 3);
  const double mass = 36.0; // sigma = 1
  const glm::dvec3 c(0.3, 0.6, 0.9);
  const metropolis::EmissionAbsorptionImage image = metropolis::CompositePoints(
    plane, n, [&x](std::uint64_t i) { return x[i]; }, [&c](std::uint64_t) { return c; }, mass);
  std::vector<std::uint64_t> counts(image.Alpha.size(), 0);
  for (const glm::dvec3& p : x)
  {
    ++counts[static_cast<std::size_t>(plane.Pixel(plane.Project(p)))];
  }
  const double delta = metropolis::OpticalDepthPerPoint(plane, mass, n);
  for (std::size_t p = 0; p < image.Alpha.size(); ++p)
  {
    const double alpha = -std::expm1(-static_cast<double>(counts[p]) * delta);
    EXPECT_NEAR(image.Alpha[p], alpha, 1e-12) << "pixel " << p;
    for (int a = 0; a < 3; ++a)
    {
      EXPECT_NEAR(image.Color[3 * p + static_cast<std::size_t>(a)], c[a] * alpha, 1e-12);
    }
  }
}
