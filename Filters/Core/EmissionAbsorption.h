// The emission-absorption picture of a volume ray caster, estimated from points drawn with
// density proportional to the extinction coefficient sigma (per world unit).
//
// A pixel of area A whose column holds optical depth tau = int sigma dl gets, of N points
// drawn from a total mass M = int sigma dV, about N A tau / M: each point stands for an
// equal share Delta = M / (N A) of the column's optical depth. In depth order from the
// viewer, the k-th point (k = 0, 1, ...) sees the transmittance exp(-k Delta) in front of
// it and absorbs 1 - exp(-Delta) of what reaches it, so
//   Alpha = 1 - exp(-n Delta),  C = (1 - exp(-Delta)) sum_k c_k exp(-k Delta),
// the front-to-back compositing of n equal slices. For points that form a Poisson process
// along the column (exact independent draws, up to O(1/N)), the mean of the estimate is
// the exact integral of the same medium with its extinction scaled by
//   s(Delta) = (1 - exp(-Delta)) / Delta = 1 - Delta / 2 + O(Delta^2)
// (each point absorbs 1 - e^-Delta of an optical depth Delta: Campbell's theorem), so
//   E[1 - Alpha] = exp(-tau s(Delta)), a bias of about -exp(-tau) tau Delta / 2, O(1/N);
// and Var[1 - Alpha] = exp(-2 tau s(2 Delta)) - exp(-2 tau s(Delta)), about
// exp(-2 tau) tau Delta: a standard deviation exp(-tau) sqrt(tau M / (N A)), O(1/sqrt(N)).
// The colour has the same orders (its mean is the scaled medium's colour). Chains are
// correlated: they widen the noise, not the mean.
// Points in a pixel lie across its footprint: the estimate is the footprint's, as a
// ray caster's one ray per pixel is the centre's (the two differ where sigma varies across
// a pixel).
#ifndef MetropolisEmissionAbsorption_h
#define MetropolisEmissionAbsorption_h

#include "ImagePlane.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace metropolis
{

struct EmissionAbsorptionImage
{
  std::vector<double> Color; ///< RGB per pixel i + W j, premultiplied by its alpha
  std::vector<double> Alpha;
  std::uint64_t Outside = 0; ///< points that fell outside the plane
};

/// The optical depth each of n points stands for on a pixel of the plane: M / (N A).
inline double OpticalDepthPerPoint(const ImagePlane& plane, double totalMass, std::uint64_t n)
{
  return n > 0 ? totalMass / (static_cast<double>(n) * plane.Du * plane.Dv) : 0.0;
}

/// Composites the n points (pointAt(i): position; colorAt(i): RGB as glm::dvec3) of a cloud
/// of total mass totalMass front to back in every pixel (see above). Points of equal depth
/// keep their order in the cloud, so the result is deterministic.
template<class PointAt, class ColorAt>
EmissionAbsorptionImage CompositePoints(const ImagePlane& plane,
  std::uint64_t n,
  PointAt&& pointAt,
  ColorAt&& colorAt,
  double totalMass)
{
  const std::size_t pixels =
    static_cast<std::size_t>(plane.Width) * static_cast<std::size_t>(plane.Height);
  EmissionAbsorptionImage image;
  image.Color.assign(3 * pixels, 0.0);
  image.Alpha.assign(pixels, 0.0);
  // The points by pixel (a counting sort), each with its depth.
  std::vector<std::int64_t> pixelOf(static_cast<std::size_t>(n));
  std::vector<double> depth(static_cast<std::size_t>(n));
  std::vector<std::uint64_t> start(pixels + 1, 0);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const glm::dvec3 p = plane.Project(pointAt(i));
    pixelOf[i] = plane.Pixel(p);
    depth[i] = p.z;
    if (pixelOf[i] < 0)
    {
      ++image.Outside;
      continue;
    }
    ++start[static_cast<std::size_t>(pixelOf[i]) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint64_t> order(start.back());
  std::vector<std::uint64_t> next(start.begin(), start.end() - 1);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    if (pixelOf[i] >= 0)
    {
      order[next[static_cast<std::size_t>(pixelOf[i])]++] = i;
    }
  }
  const double delta = OpticalDepthPerPoint(plane, totalMass, n);
  const double absorbed = -std::expm1(-delta);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    auto first = order.begin() + static_cast<std::ptrdiff_t>(start[p]);
    auto last = order.begin() + static_cast<std::ptrdiff_t>(start[p + 1]);
    // The viewer's side first: depth grows towards the viewer.
    std::stable_sort(
      first, last, [&depth](std::uint64_t a, std::uint64_t b) { return depth[a] > depth[b]; });
    glm::dvec3 color(0.0);
    double transmittance = 1.0;
    for (auto it = first; it != last; ++it)
    {
      color += glm::dvec3(colorAt(*it)) * (absorbed * transmittance);
      transmittance *= 1.0 - absorbed;
    }
    for (int a = 0; a < 3; ++a)
    {
      image.Color[3 * p + static_cast<std::size_t>(a)] = color[a];
    }
    image.Alpha[p] = 1.0 - transmittance;
  }
  return image;
}

} // namespace metropolis

#endif
