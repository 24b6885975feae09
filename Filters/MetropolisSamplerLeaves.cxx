#include "MetropolisSamplerLeaves.h"

#include <vtkAlgorithm.h>
#include <vtkCellTypes.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <cstring>

namespace metropolis
{
namespace sampler
{
namespace
{

bool HasThreeDimensionalCells(vtkDataSet* input)
{
  if (auto image = vtkImageData::SafeDownCast(input))
  {
    const int* dims = image->GetDimensions();
    return dims[0] > 1 && dims[1] > 1 && dims[2] > 1;
  }
  const vtkIdType n = input->GetNumberOfCells();
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(input->GetCellType(i))) == 3)
    {
      return true;
    }
  }
  return false;
}

/// Why a data set cannot be sampled, or nullptr: it has cells, 3-D ones, and the array.
const char* Unusable(const ArrayOf& arrayOf, vtkDataSet* data, Leaf& leaf)
{
  if (data->GetNumberOfCells() == 0)
  {
    return "no cells";
  }
  if (!HasThreeDimensionalCells(data))
  {
    return "no 3-D cells";
  }
  leaf.Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  leaf.Array = arrayOf(data, leaf.Association);
  if (!leaf.Array)
  {
    return "no scalar array";
  }
  return nullptr;
}

/// The array is usable: point or cell data of the right length, the component exists.
bool CheckArray(vtkAlgorithm* filter, const Leaf& leaf, int scalarComponent)
{
  vtkDataArray* array = leaf.Array;
  if (leaf.Association != vtkDataObject::FIELD_ASSOCIATION_POINTS &&
      leaf.Association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    vtkErrorWithObjectMacro(filter, "The scalar array must be point data or cell data.");
    return false;
  }
  const vtkIdType expected = leaf.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS
                               ? leaf.Data->GetNumberOfCells()
                               : leaf.Data->GetNumberOfPoints();
  if (array->GetNumberOfTuples() != expected)
  {
    vtkErrorWithObjectMacro(filter,
      "Array " << (array->GetName() ? array->GetName() : "(unnamed)") << " has "
               << array->GetNumberOfTuples() << " tuples; expected " << expected << ".");
    return false;
  }
  if (scalarComponent >= array->GetNumberOfComponents())
  {
    vtkErrorWithObjectMacro(filter,
      "ScalarComponent " << scalarComponent << " does not exist: the array has "
                         << array->GetNumberOfComponents() << " components.");
    return false;
  }
  return true;
}

/// One warning for the composite's leaves that were skipped (flat index and why).
void WarnSkipped(vtkAlgorithm* filter,
  vtkCompositeDataSet* composite,
  const std::vector<std::string>& skipped,
  std::size_t total)
{
  if (skipped.empty())
  {
    return;
  }
  std::string list;
  for (std::size_t i = 0; i < skipped.size() && i < 8; ++i)
  {
    list += (i ? ", " : "") + skipped[i];
  }
  vtkWarningWithObjectMacro(filter,
    << skipped.size() << " of " << total << " leaves of the " << composite->GetClassName()
    << " were skipped (flat index and why: " << list << (skipped.size() > 8 ? ", ..." : "")
    << ").");
}

std::optional<std::vector<Leaf>> CompositeLeaves(vtkAlgorithm* filter,
  const ArrayOf& arrayOf,
  vtkCompositeDataSet* composite,
  int scalarComponent,
  bool distributed)
{
  std::vector<Leaf> leaves;
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(composite->NewIterator());
  it->SkipEmptyNodesOn();
  std::size_t total = 0;
  std::vector<std::string> skipped;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    ++total;
    vtkDataSet* data = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    Leaf leaf;
    leaf.Data = data;
    leaf.FlatIndex = it->GetCurrentFlatIndex();
    const char* why = data ? Unusable(arrayOf, data, leaf) : "not a data set";
    if (why)
    {
      // Empty pieces (no cells at all) are routine in partitioned data: not worth a word.
      if (std::strcmp(why, "no cells") != 0)
      {
        skipped.push_back(std::to_string(leaf.FlatIndex) + " (" + why + ")");
      }
      continue;
    }
    if (!CheckArray(filter, leaf, scalarComponent))
    {
      return std::nullopt;
    }
    leaves.push_back(leaf);
  }
  WarnSkipped(filter, composite, skipped, total);
  if (leaves.empty() && !distributed)
  {
    vtkErrorWithObjectMacro(filter,
      "The " << composite->GetClassName() << " holds no volume: none of its " << total
             << " leaves is a data set with 3-D cells and the chosen scalar array.");
    return std::nullopt;
  }
  return leaves;
}

std::optional<std::vector<Leaf>> DataSetLeaf(vtkAlgorithm* filter,
  const ArrayOf& arrayOf,
  vtkDataSet* data,
  int scalarComponent,
  bool distributed)
{
  if (distributed && data->GetNumberOfCells() == 0)
  {
    return std::vector<Leaf>(); // an empty piece
  }
  Leaf leaf;
  leaf.Data = data;
  const char* why = Unusable(arrayOf, data, leaf);
  if (why && std::strcmp(why, "no scalar array") == 0)
  {
    vtkErrorWithObjectMacro(
      filter, "No input scalar array: choose one with SetInputArrayToProcess (Scalars).");
    return std::nullopt;
  }
  if (why)
  {
    vtkErrorWithObjectMacro(filter,
      "The input has no 3-D cells: the sampler needs a volume (image data with at least two "
      "points along every axis, or a grid of 3-D cells).");
    return std::nullopt;
  }
  if (!CheckArray(filter, leaf, scalarComponent))
  {
    return std::nullopt;
  }
  return std::vector<Leaf>{ leaf };
}

} // namespace

std::optional<std::vector<Leaf>> CollectLeaves(vtkAlgorithm* filter,
  const ArrayOf& arrayOf,
  vtkDataObject* input,
  int scalarComponent,
  bool distributed)
{
  if (auto* data = vtkDataSet::SafeDownCast(input))
  {
    return DataSetLeaf(filter, arrayOf, data, scalarComponent, distributed);
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite)
  {
    vtkErrorWithObjectMacro(filter,
      "The input is a " << (input ? input->GetClassName() : "null object")
                        << ": the sampler needs a volume (a vtkDataSet with 3-D cells, or a "
                           "composite data set of them).");
    return std::nullopt;
  }
  return CompositeLeaves(filter, arrayOf, composite, scalarComponent, distributed);
}

std::string OutputScalarName(const char* name)
{
  const std::string n = name ? name : "Scalars";
  return n == "Density" ? std::string("InputDensity") : n;
}

} // namespace sampler
} // namespace metropolis
