// The inputs of one execution of vtkParticleImageAccumulator: the points and the Source as
// leaves (a composite is taken whole), the sampler's field data, each point set's
// densities and colours, the occluder's depths, and what defines the image plane.
#ifndef ParticleImageInputs_h
#define ParticleImageInputs_h

#include "Core/ImagePlane.h"
#include "Core/ParticleAccumulator.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkPoints.h>
#include <vtkType.h> // vtkIdType

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

class vtkDataObject;
class vtkDataSet;
class vtkImageData;
class vtkMultiProcessController;
class vtkPointSet;

namespace metropolis
{

/// One point set of the input with its densities (as doubles) and colours.
struct PointLeaf
{
  vtkPointSet* Data = nullptr;
  vtkIdType Size = 0;
  const double* Density = nullptr;
  PointColors Colors;
  const float* Normals = nullptr; ///< "Normals", 3 floats a point, or null
};

/// What one execution sees: the points and the Source as leaves, the image plane, the
/// MPI controller (null: serial).
struct ParticleImageExecution
{
  vtkMultiProcessController* Controller = nullptr;
  std::vector<PointLeaf> Parts;
  std::vector<vtkDataSet*> Sources;
  std::vector<vtkPointSet*> PointSets;
  vtkDataObject* Meta = nullptr; ///< where the sampler's field data is
  vtkIdType Points = 0;          ///< this rank's points in this execution
  bool Colors = false;           ///< every point set with points has RGB(A) colours
  bool Normals = false;          ///< every point set with points has float Normals
  PointShading Shading;          ///< Shade and its coefficients; the light from the plane
  ImagePlane Plane;
  int Extent[6];
  std::size_t Pixels = 0;
  const char* BoundsFrom = "SourceBounds";
  int Threads = 1;
  std::vector<double> Occluder; ///< per pixel, the opaque surface's depth (empty: none)
};

/// Call f with a functor giving point i as a dvec3, for the points' storage type.
template<class F>
void WithPointAccess(vtkPoints* points, F&& f)
{
  vtkDataArray* data = points->GetData();
  if (auto* floats = vtkFloatArray::FastDownCast(data))
  {
    const float* x = floats->GetPointer(0);
    f([x](std::uint64_t i) { return glm::dvec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]); });
  }
  else if (auto* doubles = vtkDoubleArray::FastDownCast(data))
  {
    const double* x = doubles->GetPointer(0);
    f([x](std::uint64_t i) { return glm::dvec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]); });
  }
  else
  {
    f(
      [data](std::uint64_t i)
      {
        double x[3];
        data->GetTuple(static_cast<vtkIdType>(i), x);
        return glm::dvec3(x[0], x[1], x[2]);
      });
  }
}

/// The first value of a field-data array, or fallback.
double FieldScalar(vtkDataObject* data, const char* name, double fallback);

/// The sampler's SourceBounds (field data); false if absent or empty.
bool SourceBoundsOf(vtkDataObject* data, double bounds[6]);

/// The union of the bounds of the data sets that have points; false if none has.
bool UnionOfBounds(const std::vector<vtkPointSet*>& sets, double bounds[6]);
bool UnionOfBounds(const std::vector<vtkDataSet*>& sets, double bounds[6]);

/// The point sets (or data sets) of a data object: itself, or the leaves of a composite
/// (empty leaves skipped). False, with `error` set, for anything else.
bool LeavesOf(vtkDataObject* data,
  const char* what,
  std::vector<vtkPointSet*>& leaves,
  std::string& error);
bool LeavesOf(vtkDataObject* data,
  const char* what,
  std::vector<vtkDataSet*>& leaves,
  std::string& error);

/// How gathering the inputs went: the error (empty: none), and whether a point set has a
/// "Colors" array that is not RGB(A) bytes, one per point (worth a warning).
struct GatherReport
{
  std::string Error;
  bool BadColors = false;
};

/// The points (a point set, or the leaves of a composite, reduced exactly as ranks are)
/// and the Source into e: leaves, field data, densities, colours (with useColors). A float
/// Density is converted into `converted`, kept between executions leaf by leaf.
GatherReport GatherInputs(vtkDataObject* input,
  vtkDataObject* source,
  bool useColors,
  std::vector<std::vector<double>>& converted,
  ParticleImageExecution& e);

/// The occluder's depth per pixel (NaN as -inf: nothing there), or the error.
struct OccluderDepths
{
  std::vector<double> Depth;
  std::string Error;
};
OccluderDepths ReadOccluder(vtkImageData* occluder, const ParticleImageExecution& e);

/// The bounds whose projection the plane covers: the sampler's SourceBounds, else the
/// Source's, else the points'. Returns where they came from, or nullptr if nothing has any.
const char* PlaneBounds(const ParticleImageExecution& e, double bounds[6]);

} // namespace metropolis

#endif
