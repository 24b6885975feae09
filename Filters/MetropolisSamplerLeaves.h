// The data sets one execution of vtkMetropolisPointSampler samples: the input itself, or
// the leaves of a composite input that are volumes with the chosen array (the others
// skipped with one warning).
#ifndef MetropolisSamplerLeaves_h
#define MetropolisSamplerLeaves_h

#include <vtkDataObject.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataArray;
class vtkDataSet;

namespace metropolis
{
namespace sampler
{

/// One data set to sample and its scalar array.
struct Leaf
{
  vtkDataSet* Data = nullptr;
  unsigned int FlatIndex = 0; ///< the leaf's flat index in the composite (0: no composite)
  vtkDataArray* Array = nullptr;
  int Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
};

/// The chosen scalar array of a data set and its association (the filter's
/// GetInputArrayToProcess).
using ArrayOf = std::function<vtkDataArray*(vtkDataSet*, int&)>;

/// The leaves of `input` with the chosen array (arrayOf). A data
/// set is one leaf (an error if it is no volume, except an empty MPI piece, which gives
/// none); a composite gives its leaves that are volumes with the array, and is an error if
/// none is (serially). Nothing (with an error) when the input cannot be sampled.
std::optional<std::vector<Leaf>> CollectLeaves(vtkAlgorithm* filter,
  const ArrayOf& arrayOf,
  vtkDataObject* input,
  int scalarComponent,
  bool distributed);

/// The sampled scalar's name on the points: its own, except that "Density" is rho's.
std::string OutputScalarName(const char* name);

} // namespace sampler
} // namespace metropolis

#endif
