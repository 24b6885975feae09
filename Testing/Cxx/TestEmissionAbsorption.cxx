// Specifications of metropolis::CompositePoints (Filters/Core/EmissionAbsorption.h), the
// emission-absorption picture from points drawn with density proportional to the
// extinction: through a slab of constant sigma its mean is the exact integral (up to the
// multinomial draws' O(tau^2 / N) term, computed here exactly), not the slices' biased
// form; its noise falls as 1/sqrt(N); the colour of a uniformly coloured medium is exactly
// its colour times the opacity; passes averaged keep the mean and the noise; bricks
// composited in depth order give the whole; an occluder hides what lies behind it; at
// optical depths 0.1, 1 and 10.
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

/// Visits a range of the points with their index as the key.
auto EachOf(const std::vector<glm::dvec3>& x)
{
  return [&x](std::uint64_t begin, std::uint64_t end, auto&& visit)
  {
    for (std::uint64_t i = begin; i < end; ++i)
    {
      visit(x[i], static_cast<std::uint32_t>(i));
    }
  };
}

auto ColorOfPoint(const std::vector<glm::dvec3>& x)
{
  return [&x](std::uint32_t i) { return ColorAt(x[i].z); };
}

/// The mean of the estimate for n independent uniform draws in the slab (48 equal
/// columns: a point is in a given column with q = 1/48, and absorbs a = Delta = tau / (q n)):
///   E[T] = (1 - q a)^n = (1 - tau / n)^n,
///   E[C] = n q a / L int_0^L c(t) (1 - q a t / L)^(n - 1) dt
///        = sigma int_0^L c(t) (1 - sigma t / n)^(n - 1) dt,
/// t the depth from the front (z = Top - t). Simpson's rule on 20000 intervals: its error
/// is far below the tests' noise.
Exact MultinomialMean(double sigma, std::uint64_t n)
{
  const double dn = static_cast<double>(n);
  const int intervals = 20000;
  const double h = L / intervals;
  glm::dvec3 sum(0.0);
  for (int i = 0; i <= intervals; ++i)
  {
    const double t = i * h;
    const double w = (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * ColorAt(Top - t) * std::pow(1.0 - sigma * t / dn, dn - 1.0);
  }
  return { sigma * sum * (h / 3.0), 1.0 - std::pow(1.0 - sigma * L / dn, dn) };
}

/// The picture of n draws of the slab of extinction sigma.
metropolis::EmissionAbsorptionImage Picture(double sigma, std::uint64_t n, std::uint64_t seed)
{
  const std::vector<glm::dvec3> x = Draws(n, seed);
  const double mass = sigma * 4.0 * 3.0 * L;
  const metropolis::ImagePlane plane = Plane();
  const double a = metropolis::PointAbsorption(metropolis::OpticalDepthPerPoint(plane, mass, n));
  return metropolis::CompositePoints(plane, x.size(), EachOf(x), ColorOfPoint(x), a);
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

// The mean is the exact integral. At 20 points a pixel (Delta = tau / 20), 160 pictures of
// 48 pixels give 7680 independent columns, whose mean is compared within 5 standard errors
// (from their own spread; 5 keeps a false alarm below 1e-6 per check) with the multinomial
// draws' exact mean, which is itself within tau^2 / N of the closed form. The slices' own
// absorption (1 - e^-Delta a point: the medium with sigma scaled by (1 - e^-Delta) / Delta)
// lies more than 5 standard errors away at tau = 1 and 10, so the check tells the unbiased
// estimator from the naive one.
TEST(EmissionAbsorption, MeanIsTheExactIntegral)
{
  const metropolis::ImagePlane plane = Plane();
  const std::uint64_t n = 48 * 20;
  const int pictures = 160;
  for (double tau : { 0.1, 1.0, 10.0 })
  {
    const double sigma = tau / L;
    const double delta = metropolis::OpticalDepthPerPoint(plane, sigma * 36.0, n);
    EXPECT_NEAR(delta, tau / 20.0, 1e-12);
    const Exact mean = MultinomialMean(sigma, n);
    const Exact exact = ClosedForm(sigma);
    const Exact sliced = ClosedForm(sigma * -std::expm1(-delta) / delta);
    EXPECT_LE(std::abs(mean.Alpha - exact.Alpha), std::exp(-tau) * tau * tau / n);
    std::vector<double> values[4]; // alpha, red, green, blue per column
    for (int k = 0; k < pictures; ++k)
    {
      const metropolis::EmissionAbsorptionImage image = Picture(sigma, n, 100 + k);
      EXPECT_EQ(image.Outside, 0u);
      EXPECT_EQ(image.Points, n);
      for (std::size_t p = 0; p < image.Alpha.size(); ++p)
      {
        values[0].push_back(image.Alpha[p]);
        for (int a = 0; a < 3; ++a)
        {
          values[1 + a].push_back(image.Color[3 * p + static_cast<std::size_t>(a)]);
        }
      }
    }
    const double expected[4] = { mean.Alpha, mean.Color[0], mean.Color[1], mean.Color[2] };
    const double naive[4] = { sliced.Alpha, sliced.Color[0], sliced.Color[1], sliced.Color[2] };
    const char* names[4] = { "Alpha", "red", "green", "blue" };
    for (int q = 0; q < 4; ++q)
    {
      const PixelStatistics st = Statistics(
        values[q].size(), [&](std::size_t i) { return values[q][i]; }, expected[q]);
      std::cout << "tau " << tau << " " << names[q] << ": mean " << st.Mean << ", exact "
                << expected[q] << ", sliced " << naive[q] << ", standard error " << st.StandardError
                << std::endl;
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

// The noise falls as 1/sqrt(N): the RMS over the pixels about the exact mean at N and at
// 16 N differ 4-fold; and at N it is the derived standard deviation
// sqrt(Var T) = exp(-tau) sqrt(exp(tau Delta) - 1) within 3 x its relative spread. With 48
// pixels an RMS has a relative spread of about 1/sqrt(96) = 0.1, so the ratio of two is 4
// within 3 x 0.14 x 4 = 1.7.
TEST(EmissionAbsorption, NoiseFallsAsOneOverTheSquareRootOfN)
{
  for (double tau : { 0.1, 1.0, 10.0 })
  {
    const double sigma = tau / L;
    double rms[2], alphaRms = 0.0, derived = 0.0;
    for (int level = 0; level < 2; ++level)
    {
      const std::uint64_t n = 48 * 100 * (level ? 16 : 1);
      const Exact mean = MultinomialMean(sigma, n);
      const metropolis::EmissionAbsorptionImage image = Picture(sigma, n, 11 + level);
      rms[level] = Statistics(
        image.Alpha.size(), [&](std::size_t p) { return image.Color[3 * p]; }, mean.Color[0])
                     .RmsAbout;
      if (level == 0)
      {
        const double delta = metropolis::OpticalDepthPerPoint(Plane(), sigma * 36.0, n);
        alphaRms = Statistics(
          image.Alpha.size(), [&](std::size_t p) { return image.Alpha[p]; }, mean.Alpha)
                     .RmsAbout;
        derived = std::exp(-tau) * std::sqrt(std::expm1(tau * delta));
      }
    }
    std::cout << "tau " << tau << ": RMS error of red at N and 16 N " << rms[0] << ", " << rms[1]
              << ", ratio " << rms[0] / rms[1] << "; of Alpha at N " << alphaRms << ", derived "
              << derived << std::endl;
    EXPECT_NEAR(rms[0] / rms[1], 4.0, 1.7) << "tau " << tau;
    EXPECT_NEAR(alphaRms / derived, 1.0, 0.3) << "tau " << tau;
  }
}

// A medium of one colour c: every point adds c a T, so C = c Alpha exactly, pixel by pixel,
// whatever the points; and Alpha = 1 - (1 - a)^n for the n points of the pixel (counted
// here independently of the compositing). Any number of threads gives the same bits.
TEST(EmissionAbsorption, OneColourGivesItsColourTimesTheOpacity)
{
  const metropolis::ImagePlane plane = Plane();
  const std::uint64_t n = 4800;
  const std::vector<glm::dvec3> x = Draws(n, 3);
  const double mass = 36.0; // sigma = 1
  const glm::dvec3 c(0.3, 0.6, 0.9);
  const double a = metropolis::PointAbsorption(metropolis::OpticalDepthPerPoint(plane, mass, n));
  EXPECT_NEAR(a, 0.03, 1e-15);
  const metropolis::EmissionAbsorptionImage image = metropolis::CompositePoints(
    plane, x.size(), EachOf(x), [&c](std::uint32_t) { return c; }, a);
  std::vector<std::uint64_t> counts(image.Alpha.size(), 0);
  for (const glm::dvec3& p : x)
  {
    ++counts[static_cast<std::size_t>(plane.Pixel(plane.Project(p)))];
  }
  for (std::size_t p = 0; p < image.Alpha.size(); ++p)
  {
    const double alpha = 1.0 - std::pow(1.0 - a, static_cast<double>(counts[p]));
    EXPECT_NEAR(image.Alpha[p], alpha, 1e-12) << "pixel " << p;
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(image.Color[3 * p + static_cast<std::size_t>(k)], c[k] * alpha, 1e-12);
    }
  }
  // Enough points for three threads' ranges (65,536 points a thread at least), in
  // reversed order too: the same bits.
  std::vector<glm::dvec3> many = Draws(300000, 4);
  metropolis::CompositeScratch scratch;
  const metropolis::EmissionAbsorptionImage threaded = metropolis::CompositePoints(
    plane, many.size(), EachOf(many), ColorOfPoint(many), a, nullptr, 3, &scratch);
  const metropolis::EmissionAbsorptionImage serial = metropolis::CompositePoints(
    plane, many.size(), EachOf(many), ColorOfPoint(many), a, nullptr, 1);
  EXPECT_EQ(threaded.Points, many.size());
  EXPECT_EQ(threaded.Color, serial.Color);
  EXPECT_EQ(threaded.Alpha, serial.Alpha);
}

// Passes averaged: P independent pictures of N / P points each, each with its own Delta,
// have the exact mean (that of N / P draws) and, averaged, about the noise of one picture
// of N points (Var T ~ exp(-2 tau) tau Delta / P per pass, P of them averaged: the same).
TEST(EmissionAbsorption, PassesAveragedKeepTheMeanAndTheNoise)
{
  const double tau = 1.0, sigma = tau / L;
  const std::uint64_t n = 48 * 400;
  const int passes = 4;
  std::vector<double> averaged, whole;
  for (int k = 0; k < 40; ++k)
  {
    metropolis::EmissionAbsorptionImage sum;
    metropolis::ClearImage(sum, 48);
    for (int pass = 0; pass < passes; ++pass)
    {
      metropolis::AddImage(sum, Picture(sigma, n / passes, 1000 + 10 * k + pass));
    }
    metropolis::ScaleImage(sum, 1.0 / passes);
    EXPECT_EQ(sum.Points, n);
    averaged.insert(averaged.end(), sum.Alpha.begin(), sum.Alpha.end());
    const metropolis::EmissionAbsorptionImage one = Picture(sigma, n, 5000 + k);
    whole.insert(whole.end(), one.Alpha.begin(), one.Alpha.end());
  }
  const double mean = MultinomialMean(sigma, n / passes).Alpha;
  const PixelStatistics a = Statistics(
    averaged.size(), [&](std::size_t i) { return averaged[i]; }, mean);
  const PixelStatistics w = Statistics(
    whole.size(), [&](std::size_t i) { return whole[i]; }, MultinomialMean(sigma, n).Alpha);
  std::cout << "passes averaged: mean " << a.Mean << " (exact " << mean << ", SE "
            << a.StandardError << "), RMS " << a.RmsAbout << "; one pass of all: RMS " << w.RmsAbout
            << std::endl;
  EXPECT_NEAR(a.Mean, mean, 5.0 * a.StandardError);
  // 1920 columns each: an RMS has a relative spread of about 1 / sqrt(3840) = 0.016; the
  // derived ratio of the two noises is sqrt((e^{tau P Delta} - 1) / (P (e^{tau Delta} - 1)))
  // = 1.003 here.
  EXPECT_NEAR(a.RmsAbout / w.RmsAbout, 1.0, 0.1);
}

// Bricks composited in depth order: the slab cut at z = 0.5 into a back and a front brick,
// each composited alone with its own mass and points, then the two layers by their fronts,
// gives the picture of all the points (the same slices in the same order) to rounding; in
// the wrong order it does not.
TEST(EmissionAbsorption, BricksCompositeInDepthOrder)
{
  const metropolis::ImagePlane plane = Plane();
  const std::uint64_t n = 9600;
  const std::vector<glm::dvec3> x = Draws(n, 21);
  std::vector<glm::dvec3> front, back;
  for (const glm::dvec3& p : x)
  {
    (p.z >= 0.5 ? front : back).push_back(p);
  }
  const double a = metropolis::PointAbsorption(metropolis::OpticalDepthPerPoint(plane, 36.0, n));
  auto colorOf = [](const std::vector<glm::dvec3>& points)
  { return [&points](std::uint32_t i) { return ColorAt(points[i].z); }; };
  const metropolis::EmissionAbsorptionImage all =
    metropolis::CompositePoints(plane, x.size(), EachOf(x), colorOf(x), a);
  const metropolis::EmissionAbsorptionImage layers[2] = {
    metropolis::CompositePoints(plane, back.size(), EachOf(back), colorOf(back), a),
    metropolis::CompositePoints(plane, front.size(), EachOf(front), colorOf(front), a)
  };
  metropolis::EmissionAbsorptionImage composed;
  metropolis::CompositeLayers(
    2, [&layers](std::size_t l) -> const auto& { return layers[l]; }, 48, composed);
  EXPECT_EQ(composed.Points, n);
  double worst = 0.0;
  for (std::size_t p = 0; p < 48; ++p)
  {
    EXPECT_NEAR(composed.Alpha[p], all.Alpha[p], 1e-12);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(composed.Color[3 * p + k], all.Color[3 * p + k], 1e-12);
    }
    // Back over front instead: the back brick's colour unattenuated.
    const double wrong = layers[0].Color[3 * p] + (1 - layers[0].Alpha[p]) * layers[1].Color[3 * p];
    worst = std::max(worst, std::abs(wrong - all.Color[3 * p]));
  }
  EXPECT_GT(worst, 0.01);
}

// An occluder hides the points behind it: a surface at z = 0.5 over the left half of the
// picture gives there the picture of the points in front of it only; the right half is
// unchanged; the hidden points are counted.
TEST(EmissionAbsorption, OccluderHidesWhatIsBehindIt)
{
  const metropolis::ImagePlane plane = Plane();
  const std::uint64_t n = 9600;
  const std::vector<glm::dvec3> x = Draws(n, 22);
  std::vector<double> occluder(48, -INFINITY);
  for (int j = 0; j < 6; ++j)
  {
    for (int i = 0; i < 4; ++i)
    {
      occluder[static_cast<std::size_t>(i + 8 * j)] = 0.5;
    }
  }
  std::vector<glm::dvec3> visible;
  std::uint64_t hidden = 0;
  for (const glm::dvec3& p : x)
  {
    const bool behind = p.z < 0.5 && p.x < 2.0;
    hidden += behind ? 1 : 0;
    if (!behind)
    {
      visible.push_back(p);
    }
  }
  const double a = metropolis::PointAbsorption(metropolis::OpticalDepthPerPoint(plane, 36.0, n));
  const metropolis::EmissionAbsorptionImage seen =
    metropolis::CompositePoints(plane, x.size(), EachOf(x), ColorOfPoint(x), a, occluder.data());
  const metropolis::EmissionAbsorptionImage expected =
    metropolis::CompositePoints(plane, visible.size(), EachOf(visible), ColorOfPoint(visible), a);
  EXPECT_EQ(seen.Occluded, hidden);
  EXPECT_EQ(seen.Points, n - hidden);
  EXPECT_EQ(seen.Alpha, expected.Alpha);
  EXPECT_EQ(seen.Color, expected.Color);
}
