#include "MetropolisSamplerOutput.h"

#include "MetropolisLargeArrays.h"
#include "MetropolisSamplerDistribution.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerPoints.h"
#include "MetropolisSamplerRun.h"

#include <vtkCellData.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedIntArray.h>

#include <algorithm>

namespace metropolis
{
namespace sampler
{
namespace
{

void AddScalar(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

void AddString(vtkFieldData* fd, const char* name, const std::string& value)
{
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

/// The figures every point cloud's field data opens with, in this order.
struct CloudFigures
{
  double TotalMass = 0.0;
  double PieceMass = -1.0; ///< written when distributed (>= 0)
  const double* Bounds = nullptr;
  double AcceptanceRate = 0.0, EffectiveSampleSize = 0.0, StepLength = 0.0, CellSize = 0.0;
  std::uint64_t Seed = 0;
};

/// TotalMass, PieceMass (distributed), SourceBounds, AcceptanceRate, EffectiveSampleSize,
/// StepLength, CharacteristicCellSize, NumberOfChains, Seed and Pass (streamed: which pass
/// of how many these points are; the accumulator checks it).
void AddCloudFigures(const SamplerExecution& e, const CloudFigures& f, vtkFieldData* fd)
{
  AddScalar(fd, "TotalMass", f.TotalMass);
  if (f.PieceMass >= 0.0)
  {
    AddScalar(fd, "PieceMass", f.PieceMass);
  }
  vtkNew<vtkDoubleArray> bounds;
  bounds->SetName("SourceBounds");
  bounds->SetNumberOfValues(6);
  for (int i = 0; i < 6; ++i)
  {
    bounds->SetValue(i, f.Bounds[i]);
  }
  fd->AddArray(bounds);
  AddScalar(fd, "AcceptanceRate", f.AcceptanceRate);
  AddScalar(fd, "EffectiveSampleSize", f.EffectiveSampleSize);
  AddScalar(fd, "StepLength", f.StepLength);
  AddScalar(fd, "CharacteristicCellSize", f.CellSize);
  vtkNew<vtkIdTypeArray> chains;
  chains->SetName("NumberOfChains");
  chains->InsertNextValue(static_cast<vtkIdType>(e.Options.Run.NumberOfChains));
  fd->AddArray(chains);
  vtkNew<vtkTypeUInt64Array> seed;
  seed->SetName("Seed");
  seed->InsertNextValue(f.Seed);
  fd->AddArray(seed);
  // Opacity mode: Density is the extinction the map's opacity gives (absent: the map's
  // value itself, the default, whose output stays as it was).
  if (e.Options.SetUp.Opacity)
  {
    AddString(fd,
      "TransferFunctionMode",
      e.Options.SetUp.LinearOpacity ? "UnstructuredOpacity" : "Opacity");
    AddScalar(fd, "ScalarOpacityUnitDistance", e.Options.SetUp.UnitDistance);
    AddScalar(fd, "MaximumOpacity", e.Options.SetUp.MaximumOpacity);
  }
  if (e.Passes > 1)
  {
    vtkNew<vtkIntArray> pass;
    pass->SetName("Pass");
    pass->SetNumberOfComponents(2);
    pass->InsertNextTuple2(e.Pass, e.Passes);
    fd->AddArray(pass);
  }
}

/// Which method drew the points ("SamplingMethod": Metropolis or Independent) and, when
/// Automatic chose it, the pilots' figures.
void AddMethodData(const PassReport& report, vtkFieldData* fd)
{
  AddString(fd, "SamplingMethod", report.Independent ? "Independent" : "Metropolis");
  if (report.ByBlocks)
  {
    AddString(fd, "IndependentDraws", "ByBlocks");
  }
  if (report.Chosen)
  {
    AddScalar(fd, "AutomaticChainTau", report.Choice.ChainTau);
    AddScalar(fd, "AutomaticIndependentAcceptance", report.Choice.IndependentAcceptance);
    AddScalar(fd, "AutomaticCandidateCost", report.Choice.CandidateCost);
  }
}

/// Port 1's "Density" on points or cells, replacing any array of that name the input
/// passed through on either (so that a reader finds one, the sampler's).
void SetPortDensity(vtkDataSet* fieldOutput, vtkDataArray* density, bool onPoints)
{
  fieldOutput->GetPointData()->RemoveArray("Density");
  fieldOutput->GetCellData()->RemoveArray("Density");
  (onPoints ? static_cast<vtkDataSetAttributes*>(fieldOutput->GetPointData())
            : fieldOutput->GetCellData())
    ->AddArray(density);
}

/// A zero Density where there is none (a piece or a leaf that carries no density).
void SetZeroDensity(vtkDataSet* fieldOutput, bool onPoints)
{
  vtkNew<vtkFloatArray> zero;
  zero->SetName("Density");
  zero->SetNumberOfTuples(
    onPoints ? fieldOutput->GetNumberOfPoints() : fieldOutput->GetNumberOfCells());
  zero->Fill(0.0);
  SetPortDensity(fieldOutput, zero, onPoints);
}

/// Port 1 of a leaf: rho where the density is defined, so that downstream filters (the
/// accumulator's z_max) see exactly where it is not zero: at the points when
/// pre-classified (what the chains interpolate), else the cell averages (mass / volume;
/// 0 off the support); with the TotalMass of its points.
void WriteLeafField(const LeafRun& leaf, double totalMass)
{
  vtkDataArray* density = leaf.SetUp->PortDensity();
  if (density)
  {
    SetPortDensity(leaf.FieldOutput, density, leaf.SetUp->PortDensityOnPoints);
  }
  else
  {
    SetZeroDensity(leaf.FieldOutput, leaf.SetUp->PortDensityOnPoints);
  }
  AddScalar(leaf.FieldOutput->GetFieldData(), "TotalMass", totalMass);
}

/// A cloud without points: empty arrays of the right names.
void WriteNoPoints(const SamplerExecution& e)
{
  vtkNew<vtkPoints> points;
  e.Output->SetPoints(points);
  vtkNew<vtkDoubleArray> densities;
  densities->SetName("Density");
  e.Output->GetPointData()->AddArray(densities);
  e.Output->GetPointData()->SetScalars(densities);
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName(e.ScalarName.c_str());
  e.Output->GetPointData()->AddArray(scalars);
  if (e.Options.Run.GenerateNormals)
  {
    vtkNew<vtkFloatArray> normals;
    normals->SetName("Normals");
    normals->SetNumberOfComponents(3);
    e.Output->GetPointData()->SetNormals(normals);
    vtkNew<vtkFloatArray> magnitudes;
    magnitudes->SetName("GradientMagnitude");
    e.Output->GetPointData()->AddArray(magnitudes);
  }
}

/// What a composite's leaf reports: its place, mass, points and figures, its method ("":
/// it got no points).
struct LeafFigures
{
  unsigned int FlatIndex;
  double Mass;
  vtkIdType Points;
  const PassReport* Report;
  const char* Storage; ///< the leaf's DensityField layout (DensityField::StorageName)
  std::string Method() const
  {
    return this->Report->Ran ? (this->Report->Independent ? "Independent" : "Metropolis") : "";
  }
};

/// One tuple per leaf: LeafCompositeIndex, LeafMass, LeafNumberOfPoints, LeafStepLength,
/// LeafCharacteristicCellSize, LeafAcceptanceRate, LeafSamplingMethod, LeafDensityStorage;
/// and the whole's SamplingMethod: the leaves' method, or "Mixed" (Automatic chooses per
/// leaf).
void AddLeafArrays(const std::vector<LeafFigures>& leaves, vtkFieldData* fd)
{
  auto addPerLeaf = [fd, &leaves](vtkDataArray* a, const char* name, auto value)
  {
    a->SetName(name);
    for (const LeafFigures& l : leaves)
    {
      a->InsertNextTuple1(static_cast<double>(value(l)));
    }
    fd->AddArray(a);
  };
  addPerLeaf(vtkSmartPointer<vtkUnsignedIntArray>::New(),
    "LeafCompositeIndex",
    [](const LeafFigures& l) { return l.FlatIndex; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafMass",
    [](const LeafFigures& l) { return l.Mass; });
  addPerLeaf(vtkSmartPointer<vtkTypeUInt64Array>::New(),
    "LeafNumberOfPoints",
    [](const LeafFigures& l) { return l.Points; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafStepLength",
    [](const LeafFigures& l) { return l.Report->StepLength; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafCharacteristicCellSize",
    [](const LeafFigures& l) { return l.Report->CellSize; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafAcceptanceRate",
    [](const LeafFigures& l) { return l.Report->AcceptanceRate; });
  vtkNew<vtkStringArray> methods;
  methods->SetName("LeafSamplingMethod");
  std::string whole;
  for (const LeafFigures& l : leaves)
  {
    const std::string method = l.Method();
    methods->InsertNextValue(method);
    if (!method.empty())
    {
      whole = whole.empty() || whole == method ? method : std::string("Mixed");
    }
  }
  fd->AddArray(methods);
  vtkNew<vtkStringArray> storage;
  storage->SetName("LeafDensityStorage");
  for (const LeafFigures& l : leaves)
  {
    storage->InsertNextValue(l.Storage);
  }
  fd->AddArray(storage);
  if (!whole.empty())
  {
    AddString(fd, "SamplingMethod", whole);
  }
}

/// The whole's figures from its leaves': acceptance weighted by points, step and cell size
/// by mass, ESS summed.
CloudFigures CompositeFigures(const std::vector<LeafFigures>& leaves)
{
  double points = 0.0, accepted = 0.0, ess = 0.0, step = 0.0, size = 0.0, mass = 0.0;
  for (const LeafFigures& l : leaves)
  {
    const PassReport& r = *l.Report;
    points += static_cast<double>(l.Points);
    accepted += r.AcceptanceRate * static_cast<double>(l.Points);
    ess += r.EffectiveSampleSize;
    if (l.Points > 0)
    {
      step += r.StepLength * l.Mass;
      size += r.CellSize * l.Mass;
      mass += l.Mass;
    }
  }
  CloudFigures f;
  f.AcceptanceRate = points > 0.0 ? accepted / points : 0.0;
  f.EffectiveSampleSize = ess;
  f.StepLength = mass > 0.0 ? step / mass : 0.0;
  f.CellSize = mass > 0.0 ? size / mass : 0.0;
  return f;
}

/// The leaves' slices of the shared arrays become the cloud, with the point array
/// CompositeIndex naming each point's leaf.
std::vector<LeafFigures> AttachLeafPoints(const SamplerExecution& e,
  const RunResult& run,
  PointArrays& arrays)
{
  vtkNew<vtkUnsignedIntArray> index;
  index->SetName("CompositeIndex");
  metropolis::AllocateLargeTuples(index.GetPointer(), arrays.Size);
  std::vector<LeafFigures> figures;
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    const LeafRun& leaf = e.Leaves[i];
    const vtkIdType end = i + 1 < e.Leaves.size() ? e.Leaves[i + 1].Offset : arrays.Size;
    std::fill(index->GetPointer(leaf.Offset), index->GetPointer(end), leaf.FlatIndex);
    figures.push_back({ leaf.FlatIndex,
      leaf.Mass,
      end - leaf.Offset,
      &run.Reports[i],
      leaf.SetUp ? leaf.SetUp->Field.StorageName() : "" });
  }
  arrays.Attach(e.Output,
    e.Options.Run.Colors,
    e.Options.Run.GenerateVertices,
    e.Options.Run.Threads,
    e.Vertices);
  e.Output->GetPointData()->AddArray(index);
  return figures;
}

/// Port 1 of a composite input: its structure, each sampled leaf with its Density, the
/// others shallow copies with Density 0 (they carry no density).
void AssembleCompositeField(const SamplerExecution& e, double totalMass)
{
  auto* input = vtkCompositeDataSet::SafeDownCast(e.Input);
  auto* fieldOutput = vtkCompositeDataSet::SafeDownCast(e.FieldOutput);
  fieldOutput->CopyStructure(input);
  std::size_t next = 0;
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(input->NewIterator());
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    if (next < e.Leaves.size() && e.Leaves[next].FlatIndex == it->GetCurrentFlatIndex())
    {
      fieldOutput->SetDataSet(it, e.Leaves[next].FieldOutput);
      ++next;
      continue;
    }
    vtkDataSet* data = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (!data)
    {
      continue;
    }
    vtkSmartPointer<vtkDataSet> copy = vtk::TakeSmartPointer(data->NewInstance());
    copy->ShallowCopy(data);
    // No density here: a zero rho where the sampled leaves carry theirs (points when
    // pre-classified, cells when post-classified).
    SetZeroDensity(copy, !e.Options.SetUp.PostClassified);
    fieldOutput->SetDataSet(it, copy);
  }
  AddScalar(fieldOutput->GetFieldData(), "TotalMass", totalMass);
}

/// The composite cloud's field data: the whole's figures, then one tuple per leaf.
void AddCompositeFieldData(const SamplerExecution& e,
  const std::vector<LeafFigures>& leaves,
  const RankShare& share,
  double pieceMass)
{
  CloudFigures f = CompositeFigures(leaves);
  f.TotalMass = share.GlobalMass;
  f.PieceMass = e.Distributed() ? pieceMass : -1.0;
  f.Bounds = share.Bounds;
  f.Seed = share.Seed;
  vtkFieldData* fd = e.Output->GetFieldData();
  AddCloudFigures(e, f, fd);
  AddLeafArrays(leaves, fd);
}

} // namespace

void WriteDataSetOutput(const SamplerExecution& e, RunResult& run, const RankShare& share)
{
  const LeafRun& leaf = e.Leaves.front();
  PassReport& report = run.Reports.front();
  CloudFigures f;
  f.TotalMass = e.Distributed() ? share.GlobalMass : report.Mass;
  f.PieceMass = e.Distributed() ? report.Mass : -1.0;
  f.Bounds = e.Distributed() ? share.Bounds : leaf.Bounds;
  f.Seed = report.Seed;
  if (report.Ran)
  {
    const RunOptions& options = e.Options.Run;
    report.Points->Attach(
      e.Output, options.Colors, options.GenerateVertices, options.Threads, e.Vertices);
    f.AcceptanceRate = report.AcceptanceRate;
    f.EffectiveSampleSize = report.EffectiveSampleSize;
    f.StepLength = report.StepLength;
    f.CellSize = report.CellSize;
    AddCloudFigures(e, f, e.Output->GetFieldData());
    AddMethodData(report, e.Output->GetFieldData());
    if (leaf.SetUp)
    {
      AddString(e.Output->GetFieldData(), "DensityStorage", leaf.SetUp->Field.StorageName());
    }
  }
  else
  {
    WriteNoPoints(e);
    AddCloudFigures(e, f, e.Output->GetFieldData());
  }
  WriteLeafField(leaf, f.TotalMass);
}

void WritePreviewOutput(const SamplerExecution& e, PointArrays& points, const PreviewFigures& f)
{
  const RunOptions& options = e.Options.Run;
  points.Attach(e.Output, options.Colors, options.GenerateVertices, options.Threads, e.Vertices);
  CloudFigures figures;
  figures.TotalMass = f.TotalMass;
  figures.Bounds = f.Bounds;
  figures.Seed = f.Seed;
  figures.AcceptanceRate = f.Acceptance;
  figures.EffectiveSampleSize = static_cast<double>(points.Size);
  figures.CellSize = f.CellSize;
  vtkFieldData* fd = e.Output->GetFieldData();
  AddCloudFigures(e, figures, fd);
  AddString(fd, "SamplingMethod", "Preview");
  AddScalar(fd, "TotalMassStandardError", f.MassError);
  vtkNew<vtkIntArray> preview;
  preview->SetName("Preview");
  preview->InsertNextValue(1);
  fd->AddArray(preview);
  // Port 1: the input as it is; its Density is the full run's (rho at every vertex).
  auto* field = vtkDataSet::SafeDownCast(e.FieldOutput);
  field->ShallowCopy(e.Input);
  field->GetPointData()->RemoveArray("Density");
  field->GetCellData()->RemoveArray("Density");
  AddScalar(field->GetFieldData(), "TotalMass", f.TotalMass);
  field->GetFieldData()->AddArray(preview);
}

void WriteCompositeOutput(const SamplerExecution& e,
  RunResult& run,
  const RankShare& share,
  double pieceMass)
{
  const std::vector<LeafFigures> leaves = AttachLeafPoints(e, run, *run.Shared);
  AddCompositeFieldData(e, leaves, share, pieceMass);
  for (std::size_t i = 0; i < e.Leaves.size(); ++i)
  {
    WriteLeafField(e.Leaves[i], e.Distributed() ? share.GlobalMass : run.Reports[i].Mass);
  }
  AssembleCompositeField(e, share.GlobalMass);
}

void WriteEmptyPiece(const SamplerExecution& e, const RankShare& share)
{
  const bool onPoints = !e.Options.SetUp.PostClassified;
  if (auto* data = vtkDataSet::SafeDownCast(e.Input))
  {
    auto* fieldOutput = vtkDataSet::SafeDownCast(e.FieldOutput);
    fieldOutput->CopyStructure(data);
    SetZeroDensity(fieldOutput, onPoints);
    WriteNoPoints(e);
    CloudFigures f;
    f.TotalMass = share.GlobalMass;
    f.PieceMass = 0.0;
    f.Bounds = share.Bounds;
    f.Seed = share.Seed;
    AddCloudFigures(e, f, e.Output->GetFieldData());
    return;
  }
  vtkCompositeDataSet::SafeDownCast(e.FieldOutput)
    ->CopyStructure(vtkCompositeDataSet::SafeDownCast(e.Input));
  PointArrays nothing(0, false, e.ScalarName, share.Bounds);
  if (e.Options.Run.GenerateNormals)
  {
    nothing.AllocateGradients();
  }
  RunResult none;
  AddCompositeFieldData(e, AttachLeafPoints(e, none, nothing), share, 0.0);
}

} // namespace sampler
} // namespace metropolis
