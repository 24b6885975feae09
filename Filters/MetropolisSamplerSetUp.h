// The density set-ups of vtkMetropolisPointSampler, kept between executions: for each leaf
// the density field, the evaluator of its kind of grid (image data, tetrahedra, any data
// set through a cell locator), the cell tables and the chains' state. A set-up is reused
// while the leaf's data (its arrays, by identity and modification time) and the set-up's
// options are the same; the chains restart when only a chain's knob changed.
#ifndef MetropolisSamplerSetUp_h
#define MetropolisSamplerSetUp_h

#include "Core/BlockSampler.h"
#include "Core/LargeAllocation.h"
#include "Core/MethodChoice.h"
#include "Core/RegularGridDensity.h"
#include "Core/SamplingTables.h"
#include "Core/TetrahedralMeshDensity.h"
#include "MetropolisDataSetDensity.h"
#include "MetropolisSamplerOptions.h"
#include "MetropolisSamplerScalars.h"

#include <vtkAbstractCellLocator.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h> // for DataSetDensity
#include <vtkPoints.h>      // for DataSetDensity
#include <vtkSmartPointer.h>

#include <cstdint>
#include <memory>
#include <variant>
#include <vector>

class vtkObject;

namespace metropolis
{
namespace sampler
{

struct SamplerExecution;

/// What one pass leaves for the next (streamed sampling): the tables from the cell
/// summaries, the chains' state, port 1's cell means when it needs them, and the pilots'
/// verdict (SamplingMethod Automatic).
template<class Density>
struct PassState
{
  bool HaveTables = false;
  metropolis::SamplingTables Tables;
  metropolis::SamplerState<Density> Chains;
  vtkSmartPointer<vtkFloatArray> CellMeans; ///< built with the tables when needed
  metropolis::KeptChoice Choice;
};

/// The evaluators of one kind of grid: TableDensity gives the cell summaries, Density
/// runs the chains (they may be the same object).
template<class TableDensity, class DensityType>
struct TypedSetUp
{
  using Density = DensityType;
  std::unique_ptr<TableDensity> SummaryOwner;
  std::unique_ptr<Density> DensityOwner;
  const TableDensity* Summaries = nullptr;
  PassState<Density> State;
};
using ImageSetUp = TypedSetUp<metropolis::RegularGridDensity, metropolis::RegularGridDensity>;
using TetrahedraSetUp = TypedSetUp<metropolis::DataSetDensity, metropolis::TetrahedralMeshDensity>;
using GeneralSetUp = TypedSetUp<metropolis::DataSetDensity, metropolis::DataSetDensity>;

/// A leaf's set-up with everything it refers to.
struct LeafSetUp
{
  /// The cell tables (built on the first call): the mass, the cells, the cell size; the
  /// jump sites too under the paper's rules.
  const metropolis::SamplingTables& Tables(bool paperRules, int threads, vtkObject* reporter);
  /// Port 1's density (FieldDensity, or the cell means built with the tables).
  vtkDataArray* PortDensity();
  /// Back to the first pass: the chains restart (the tables are kept).
  void ResetChains();

  /// Whether PortDensity is point data (rho at the vertices, pre-classified) or cell data.
  bool PortDensityOnPoints = false;
  /// rho at the vertices (pre-classified) or cells (cell data), as port 1 shows it: the
  /// very floats the chains read when the scalars are read in place, else a copy. Null:
  /// post-classified, where rho can be positive inside a cell whose corners are all zero;
  /// port 1 then gets the cell means from the tables.
  vtkSmartPointer<vtkDataArray> FieldDensity;

  // What the set-up was built from: the input (Fingerprint) and the options the field and
  // the tables depend on; the chains' state is kept only for the same filter time and
  // number of passes.
  std::vector<std::uint64_t> Fingerprint;
  SetUpOptions Options;
  vtkMTimeType FilterTime = 0;
  int Passes = 0;
  double ScalarLow = 0.0, ScalarHigh = 0.0; ///< this leaf's finite scalar range
  double RampLow = 0.0, RampHigh = 0.0;     ///< the default ramp's range (all leaves, ranks)
  metropolis::DensityField Field;
  /// The input's scalar array, which Field may read in place (ScalarInPlace).
  vtkSmartPointer<vtkDataArray> Scalars;
  vtkSmartPointer<vtkDataSet> Data;
  vtkSmartPointer<vtkAbstractCellLocator> Locator;
  metropolis::LargeVector<double> Points;
  metropolis::LargeVector<std::int64_t> Ids;
  /// The tables of the set-up this one replaced, for the first Tables() to write into
  /// (SamplingTables::AdoptBuffers); empty after.
  metropolis::SamplingTables Recycled;
  /// The draws by blocks' bounds and masses (image data; built on first use: LeafBlocks).
  std::unique_ptr<metropolis::SamplingBlocks> Blocks;
  /// Last: destroyed first, since the evaluators refer to the members above.
  std::variant<ImageSetUp, TetrahedraSetUp, GeneralSetUp> Typed;
};

/// The set-up step's first half: the leaves' fingerprints, whether the kept set-ups match
/// them and the options, and the scalars (with their range) when they do not.
/// The large buffers of a kept set-up that is replaced, for the new one of the same leaf:
/// port 1's Density floats (written again where nobody else holds them and the size is the
/// same) and the tables' buffers.
struct RecycledBuffers
{
  vtkSmartPointer<vtkDataArray> Density;
  metropolis::SamplingTables Tables;
};

struct SetUpPlan
{
  bool Reuse = false;
  ScalarFields Scalars;                  ///< empty when reused
  std::vector<RecycledBuffers> Recycled; ///< per leaf, when the kept set-ups are replaced
  double Low = 0.0;                      ///< the scalars' range over this piece's leaves
  double High = 0.0;
};

enum class SetUpOutcome
{
  Reused,
  Built
};

/// The set-ups kept between executions, one per leaf.
class SetUpCache
{
public:
  /// Fingerprints the execution's leaves and compares them with the kept set-ups; frees
  /// those that cannot be reused (before the new ones are built: peak memory) and extracts
  /// the scalars then.
  SetUpPlan Plan(SamplerExecution& e);
  /// Whether the kept set-ups are those of the execution's leaves and options (Plan would
  /// reuse them), without changing anything.
  bool Matches(const SamplerExecution& e) const;
  /// Reuses the kept set-ups when the default ramp's range [rampLow, rampHigh] (over all
  /// leaves and ranks) is theirs too, else builds new ones (SamplerExecution::Fresh); each
  /// leaf's LeafRun::SetUp points at its set-up.
  SetUpOutcome Finish(SamplerExecution& e, SetUpPlan plan, double rampLow, double rampHigh);
  /// After the run: a built set-up is kept for the next execution; a failed run keeps none.
  void Keep(SamplerExecution& e, bool ok, SetUpOutcome outcome);

private:
  std::vector<std::unique_ptr<LeafSetUp>> Kept;
};

} // namespace sampler
} // namespace metropolis

#endif
