// The gradient of the scalar a sampled point carries, from its cell's own interpolant, and
// the shading normal it gives: the trilinear voxel in closed form, the normal and magnitude
// with the sign convention of VTK's volume mappers.
#ifndef ScalarGradient_h
#define ScalarGradient_h

#include <glm/glm.hpp>

#include <cmath>

namespace metropolis
{

/// The gradient (world units) of the trilinear interpolant of s[8] (vtkVoxel's point order)
/// at fractions f of an axis-aligned voxel of the given spacing.
inline glm::dvec3 TrilinearGradient(const double s[8],
  const glm::dvec3& f,
  const glm::dvec3& spacing)
{
  const glm::dvec3 g = 1.0 - f;
  // Each derivative is the bilinear blend of the four edge differences along its axis.
  const double dx = g.y * g.z * (s[1] - s[0]) + f.y * g.z * (s[3] - s[2]) +
                    g.y * f.z * (s[5] - s[4]) + f.y * f.z * (s[7] - s[6]);
  const double dy = g.x * g.z * (s[2] - s[0]) + f.x * g.z * (s[3] - s[1]) +
                    g.x * f.z * (s[6] - s[4]) + f.x * f.z * (s[7] - s[5]);
  const double dz = g.x * g.y * (s[4] - s[0]) + f.x * g.y * (s[5] - s[1]) +
                    g.x * f.y * (s[6] - s[2]) + f.x * f.y * (s[7] - s[3]);
  return glm::dvec3(dx / spacing.x, dy / spacing.y, dz / spacing.z);
}

/// A shading normal and |grad s|, as the sampler writes them.
struct ShadingNormal
{
  float Normal[3] = { 0.0f, 0.0f, 0.0f };
  float Magnitude = 0.0f;
};

/// -grad s / |grad s| (VTK's volume mappers shade with the normal pointing down the
/// gradient, out of a bright region) and |grad s|; (0, 0, 0) where the gradient is zero or
/// not finite.
inline ShadingNormal ShadingNormalOf(const glm::dvec3& gradient)
{
  ShadingNormal n;
  const double magnitude = glm::length(gradient);
  n.Magnitude = static_cast<float>(magnitude);
  if (magnitude > 0.0 && std::isfinite(magnitude))
  {
    for (int a = 0; a < 3; ++a)
    {
      n.Normal[a] = static_cast<float>(-gradient[a] / magnitude);
    }
  }
  return n;
}

} // namespace metropolis

#endif
