#include "MetropolisSamplerSetUp.h"

#include "Core/BlockSampler.h"
#include "Core/BuildSamplingTables.h"
#include "MetropolisComputedDensity.h"
#include "MetropolisLargeArrays.h"
#include "MetropolisPipelineHelpers.h"
#include "MetropolisSamplerExecution.h"

#include <vtkCellArray.h>
#include <vtkExplicitStructuredGrid.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkRectilinearGrid.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#include <cstring>
#include <limits>

namespace metropolis
{
namespace sampler
{
namespace
{

void AddBits(std::vector<std::uint64_t>& f, double v)
{
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  f.push_back(b);
}

void AddObject(std::vector<std::uint64_t>& f, vtkObject* o)
{
  f.push_back(reinterpret_cast<std::uintptr_t>(o));
  f.push_back(o ? static_cast<std::uint64_t>(o->GetMTime()) : 0);
}

void AddExtent(std::vector<std::uint64_t>& f, const int extent[6])
{
  for (int i = 0; i < 6; ++i)
  {
    f.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(extent[i])));
  }
}

// The geometry and cells of a leaf by what defines them (the arrays themselves and their
// modification times), not by the data object's MTime: a pass-through filter upstream
// (ParaView puts one before every filter) shallow-copies the attributes on every
// execution, which moves that MTime while nothing the set-up reads changed.
void AddGeometry(std::vector<std::uint64_t>& f, vtkDataSet* input)
{
  if (auto* image = vtkImageData::SafeDownCast(input))
  {
    AddExtent(f, image->GetExtent());
    for (int i = 0; i < 3; ++i)
    {
      AddBits(f, image->GetOrigin()[i]);
      AddBits(f, image->GetSpacing()[i]);
    }
    for (int i = 0; i < 9; ++i)
    {
      AddBits(f, image->GetDirectionMatrix()->GetData()[i]);
    }
  }
  else if (auto* rectilinear = vtkRectilinearGrid::SafeDownCast(input))
  {
    AddExtent(f, rectilinear->GetExtent());
    AddObject(f, rectilinear->GetXCoordinates());
    AddObject(f, rectilinear->GetYCoordinates());
    AddObject(f, rectilinear->GetZCoordinates());
  }
  else if (auto* points = vtkPointSet::SafeDownCast(input))
  {
    AddObject(f, points->GetPoints() ? points->GetPoints()->GetData() : nullptr);
    if (auto* grid = vtkUnstructuredGrid::SafeDownCast(input))
    {
      AddObject(f, grid->GetCells() ? grid->GetCells()->GetConnectivityArray() : nullptr);
      AddObject(f, grid->GetCellTypesArray());
    }
    else if (auto* structured = vtkStructuredGrid::SafeDownCast(input))
    {
      AddExtent(f, structured->GetExtent());
    }
    else if (auto* explicitGrid = vtkExplicitStructuredGrid::SafeDownCast(input))
    {
      AddExtent(f, explicitGrid->GetExtent());
      AddObject(
        f, explicitGrid->GetCells() ? explicitGrid->GetCells()->GetConnectivityArray() : nullptr);
    }
    else
    {
      f.push_back(static_cast<std::uint64_t>(input->GetMTime())); // other point sets
    }
  }
  else
  {
    f.push_back(static_cast<std::uint64_t>(input->GetMTime())); // other data sets
  }
}

// What identifies the data a set-up was built from, shared by shallow copies: the scalar
// array, the geometry and the cells, the ghost array, the leaf's place in a composite.
std::vector<std::uint64_t> Fingerprint(const Leaf& leaf)
{
  vtkDataSet* input = leaf.Data;
  std::vector<std::uint64_t> f;
  f.push_back(static_cast<std::uint64_t>(input->GetDataObjectType()));
  f.push_back(static_cast<std::uint64_t>(input->GetNumberOfPoints()));
  f.push_back(static_cast<std::uint64_t>(input->GetNumberOfCells()));
  AddObject(f, leaf.Array);
  AddObject(f, input->GetCellGhostArray());
  AddObject(f, input->GetPointGhostArray()); // blanked points hide structured cells
  AddGeometry(f, input);
  f.push_back(leaf.FlatIndex);
  return f;
}

// The input as an unstructured grid of tetrahedra only (and few enough for 32-bit cell
// lists), or nullptr.
vtkUnstructuredGrid* TetrahedraOnly(vtkDataSet* input, bool allowed)
{
  vtkUnstructuredGrid* grid = allowed ? metropolis::TetrahedralGrid(input) : nullptr;
  return grid && grid->GetNumberOfCells() < std::numeric_limits<std::int32_t>::max() ? grid
                                                                                     : nullptr;
}

/// Image data: rho on the voxels in closed form.
void SetUpImage(LeafSetUp& setUp, vtkImageData* image)
{
  auto& typed = setUp.Typed.emplace<ImageSetUp>();
  const double* spacing = image->GetSpacing();
  double origin[3];
  image->GetPoint(0, origin); // the first point of the extent, which need not start at 0
  typed.DensityOwner = std::make_unique<metropolis::RegularGridDensity>(image->GetDimensions(),
    glm::dvec3(origin[0], origin[1], origin[2]),
    glm::dvec3(spacing[0], spacing[1], spacing[2]),
    setUp.Field);
  typed.Summaries = typed.DensityOwner.get();
}

/// Tetrahedra located by their own barycentric maps and a bin grid; the tables come from
/// the general path's cell summaries (no locator needed for those).
void SetUpTetrahedra(LeafSetUp& setUp, vtkUnstructuredGrid* tetrahedra, int threads)
{
  auto& typed = setUp.Typed.emplace<TetrahedraSetUp>();
  const vtkIdType nPoints = tetrahedra->GetNumberOfPoints();
  const vtkIdType nCells = tetrahedra->GetNumberOfCells();
  setUp.Points.resize(static_cast<std::size_t>(3 * nPoints));
  for (vtkIdType i = 0; i < nPoints; ++i)
  {
    tetrahedra->GetPoint(i, setUp.Points.data() + 3 * i);
  }
  // The cells' four ids each, copied on all threads (the first touch of the copy's pages
  // included): every cell is a tetrahedron, so cell c's ids are entries 4c..4c+3 of the
  // connectivity.
  setUp.Ids.resize(static_cast<std::size_t>(4 * nCells));
  std::int64_t* ids = setUp.Ids.data();
  auto copyIds = [&](auto* connectivity)
  {
    const auto* from = connectivity->GetPointer(0);
#pragma omp parallel for schedule(static) num_threads(metropolis::ResolveThreads(threads))
    for (vtkIdType k = 0; k < 4 * nCells; ++k)
    {
      ids[k] = static_cast<std::int64_t>(from[k]);
    }
  };
  vtkCellArray* cells = tetrahedra->GetCells();
  if (cells->IsStorage64Bit())
  {
    copyIds(cells->GetConnectivityArray64());
  }
  else
  {
    copyIds(cells->GetConnectivityArray32());
  }
  setUp.Data = vtk::TakeSmartPointer(tetrahedra->NewInstance());
  setUp.Data->ShallowCopy(tetrahedra);
  typed.SummaryOwner =
    std::make_unique<metropolis::DataSetDensity>(setUp.Data, nullptr, setUp.Field);
  typed.SummaryOwner->UseTetrahedra(setUp.Points.data(), setUp.Ids.data());
  typed.Summaries = typed.SummaryOwner.get();
  typed.DensityOwner = std::make_unique<metropolis::TetrahedralMeshDensity>(
    setUp.Points.data(), nPoints, setUp.Ids.data(), nCells, setUp.Field, threads);
}

/// Any data set, through a fresh cell locator of the chosen kind (so that executing never
/// modifies the filter's members) on a shallow copy (so that the user's data set is never
/// touched).
void SetUpGeneral(LeafSetUp& setUp, vtkDataSet* input, const SetUpOptions& options)
{
  auto& typed = setUp.Typed.emplace<GeneralSetUp>();
  if (options.Locator)
  {
    setUp.Locator = vtk::TakeSmartPointer(options.Locator->NewInstance());
    setUp.Locator->SetNumberOfCellsPerNode(options.LocatorCellsPerNode);
  }
  else
  {
    setUp.Locator = vtkSmartPointer<vtkStaticCellLocator>::New();
  }
  // (An oblique image as hexahedra: vtkVoxel assumes axis-aligned voxels.)
  setUp.Data = metropolis::GeneralPathData(input);
  setUp.Locator->SetDataSet(setUp.Data);
  setUp.Locator->BuildLocator();
  typed.DensityOwner =
    std::make_unique<metropolis::DataSetDensity>(setUp.Data, setUp.Locator, setUp.Field);
  typed.Summaries = typed.DensityOwner.get();
}

/// A leaf's set-up: the density evaluation for its kind of grid (image, tetrahedra, any
/// data set), which owns the field and everything the density refers to.
std::unique_ptr<LeafSetUp> BuildLeafSetUp(const SamplerExecution& e,
  const LeafRun& leaf,
  metropolis::DensityField&& field)
{
  const SetUpOptions& options = e.Options.SetUp;
  auto setUp = std::make_unique<LeafSetUp>();
  setUp->Field = std::move(field);
  vtkImageData* image = metropolis::AxisAlignedImage(leaf.Data);
  if (image && options.UseImageFastPath)
  {
    SetUpImage(*setUp, image);
  }
  else if (vtkUnstructuredGrid* tetrahedra =
             TetrahedraOnly(leaf.Data, options.UseTetrahedralFastPath))
  {
    SetUpTetrahedra(*setUp, tetrahedra, e.Options.Run.Threads);
  }
  else
  {
    SetUpGeneral(*setUp, leaf.Data, options);
  }
  return setUp;
}

/// The tables from the cell summaries, once per set-up; with port 1's cell means when
/// the set-up has no FieldDensity (cellMeans).
template<class Typed>
const metropolis::SamplingTables& TablesOf(Typed& typed,
  bool cellMeans,
  bool paperRules,
  int threads,
  vtkObject* reporter,
  metropolis::SamplingTables& recycled)
{
  auto& state = typed.State;
  if (!state.HaveTables)
  {
    float* means = nullptr;
    if (cellMeans)
    {
      state.CellMeans = vtkSmartPointer<vtkFloatArray>::New();
      state.CellMeans->SetName("Density");
      const vtkIdType cells = typed.Summaries->NumberOfCells();
      metropolis::AllocateLargeTuples(state.CellMeans.GetPointer(), cells);
      means = state.CellMeans->GetPointer(0);
      // Zeroed by all threads: the first touch of fresh pages is much of the set-up's cost.
#pragma omp parallel for schedule(static) num_threads(threads)
      for (vtkIdType c = 0; c < cells; ++c)
      {
        means[c] = 0.0f;
      }
    }
    state.Tables = metropolis::BuildSamplingTables(*typed.Summaries, threads, means, &recycled);
    state.HaveTables = true;
    if (state.Tables.DegenerateCells > 0)
    {
      vtkWarningWithObjectMacro(reporter,
        << state.Tables.DegenerateCells << " cells with zero or non-finite volume were skipped.");
    }
  }
  if (paperRules)
  {
    metropolis::BuildSites(*typed.Summaries, state.Tables, threads); // once, when first needed
  }
  return state.Tables;
}

} // namespace

const metropolis::SamplingTables& LeafSetUp::Tables(bool paperRules,
  int threads,
  vtkObject* reporter)
{
  const bool cellMeans = !this->FieldDensity;
  return std::visit([&](auto& typed) -> const metropolis::SamplingTables&
    { return TablesOf(typed, cellMeans, paperRules, threads, reporter, this->Recycled); },
    this->Typed);
}

vtkDataArray* LeafSetUp::PortDensity()
{
  if (this->FieldDensity)
  {
    return this->FieldDensity;
  }
  return std::visit([](auto& typed)
    { return static_cast<vtkDataArray*>(typed.State.CellMeans.GetPointer()); },
    this->Typed);
}

void LeafSetUp::ResetChains()
{
  std::visit([](auto& typed) { typed.State.Chains.Restart(); }, // keeps the sweeps' buffers
    this->Typed);
}

bool SetUpCache::Matches(const SamplerExecution& e) const
{
  if (this->Kept.size() != e.Leaves.size() || e.Leaves.empty())
  {
    return false;
  }
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    if (!this->Kept[i] || this->Kept[i]->Fingerprint != Fingerprint(e.Leaves[i]) ||
        this->Kept[i]->Options != e.Options.SetUp)
    {
      return false;
    }
  }
  return true;
}

SetUpPlan SetUpCache::Plan(SamplerExecution& e)
{
  SetUpPlan plan;
  plan.Reuse = this->Kept.size() == e.Leaves.size() && !e.Leaves.empty();
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    LeafRun& leaf = e.Leaves[i];
    leaf.Fingerprint = Fingerprint(leaf);
    plan.Reuse = plan.Reuse && this->Kept[i] && this->Kept[i]->Fingerprint == leaf.Fingerprint &&
                 this->Kept[i]->Options == e.Options.SetUp;
  }
  // The scalars of every leaf first: without a transfer function the ramp spans the
  // whole input's range (all leaves, all ranks), not each leaf's.
  plan.Low = std::numeric_limits<double>::infinity();
  plan.High = -plan.Low;
  if (plan.Reuse)
  {
    for (const auto& setUp : this->Kept)
    {
      plan.Low = std::min(plan.Low, setUp->ScalarLow);
      plan.High = std::max(plan.High, setUp->ScalarHigh);
    }
    return plan;
  }
  // The old set-ups' large buffers go to the new ones of the same leaves (an edit of the
  // transfer function, a time step of the same size: pages already touched are written
  // again); the rest of the old set-ups is freed before the new ones are built (peak
  // memory).
  if (this->Kept.size() == e.Leaves.size())
  {
    plan.Recycled.resize(this->Kept.size());
    for (std::size_t i = 0; i < this->Kept.size(); ++i)
    {
      if (!this->Kept[i])
      {
        continue;
      }
      plan.Recycled[i].Density = this->Kept[i]->FieldDensity;
      std::visit([&](auto& typed)
        { plan.Recycled[i].Tables.AdoptBuffers(std::move(typed.State.Tables)); },
        this->Kept[i]->Typed);
    }
  }
  this->Kept.clear();
  plan.Scalars = ExtractAllScalars(e);
  plan.Low = plan.Scalars.Low;
  plan.High = plan.Scalars.High;
  return plan;
}

SetUpOutcome SetUpCache::Finish(SamplerExecution& e,
  SetUpPlan plan,
  double rampLow,
  double rampHigh)
{
  const RunOptions& run = e.Options.Run;
  if (plan.Reuse && !e.Options.SetUp.HasTransferFunction &&
      (this->Kept.front()->RampLow != rampLow || this->Kept.front()->RampHigh != rampHigh))
  {
    plan.Reuse = false; // another rank's data changed the default ramp
    this->Kept.clear();
    plan.Scalars = ExtractAllScalars(e);
  }
  if (plan.Reuse)
  {
    for (std::size_t i = 0; i < e.Leaves.size(); ++i)
    {
      LeafSetUp& setUp = *this->Kept[i];
      if (setUp.FilterTime != run.FilterTime || setUp.Passes != e.Passes)
      {
        setUp.ResetChains(); // a chain's knob changed (Seed, NumberOfPoints, ...)
        setUp.FilterTime = run.FilterTime;
        setUp.Passes = e.Passes;
      }
      e.Leaves[i].SetUp = &setUp;
    }
    return SetUpOutcome::Reused;
  }
  this->Kept.clear();
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    LeafRun& leaf = e.Leaves[i];
    metropolis::DensityField& field = plan.Scalars.Fields[i];
    RecycledBuffers* recycled = i < plan.Recycled.size() ? &plan.Recycled[i] : nullptr;
    ComputedLeafBlocks blocks;
    vtkSmartPointer<vtkDataArray> density = FinishDensityField(
      e, leaf, field, rampLow, rampHigh, recycled ? &recycled->Density : nullptr, &blocks);
    if (field.ScalarRangeFound) // found by the pre-classification (no range pass before)
    {
      plan.Scalars.Ranges[i] = { field.ScalarRange[0], field.ScalarRange[1] };
    }
    std::unique_ptr<LeafSetUp> setUp = BuildLeafSetUp(e, leaf, std::move(field));
    if (recycled)
    {
      setUp->Recycled = std::move(recycled->Tables);
    }
    setUp->FieldDensity = density;
    setUp->PortDensityOnPoints = density && !setUp->Field.CellCentred;
    if (blocks.Blocks)
    {
      setUp->Blocks = std::move(blocks.Blocks);
      if (auto* port = ComputedDensityArray::SafeDownCast(density))
      {
        port->SetSupportBricks(std::move(blocks.Support));
      }
    }
    setUp->Scalars = leaf.Array;
    setUp->Fingerprint = leaf.Fingerprint;
    setUp->Options = e.Options.SetUp;
    setUp->FilterTime = run.FilterTime;
    setUp->Passes = e.Passes;
    setUp->ScalarLow = plan.Scalars.Ranges[i].first;
    setUp->ScalarHigh = plan.Scalars.Ranges[i].second;
    setUp->RampLow = rampLow;
    setUp->RampHigh = rampHigh;
    leaf.SetUp = setUp.get();
    e.Fresh.push_back(std::move(setUp));
  }
  return SetUpOutcome::Built;
}

void SetUpCache::Keep(SamplerExecution& e, bool ok, SetUpOutcome outcome)
{
  if (!ok)
  {
    this->Kept.clear();
    return;
  }
  if (outcome == SetUpOutcome::Built)
  {
    for (auto& setUp : e.Fresh)
    {
      this->Kept.push_back(std::move(setUp));
    }
  }
}

} // namespace sampler
} // namespace metropolis
