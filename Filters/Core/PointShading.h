// Shading of the particles' colours from their normals (the sampler's GenerateNormals:
// n = -grad s / |grad s|, VTK's volume mappers' sign), as the Volume representation's
// Shade does: Phong with one light, two-sided,
//   c' = c (Ambient + Diffuse |n . l|) + Specular |n . h|^SpecularPower,
// clamped to [0, 1] per channel, with l the direction to the light and h the half vector.
// The light is a headlight (from the viewer: l = h = minus the view direction), the render
// view's default light. A zero normal (no gradient) gets the ambient term only.
#ifndef MetropolisPointShading_h
#define MetropolisPointShading_h

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace metropolis
{

struct PointShading
{
  bool On = false;
  double Ambient = 0.0;
  double Diffuse = 1.0;
  double Specular = 0.0;
  double SpecularPower = 100.0;
  glm::dvec3 Light{ 0.0, 0.0, 1.0 }; ///< unit, towards the light (and the viewer)

  /// The shaded colour of colour c (RGB in [0, 1]) at a point of normal n (unit or zero).
  glm::dvec3 Shade(const glm::dvec3& c, const float* n) const
  {
    const double d = std::abs(static_cast<double>(n[0]) * this->Light.x +
                              static_cast<double>(n[1]) * this->Light.y +
                              static_cast<double>(n[2]) * this->Light.z);
    const double specular =
      this->Specular > 0.0 && d > 0.0 ? this->Specular * std::pow(d, this->SpecularPower) : 0.0;
    const glm::dvec3 shaded = c * (this->Ambient + this->Diffuse * d) + glm::dvec3(specular);
    return glm::clamp(shaded, glm::dvec3(0.0), glm::dvec3(1.0));
  }
};

} // namespace metropolis

#endif
