// The point arrays one run of vtkMetropolisPointSampler writes into (coordinates, Density,
// the scalar), how they become an output (colours through the lookup table, one vertex
// per point), and the checks made before allocating them.
#ifndef MetropolisSamplerPoints_h
#define MetropolisSamplerPoints_h

#include "Core/DensityField.h"
#include "Core/RecycledMemory.h"
#include "Core/ScalarGradient.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>

class vtkDataArray;
class vtkObject;
class vtkPolyData;
class vtkScalarsToColors;

namespace metropolis
{
namespace sampler
{

/// Double-precision output points when asked for (vtkAlgorithm's precision), or by
/// default when float cannot resolve a thousandth of a cell (h) at the largest coordinate.
bool UseDoublePoints(int precision, const double bounds[6], double h);

/// What the output of n points needs: coordinates, vertices, colours, normals.
struct PointsLayout
{
  bool Double = false;
  bool Vertices = false;
  bool Colors = false;
  bool Normals = false; ///< Normals and GradientMagnitude
};

/// Refuses (with an error) what cannot fit in this machine's memory before allocating it
/// (the outputs are the bulk); passes > 1 words the error for one streamed pass.
bool FitsInMemory(vtkObject* reporter, vtkIdType n, const PointsLayout& layout, int passes);

/// The point arrays of the filter's last output (coordinates, Density, the scalar), kept
/// between executions so that the next one writes into them instead of touching fresh
/// pages, when nobody else holds them: an array is taken again only while this is its one
/// reference (the executive has released the old output before the filter runs; a
/// downstream filter, a representation or a script that still holds the old output, its
/// points or an array of it holds a reference, and then new arrays are made and the old
/// ones are left as they are). New arrays come from Memory: when the output that held
/// the old ones is let go, their memory waits there for the next execution (RecycledMemory:
/// no fresh pages to zero; at most one output's worth is kept).
struct KeptPointArrays
{
  vtkSmartPointer<vtkDataArray> Coordinates;
  vtkSmartPointer<vtkDoubleArray> Densities;
  vtkSmartPointer<vtkDoubleArray> Scalars;
  std::uint64_t Reused = 0; ///< arrays written again (a diagnostic, for tests)
  std::shared_ptr<metropolis::RecycledMemory> Memory = metropolis::RecycledMemory::Create();
};

struct PointArrays
{
  vtkSmartPointer<vtkDataArray> Coordinates;
  vtkSmartPointer<vtkDoubleArray> Densities;
  vtkSmartPointer<vtkDoubleArray> Scalars;
  double* Doubles = nullptr;
  float* Floats = nullptr;
  double* Rho = nullptr;
  double* S = nullptr;
  float Lower[3], Upper[3]; ///< the largest float box inside the bounds
  vtkIdType Size;

  /// Arrays for n points: those in *kept where they are free and of this size and type
  /// (KeptPointArrays), else new ones; either way they are kept there for the next
  /// execution (kept may be null: always new ones).
  PointArrays(vtkIdType n,
    bool useDouble,
    const std::string& scalarName,
    const double bounds[6],
    KeptPointArrays* kept = nullptr);

  void Write(std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& e)
  {
    if (this->Doubles)
    {
      this->Doubles[3 * i] = x.x;
      this->Doubles[3 * i + 1] = x.y;
      this->Doubles[3 * i + 2] = x.z;
    }
    else
    {
      // Rounded to float, a point on the data's boundary (the Paper rules jump to
      // vertices) could land an ulp outside: keep it within the float-rounded bounds.
      for (int a = 0; a < 3; ++a)
      {
        this->Floats[3 * i + a] =
          std::min(std::max(static_cast<float>(x[a]), this->Lower[a]), this->Upper[a]);
      }
    }
    this->Rho[i] = e.Density;
    this->S[i] = e.Scalar;
  }

  /// GenerateNormals: the shading normals (-grad s / |grad s|) and |grad s| of every point
  /// (AllocateGradients); null otherwise.
  vtkSmartPointer<vtkFloatArray> Normals;
  vtkSmartPointer<vtkFloatArray> GradientMagnitudes;
  void AllocateGradients();
  void WriteGradient(std::uint64_t i, const glm::dvec3& gradient)
  {
    const metropolis::ShadingNormal n = metropolis::ShadingNormalOf(gradient);
    float* normal = this->Normals->GetPointer(static_cast<vtkIdType>(3 * i));
    normal[0] = n.Normal[0];
    normal[1] = n.Normal[1];
    normal[2] = n.Normal[2];
    this->GradientMagnitudes->SetValue(static_cast<vtkIdType>(i), n.Magnitude);
  }

  /// Point i as doubles.
  glm::dvec3 At(std::uint64_t i) const
  {
    return this->Doubles
             ? glm::dvec3(this->Doubles[3 * i], this->Doubles[3 * i + 1], this->Doubles[3 * i + 2])
             : glm::dvec3(this->Floats[3 * i], this->Floats[3 * i + 1], this->Floats[3 * i + 2]);
  }

  /// The ranges of the coordinates (per component), Density and the scalar, found in one
  /// parallel pass and put into VTK's range cache of each array (vtkDataArray::GetRange,
  /// GetFiniteRange): ParaView's data information of the output reads them from there
  /// instead of passing over every point on one thread. Attach calls it. bounds (when
  /// given): the coordinates' least and largest per axis, as vtkPoints::GetBounds gives them.
  void CacheRanges(int threads, double* bounds = nullptr) const;

  /// The arrays become the output's points and point data (their ranges cached): Density (the
  /// scalars), the scalar, "Colors" through lut (if any), Normals (the active normals) and
  /// GradientMagnitude (if allocated), one vertex per point (if vertices; the cells kept
  /// in *kept when it holds as many, else new ones kept there).
  void Attach(vtkPolyData* output,
    vtkScalarsToColors* lut,
    bool vertices,
    int threads,
    vtkSmartPointer<vtkCellArray>* kept = nullptr);
};

} // namespace sampler
} // namespace metropolis

#endif
