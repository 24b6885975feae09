// Per-pixel sums of the paper's three rendering models (section 2.3) and the colours
// they converge to. Only the sums the chosen model needs are kept.
#ifndef ParticleAccumulator_h
#define ParticleAccumulator_h

#include "ImagePlane.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace metropolis
{

enum class RenderingModel
{
  XRay,                ///< eq. 4: C_p = N_p I_max / N_max
  Illuminant,          ///< eq. 5: c_p = (1/N_p) sum rho_j
  AttenuatedIlluminant ///< eqs. 6-7: c_p = sum w rho / sum w, w = a / ((z_max - z)^2 + a)
};

struct PixelSums
{
  RenderingModel Model = RenderingModel::XRay;
  std::vector<std::uint64_t> Count;       ///< XRay, Illuminant
  std::vector<double> DensitySum;         ///< Illuminant
  std::vector<double> WeightSum;          ///< AttenuatedIlluminant
  std::vector<double> WeightedDensitySum; ///< AttenuatedIlluminant
  std::vector<double> ZMax;               ///< AttenuatedIlluminant: nearest depth of rho > 0
  std::uint64_t Outside = 0;              ///< points that fell outside the plane
};

/// Accumulate n points (point(i) gives the position, density[i] rho there). For the
/// attenuated model, sums.ZMax must hold z_max per pixel already.
template<class PointAt>
void Accumulate(const ImagePlane& plane,
  std::uint64_t n,
  PointAt&& point,
  const double* density,
  double attenuation,
  PixelSums& sums)
{
  const std::size_t pixels = static_cast<std::size_t>(plane.Width) * plane.Height;
  if (sums.Model == RenderingModel::AttenuatedIlluminant)
  {
    sums.WeightSum.assign(pixels, 0.0);
    sums.WeightedDensitySum.assign(pixels, 0.0);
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
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const glm::dvec3 p = plane.Project(point(i));
    const std::int64_t pixel = plane.Pixel(p);
    if (pixel < 0)
    {
      ++sums.Outside;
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
        break;
      case RenderingModel::AttenuatedIlluminant:
      {
        const double d = sums.ZMax[pixel] - p.z;
        const double w = attenuation / (d * d + attenuation);
        sums.WeightSum[pixel] += w;
        sums.WeightedDensitySum[pixel] += w * density[i];
        break;
      }
    }
  }
}

/// z_max estimated from the points: the largest depth of a point in each pixel. It lies
/// below the true front face by about the points' spacing along the ray, so it weights
/// the front points slightly more than the grid's z_max would.
template<class PointAt>
std::vector<double> ZMaxFromPoints(const ImagePlane& plane, std::uint64_t n, PointAt&& point)
{
  std::vector<double> zmax(static_cast<std::size_t>(plane.Width) * plane.Height, -INFINITY);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const glm::dvec3 p = plane.Project(point(i));
    const std::int64_t pixel = plane.Pixel(p);
    if (pixel >= 0)
    {
      zmax[pixel] = std::max(zmax[pixel], p.z);
    }
  }
  for (double& z : zmax)
  {
    z = std::isfinite(z) ? z : 0.0;
  }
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

} // namespace metropolis

#endif
