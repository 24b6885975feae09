#include "MetropolisSamplerRun.h"

#include "Core/EffectiveSampleSize.h"
#include "Core/PointShare.h"
#include "MetropolisSamplerBlocks.h"
#include "MetropolisSamplerDistribution.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerNormals.h"

#include <vtkAlgorithm.h>
#include <vtkCellData.h>
#include <vtkPointData.h>

#include <functional>
#include <new>

namespace metropolis
{
namespace sampler
{
namespace
{

/// What a leaf's pass is asked for: its settings (points, seed, step), its bounds (the
/// piece's or the whole's), the arrays to write into from Offset (composites) or none.
struct LeafPass
{
  const SamplerExecution& E;
  std::size_t Index;
  metropolis::SamplerSettings Settings;
  const double* Bounds;
  PointArrays* Shared;
  vtkIdType Offset;

  /// Progress over the leaves; false when the user aborted.
  bool Progress(double f) const
  {
    const double count = static_cast<double>(this->E.Leaves.size());
    this->E.Filter->UpdateProgress((static_cast<double>(this->Index) + f) / count);
    return !this->E.Filter->CheckAbort();
  }
};

/// This pass's points: pass `pass` of the chains' one-pass layout.
vtkIdType PassPoints(const metropolis::SamplerSettings& settings, int pass, int passes)
{
  const std::uint64_t chains = std::max<std::uint64_t>(1, settings.NumberOfChains);
  return static_cast<vtkIdType>(
    metropolis::PassOffsets(metropolis::ChainOffsets(settings.NumberOfPoints, chains), pass, passes)
      .back());
}

/// Whether the leaf draws independently: SamplingMethod, or the pilots' verdict.
template<class Density>
bool DrawIndependently(LeafPass& r,
  const Density& density,
  PassState<Density>& state,
  PassReport& report)
{
  const RunOptions& run = r.E.Options.Run;
  if (!run.Automatic)
  {
    return run.Independent;
  }
  report.Chosen = metropolis::UsesPilots(r.Settings.Chain);
  if (report.Chosen)
  {
    report.Choice = state.Choice.For(density, state.Tables, r.Settings);
  }
  return report.Chosen && report.Choice.Independent;
}

/// Which pass a leaf draws, how, and whom it tells of its progress.
struct Drawing
{
  int Pass;
  bool Independent;
  std::function<bool(double)> Progress; ///< empty: no progress
};

template<class Density, class Write>
metropolis::SamplerResult Draw(const LeafPass& r,
  const Density& density,
  PassState<Density>& state,
  const Drawing& d,
  Write&& write)
{
  return d.Independent ? metropolis::RunIndependentSamplerPass(density,
                           state.Tables,
                           r.Settings,
                           state.Chains,
                           d.Pass,
                           r.E.Passes,
                           write,
                           d.Progress)
                       : metropolis::RunSamplerPass(density,
                           state.Tables,
                           r.Settings,
                           state.Chains,
                           d.Pass,
                           r.E.Passes,
                           write,
                           d.Progress);
}

/// The effective sample size of the points a pass wrote from `at`.
double PassEffectiveSampleSize(const PointArrays& arrays,
  std::uint64_t at,
  const metropolis::SamplerResult& result,
  int threads)
{
  return metropolis::EffectiveSampleSize(
    result.ChainOffsets,
    [&](std::uint64_t i) { return arrays.At(at + i); },
    [&](std::uint64_t i) { return arrays.Rho[at + i]; },
    threads);
}

/// One pass of the leaf's chains (report null: a replay whose points go nowhere).
template<class Density>
bool RunPass(LeafPass& r,
  const Density& density,
  PassState<Density>& state,
  int pass,
  PassReport* report)
{
  const double h = state.Tables.CharacteristicCellSize();
  r.Settings.Chain.StepLength = r.E.Options.Run.StepLength * h;
  PassReport scratch;
  PassReport& out = report ? *report : scratch;
  const bool independent = DrawIndependently(r, density, state, out);
  if (!r.Progress(0.05))
  {
    return false;
  }
  if (!report)
  {
    // Replaying a pass nobody asked for (passes requested out of order): the chains
    // must advance through it, its points go nowhere.
    auto nowhere = [](std::uint64_t, const glm::dvec3&, const metropolis::Evaluation&) {};
    return Draw(r, density, state, Drawing{ pass, independent, nullptr }, nowhere).Completed;
  }
  const vtkIdType n = PassPoints(r.Settings, pass, r.E.Passes);
  PointArrays* arrays = r.Shared;
  const std::uint64_t at = arrays ? static_cast<std::uint64_t>(r.Offset) : 0;
  if (!arrays)
  {
    out.Points = NewLeafArrays(r.E, n, r.Bounds, h);
    if (!(arrays = out.Points.get()))
    {
      return false;
    }
  }
  auto progress = [&r](double f) { return r.Progress(0.05 + 0.9 * f); };
  auto write = [arrays, at](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& e)
  { arrays->Write(at + i, x, e); };
  const metropolis::SamplerResult result =
    Draw(r, density, state, Drawing{ pass, independent, progress }, write);
  if (result.StartFailed)
  {
    vtkErrorWithObjectMacro(r.E.Filter,
      "Could not draw starting points: the density is numerically zero on its support.");
    return false;
  }
  if (!result.Completed)
  {
    return false;
  }
  out.Ran = true;
  out.Mass = state.Tables.TotalMass;
  out.AcceptanceRate = result.Statistics.AcceptanceRate();
  out.EffectiveSampleSize =
    PassEffectiveSampleSize(*arrays, at, result, r.Settings.NumberOfThreads);
  out.StepLength = r.Settings.Chain.StepLength;
  out.CellSize = h;
  out.Independent = independent;
  r.Progress(1.0);
  return true;
}

/// Pass `pass` of the leaf, replaying the passes before it (without output) when the
/// chains are not there yet, restarting them when they are past it.
template<class Density>
bool RunLeafPass(LeafPass& r, const Density& density, PassState<Density>& state, PassReport& report)
{
  const int pass = r.E.Pass;
  if (state.Chains.Started && state.Chains.NextPass > static_cast<std::uint64_t>(pass))
  {
    state.Chains.Restart(); // keeps the independent sweeps' buffers
  }
  for (int p = static_cast<int>(state.Chains.NextPass); p < pass; ++p)
  {
    if (!RunPass(r, density, state, p, nullptr))
    {
      return false;
    }
  }
  return RunPass(r, density, state, pass, &report);
}

/// A composite input's points, one set of arrays for all leaves, each leaf writing its
/// slice (LeafRun::Offset): allocated for this pass's share of every leaf, in double
/// precision if any leaf needs it. Null (with an error) if it cannot fit in memory.
std::unique_ptr<PointArrays> AllocateLeafPoints(SamplerExecution& e, const RankShare& share)
{
  const RunOptions& run = e.Options.Run;
  vtkIdType total = 0;
  PointsLayout layout;
  for (LeafRun& leaf : e.Leaves)
  {
    metropolis::SamplerSettings settings = run.Settings();
    settings.NumberOfPoints = leaf.Points;
    const vtkIdType n = PassPoints(settings, e.Pass, e.Passes);
    leaf.Offset = total;
    total += n;
    if (n > 0)
    {
      const double h =
        leaf.SetUp->Tables(run.PaperRules, run.Threads, e.Filter).CharacteristicCellSize();
      layout.Double = layout.Double || UseDoublePoints(run.OutputPointsPrecision, share.Bounds, h);
    }
  }
  layout.Vertices = run.GenerateVertices;
  layout.Colors = run.Colors != nullptr;
  layout.Normals = run.GenerateNormals;
  if (!FitsInMemory(e.Filter, total, layout, e.Passes))
  {
    return nullptr;
  }
  return std::make_unique<PointArrays>(total, layout.Double, e.ScalarName, share.Bounds, e.Arrays);
}

bool RunEveryLeaf(SamplerExecution& e, const RankShare& share, RunResult& result)
{
  const RunOptions& run = e.Options.Run;
  result.Reports.resize(e.Leaves.size());
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    LeafRun& leaf = e.Leaves[i];
    LeafPass r{ e,
      i,
      run.Settings(),
      e.Composite || e.Distributed() ? share.Bounds : leaf.Bounds,
      result.Shared.get(),
      leaf.Offset };
    r.Settings.NumberOfPoints = leaf.Points;
    r.Settings.Seed = e.Composite ? metropolis::PartSeed(share.Seed, leaf.FlatIndex) : share.Seed;
    PassReport& report = result.Reports[i];
    report.Seed = r.Settings.Seed;
    if (leaf.ByBlocks)
    {
      report.Mass = leaf.Mass;
      auto progress = [&r](double f) { return r.Progress(f); };
      if (leaf.Points > 0 &&
          !RunBlockPass(e, leaf, leaf.Points, r.Settings.Seed, r.Bounds, progress, report))
      {
        return false;
      }
      continue;
    }
    const metropolis::SamplingTables& tables =
      leaf.SetUp->Tables(run.PaperRules, run.Threads, e.Filter);
    if (leaf.Points == 0)
    {
      report.Mass = std::max(0.0, tables.TotalMass);
      continue;
    }
    const bool ok = std::visit([&](auto& typed)
      { return RunLeafPass(r, *typed.DensityOwner, typed.State, report); },
      leaf.SetUp->Typed);
    if (!ok)
    {
      return false;
    }
  }
  return true;
}

double PrepareEveryLeaf(SamplerExecution& e)
{
  const RunOptions& run = e.Options.Run;
  double mass = 0.0;
  for (LeafRun& leaf : e.Leaves)
  {
    leaf.FieldOutput = e.Composite
                         ? vtk::TakeSmartPointer(leaf.Data->NewInstance())
                         : vtkSmartPointer<vtkDataSet>(vtkDataSet::SafeDownCast(e.FieldOutput));
    // Port 1 shares the input's structure and arrays; it only adds rho (Density).
    leaf.FieldOutput->CopyStructure(leaf.Data);
    leaf.FieldOutput->GetPointData()->PassData(leaf.Data->GetPointData());
    leaf.FieldOutput->GetCellData()->PassData(leaf.Data->GetCellData());
    leaf.Data->GetBounds(leaf.Bounds);
    for (int a = 0; a < 3; ++a)
    {
      e.PieceBounds[2 * a] = std::min(e.PieceBounds[2 * a], leaf.Bounds[2 * a]);
      e.PieceBounds[2 * a + 1] = std::max(e.PieceBounds[2 * a + 1], leaf.Bounds[2 * a + 1]);
    }
    leaf.ByBlocks = BlockRefusal(e, leaf).empty();
    if (leaf.ByBlocks)
    {
      // Drawn by blocks: their exact mass, and no cell tables.
      const metropolis::SamplingBlocks& blocks = LeafBlocks(e, leaf);
      leaf.Mass = blocks.Ok() && blocks.Mass > 0.0 ? blocks.Mass : 0.0;
      mass += leaf.Mass;
      continue;
    }
    const metropolis::SamplingTables& tables =
      leaf.SetUp->Tables(run.PaperRules, run.Threads, e.Filter);
    const bool sampled = !tables.Cells.empty() && tables.TotalMass > 0.0;
    leaf.Mass = sampled ? tables.TotalMass : 0.0;
    mass += leaf.Mass;
  }
  return mass;
}

} // namespace

std::unique_ptr<PointArrays> NewLeafArrays(const SamplerExecution& e,
  vtkIdType n,
  const double bounds[6],
  double h)
{
  const RunOptions& run = e.Options.Run;
  PointsLayout layout;
  layout.Double = UseDoublePoints(run.OutputPointsPrecision, bounds, h);
  layout.Vertices = run.GenerateVertices;
  layout.Colors = run.Colors != nullptr;
  layout.Normals = run.GenerateNormals;
  if (!FitsInMemory(e.Filter, n, layout, e.Passes))
  {
    return nullptr;
  }
  return std::make_unique<PointArrays>(n, layout.Double, e.ScalarName, bounds, e.Arrays);
}

std::optional<double> PrepareLeaves(SamplerExecution& e)
{
  try
  {
    return PrepareEveryLeaf(e);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorWithObjectMacro(e.Filter, "Out of memory while setting up: sample a smaller data set.");
    return std::nullopt;
  }
}

RunResult RunLeaves(SamplerExecution& e, const RankShare& share)
{
  RunResult result;
  std::vector<double> masses;
  for (const LeafRun& leaf : e.Leaves)
  {
    masses.push_back(leaf.Mass);
  }
  const std::vector<std::uint64_t> counts = metropolis::ShareByMass(masses, share.Points);
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    e.Leaves[i].Points = counts[i];
  }
  try
  {
    if (e.Composite && !(result.Shared = AllocateLeafPoints(e, share)))
    {
      return result;
    }
    result.Ok = RunEveryLeaf(e, share, result);
    if (result.Ok && e.Options.Run.GenerateNormals)
    {
      WriteNormals(e, result);
    }
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorWithObjectMacro(e.Filter,
      "Out of memory: lower NumberOfPoints, stream them in more passes (the accumulator's "
      "NumberOfPasses), or sample a smaller data set.");
    result.Ok = false;
  }
  return result;
}

} // namespace sampler
} // namespace metropolis
