// The emission-absorption picture of a volume ray caster, estimated from points drawn with
// density proportional to the extinction coefficient sigma (per world unit).
//
// A pixel of area A whose column holds optical depth tau = int sigma dl gets, of N points
// drawn from a total mass M = int sigma dV, about N A tau / M: each point stands for an
// equal share Delta = M / (N A) of the column's optical depth (OpticalDepthPerPoint). In
// depth order from the viewer, each point absorbs a share a of the light that reaches it
// and emits its colour c with it:
//   T = (1 - a)^n,  Alpha = 1 - T,  C = a sum_k c_k (1 - a)^k   (k = 0 the nearest),
// the front-to-back compositing of n equal slices.
//
// The choice a = Delta makes the estimate unbiased. For points that form a Poisson process
// along the column, E[(1 - a)^n] = exp(-a tau / Delta), and by Mecke's formula
//   E[C] = int c(t) sigma(t) (a / Delta) exp(-(a / Delta) tau(t)) dt,
// tau(t) the optical depth in front of t: with a = Delta both are the exact integral,
// E[T] = exp(-tau) and E[C] = int c sigma T dt. (The slices' own absorption, a =
// 1 - exp(-Delta), would give the medium with sigma scaled by (1 - e^-Delta) / Delta, a bias
// of about -exp(-tau) tau Delta / 2 in Alpha.) N independent draws are multinomial, not
// Poisson: then E[T] = (1 - tau / N)^N = exp(-tau) (1 - tau^2 / (2 N) + ...), a bias of
// order tau^2 / N_total, with N_total all the points, not the pixel's. The variance:
//   Var[T] = exp(-2 tau) (exp(tau Delta) - 1), about exp(-2 tau) tau Delta,
// a standard deviation exp(-tau) sqrt(tau M / (N A)), O(1/sqrt(N)); the colour has the
// same order. a must not exceed 1: PointAbsorption clamps it, and with Delta > 1 (fewer
// points in a pixel than optical depths in its column) the estimate is biased, too opaque
// where points fall and too clear between. Chains' points are correlated: overdispersed
// counts raise E[T] by about tau Delta (t_int - 1) / 2 (t_int the chain's integrated
// autocorrelation of the pixel count), so the exact mean needs independent draws.
//
// Averages of independent estimates (passes of a streamed run, NumberOfPasses > 1, each
// composited on its own with its own Delta = P M / (N A)) keep the mean exact and the
// variance about that of one estimate from all the points (for tau Delta << 1).
//
// Bricks (ranks, blocks) composite in visibility order: each brick's picture of its own
// points, with its own M and N, is exact in the mean for its part of the medium, and
// C = C_front + T_front C_back, T = T_front T_back along a ray whose bricks do not overlap
// in depth is the whole column's. CompositeLayers orders them per pixel by their nearest
// point (exact where the bricks' points do not interleave in depth inside a pixel).
//
// Points in a pixel lie across its footprint: the estimate is the footprint's, where a ray
// caster's one ray per pixel is the centre's (the two differ where sigma varies across a
// pixel).
#ifndef MetropolisEmissionAbsorption_h
#define MetropolisEmissionAbsorption_h

#include "ImagePlane.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <utility>
#include <vector>

namespace metropolis
{

struct EmissionAbsorptionImage
{
  std::vector<double> Color; ///< RGB per pixel i + W j, premultiplied by its alpha
  std::vector<double> Alpha;
  /// The depth of the nearest visible point per pixel (larger is nearer the viewer), -inf
  /// where none: the order of bricks in CompositeLayers.
  std::vector<double> Front;
  std::uint64_t Points = 0;   ///< points composited
  std::uint64_t Outside = 0;  ///< points that fell outside the plane
  std::uint64_t Occluded = 0; ///< points behind the occluder
};

/// The optical depth each of n points stands for on a pixel of the plane: M / (N A).
inline double OpticalDepthPerPoint(const ImagePlane& plane, double totalMass, std::uint64_t n)
{
  return n > 0 ? totalMass / (static_cast<double>(n) * plane.Du * plane.Dv) : 0.0;
}

/// The share of the light each point absorbs: Delta, which makes the estimate unbiased
/// (see above), up to 1.
inline double PointAbsorption(double delta)
{
  return std::min(std::max(delta, 0.0), 1.0);
}

/// An image with nothing in it: colour 0, alpha 0, no front.
inline void ClearImage(EmissionAbsorptionImage& image, std::size_t pixels)
{
  image.Color.assign(3 * pixels, 0.0);
  image.Alpha.assign(pixels, 0.0);
  image.Front.assign(pixels, -std::numeric_limits<double>::infinity());
  image.Points = image.Outside = image.Occluded = 0;
}

/// A point's depth and key as one sortable word: the float depth's bits made monotone in
/// the high half (a larger word is nearer the viewer), the key in the low half.
inline std::uint64_t DepthKey(double z, std::uint32_t key)
{
  const float f = static_cast<float>(z);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  bits = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
  return (static_cast<std::uint64_t>(bits) << 32) | key;
}

/// The depth (as the float DepthKey kept) of a DepthKey word.
inline double DepthOfKey(std::uint64_t word)
{
  const std::uint32_t bits = static_cast<std::uint32_t>(word >> 32);
  const std::uint32_t raw = (bits & 0x80000000u) ? (bits & 0x7FFFFFFFu) : ~bits;
  float depth;
  std::memcpy(&depth, &raw, sizeof depth);
  return depth;
}

/// Working memory of CompositePoints, kept between calls by a caller that composites
/// often (a render view's frames): its pages are touched once.
struct CompositeScratch
{
  std::unique_ptr<std::uint64_t[]> Slots; ///< uninitialised: every used slot is written
  std::size_t Capacity = 0;
  std::vector<std::uint64_t> Counts; ///< per thread and pixel
  std::uint64_t* SlotsFor(std::size_t n)
  {
    if (n > this->Capacity)
    {
      this->Slots.reset(new std::uint64_t[n]);
      this->Capacity = n;
    }
    return this->Slots.get();
  }
};

namespace detail
{
/// Where a point goes: its pixel, or Outside / Behind (the occluder hides it).
constexpr std::int64_t Outside = -1;
constexpr std::int64_t Behind = -2;
inline std::int64_t PixelOf(const ImagePlane& plane,
  const glm::dvec3& x,
  const double* occluder,
  double& z)
{
  const glm::dvec3 p = plane.Project(x);
  const std::int64_t pixel = plane.Pixel(p);
  z = p.z;
  return pixel < 0 ? Outside : (occluder && p.z < occluder[pixel] ? Behind : pixel);
}

/// The counts per (thread, pixel) become each one's first slot, pixels in order and
/// threads in order within a pixel; start[p] is pixel p's first slot. Returns the total.
inline std::uint64_t SlotsFromCounts(std::vector<std::uint64_t>& counts,
  int teams,
  std::size_t pixels,
  std::vector<std::uint64_t>& start)
{
  start.assign(pixels + 1, 0);
  std::uint64_t total = 0;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    start[p] = total;
    for (int t = 0; t < teams; ++t)
    {
      std::uint64_t& c = counts[static_cast<std::size_t>(t) * pixels + p];
      const std::uint64_t here = c;
      c = total;
      total += here;
    }
  }
  start[pixels] = total;
  return total;
}

/// Counts each thread's points per pixel (counts: teams x pixels), and those outside the
/// plane or behind the occluder.
template<class ForRange, class RangeOf>
void CountPixels(const ImagePlane& plane,
  const double* occluder,
  ForRange&& forRange,
  RangeOf&& rangeOf,
  int teams,
  std::uint64_t* counts,
  EmissionAbsorptionImage& image)
{
  const std::size_t pixels =
    static_cast<std::size_t>(plane.Width) * static_cast<std::size_t>(plane.Height);
  std::uint64_t outside = 0, occluded = 0;
#pragma omp parallel for schedule(static, 1) num_threads(teams) reduction(+ : outside, occluded)
  for (int t = 0; t < teams; ++t)
  {
    std::uint64_t* mine = counts + static_cast<std::size_t>(t) * pixels;
    const auto range = rangeOf(t);
    forRange(range.first,
      range.second,
      [&](const glm::dvec3& x, std::uint32_t)
      {
        double z;
        const std::int64_t pixel = PixelOf(plane, x, occluder, z);
        if (pixel >= 0)
        {
          ++mine[pixel];
        }
        else if (pixel == Outside)
        {
          ++outside;
        }
        else
        {
          ++occluded;
        }
      });
  }
  image.Outside = outside;
  image.Occluded = occluded;
}

/// Writes each thread's points into their slots (next: teams x pixels, each one's next
/// slot, from SlotsFromCounts).
template<class ForRange, class RangeOf>
void PlacePoints(const ImagePlane& plane,
  const double* occluder,
  ForRange&& forRange,
  RangeOf&& rangeOf,
  int teams,
  std::uint64_t* next,
  std::uint64_t* slots)
{
  const std::size_t pixels =
    static_cast<std::size_t>(plane.Width) * static_cast<std::size_t>(plane.Height);
#pragma omp parallel for schedule(static, 1) num_threads(teams)
  for (int t = 0; t < teams; ++t)
  {
    std::uint64_t* mine = next + static_cast<std::size_t>(t) * pixels;
    const auto range = rangeOf(t);
    forRange(range.first,
      range.second,
      [&](const glm::dvec3& x, std::uint32_t k)
      {
        double z;
        const std::int64_t pixel = PixelOf(plane, x, occluder, z);
        if (pixel >= 0)
        {
          slots[mine[pixel]++] = DepthKey(z, k);
        }
      });
  }
}

/// One pixel's points (DepthKey words) sorted nearest first and composited into pixel p.
template<class ColorOf>
void CompositePixel(std::uint64_t* first,
  std::uint64_t* last,
  ColorOf&& colorOf,
  double absorption,
  std::size_t p,
  EmissionAbsorptionImage& image)
{
  // The viewer's side first: depth grows towards the viewer.
  std::sort(first, last, std::greater<std::uint64_t>());
  glm::dvec3 color(0.0);
  double transmittance = 1.0;
  for (const std::uint64_t* it = first; it != last; ++it)
  {
    color += glm::dvec3(colorOf(static_cast<std::uint32_t>(*it & 0xFFFFFFFFu))) *
             (absorption * transmittance);
    transmittance *= 1.0 - absorption;
  }
  for (std::size_t a = 0; a < 3; ++a)
  {
    image.Color[3 * p + a] = color[static_cast<int>(a)];
  }
  image.Alpha[p] = 1.0 - transmittance;
  image.Front[p] = DepthOfKey(*first);
}
} // namespace detail

/// Composites n points front to back in every pixel, each absorbing `absorption` (use
/// PointAbsorption(OpticalDepthPerPoint(...))). forRange(begin, end, visit) must call
/// visit(glm::dvec3 x, std::uint32_t key) for the points begin..end-1, in order, the same
/// each time (each range is visited twice, from several threads at once: once to count
/// the pixels' points, once to place them, which costs a second projection instead of 4
/// bytes a point); colorOf(key) gives the point's RGB (glm::dvec3), e.g. from packed
/// bytes. Points behind occluder[pixel] (a smaller depth; nullptr: nothing) are left out. A
/// pixel's points are sorted by (depth as a float, key), nearest first: the result depends
/// neither on the points' order nor on the number of threads. Memory: 8 bytes a point, and
/// a count per pixel and thread.
template<class ForRange, class ColorOf>
EmissionAbsorptionImage CompositePoints(const ImagePlane& plane,
  std::uint64_t n,
  ForRange&& forRange,
  ColorOf&& colorOf,
  double absorption,
  const double* occluder = nullptr,
  int threads = 1,
  CompositeScratch* scratch = nullptr)
{
  const std::size_t pixels =
    static_cast<std::size_t>(plane.Width) * static_cast<std::size_t>(plane.Height);
  EmissionAbsorptionImage image;
  ClearImage(image, pixels);
  CompositeScratch local;
  CompositeScratch& work = scratch ? *scratch : local;
  // Few points a thread are not worth a thread's counts.
  const int teams = static_cast<int>(std::max<std::uint64_t>(
    1, std::min<std::uint64_t>(static_cast<std::uint64_t>(std::max(threads, 1)), n / 65536)));
  auto rangeOf = [n, teams](int t)
  {
    return std::make_pair(n * static_cast<std::uint64_t>(t) / static_cast<std::uint64_t>(teams),
      n * static_cast<std::uint64_t>(t + 1) / static_cast<std::uint64_t>(teams));
  };
  // The points by pixel: a counting sort over each thread's contiguous range.
  work.Counts.assign(static_cast<std::size_t>(teams) * pixels, 0);
  detail::CountPixels(plane, occluder, forRange, rangeOf, teams, work.Counts.data(), image);
  std::vector<std::uint64_t> start;
  image.Points = detail::SlotsFromCounts(work.Counts, teams, pixels, start);
  std::uint64_t* slots = work.SlotsFor(static_cast<std::size_t>(image.Points));
  detail::PlacePoints(plane, occluder, forRange, rangeOf, teams, work.Counts.data(), slots);
  const std::int64_t count = static_cast<std::int64_t>(pixels);
#pragma omp parallel for schedule(dynamic, 256) num_threads(std::max(threads, 1))
  for (std::int64_t p = 0; p < count; ++p)
  {
    const std::size_t q = static_cast<std::size_t>(p);
    if (start[q] < start[q + 1])
    {
      detail::CompositePixel(slots + start[q], slots + start[q + 1], colorOf, absorption, q, image);
    }
  }
  return image;
}

/// Adds an estimate into a running sum (the passes of a streamed run; their mean is the
/// sum scaled by 1 / passes, ScaleImage). The front is the nearest of the two.
inline void AddImage(EmissionAbsorptionImage& sum, const EmissionAbsorptionImage& image)
{
  for (std::size_t i = 0; i < sum.Color.size(); ++i)
  {
    sum.Color[i] += image.Color[i];
  }
  for (std::size_t p = 0; p < sum.Alpha.size(); ++p)
  {
    sum.Alpha[p] += image.Alpha[p];
    sum.Front[p] = std::max(sum.Front[p], image.Front[p]);
  }
  sum.Points += image.Points;
  sum.Outside += image.Outside;
  sum.Occluded += image.Occluded;
}

inline void ScaleImage(EmissionAbsorptionImage& image, double factor)
{
  for (double& c : image.Color)
  {
    c *= factor;
  }
  for (double& a : image.Alpha)
  {
    a *= factor;
  }
}

/// The pictures of bricks composited per pixel in visibility order, the nearest front
/// first: C = C_1 + T_1 C_2 + T_1 T_2 C_3 ..., T = T_1 T_2 ... layer(l) gives brick l's
/// image; equal fronts keep the layers' order.
template<class LayerAt>
void CompositeLayers(std::size_t layers,
  LayerAt&& layer,
  std::size_t pixels,
  EmissionAbsorptionImage& out)
{
  ClearImage(out, pixels);
  std::vector<std::size_t> order(layers);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(),
      order.end(),
      [&](std::size_t a, std::size_t b) { return layer(a).Front[p] > layer(b).Front[p]; });
    double transmittance = 1.0;
    for (const std::size_t l : order)
    {
      const EmissionAbsorptionImage& in = layer(l);
      for (int a = 0; a < 3; ++a)
      {
        out.Color[3 * p + static_cast<std::size_t>(a)] +=
          transmittance * in.Color[3 * p + static_cast<std::size_t>(a)];
      }
      transmittance *= 1.0 - in.Alpha[p];
      out.Front[p] = std::max(out.Front[p], in.Front[p]);
    }
    out.Alpha[p] = 1.0 - transmittance;
  }
  for (std::size_t l = 0; l < layers; ++l)
  {
    out.Points += layer(l).Points;
    out.Outside += layer(l).Outside;
    out.Occluded += layer(l).Occluded;
  }
}

/// RGB bytes packed into a key (r | g << 8 | b << 16) and back, as colours in [0, 1].
inline std::uint32_t PackColor(const unsigned char* rgb)
{
  return static_cast<std::uint32_t>(rgb[0]) | (static_cast<std::uint32_t>(rgb[1]) << 8) |
         (static_cast<std::uint32_t>(rgb[2]) << 16);
}
/// A colour in [0, 1] rounded to bytes and packed.
inline std::uint32_t PackColor(const glm::dvec3& c)
{
  unsigned char rgb[3];
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] =
      static_cast<unsigned char>(std::floor(255.0 * std::min(std::max(c[k], 0.0), 1.0) + 0.5));
  }
  return PackColor(rgb);
}
inline glm::dvec3 UnpackColor(std::uint32_t key)
{
  return glm::dvec3(key & 255u, (key >> 8) & 255u, (key >> 16) & 255u) / 255.0;
}

} // namespace metropolis

#endif
