// VTK arrays whose memory comes from metropolis::AllocateLarge (huge pages where the
// kernel allows): the outputs of millions of points are written once, and with 4 KiB
// pages their page faults cost as much as the chains that fill them.
#ifndef MetropolisLargeArrays_h
#define MetropolisLargeArrays_h

#include "Core/LargeAllocation.h"

#include <vtkAbstractArray.h>
#include <vtkType.h>

namespace metropolis
{

/// Give `array` (a vtkAOSDataArrayTemplate: vtkFloatArray, vtkDoubleArray, ...) room for
/// `tuples` tuples of its current number of components; the array owns the memory.
template<class ArrayT>
void AllocateLargeTuples(ArrayT* array, vtkIdType tuples)
{
  using Value = typename ArrayT::ValueType;
  const vtkIdType values = tuples * array->GetNumberOfComponents();
  void* memory = AllocateLarge(sizeof(Value) * static_cast<std::size_t>(values));
  array->SetArray(static_cast<Value*>(memory), values, 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
}

} // namespace metropolis

#endif
