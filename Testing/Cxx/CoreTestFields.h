// The core tests' small fields and their chi-square check: a regular grid and a mesh of
// tetrahedra with random densities that vanish on part of them (TestCore, TestReference).
#ifndef CoreTestFields_h
#define CoreTestFields_h

#include "Core/DensityField.h"
#include "Core/MetropolisRandom.h"
#include "Core/RegularGridDensity.h"
#include "Core/SamplingTables.h"
#include "Core/TetrahedralMeshDensity.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace coretest
{
using namespace metropolis;

// Pearson's statistic against expected probabilities.
inline double ChiSquare(const std::vector<double>& counts, const std::vector<double>& p, double n)
{
  double chi2 = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    if (p[i] > 0)
    {
      const double e = n * p[i];
      chi2 += (counts[i] - e) * (counts[i] - e) / e;
    }
  }
  return chi2;
}
// The chi-square quantile for a small false-alarm rate (Wilson-Hilferty, z = 4.26: p = 1e-5).
inline double ChiSquareBound(double dof)
{
  const double z = 4.26;
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

// A 5x4x3-point grid with a density that vanishes on part of it.
struct SmallGrid
{
  int Dims[3] = { 5, 4, 3 };
  DensityField Field;
  RegularGridDensity Density;
  SmallGrid()
    : Density(Dims, glm::dvec3(0.0), glm::dvec3(1.0, 2.0, 0.5), Fill(Field, Dims))
  {
  }
  static const DensityField& Fill(DensityField& f, const int dims[3])
  {
    RandomStream rng(21);
    const int n = dims[0] * dims[1] * dims[2];
    for (int i = 0; i < n; ++i)
    {
      const double v = rng.Uniform() < 0.3 ? 0.0 : rng.Uniform();
      f.Scalar.push_back(v);
      f.Density.push_back(v);
    }
    return f;
  }
  std::vector<double> CellProbabilities(const SamplingTables& tables) const
  {
    auto cursor = this->Density.NewCursor();
    std::vector<double> p(static_cast<std::size_t>(this->Density.NumberOfCells()), 0.0);
    for (std::int64_t c = 0; c < this->Density.NumberOfCells(); ++c)
    {
      p[c] = this->Density.Summarize(c, cursor).Mass / tables.TotalMass;
    }
    return p;
  }
  std::int64_t CellOf(const glm::dvec3& x) const
  {
    const int i = std::min(static_cast<int>(x.x / 1.0), Dims[0] - 2);
    const int j = std::min(static_cast<int>(x.y / 2.0), Dims[1] - 2);
    const int k = std::min(static_cast<int>(x.z / 0.5), Dims[2] - 2);
    return i + (Dims[0] - 1) * (j + (Dims[1] - 1) * k);
  }
};

// Tetrahedra: a 3x3x3 lattice of unit cubes, each cut into Kuhn's 6 tetrahedra (conforming),
// with a random density that vanishes at some vertices.
struct SmallTetrahedra
{
  std::vector<double> Points;
  std::vector<std::int64_t> Ids;
  DensityField Field;
  std::unique_ptr<TetrahedralMeshDensity> Density;
  SmallTetrahedra()
  {
    const int n = 4; // points per axis
    RandomStream rng(5);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
        {
          this->Points.insert(this->Points.end(), { double(i), double(j), 1.5 * k });
          const double v = rng.Uniform() < 0.3 ? 0.0 : rng.Uniform();
          this->Field.Scalar.push_back(v);
          this->Field.Density.push_back(v);
        }
    auto id = [n](int i, int j, int k) { return std::int64_t(i + n * (j + n * k)); };
    const int perms[6][3] = {
      { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 }
    };
    for (int k = 0; k + 1 < n; ++k)
      for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i)
          for (const auto& p : perms)
          {
            int v[3] = { i, j, k };
            this->Ids.push_back(id(v[0], v[1], v[2]));
            for (int s = 0; s < 3; ++s)
            {
              ++v[p[s]];
              this->Ids.push_back(id(v[0], v[1], v[2]));
            }
          }
    this->Density = std::make_unique<TetrahedralMeshDensity>(this->Points.data(),
      std::int64_t(this->Points.size() / 3),
      this->Ids.data(),
      std::int64_t(this->Ids.size() / 4),
      this->Field,
      2);
  }
  /// The independent sampler's part of the tables (the filter builds them from VTK's cells):
  /// the tetrahedra with a positive corner, their volumes and corner maxima.
  SamplingTables Tables() const
  {
    SamplingTables t;
    const std::int64_t cells = std::int64_t(this->Ids.size() / 4);
    std::vector<double> bounds;
    t.Cells.Reserve(cells, std::size_t(cells));
    for (std::int64_t c = 0; c < cells; ++c)
    {
      glm::dvec3 p[4];
      double bound = 0.0;
      for (int v = 0; v < 4; ++v)
      {
        const std::int64_t id = this->Ids[std::size_t(4 * c + v)];
        p[v] = glm::dvec3(this->Points[3 * id], this->Points[3 * id + 1], this->Points[3 * id + 2]);
        bound = std::max(bound, this->Field.Density[std::size_t(id)]);
      }
      if (bound > 0.0)
      {
        t.Cells.Append(c);
        t.CellVolume.push_back(
          std::abs(glm::dot(p[1] - p[0], glm::cross(p[2] - p[0], p[3] - p[0]))) / 6.0);
        bounds.push_back(bound);
      }
    }
    t.BoundScale = *std::max_element(bounds.begin(), bounds.end());
    for (double b : bounds)
    {
      t.CellBound.push_back(RelativeBoundUp(b, t.BoundScale));
    }
    return t;
  }
};

} // namespace coretest

#endif
