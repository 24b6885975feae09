// One execution of vtkMetropolisPointSampler: its options (read once), its inputs and
// outputs, the leaves it samples and each leaf's state in this execution. RequestData
// makes one and hands it to the steps: collect the leaves (MetropolisSamplerLeaves), set
// up or reuse (MetropolisSamplerSetUp), share over the ranks (MetropolisSamplerDistribution)
// and the leaves, run (MetropolisSamplerRun), write (MetropolisSamplerOutput).
#ifndef MetropolisSamplerExecution_h
#define MetropolisSamplerExecution_h

#include "MetropolisSamplerLeaves.h"
#include "MetropolisSamplerOptions.h"
#include "MetropolisSamplerSetUp.h"

#include <vtkCellArray.h>
#include <vtkDataSet.h>
#include <vtkSmartPointer.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkMultiProcessController;
class vtkPolyData;

namespace metropolis
{
namespace sampler
{

/// A leaf in this execution: the data found, its set-up, its share and its port-1 output.
struct LeafRun : Leaf
{
  explicit LeafRun(const Leaf& leaf)
    : Leaf(leaf)
  {
  }
  std::vector<std::uint64_t> Fingerprint;
  LeafSetUp* SetUp = nullptr; ///< kept from an execution before, or built by this one
  vtkSmartPointer<vtkDataSet> FieldOutput;
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 }; ///< the leaf's own (SourceBounds serially)
  double Mass = 0.0;        ///< its tables' (or blocks') mass; 0 when no cell has mass
  bool ByBlocks = false;    ///< it draws by blocks (MetropolisSamplerBlocks.h): no cell tables
  std::uint64_t Points = 0; ///< its share of this piece's points
  vtkIdType Offset = 0;     ///< composite inputs: where its points start in the shared arrays
};

struct KeptPointArrays; // MetropolisSamplerPoints.h

struct SamplerExecution
{
  vtkAlgorithm* Filter = nullptr; ///< errors, warnings, progress, abort, the input array
  SamplerOptions Options;
  int Pass = 0; ///< streamed: this execution's pass of Passes
  int Passes = 1;
  vtkDataObject* Input = nullptr;
  vtkPolyData* Output = nullptr;
  vtkDataObject* FieldOutput = nullptr;
  /// The MPI controller when every rank samples its piece; null: serial.
  vtkMultiProcessController* Controller = nullptr;
  bool Composite = false;
  std::vector<LeafRun> Leaves;
  std::vector<std::unique_ptr<LeafSetUp>> Fresh; ///< the set-ups built by this execution
  std::string ScalarName;                        ///< the sampled scalar's name on the points
  /// The filter's vertex cells kept between executions (one per point, 0..n-1): the same
  /// object again while the number of points stays (they never change; nothing writes an
  /// input's cells). Null: built anew.
  vtkSmartPointer<vtkCellArray>* Vertices = nullptr;
  /// The filter's output point arrays kept between executions, written again where nobody
  /// else holds them (KeptPointArrays). Null: always new ones.
  KeptPointArrays* Arrays = nullptr;
  double PieceBounds[6] = { VTK_DOUBLE_MAX,
    VTK_DOUBLE_MIN,
    VTK_DOUBLE_MAX,
    VTK_DOUBLE_MIN,
    VTK_DOUBLE_MAX,
    VTK_DOUBLE_MIN }; ///< the union of this piece's leaves' bounds

  bool Distributed() const { return this->Controller != nullptr; }
  /// The default ramp's range is a collective over the ranks (no transfer function).
  bool RangeOverRanks() const
  {
    return this->Distributed() && !this->Options.SetUp.HasTransferFunction;
  }
};

} // namespace sampler
} // namespace metropolis

#endif
