// VTK arrays whose memory comes from metropolis::AllocateLarge (huge pages where the
// kernel allows): the outputs of millions of points are written once, and with 4 KiB
// pages their page faults cost as much as the chains that fill them.
#ifndef MetropolisLargeArrays_h
#define MetropolisLargeArrays_h

#include "Core/LargeAllocation.h"
#include "Core/RecycledMemory.h"

#include <vtkAbstractArray.h>
#include <vtkDataArray.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationInformationVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkType.h>

#include <cmath>

namespace metropolis
{

/// Give `array` (a vtkAOSDataArrayTemplate: vtkFloatArray, vtkDoubleArray, ...) room for
/// `tuples` tuples of its current number of components; the array owns the memory. With a
/// pool (RecycledMemory), the memory is a block a released output left there where there
/// is one, and the array's free function gives it back to the pool.
template<class ArrayT>
void AllocateLargeTuples(ArrayT* array, vtkIdType tuples, RecycledMemory* pool = nullptr)
{
  using Value = typename ArrayT::ValueType;
  const vtkIdType values = tuples * array->GetNumberOfComponents();
  const std::size_t bytes = sizeof(Value) * static_cast<std::size_t>(values);
  if (!pool)
  {
    array->SetArray(
      static_cast<Value*>(AllocateLarge(bytes)), values, 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
    return;
  }
  array->SetArray(static_cast<Value*>(pool->Allocate(bytes)),
    values,
    0,
    vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(&RecycledMemory::Release);
}

/// Puts ranges into VTK's range cache of `array` (what vtkDataArray::GetRange(c) and
/// GetFiniteRange(c) return until the array is next modified): ranges[2c], ranges[2c + 1]
/// for each component c, finite[..] the same over finite values only. A component whose
/// range is empty (no such value) is left for VTK to compute.
inline void SetCachedRanges(vtkDataArray* array, const double* ranges, const double* finite)
{
  const int components = array->GetNumberOfComponents();
  const double* of[2] = { ranges, finite };
  vtkInformationInformationVectorKey* keys[2] = { vtkDataArray::PER_COMPONENT(),
    vtkDataArray::PER_FINITE_COMPONENT() };
  for (int k = 0; k < 2; ++k)
  {
    vtkNew<vtkInformationVector> perComponent;
    perComponent->SetNumberOfInformationObjects(components);
    for (int c = 0; c < components; ++c)
    {
      const double* range = of[k] + 2 * c;
      const double unset[2] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MIN }; // VTK's "not computed"
      perComponent->GetInformationObject(c)->Set(
        vtkDataArray::COMPONENT_RANGE(), range[0] <= range[1] ? range : unset, 2);
    }
    array->GetInformation()->Set(keys[k], perComponent);
  }
}

/// The same for the range of the tuples' Euclidean norm (GetRange(-1) of an array of several
/// components), from the least and largest sums of the squared components (in component
/// order, as VTK sums them) over all tuples, and over those with finite components.
inline void SetCachedNormRanges(vtkDataArray* array,
  const double squared[2],
  const double finiteSquared[2])
{
  const double* of[2] = { squared, finiteSquared };
  vtkInformationDoubleVectorKey* keys[2] = { vtkDataArray::L2_NORM_RANGE(),
    vtkDataArray::L2_NORM_FINITE_RANGE() };
  for (int k = 0; k < 2; ++k)
  {
    if (of[k][0] <= of[k][1])
    {
      const double range[2] = { std::sqrt(of[k][0]), std::sqrt(of[k][1]) };
      array->GetInformation()->Set(keys[k], range, 2);
    }
  }
}

} // namespace metropolis

#endif
