// Deterministic ray integration of the three rendering models' per-pixel limits: what
// ray casting computes for the picture the Metropolis points converge to; and the
// emission-absorption integral a volume ray caster computes (IntegrateEmissionAbsorption).
//
// For pixel p of a metropolis::ImagePlane (the pixels of vtkParticleImageAccumulator)
// the column is the pixel's footprint times the depth range of the source's bounds, and
//   I1 = int rho,  I2 = int rho^2,  W1 = int w rho,  W2 = int w rho^2  over the column,
// with w = a / ((z_max - z)^2 + a), z the plane's depth (larger nearer the viewer) and
// z_max the pixel's front face of the support (the accumulator's ZMax array). The limits:
//   X-ray I1 / area, Illuminant I2 / I1, Attenuated W2 / W1.
//
// Quadrature: S x S rays per pixel at the Gauss-Legendre positions of the footprint
// (S = 1: the pixel centre, the one ray of a ray caster), and along each ray the depth
// range cut into n = ceil(L / h) equal segments (the step is L / n <= h, so the segments
// end on the range's ends) with the midpoint rule, the trapezoid rule, or Q Gauss-Legendre
// nodes per segment. When pixels are voxel columns and segments are cells, Gauss with
// S = 3 and Q = 10 is exact for the trilinear rho and rho^2 (degree 2 per axis) and
// near-exact for the smooth w: the exact reference of the benchmarks.
//
// Generic over the density classes of Filters/Core (Cursor NewCursor(), bool
// Evaluate(x, Cursor&, Evaluation&)); rho = 0 where Evaluate fails (outside the mesh).
// OpenMP over pixels, each pixel's sums in a fixed order: the result does not depend on
// the number of threads.
#ifndef RayIntegration_h
#define RayIntegration_h

#include "DensityField.h"
#include "ImagePlane.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace metropolis
{

/// Gauss-Legendre nodes and weights on [0, 1] (n >= 1), by Newton on P_n.
inline void GaussLegendre01(int n, std::vector<double>& x, std::vector<double>& w)
{
  x.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
  {
    double t = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it)
    {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k)
      {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-15)
      {
        break;
      }
    }
    x[static_cast<std::size_t>(i)] = 0.5 * (1.0 - t);
    w[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - t * t) * dp * dp);
  }
}

enum class RayRule
{
  Midpoint,  ///< one node per segment, at its centre
  Trapezoid, ///< the segments' ends, halved at the range's two ends
  Gauss      ///< GaussNodes Gauss-Legendre nodes per segment
};

struct RaySettings
{
  int RaysPerSide = 1; ///< S: S x S rays per pixel at Gauss-Legendre positions
  double Step = 1.0;   ///< h: the largest segment length along the ray (world units)
  RayRule Rule = RayRule::Midpoint;
  int GaussNodes = 1; ///< Q, for RayRule::Gauss
  double AttenuationA = 50.0;
  int NumberOfThreads = 0; ///< 0: OpenMP's default
};

/// The per-pixel integrals over the columns, pixel i + W j.
struct RayIntegrals
{
  int Width = 0;
  int Height = 0;
  double PixelArea = 1.0;
  std::vector<double> I1, I2, W1, W2;
  std::uint64_t Samples = 0; ///< density evaluations
  double XRay(std::size_t p) const { return this->I1[p] / this->PixelArea; }
  double Illuminant(std::size_t p) const
  {
    return this->I1[p] > 0 ? this->I2[p] / this->I1[p] : 0.0;
  }
  double Attenuated(std::size_t p) const
  {
    return this->W1[p] > 0 ? this->W2[p] / this->W1[p] : 0.0;
  }
  /// model: 0 X-ray, 1 Illuminant, 2 Attenuated (vtkParticleImageAccumulator's numbering).
  double Estimate(int model, std::size_t p) const
  {
    return model == 0 ? this->XRay(p) : (model == 1 ? this->Illuminant(p) : this->Attenuated(p));
  }
};

/// The depth nodes along a ray over [zlo, zhi]: positions and weights (world units).
inline void DepthNodes(double zlo,
  double zhi,
  const RaySettings& s,
  std::vector<double>& z,
  std::vector<double>& w)
{
  z.clear();
  w.clear();
  const double length = zhi - zlo;
  if (!(length > 0.0) || !(s.Step > 0.0))
  {
    return;
  }
  const auto n = static_cast<std::int64_t>(std::max(1.0, std::ceil(length / s.Step - 1e-9)));
  const double h = length / static_cast<double>(n);
  if (s.Rule == RayRule::Trapezoid)
  {
    for (std::int64_t k = 0; k <= n; ++k)
    {
      z.push_back(k == n ? zhi : zlo + static_cast<double>(k) * h);
      w.push_back(k == 0 || k == n ? 0.5 * h : h);
    }
    return;
  }
  std::vector<double> gx, gw;
  GaussLegendre01(s.Rule == RayRule::Midpoint ? 1 : std::max(1, s.GaussNodes), gx, gw);
  for (std::int64_t k = 0; k < n; ++k)
  {
    const double start = zlo + static_cast<double>(k) * h;
    for (std::size_t q = 0; q < gx.size(); ++q)
    {
      z.push_back(start + gx[q] * h);
      w.push_back(gw[q] * h);
    }
  }
}

/// The depths a source's bounds span on the plane (larger nearer the viewer).
struct DepthRange
{
  double Low = INFINITY;
  double High = -INFINITY;
};

inline DepthRange DepthRangeOf(const ImagePlane& plane, const double bounds[6])
{
  DepthRange range;
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec3 corner(bounds[c & 1], bounds[2 + ((c >> 1) & 1)], bounds[4 + ((c >> 2) & 1)]);
    const double z = plane.Project(corner).z;
    range.Low = std::min(range.Low, z);
    range.High = std::max(range.High, z);
  }
  return range;
}

/// The threads of a run: the settings' count, else OpenMP's default.
inline int RayThreads(const RaySettings& settings)
{
#ifdef _OPENMP
  return settings.NumberOfThreads > 0 ? settings.NumberOfThreads : omp_get_max_threads();
#else
  return 1;
#endif
}

/// The quadrature of a plane's columns: the depth nodes along every ray, and the S x S
/// ray positions in a pixel (Gauss-Legendre on [0, 1], weights summing to 1).
struct ColumnNodes
{
  std::vector<double> Depths, DepthWeights;
  std::vector<double> Positions, PositionWeights;
  int Side = 1;
  /// Density evaluations for a plane of `pixels` pixels.
  std::uint64_t Samples(std::size_t pixels) const
  {
    return static_cast<std::uint64_t>(pixels) *
           static_cast<std::uint64_t>(this->Side * this->Side) *
           static_cast<std::uint64_t>(this->Depths.size());
  }
};

inline ColumnNodes ColumnNodesOf(const ImagePlane& plane,
  const double bounds[6],
  const RaySettings& settings)
{
  ColumnNodes nodes;
  const DepthRange range = DepthRangeOf(plane, bounds);
  DepthNodes(range.Low, range.High, settings, nodes.Depths, nodes.DepthWeights);
  nodes.Side = std::max(1, settings.RaysPerSide);
  GaussLegendre01(nodes.Side, nodes.Positions, nodes.PositionWeights);
  return nodes;
}

/// Integrate the columns of every pixel of the plane. bounds: the source's bounds (the
/// depth range is their projection's); zmax: W x H depths (nullptr: W1 = W2 = 0).
template<class Density>
RayIntegrals IntegrateRays(const Density& density,
  const ImagePlane& plane,
  const double bounds[6],
  const double* zmax,
  const RaySettings& settings)
{
  RayIntegrals out;
  out.Width = plane.Width;
  out.Height = plane.Height;
  out.PixelArea = plane.Du * plane.Dv;
  const std::size_t pixels =
    static_cast<std::size_t>(plane.Width) * static_cast<std::size_t>(plane.Height);
  out.I1.assign(pixels, 0.0);
  out.I2.assign(pixels, 0.0);
  out.W1.assign(pixels, 0.0);
  out.W2.assign(pixels, 0.0);

  const ColumnNodes nodes = ColumnNodesOf(plane, bounds, settings);
  const std::vector<double>&zs = nodes.Depths, &zw = nodes.DepthWeights;
  const std::vector<double>&gx = nodes.Positions, &gw = nodes.PositionWeights;
  const int side = nodes.Side;
  out.Samples = nodes.Samples(pixels);
  const double a = settings.AttenuationA;
  const std::int64_t count = static_cast<std::int64_t>(pixels);
  const int threads = RayThreads(settings);

#pragma omp parallel num_threads(threads)
  {
    typename Density::Cursor cursor = density.NewCursor();
    Evaluation e;
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t p = 0; p < count; ++p)
    {
      const std::int64_t i = p % plane.Width;
      const std::int64_t j = p / plane.Width;
      const double zm = zmax ? zmax[p] : 0.0;
      double i1 = 0.0, i2 = 0.0, w1 = 0.0, w2 = 0.0;
      for (int b = 0; b < side; ++b)
      {
        const double v = plane.V0 + (static_cast<double>(j) + gx[b]) * plane.Dv;
        for (int c = 0; c < side; ++c)
        {
          const double u = plane.U0 + (static_cast<double>(i) + gx[c]) * plane.Du;
          const double area = gw[b] * gw[c];
          const glm::dvec3 base = u * plane.Right + v * plane.Up;
          double r1 = 0.0, r2 = 0.0, s1 = 0.0, s2 = 0.0;
          for (std::size_t k = 0; k < zs.size(); ++k)
          {
            const glm::dvec3 x = base - zs[k] * plane.Direction;
            const double r = density.Evaluate(x, cursor, e) ? e.Density : 0.0;
            const double wr = zw[k] * r;
            r1 += wr;
            r2 += wr * r;
            if (zmax)
            {
              const double d = zm - zs[k];
              const double att = a / (d * d + a);
              s1 += att * wr;
              s2 += att * wr * r;
            }
          }
          i1 += area * r1;
          i2 += area * r2;
          w1 += area * s1;
          w2 += area * s2;
        }
      }
      // Gauss weights on [0,1]^2 sum to 1: scale to the footprint's area.
      out.I1[static_cast<std::size_t>(p)] = out.PixelArea * i1;
      out.I2[static_cast<std::size_t>(p)] = out.PixelArea * i2;
      out.W1[static_cast<std::size_t>(p)] = out.PixelArea * w1;
      out.W2[static_cast<std::size_t>(p)] = out.PixelArea * w2;
    }
  }
  return out;
}

/// The emission-absorption image of a volume ray caster, per pixel i + W j: the average
/// over the pixel's S x S rays of the colour C (RGB) and the opacity Alpha.
struct EmissionAbsorption
{
  int Width = 0;
  int Height = 0;
  std::vector<double> Color; ///< 3 per pixel
  std::vector<double> Alpha;
  std::uint64_t Samples = 0; ///< density evaluations
};

/// The emission-absorption image of a plane, pixel by pixel (OpenMP over pixels):
/// pixelOf(i, j, nodes, cursor, evaluation) returns the pixel's (colour, alpha).
template<class Density, class PixelOf>
EmissionAbsorption EmissionAbsorptionPixels(const Density& density,
  const ImagePlane& plane,
  const double bounds[6],
  const RaySettings& settings,
  PixelOf&& pixelOf)
{
  EmissionAbsorption out;
  out.Width = plane.Width;
  out.Height = plane.Height;
  const std::size_t pixels =
    static_cast<std::size_t>(plane.Width) * static_cast<std::size_t>(plane.Height);
  out.Color.assign(3 * pixels, 0.0);
  out.Alpha.assign(pixels, 0.0);
  const ColumnNodes nodes = ColumnNodesOf(plane, bounds, settings);
  out.Samples = nodes.Samples(pixels);
  const std::int64_t count = static_cast<std::int64_t>(pixels);
#pragma omp parallel num_threads(RayThreads(settings))
  {
    typename Density::Cursor cursor = density.NewCursor();
    Evaluation e;
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t p = 0; p < count; ++p)
    {
      const std::pair<glm::dvec3, double> pixel =
        pixelOf(p % plane.Width, p / plane.Width, nodes, cursor, e);
      for (int a = 0; a < 3; ++a)
      {
        out.Color[3 * static_cast<std::size_t>(p) + static_cast<std::size_t>(a)] = pixel.first[a];
      }
      out.Alpha[static_cast<std::size_t>(p)] = pixel.second;
    }
  }
  return out;
}

/// colorOf(scalar) or, where the colour depends on the position too (shading),
/// colorOf(scalar, x).
template<class ColorOf>
glm::dvec3 ColorAt(ColorOf&& colorOf, double scalar, const glm::dvec3& x)
{
  if constexpr (std::is_invocable_v<ColorOf, double, const glm::dvec3&>)
  {
    return glm::dvec3(colorOf(scalar, x));
  }
  else
  {
    return glm::dvec3(colorOf(scalar));
  }
}

/// The emission-absorption integral along each ray, front (the viewer's side) to back:
///   C = int c(s) sigma T dt,  T(t) = exp(-int_0^t sigma),  Alpha = 1 - T(back),
/// with sigma the density's rho (the extinction coefficient, per world unit), c =
/// colorOf(scalar) an RGB colour (glm::dvec3) and t the distance from the front of the
/// source's depth range. Each depth node stands for a slice as thick as its weight, with
/// its sigma and c constant, composited front to back (colour += c (1 - e^-d) T, T *=
/// e^-d, d = weight x sigma): exact for media constant along the ray's slices, and of
/// second order in the step with the midpoint rule for smooth ones (tested against closed
/// forms).
template<class Density, class ColorOf>
EmissionAbsorption IntegrateEmissionAbsorption(const Density& density,
  const ImagePlane& plane,
  const double bounds[6],
  const RaySettings& settings,
  ColorOf&& colorOf)
{
  return EmissionAbsorptionPixels(density,
    plane,
    bounds,
    settings,
    [&](std::int64_t i, std::int64_t j, const ColumnNodes& nodes, auto& cursor, Evaluation& e)
    {
      const std::vector<double>&zs = nodes.Depths, &zw = nodes.DepthWeights;
      const std::vector<double>&gx = nodes.Positions, &gw = nodes.PositionWeights;
      glm::dvec3 color(0.0);
      double alpha = 0.0;
      for (int b = 0; b < nodes.Side; ++b)
      {
        const double v = plane.V0 + (static_cast<double>(j) + gx[b]) * plane.Dv;
        for (int c = 0; c < nodes.Side; ++c)
        {
          const double u = plane.U0 + (static_cast<double>(i) + gx[c]) * plane.Du;
          const glm::dvec3 base = u * plane.Right + v * plane.Up;
          glm::dvec3 ray(0.0);
          double transmittance = 1.0;
          for (std::size_t k = zs.size(); k-- > 0;) // the largest depth (the front) first
          {
            const glm::dvec3 x = base - zs[k] * plane.Direction;
            if (!density.Evaluate(x, cursor, e) || !(e.Density > 0.0))
            {
              continue;
            }
            const double absorbed = -std::expm1(-zw[k] * e.Density);
            ray += ColorAt(colorOf, e.Scalar, x) * (absorbed * transmittance);
            transmittance *= 1.0 - absorbed;
          }
          color += gw[b] * gw[c] * ray;
          alpha += gw[b] * gw[c] * (1.0 - transmittance);
        }
      }
      return std::make_pair(color, alpha);
    });
}

/// The exact mean of the estimate from points (Core/EmissionAbsorption.h): the points of a
/// pixel are composited in depth order across its whole footprint, so their mean is the
/// emission-absorption integral of the pixel's medium averaged across the footprint at
/// each depth, sigma_bar(t) and (c sigma)_bar(t) over the S x S positions, one column per
/// pixel: C = int (c sigma)_bar T_bar dt, T_bar = exp(-int sigma_bar). A ray caster's
/// average of S x S rays (IntegrateEmissionAbsorption) differs from it where sigma varies
/// across the pixel (by Jensen's inequality, at second order in that variation); for media
/// constant across a pixel the two are the same.
template<class Density, class ColorOf>
EmissionAbsorption IntegrateFootprintEmissionAbsorption(const Density& density,
  const ImagePlane& plane,
  const double bounds[6],
  const RaySettings& settings,
  ColorOf&& colorOf)
{
  return EmissionAbsorptionPixels(density,
    plane,
    bounds,
    settings,
    [&](std::int64_t i, std::int64_t j, const ColumnNodes& nodes, auto& cursor, Evaluation& e)
    {
      const std::vector<double>&zs = nodes.Depths, &zw = nodes.DepthWeights;
      const std::vector<double>&gx = nodes.Positions, &gw = nodes.PositionWeights;
      glm::dvec3 color(0.0);
      double transmittance = 1.0;
      for (std::size_t k = zs.size(); k-- > 0;) // the largest depth (the front) first
      {
        double sigma = 0.0;
        glm::dvec3 emitted(0.0);
        for (int b = 0; b < nodes.Side; ++b)
        {
          const double v = plane.V0 + (static_cast<double>(j) + gx[b]) * plane.Dv;
          for (int c = 0; c < nodes.Side; ++c)
          {
            const double u = plane.U0 + (static_cast<double>(i) + gx[c]) * plane.Du;
            const glm::dvec3 x = u * plane.Right + v * plane.Up - zs[k] * plane.Direction;
            if (density.Evaluate(x, cursor, e) && e.Density > 0.0)
            {
              sigma += gw[b] * gw[c] * e.Density;
              emitted += gw[b] * gw[c] * e.Density * ColorAt(colorOf, e.Scalar, x);
            }
          }
        }
        if (!(sigma > 0.0))
        {
          continue;
        }
        // A slice of constant sigma_bar and colour (c sigma)_bar / sigma_bar.
        const double absorbed = -std::expm1(-zw[k] * sigma);
        color += emitted / sigma * (absorbed * transmittance);
        transmittance *= 1.0 - absorbed;
      }
      return std::make_pair(color, 1.0 - transmittance);
    });
}

} // namespace metropolis

#endif
