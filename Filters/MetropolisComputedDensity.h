// Port 1's Density when the set-up stores no rho (DensityField's Computed layout, volumes
// of at least BlockDrawMinimumVertices vertices): a read-only float array whose value at
// vertex i is the transfer function of the input's scalar there, rounded to float,
// computed when it is read. The same floats the stored layout writes, bit for bit, at
// 0 bytes a vertex instead of 4.
//
// It is a vtkGenericDataArray, so that VTK's and ParaView's code reads it through the
// data array API (ranges, interpolation, copies, dispatch). Its range is in VTK's range
// cache from the set-up's own pass. What needs raw memory (GetVoidPointer, an array
// iterator) or writes into it (a value, a resize) first turns it into floats of its own,
// once (4 bytes a vertex, kept with the array and freed with it): from then on it is a
// plain float array, and the sampler, which reads the scalars, is not affected. An
// instance made from it (NewInstance) is a vtkFloatArray, so that a filter building its
// output from port 1 gets a plain array.
#ifndef MetropolisComputedDensity_h
#define MetropolisComputedDensity_h

#include "Core/DensityField.h"
#include "Core/SupportBricks.h"
#include "Core/TransferFunction.h"
#include "MetropolisSupportMask.h"

#include <vtkFloatArray.h>
#include <vtkGenericDataArray.h>
#include <vtkSmartPointer.h>

#include <memory>

namespace metropolis
{
namespace sampler
{

class ComputedDensityArray : public vtkGenericDataArray<ComputedDensityArray, float>
{
  using GenericDataArrayType = vtkGenericDataArray<ComputedDensityArray, float>;

public:
  vtkAbstractTypeMacroWithNewInstanceType(ComputedDensityArray,
    GenericDataArrayType,
    vtkDataArray,
    "vtkMetropolisComputedDensity");
  static ComputedDensityArray* New();
  using ValueType = float;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Read `scalars` (one component, the standard layout, of the in-place type `kind`;
  /// held by the array) through f: one value a tuple.
  void Bind(vtkDataArray* scalars, DensityField::InPlaceType kind, const TransferFunction& f);

  /// Whether the values are computed from the scalars (Bind), not yet floats of its own.
  bool Computes() const { return !this->FloatCopy && this->Scalars; }
  /// The image's cells where rho > 0 somewhere (block by block; SupportMask takes one bit
  /// a cell from them, CellBitsOf), when the set-up found them in its pass over rho (the
  /// draws by blocks); null otherwise, and once the array has floats of its own (they may
  /// have been written).
  void SetSupportBricks(std::shared_ptr<const SupportBricks> bricks)
  {
    this->Bricks = std::move(bricks);
  }
  const SupportBricks* SupportCells() const
  {
    return this->Computes() ? this->Bricks.get() : nullptr;
  }
  /// Its own floats once it has them (null while it Computes).
  const float* OwnValues() const { return this->Owned; }
  /// f(const T* scalars, const TransferFunction& function) for the bound scalars' type T:
  /// rho at vertex i is DensityField::RhoOf(function, scalars[i]). Only while it Computes;
  /// for the fast paths that read every value (the support mask).
  template<class F>
  decltype(auto) WithScalarValues(F&& f) const
  {
    const TransferFunction& function = *this->Function;
    return DensityField::WithScalars(
      this->Kind, this->ScalarData(), [&](const auto* v) { return f(v, function); });
  }

  // The vtkGenericDataArray concept (read-only).
  ValueType GetValue(vtkIdType valueIdx) const
  {
    if (this->FloatCopy)
    {
      return this->Owned[valueIdx];
    }
    const TransferFunction& function = *this->Function;
    return DensityField::WithScalars(this->Kind,
      this->ScalarData(),
      [&](const auto* v) { return DensityField::RhoOf(function, v[valueIdx]); });
  }
  void GetTypedTuple(vtkIdType tupleIdx, ValueType* tuple) const
  {
    const int n = this->NumberOfComponents;
    for (int c = 0; c < n; ++c)
    {
      tuple[c] = this->GetValue(tupleIdx * n + c);
    }
  }
  ValueType GetTypedComponent(vtkIdType tupleIdx, int compIdx) const
  {
    return this->GetValue(tupleIdx * this->NumberOfComponents + compIdx);
  }
  void SetValue(vtkIdType valueIdx, ValueType value)
  {
    this->OwnFloats();
    this->Owned[valueIdx] = value;
  }
  void SetTypedTuple(vtkIdType tupleIdx, const ValueType* tuple)
  {
    for (int c = 0; c < this->NumberOfComponents; ++c)
    {
      this->SetValue(tupleIdx * this->NumberOfComponents + c, tuple[c]);
    }
  }
  void SetTypedComponent(vtkIdType tupleIdx, int compIdx, ValueType value)
  {
    this->SetValue(tupleIdx * this->NumberOfComponents + compIdx, value);
  }

  /// Its own floats (made on the first call, kept with the array).
  void* GetVoidPointer(vtkIdType valueIdx) override;
  vtkArrayIterator* NewIterator() override;
  void SetNumberOfComponents(int num) override;
  /// KiB: the array's own few, and its own floats once it has them.
  unsigned long GetActualMemorySize() const override;

protected:
  ComputedDensityArray();
  ~ComputedDensityArray() override;
  bool AllocateTuples(vtkIdType numTuples);
  bool ReallocateTuples(vtkIdType numTuples);
  vtkObjectBase* NewInstanceInternal() const override { return vtkFloatArray::New(); }
  friend GenericDataArrayType;

private:
  ComputedDensityArray(const ComputedDensityArray&) = delete;
  void operator=(const ComputedDensityArray&) = delete;
  const void* ScalarData() const { return this->Scalars->GetVoidPointer(0); }
  /// From computed values to floats of its own (room for Size values), once.
  void OwnFloats();

  vtkSmartPointer<vtkDataArray> Scalars;
  DensityField::InPlaceType Kind = DensityField::InPlaceType::Float;
  std::shared_ptr<const TransferFunction> Function;
  vtkSmartPointer<vtkFloatArray> FloatCopy; ///< its own floats' storage, once it has them
  float* Owned = nullptr;                   ///< FloatCopy's values
  std::shared_ptr<const SupportBricks> Bricks;
};

} // namespace sampler
} // namespace metropolis

#endif
