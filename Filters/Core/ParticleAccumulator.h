// Per-pixel sums of the paper's three rendering models (section 2.3) and the colours
// they converge to. Only the sums the chosen model needs are kept.
#ifndef ParticleAccumulator_h
#define ParticleAccumulator_h

#include "ImagePlane.h"
#include "PointShading.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace metropolis
{

enum class RenderingModel
{
  XRay,                 ///< eq. 4: C_p = N_p I_max / N_max
  Illuminant,           ///< eq. 5: c_p = (1/N_p) sum rho_j
  AttenuatedIlluminant, ///< eqs. 6-7: c_p = sum w rho / sum w, w = a / ((z_max - z)^2 + a)
  EmissionAbsorption    ///< a volume ray caster's integral, rho the extinction
                        ///< (EmissionAbsorption.h; not formed from PixelSums)
};

struct PixelSums
{
  RenderingModel Model = RenderingModel::XRay;
  std::vector<std::uint64_t> Count;       ///< XRay, Illuminant
  std::vector<double> DensitySum;         ///< Illuminant
  std::vector<double> WeightSum;          ///< AttenuatedIlluminant
  std::vector<double> WeightedDensitySum; ///< AttenuatedIlluminant
  std::vector<double> ZMax;               ///< AttenuatedIlluminant: nearest depth of rho > 0
  /// Illuminant: sum rho c, AttenuatedIlluminant: sum w rho c, per pixel (3 per pixel,
  /// c the point's RGB in [0, 1]); empty without colours or for XRay.
  std::vector<double> ColorSum;
  std::uint64_t Outside = 0; ///< points that fell outside the plane
  /// Opaque geometry in front of the cloud: per pixel the depth of its nearest surface
  /// (points with a smaller depth, behind it, are hidden; -inf: nothing there). Empty:
  /// nothing hides the points. Kept by ResetSums.
  std::vector<double> Occluder;
  std::uint64_t Occluded = 0; ///< points hidden behind Occluder
  /// AttenuatedIlluminant: count the points of each pixel too (Count), for the pixel's
  /// opacity. The other models always count.
  bool CountAttenuated = false;
};

/// Per-point colours for the illuminant models: RGB bytes, Stride bytes apart (3 or 4);
/// with Shading on and Normals (3 floats a point), each shaded (PointShading.h).
struct PointColors
{
  const unsigned char* Data = nullptr;
  int Stride = 3;
  const float* Normals = nullptr;
  const PointShading* Shading = nullptr;
  explicit operator bool() const { return this->Data != nullptr; }
  bool Shaded() const { return this->Normals && this->Shading && this->Shading->On; }

  /// Point i's colour in [0, 1], shaded where it is to be.
  glm::dvec3 At(std::uint64_t i) const
  {
    const unsigned char* c = this->Data + static_cast<std::size_t>(this->Stride) * i;
    const glm::dvec3 colour(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    return this->Shaded() ? this->Shading->Shade(colour, this->Normals + 3 * i) : colour;
  }
};

inline void AddColor(std::vector<double>& sum,
  std::int64_t pixel,
  double weight,
  const PointColors& colors,
  std::uint64_t i)
{
  const glm::dvec3 c = colors.At(i);
  double* s = sum.data() + 3 * pixel;
  s[0] += weight * c[0];
  s[1] += weight * c[1];
  s[2] += weight * c[2];
}

/// Zeroed sums for the model (ZMax is kept), with colour sums when colored.
inline void ResetSums(const ImagePlane& plane, PixelSums& sums, bool colored)
{
  const std::size_t pixels = static_cast<std::size_t>(plane.Width) * plane.Height;
  colored = colored && sums.Model != RenderingModel::XRay;
  sums.ColorSum.assign(colored ? 3 * pixels : 0, 0.0);
  sums.Count.clear();
  sums.DensitySum.clear();
  sums.WeightSum.clear();
  sums.WeightedDensitySum.clear();
  if (sums.Model == RenderingModel::AttenuatedIlluminant)
  {
    sums.WeightSum.assign(pixels, 0.0);
    sums.WeightedDensitySum.assign(pixels, 0.0);
    if (sums.CountAttenuated)
    {
      sums.Count.assign(pixels, 0);
    }
  }
  else
  {
    sums.Count.assign(pixels, 0);
    if (sums.Model == RenderingModel::Illuminant)
    {
      sums.DensitySum.assign(pixels, 0.0);
    }
  }
  sums.Outside = 0;
  sums.Occluded = 0;
}

/// True when the point at depth z in this pixel lies behind the opaque surface there.
inline bool Hidden(const PixelSums& sums, std::int64_t pixel, double z)
{
  return !sums.Occluder.empty() && z < sums.Occluder[static_cast<std::size_t>(pixel)];
}

/// Add n points to sums (set up by ResetSums): point(i) gives the position, density[i]
/// rho there. For the attenuated model, sums.ZMax must hold z_max per pixel already; the
/// points of a pixel whose z_max is NaN are left out (a later call adds them once that
/// z_max is known). With colours (and colour sums), the illuminant models also sum each
/// point's colour with the weight its density gets: a particle glows with rho times its
/// colour, so white particles give the grey image. Points added over several calls give
/// the sums of one call over all of them (the same additions; counts exactly equal).
/// Points behind sums.Occluder are left out of every sum and counted in sums.Occluded.
template<class PointAt>
void AccumulateMore(const ImagePlane& plane,
  std::uint64_t n,
  PointAt&& point,
  const double* density,
  double attenuation,
  PixelSums& sums,
  PointColors colors = {})
{
  const bool colored = colors && !sums.ColorSum.empty();
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const glm::dvec3 p = plane.Project(point(i));
    const std::int64_t pixel = plane.Pixel(p);
    if (pixel < 0)
    {
      ++sums.Outside;
      continue;
    }
    if (Hidden(sums, pixel, p.z))
    {
      ++sums.Occluded;
      continue;
    }
    switch (sums.Model)
    {
      case RenderingModel::XRay:
        ++sums.Count[pixel];
        break;
      case RenderingModel::Illuminant:
        ++sums.Count[pixel];
        sums.DensitySum[pixel] += density[i];
        if (colored)
        {
          AddColor(sums.ColorSum, pixel, density[i], colors, i);
        }
        break;
      case RenderingModel::AttenuatedIlluminant:
      {
        if (std::isnan(sums.ZMax[pixel]))
        {
          break;
        }
        if (!sums.Count.empty())
        {
          ++sums.Count[pixel];
        }
        const double d = sums.ZMax[pixel] - p.z;
        const double w = attenuation / (d * d + attenuation);
        sums.WeightSum[pixel] += w;
        sums.WeightedDensitySum[pixel] += w * density[i];
        if (colored)
        {
          AddColor(sums.ColorSum, pixel, w * density[i], colors, i);
        }
        break;
      }
      case RenderingModel::EmissionAbsorption:
        break;
    }
  }
}

/// Accumulate n points into fresh sums (ResetSums, then AccumulateMore).
template<class PointAt>
void Accumulate(const ImagePlane& plane,
  std::uint64_t n,
  PointAt&& point,
  const double* density,
  double attenuation,
  PixelSums& sums,
  PointColors colors = {})
{
  ResetSums(plane, sums, static_cast<bool>(colors));
  AccumulateMore(plane, n, point, density, attenuation, sums, colors);
}

/// z_max estimated from the points: the largest depth of a point in each pixel. It lies
/// below the true front face by about the points' spacing along the ray, so it weights
/// the front points slightly more than the grid's z_max would. With an occluder (per
/// pixel, as PixelSums::Occluder), only the points in front of it count.
template<class PointAt>
void ZMaxFromPoints(const ImagePlane& plane,
  std::uint64_t n,
  PointAt&& point,
  std::vector<double>& zmax,
  double empty = 0.0,
  const double* occluder = nullptr)
{
  zmax.assign(static_cast<std::size_t>(plane.Width) * plane.Height, -INFINITY);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const glm::dvec3 p = plane.Project(point(i));
    const std::int64_t pixel = plane.Pixel(p);
    if (pixel >= 0 && !(occluder && p.z < occluder[pixel]))
    {
      zmax[pixel] = std::max(zmax[pixel], p.z);
    }
  }
  for (double& z : zmax)
  {
    z = std::isfinite(z) ? z : empty;
  }
}

/// The same, returned (a fresh vector).
template<class PointAt>
std::vector<double> ZMaxFromPoints(const ImagePlane& plane,
  std::uint64_t n,
  PointAt&& point,
  double empty = 0.0,
  const double* occluder = nullptr)
{
  std::vector<double> zmax;
  ZMaxFromPoints(plane, n, point, zmax, empty, occluder);
  return zmax;
}

/// The model's limit per pixel (Estimate) and its colour C_p in [0, maxIntensity]
/// (Intensity). X-ray's estimate is the column integral of rho per unit pixel area,
/// (N_p / N) TotalMass / area. Empty pixels are 0.
inline void FinishImage(const PixelSums& sums,
  std::uint64_t n,
  double totalMass,
  double pixelArea,
  double maxIntensity,
  std::vector<double>& estimate,
  std::vector<double>& intensity)
{
  const std::size_t pixels =
    sums.Model == RenderingModel::AttenuatedIlluminant ? sums.WeightSum.size() : sums.Count.size();
  estimate.assign(pixels, 0.0);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    switch (sums.Model)
    {
      case RenderingModel::XRay:
        estimate[p] =
          n ? static_cast<double>(sums.Count[p]) / static_cast<double>(n) * totalMass / pixelArea
            : 0.0;
        break;
      case RenderingModel::Illuminant:
        estimate[p] = sums.Count[p] ? sums.DensitySum[p] / static_cast<double>(sums.Count[p]) : 0.0;
        break;
      case RenderingModel::AttenuatedIlluminant:
        estimate[p] =
          sums.WeightSum[p] > 0.0 ? sums.WeightedDensitySum[p] / sums.WeightSum[p] : 0.0;
        break;
      case RenderingModel::EmissionAbsorption:
        break;
    }
  }
  double peak = 0.0;
  for (double e : estimate)
  {
    peak = std::max(peak, e);
  }
  intensity.assign(pixels, 0.0);
  if (peak > 0.0)
  {
    for (std::size_t p = 0; p < pixels; ++p)
    {
      intensity[p] = std::min(maxIntensity, estimate[p] * maxIntensity / peak);
    }
  }
}

/// The opacity of each pixel's column as an emission-absorption medium whose extinction
/// is rho per unitDistance: 1 - exp(-tau), tau = int rho dl / unitDistance over the visible
/// part of the column, estimated as (N_p / N) totalMass / (pixelArea unitDistance). Needs
/// sums.Count (every model but AttenuatedIlluminant, which counts with CountAttenuated).
inline void FinishOpacity(const PixelSums& sums,
  std::uint64_t n,
  double totalMass,
  double pixelArea,
  double unitDistance,
  std::vector<double>& opacity)
{
  opacity.assign(sums.Count.size(), 0.0);
  if (n == 0 || !(pixelArea > 0.0) || !(unitDistance > 0.0))
  {
    return;
  }
  const double perPoint = totalMass / (static_cast<double>(n) * pixelArea * unitDistance);
  for (std::size_t p = 0; p < opacity.size(); ++p)
  {
    opacity[p] = sums.Count[p] ? -std::expm1(-static_cast<double>(sums.Count[p]) * perPoint) : 0.0;
  }
}

/// The colour image of the illuminant models: per pixel the colour sum normalised as the
/// density is (by N_p or sum w), so `colorEstimate` tends to int rho^2 c / int rho
/// (attenuated: with the weights), and `rgb` = 255 colorEstimate / max Estimate, the
/// grey Intensity for white particles. Empty pixels 0.
inline void FinishColors(const PixelSums& sums,
  const std::vector<double>& estimate,
  std::vector<double>& colorEstimate,
  std::vector<unsigned char>& rgb)
{
  const std::size_t pixels = sums.ColorSum.size() / 3;
  colorEstimate.assign(3 * pixels, 0.0);
  rgb.assign(3 * pixels, 0);
  double peak = 0.0;
  for (double e : estimate)
  {
    peak = std::max(peak, e);
  }
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const double norm = sums.Model == RenderingModel::AttenuatedIlluminant
                          ? sums.WeightSum[p]
                          : static_cast<double>(sums.Count[p]);
    if (!(norm > 0.0))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      const double value = sums.ColorSum[3 * p + k] / norm;
      colorEstimate[3 * p + k] = value;
      rgb[3 * p + k] =
        peak > 0.0 ? static_cast<unsigned char>(std::lround(std::min(255.0, 255.0 * value / peak)))
                   : 0;
    }
  }
}

} // namespace metropolis

#endif
