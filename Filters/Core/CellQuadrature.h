// Small geometric helpers shared by the densities: Gauss quadrature on the unit
// cube and uniform draws in tetrahedra.
#ifndef CellQuadrature_h
#define CellQuadrature_h

#include "MetropolisRandom.h"

#include <glm/glm.hpp>

#include <cmath>

namespace metropolis
{

/// 3x3x3 Gauss-Legendre on [0,1]^3: exact for polynomials of degree 5 in each variable,
/// which covers rho |J| for trilinear cells, wedges and pyramids under pre-classification.
template<typename F>
double IntegrateOverUnitCube(F&& f)
{
  const double a = 0.5 * std::sqrt(0.6);
  const double nodes[3] = { 0.5 - a, 0.5, 0.5 + a };
  const double weights[3] = { 5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0 };
  double sum = 0.0;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int k = 0; k < 3; ++k)
      {
        sum += weights[i] * weights[j] * weights[k] * f(glm::dvec3(nodes[i], nodes[j], nodes[k]));
      }
    }
  }
  return sum;
}

inline double TetrahedronVolume(const glm::dvec3& p0,
  const glm::dvec3& p1,
  const glm::dvec3& p2,
  const glm::dvec3& p3)
{
  return std::abs(glm::dot(p1 - p0, glm::cross(p2 - p0, p3 - p0))) / 6.0;
}

/// The point of three numbers s, t, u in [0, 1) folded into the unit simplex and mapped
/// to the tetrahedron (Rocchini and Cignoni, 2000, a measure-preserving map): uniform in it
/// when they are independent uniforms.
inline glm::dvec3 UniformInTetrahedron(const glm::dvec3& p0,
  const glm::dvec3& p1,
  const glm::dvec3& p2,
  const glm::dvec3& p3,
  double s,
  double t,
  double u)
{
  if (s + t > 1.0)
  {
    s = 1.0 - s;
    t = 1.0 - t;
  }
  if (t + u > 1.0)
  {
    const double tmp = u;
    u = 1.0 - s - t;
    t = 1.0 - tmp;
  }
  else if (s + t + u > 1.0)
  {
    const double tmp = u;
    u = s + t + u - 1.0;
    s = 1.0 - t - tmp;
  }
  return p0 + s * (p1 - p0) + t * (p2 - p0) + u * (p3 - p0);
}

/// A point uniform in the tetrahedron, from three draws of rng.
inline glm::dvec3 UniformInTetrahedron(const glm::dvec3& p0,
  const glm::dvec3& p1,
  const glm::dvec3& p2,
  const glm::dvec3& p3,
  RandomStream& rng)
{
  const double s = rng.Uniform();
  const double t = rng.Uniform();
  const double u = rng.Uniform();
  return UniformInTetrahedron(p0, p1, p2, p3, s, t, u);
}

} // namespace metropolis

#endif
