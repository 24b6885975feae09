#include "ParticleImageInputs.h"

#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace metropolis
{

namespace
{

template<class T>
bool UnionOfBoundsOf(const std::vector<T*>& sets, double bounds[6])
{
  bool any = false;
  for (T* set : sets)
  {
    if (set->GetNumberOfPoints() == 0)
    {
      continue;
    }
    double b[6];
    set->GetBounds(b);
    for (int a = 0; a < 3; ++a)
    {
      bounds[2 * a] = any ? std::min(bounds[2 * a], b[2 * a]) : b[2 * a];
      bounds[2 * a + 1] = any ? std::max(bounds[2 * a + 1], b[2 * a + 1]) : b[2 * a + 1];
    }
    any = true;
  }
  return any;
}

template<class T>
bool LeavesOfType(vtkDataObject* data,
  const char* what,
  std::vector<T*>& leaves,
  std::string& error)
{
  const char* type = std::is_same<T, vtkPointSet>::value ? "vtkPointSet" : "vtkDataSet";
  if (auto* one = T::SafeDownCast(data))
  {
    leaves.push_back(one);
    return true;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(data);
  if (!composite)
  {
    error = std::string("The ") + what + " input is a " +
            (data ? data->GetClassName() : "null object") + ", not a " + type +
            " or a composite data set of them.";
    return false;
  }
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(composite->NewIterator());
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    if (auto* one = T::SafeDownCast(leaf))
    {
      leaves.push_back(one);
      continue;
    }
    error = std::string("Leaf ") + std::to_string(it->GetCurrentFlatIndex()) + " of the " + what +
            " input is a " + leaf->GetClassName() + ", not a " + type + ".";
    return false;
  }
  return true;
}

/// Where the sampler's field data (TotalMass, SourceBounds, Pass) is: the point set itself,
/// or for a composite its own field data, else its first leaf's that has TotalMass. Leaves
/// from different samplers (different TotalMass) cannot form one image: nullptr, error set.
vtkDataObject* MetaDataOf(vtkDataObject* data,
  const std::vector<vtkPointSet*>& leaves,
  std::string& error)
{
  if (vtkPointSet::SafeDownCast(data))
  {
    return data;
  }
  vtkDataObject* first = nullptr;
  for (vtkPointSet* leaf : leaves)
  {
    const double mass = FieldScalar(leaf, "TotalMass", -1.0);
    if (mass < 0.0)
    {
      continue;
    }
    if (!first)
    {
      first = leaf;
    }
    else if (mass != FieldScalar(first, "TotalMass", -1.0))
    {
      error = "The leaves of the points input have different TotalMass: they come from "
              "different samplers and do not form one image. Accumulate them separately.";
      return nullptr;
    }
  }
  return FieldScalar(data, "TotalMass", -1.0) >= 0.0 || !first ? data : first;
}

/// The point array "Density" of one point set as doubles (a pointer into the array, or
/// into `converted`), or the error if it is missing, misshapen or negative.
struct Densities
{
  const double* Values = nullptr;
  std::string Error;
};

Densities DensitiesOf(vtkPointSet* input, bool allowEmpty, std::vector<double>& converted)
{
  const vtkIdType n = input->GetNumberOfPoints();
  vtkDataArray* densityArray = input->GetPointData()->GetArray("Density");
  Densities result;
  if (n == 0 && allowEmpty)
  {
    return result; // an empty MPI piece or composite leaf adds nothing
  }
  std::ostringstream error;
  if (!densityArray)
  {
    result.Error = "The input points have no point array \"Density\" (rho at each point): use "
                   "the output of the Metropolis Point Sampler, or add the array.";
    return result;
  }
  if (densityArray->GetNumberOfComponents() != 1 || densityArray->GetNumberOfTuples() != n)
  {
    error << "The point array \"Density\" must have one component and one value per "
             "point; it has "
          << densityArray->GetNumberOfComponents() << " components and "
          << densityArray->GetNumberOfTuples() << " tuples for " << n << " points.";
    result.Error = error.str();
    return result;
  }
  if (auto* doubles = vtkDoubleArray::FastDownCast(densityArray))
  {
    result.Values = doubles->GetPointer(0);
  }
  else
  {
    converted.resize(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      converted[static_cast<std::size_t>(i)] = densityArray->GetComponent(i, 0);
    }
    result.Values = converted.data();
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (!(result.Values[i] >= 0.0) || !std::isfinite(result.Values[i]))
    {
      error << "Point " << i << " has Density " << result.Values[i]
            << ": densities must be finite and >= 0.";
      result.Error = error.str();
      return result;
    }
  }
  return result;
}

/// The leaf's RGB(A) byte colours, one per point; none (Data null) otherwise.
PointColors ColorsOf(const PointLeaf& part)
{
  PointColors colors;
  vtkUnsignedCharArray* colorArray =
    vtkUnsignedCharArray::SafeDownCast(part.Data->GetPointData()->GetArray("Colors"));
  if (colorArray && colorArray->GetNumberOfTuples() == part.Size &&
      (colorArray->GetNumberOfComponents() == 3 || colorArray->GetNumberOfComponents() == 4))
  {
    colors.Data = colorArray->GetPointer(0);
    colors.Stride = colorArray->GetNumberOfComponents();
  }
  return colors;
}

/// The leaf's float normals (the sampler's GenerateNormals), one per point, or null.
const float* NormalsOf(const PointLeaf& part)
{
  auto* normals = vtkFloatArray::SafeDownCast(part.Data->GetPointData()->GetArray("Normals"));
  return normals && normals->GetNumberOfTuples() == part.Size &&
             normals->GetNumberOfComponents() == 3
           ? normals->GetPointer(0)
           : nullptr;
}

/// A Source must hold cells: it is there to find z_max (and the plane) from. (Under MPI a
/// rank's piece of it may be empty.)
std::string CheckSourceCells(vtkDataObject* source, const ParticleImageExecution& e)
{
  if (!source || e.Controller ||
      std::any_of(e.Sources.begin(),
        e.Sources.end(),
        [](vtkDataSet* leaf) { return leaf->GetNumberOfCells() > 0; }))
  {
    return std::string();
  }
  return std::string("The Source (a ") + source->GetClassName() +
         ") has no cells: nothing to find z_max from. Connect the sampler's Density Field, or "
         "no Source.";
}

} // namespace

double FieldScalar(vtkDataObject* data, const char* name, double fallback)
{
  vtkDataArray* array = data->GetFieldData() ? data->GetFieldData()->GetArray(name) : nullptr;
  return array && array->GetNumberOfTuples() > 0 ? array->GetComponent(0, 0) : fallback;
}

bool SourceBoundsOf(vtkDataObject* data, double bounds[6])
{
  if (!data)
  {
    return false;
  }
  vtkDataArray* array =
    data->GetFieldData() ? data->GetFieldData()->GetArray("SourceBounds") : nullptr;
  if (!array || array->GetNumberOfValues() != 6)
  {
    return false;
  }
  for (int i = 0; i < 6; ++i)
  {
    bounds[i] =
      array->GetComponent(i / array->GetNumberOfComponents(), i % array->GetNumberOfComponents());
  }
  return bounds[0] <= bounds[1] && bounds[2] <= bounds[3] && bounds[4] <= bounds[5];
}

bool UnionOfBounds(const std::vector<vtkPointSet*>& sets, double bounds[6])
{
  return UnionOfBoundsOf(sets, bounds);
}

bool UnionOfBounds(const std::vector<vtkDataSet*>& sets, double bounds[6])
{
  return UnionOfBoundsOf(sets, bounds);
}

bool LeavesOf(vtkDataObject* data,
  const char* what,
  std::vector<vtkPointSet*>& leaves,
  std::string& error)
{
  return LeavesOfType(data, what, leaves, error);
}

bool LeavesOf(vtkDataObject* data,
  const char* what,
  std::vector<vtkDataSet*>& leaves,
  std::string& error)
{
  return LeavesOfType(data, what, leaves, error);
}

GatherReport GatherInputs(vtkDataObject* input,
  vtkDataObject* source,
  bool useColors,
  std::vector<std::vector<double>>& converted,
  ParticleImageExecution& e)
{
  GatherReport report;
  if (!LeavesOf(input, "points", e.PointSets, report.Error) ||
      (source && !LeavesOf(source, "Source", e.Sources, report.Error)) ||
      !(e.Meta = MetaDataOf(input, e.PointSets, report.Error)))
  {
    return report;
  }
  if (!(report.Error = CheckSourceCells(source, e)).empty())
  {
    return report;
  }
  const bool allowEmpty = e.Controller || input->IsA("vtkCompositeDataSet");
  e.Parts.resize(e.PointSets.size());
  e.Colors = useColors;
  e.Normals = true;
  converted.resize(std::max(converted.size(), e.PointSets.size()));
  for (std::size_t k = 0; k < e.PointSets.size(); ++k)
  {
    PointLeaf& part = e.Parts[k];
    part.Data = e.PointSets[k];
    part.Size = part.Data->GetNumberOfPoints();
    e.Points += part.Size;
    const Densities density = DensitiesOf(part.Data, allowEmpty, converted[k]);
    if (!density.Error.empty())
    {
      report.Error = density.Error;
      return report;
    }
    part.Density = density.Values;
    // Colours: only if every point set with points has them.
    part.Colors = ColorsOf(part);
    part.Normals = NormalsOf(part);
    e.Normals = e.Normals && (part.Normals || part.Size == 0);
    if (!part.Colors && part.Size > 0)
    {
      e.Colors = false;
      report.BadColors = report.BadColors || part.Data->GetPointData()->GetArray("Colors");
    }
  }
  e.Colors = e.Colors && e.Points > 0;
  e.Normals = e.Normals && e.Points > 0;
  return report;
}

OccluderDepths ReadOccluder(vtkImageData* occluder, const ParticleImageExecution& e)
{
  OccluderDepths result;
  vtkDataArray* depth = occluder->GetPointData()->GetScalars();
  const int* dims = occluder->GetDimensions();
  const std::size_t width = static_cast<std::size_t>(e.Extent[1] - e.Extent[0] + 1);
  if (!depth || depth->GetNumberOfComponents() != 1 ||
      static_cast<std::size_t>(depth->GetNumberOfTuples()) != e.Pixels ||
      static_cast<std::size_t>(dims[0]) != width)
  {
    std::ostringstream error;
    error << "The Occluder must be image data of the output's " << width << " x "
          << (width ? e.Pixels / width : 0) << " points with one depth per point (scalars); it has "
          << dims[0] << " x " << dims[1] << " points and "
          << (depth ? depth->GetNumberOfTuples() : 0) << " scalars.";
    result.Error = error.str();
    return result;
  }
  result.Depth.resize(e.Pixels);
  if (auto* doubles = vtkDoubleArray::FastDownCast(depth))
  {
    std::copy(doubles->GetPointer(0), doubles->GetPointer(0) + e.Pixels, result.Depth.begin());
  }
  else
  {
    for (std::size_t p = 0; p < e.Pixels; ++p)
    {
      result.Depth[p] = depth->GetComponent(static_cast<vtkIdType>(p), 0);
    }
  }
  for (double& z : result.Depth)
  {
    z = std::isnan(z) ? -INFINITY : z;
  }
  return result;
}

const char* PlaneBounds(const ParticleImageExecution& e, double bounds[6])
{
  if (SourceBoundsOf(e.Meta, bounds))
  {
    return "SourceBounds";
  }
  if (UnionOfBounds(e.Sources, bounds))
  {
    return "Source";
  }
  return UnionOfBounds(e.PointSets, bounds) ? "Points" : nullptr;
}

} // namespace metropolis
