#include "MetropolisComputedDensity.h"

#include "Core/Threads.h"
#include "MetropolisLargeArrays.h"

#include <vtkArrayIteratorTemplate.h>
#include <vtkObjectFactory.h>

namespace metropolis
{
namespace sampler
{

vtkStandardNewMacro(ComputedDensityArray);

ComputedDensityArray::ComputedDensityArray() = default;
ComputedDensityArray::~ComputedDensityArray() = default;

void ComputedDensityArray::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scalars: " << (this->Scalars ? this->Scalars->GetName() : "(none)") << "\n";
  os << indent << "Computes: " << (this->Computes() ? "yes" : "no (its own floats)") << "\n";
}

void ComputedDensityArray::Bind(vtkDataArray* scalars,
  DensityField::InPlaceType kind,
  const TransferFunction& f)
{
  this->Scalars = scalars;
  this->Kind = kind;
  this->Function = std::make_shared<const TransferFunction>(f);
  this->FloatCopy = nullptr;
  this->Owned = nullptr;
  this->Bricks = nullptr;
  this->Superclass::SetNumberOfComponents(1); // also sizes vtkGenericDataArray's tuple buffer //
                                              // also sizes vtkGenericDataArray's tuple buffer
  this->Size = scalars->GetNumberOfTuples();
  this->MaxId = this->Size - 1;
  this->Modified();
}

bool ComputedDensityArray::AllocateTuples(vtkIdType numTuples)
{
  // A new allocation: its own floats, the old values not kept.
  this->Scalars = nullptr;
  this->Function = nullptr;
  this->Bricks = nullptr;
  this->FloatCopy = vtkSmartPointer<vtkFloatArray>::New();
  this->FloatCopy->SetNumberOfValues(numTuples * this->NumberOfComponents);
  this->Owned = this->FloatCopy->GetPointer(0);
  return true;
}

bool ComputedDensityArray::ReallocateTuples(vtkIdType numTuples)
{
  if (numTuples <= 0) // Initialize(): nothing kept, nothing computed
  {
    return this->AllocateTuples(0);
  }
  this->OwnFloats();
  const vtkIdType values = numTuples * this->NumberOfComponents;
  if (values > this->FloatCopy->GetNumberOfValues())
  {
    this->FloatCopy->Resize(numTuples * this->NumberOfComponents); // keeps the values
  }
  this->FloatCopy->SetNumberOfValues(values);
  this->Owned = this->FloatCopy->GetPointer(0);
  return true;
}

void ComputedDensityArray::OwnFloats()
{
  if (this->FloatCopy)
  {
    return;
  }
  const vtkIdType size = this->Size, n = this->GetNumberOfValues();
  auto copy = vtkSmartPointer<vtkFloatArray>::New();
  metropolis::AllocateLargeTuples(copy.GetPointer(), size);
  float* out = copy->GetPointer(0);
  if (this->Scalars && n > 0)
  {
    const int threads = ResolveThreads(0);
    this->WithScalarValues(
      [&](const auto* v, const TransferFunction& f)
      {
#pragma omp parallel for schedule(static) num_threads(threads)
        for (vtkIdType i = 0; i < n; ++i)
        {
          out[i] = DensityField::RhoOf(f, v[i]);
        }
      });
  }
  this->FloatCopy = copy;
  this->Owned = out;
  this->Scalars = nullptr;
  this->Function = nullptr;
  this->Bricks = nullptr;
}

void* ComputedDensityArray::GetVoidPointer(vtkIdType valueIdx)
{
  this->OwnFloats();
  return this->Owned ? this->Owned + valueIdx : nullptr;
}

vtkArrayIterator* ComputedDensityArray::NewIterator()
{
  vtkArrayIterator* iterator = vtkArrayIteratorTemplate<float>::New();
  iterator->Initialize(this); // reads GetVoidPointer(0): its own floats
  return iterator;
}

void ComputedDensityArray::SetNumberOfComponents(int num)
{
  if (num != this->NumberOfComponents)
  {
    this->OwnFloats(); // computed values are one a tuple
  }
  this->Superclass::SetNumberOfComponents(num);
}

unsigned long ComputedDensityArray::GetActualMemorySize() const
{
  return 1 + (this->FloatCopy ? this->FloatCopy->GetActualMemorySize() : 0);
}

} // namespace sampler
} // namespace metropolis
