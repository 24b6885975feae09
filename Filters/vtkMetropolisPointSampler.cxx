#include "vtkMetropolisPointSampler.h"

#include "MetropolisPipelineHelpers.h"
#include "MetropolisSamplerDistribution.h"
#include "MetropolisSamplerExecution.h"
#include "MetropolisSamplerOutput.h"
#include "MetropolisSamplerPreview.h"
#include "MetropolisSamplerRun.h"
#include "MetropolisSamplingVersion.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include "Core/Threads.h"
#include "MetropolisImageGeometry.h"

#include <vtkAbstractCellLocator.h>
#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSetAttributes.h>
#include <vtkDiscretizableColorTransferFunction.h>
#include <vtkExecutive.h>
#include <vtkExtentTranslator.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationIntegerVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPolyData.h>
#include <vtkScalarsToColors.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <optional>
#include <vector>

vtkStandardNewMacro(vtkMetropolisPointSampler);

const char* vtkMetropolisPointSampler::GetVersion()
{
  return METROPOLIS_SAMPLING_VERSION;
}

vtkDataObject* vtkMetropolisPointSampler::DensityFieldOf(vtkAlgorithmOutput* points)
{
  return metropolis::SamplerDensityField(points);
}

vtkInformationDoubleVectorKey* vtkMetropolisPointSampler::SOURCE_BOUNDS()
{
  return vtkMetropolisSamplingKeys::SOURCE_BOUNDS();
}
vtkInformationDoubleVectorKey* vtkMetropolisPointSampler::SOURCE_DIMENSIONS()
{
  return vtkMetropolisSamplingKeys::SOURCE_DIMENSIONS();
}
vtkInformationDoubleVectorKey* vtkMetropolisPointSampler::SOURCE_AXES()
{
  return vtkMetropolisSamplingKeys::SOURCE_AXES();
}
vtkInformationIntegerVectorKey* vtkMetropolisPointSampler::PASS()
{
  return vtkMetropolisSamplingKeys::PASS();
}
vtkInformationIntegerVectorKey* vtkMetropolisPointSampler::DATA_PASS()
{
  return vtkMetropolisSamplingKeys::DATA_PASS();
}

vtkCxxSetObjectMacro(vtkMetropolisPointSampler, TransferFunction, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkMetropolisPointSampler, CellLocator, vtkAbstractCellLocator);
vtkCxxSetObjectMacro(vtkMetropolisPointSampler, ColorTransferFunction, vtkScalarsToColors);

class vtkMetropolisPointSampler::vtkInternals
{
public:
  metropolis::sampler::SetUpCache SetUps;      // per leaf, between executions
  vtkSmartPointer<vtkCellArray> Vertices;      // the output's vertex cells, between executions
  metropolis::sampler::KeptPointArrays Arrays; // the output's point arrays, between executions
};

vtkMetropolisPointSampler::vtkMetropolisPointSampler()
  : Internals(new vtkInternals)
{
  this->SetNumberOfOutputPorts(2);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkMetropolisPointSampler::~vtkMetropolisPointSampler()
{
  this->SetTransferFunction(nullptr);
  this->SetColorTransferFunction(nullptr);
  this->SetCellLocator(nullptr);
  delete this->Internals;
}

vtkIdType vtkMetropolisPointSampler::GetNumberOfOutputArraysReused()
{
  return static_cast<vtkIdType>(this->Internals->Arrays.Reused);
}

vtkIdType vtkMetropolisPointSampler::GetNumberOfOutputArraysRecycled()
{
  return static_cast<vtkIdType>(this->Internals->Arrays.Memory->GetFigures().Taken);
}

namespace
{
// What a colour map maps, read without building it (no side effects).
std::vector<double> ColorMapDigestOf(vtkScalarsToColors* lut)
{
  std::vector<double> d = { static_cast<double>(lut->GetVectorMode()),
    static_cast<double>(lut->GetVectorComponent()),
    static_cast<double>(lut->GetVectorSize()),
    static_cast<double>(lut->GetIndexedLookup()),
    lut->GetAlpha() };
  if (lut->GetIndexedLookup())
  {
    for (vtkIdType i = 0; i < lut->GetNumberOfAnnotatedValues(); ++i)
    {
      d.push_back(lut->GetAnnotatedValue(i).ToDouble());
    }
  }
  if (auto* ctf = vtkColorTransferFunction::SafeDownCast(lut))
  {
    d.insert(d.end(),
      { static_cast<double>(ctf->GetColorSpace()),
        static_cast<double>(ctf->GetHSVWrap()),
        static_cast<double>(ctf->GetScale()),
        static_cast<double>(ctf->GetClamping()),
        ctf->GetNanOpacity(),
        static_cast<double>(ctf->GetUseBelowRangeColor()),
        static_cast<double>(ctf->GetUseAboveRangeColor()) });
    d.insert(d.end(), ctf->GetNanColor(), ctf->GetNanColor() + 3);
    d.insert(d.end(), ctf->GetBelowRangeColor(), ctf->GetBelowRangeColor() + 3);
    d.insert(d.end(), ctf->GetAboveRangeColor(), ctf->GetAboveRangeColor() + 3);
    for (int i = 0; i < ctf->GetSize(); ++i)
    {
      double node[6];
      ctf->GetNodeValue(i, node);
      d.insert(d.end(), node, node + 6);
    }
    if (auto* dctf = vtkDiscretizableColorTransferFunction::SafeDownCast(lut))
    {
      d.push_back(dctf->GetDiscretize());
      d.push_back(static_cast<double>(dctf->GetNumberOfValues()));
      for (unsigned int i = 0; i < dctf->GetNumberOfIndexedColors(); ++i)
      {
        double rgba[4];
        dctf->GetIndexedColor(i, rgba);
        d.insert(d.end(), rgba, rgba + 4);
      }
    }
  }
  else
  {
    d.push_back(static_cast<double>(lut->GetMTime())); // another kind: its time
  }
  return d;
}
} // namespace

vtkMTimeType vtkMetropolisPointSampler::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->TransferFunction)
  {
    t = std::max(t, this->TransferFunction->GetMTime());
  }
  if (this->ColorTransferFunction)
  {
    // By content: ParaView's colour maps call Modified() when a mapper builds them to render
    // (vtkPVDiscretizableColorTransferFunction::Build -> ResetAnnotations), with nothing
    // changed; by MTime, the next update through the sampler (a new accumulator) re-samples.
    const vtkMTimeType lutTime = this->ColorTransferFunction->GetMTime();
    if (lutTime != this->ColorMapCheckedTime)
    {
      std::vector<double> digest = ColorMapDigestOf(this->ColorTransferFunction);
      if (digest != this->ColorMapDigest)
      {
        this->ColorMapDigest.swap(digest);
        this->ColorMapTime.Modified();
      }
      this->ColorMapCheckedTime = lutTime;
    }
    t = std::max(t, this->ColorMapTime.GetMTime());
  }
  return t;
}

int vtkMetropolisPointSampler::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  // A composite is one volume (its leaves share one budget): the pipeline must hand it
  // over whole rather than run the filter once per block.
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

int vtkMetropolisPointSampler::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    return this->Superclass::FillOutputPortInformation(port, info);
  }
  // The type of the input, created in RequestDataObject.
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject");
  return 1;
}

vtkTypeBool vtkMetropolisPointSampler::ProcessRequest(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA_OBJECT()))
  {
    // Port 1 has the input's type: a data set, or a composite of the same structure.
    vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
    if (!input || !(input->IsA("vtkDataSet") || input->IsA("vtkCompositeDataSet")))
    {
      vtkErrorMacro("The input is a " << (input ? input->GetClassName() : "null object")
                                      << ": the sampler needs a vtkDataSet with 3-D cells or a "
                                         "composite data set of them.");
      return 0;
    }
    vtkInformation* info = outputVector->GetInformationObject(1);
    vtkDataObject* current = info->Get(vtkDataObject::DATA_OBJECT());
    if (!current || !current->IsA(input->GetClassName()))
    {
      vtkSmartPointer<vtkDataObject> field = vtk::TakeSmartPointer(input->NewInstance());
      info->Set(vtkDataObject::DATA_OBJECT(), field);
    }
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

int vtkMetropolisPointSampler::RequestInformation(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // For image data the source's geometry is known before any data flows: publish it so
  // that downstream filters (the accumulator's default resolution) can size their output.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Remove(SOURCE_BOUNDS());
  outInfo->Remove(SOURCE_DIMENSIONS());
  outInfo->Remove(SOURCE_AXES());
  metropolis::ImageGeometry geometry;
  if (!metropolis::ImageGeometryFromInformation(inInfo, geometry))
  {
    return 1;
  }
  outInfo->Set(SOURCE_BOUNDS(), geometry.Bounds, 6);
  const double dims[3] = { static_cast<double>(geometry.Dimensions[0]),
    static_cast<double>(geometry.Dimensions[1]),
    static_cast<double>(geometry.Dimensions[2]) };
  outInfo->Set(SOURCE_DIMENSIONS(), dims, 3);
  outInfo->Set(SOURCE_AXES(), geometry.Axes, 9);
  return 1;
}

namespace
{
/// Distributed: each rank takes its piece of the input (an extent split for structured
/// data).
void RequestPiece(vtkInformation* inInfo, vtkInformation* outInfo, int pieces)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()));
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), pieces);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  if (!inInfo->Has(SDDP::WHOLE_EXTENT()))
  {
    // No whole extent (a composite, unstructured data): the pieces alone say what to
    // read; a downstream image's extent must not reach structured leaves upstream.
    inInfo->Remove(SDDP::UPDATE_EXTENT());
    return;
  }
  vtkNew<vtkExtentTranslator> translator;
  translator->SetWholeExtent(inInfo->Get(SDDP::WHOLE_EXTENT()));
  translator->SetPiece(outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()));
  translator->SetNumberOfPieces(pieces);
  translator->SetGhostLevel(0);
  translator->PieceToExtent();
  inInfo->Set(SDDP::UPDATE_EXTENT(), translator->GetExtent(), 6);
  // The extent is the piece: upstream must not split it again.
  inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
}
} // namespace

int vtkMetropolisPointSampler::RequestUpdateExtent(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // One execution makes both outputs: every port gets the piece request of the port that
  // asked, so that the executive records each port's data as that piece of its whole
  // extent (ALL_PIECES_EXTENT) and a later request of the other port finds it up to date.
  const int from = request->Has(vtkExecutive::FROM_OUTPUT_PORT())
                     ? std::max(0, request->Get(vtkExecutive::FROM_OUTPUT_PORT()))
                     : 0;
  vtkInformation* outInfo = outputVector->GetInformationObject(from);
  for (int port = 0; port < outputVector->GetNumberOfInformationObjects(); ++port)
  {
    vtkInformation* other = outputVector->GetInformationObject(port);
    if (port == from)
    {
      continue;
    }
    other->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
    other->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
    other->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS());
    if (other->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      other->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
        other->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()),
        6);
    }
  }
  // The density is defined by the whole grid: never let a downstream image extent (the
  // accumulator's) shrink the request for a structured input.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  // The pass request is this filter's: the pipeline copied it upstream (so that it crosses
  // pass-through filters), but the input must not re-execute for every pass.
  inInfo->Remove(PASS());
  const int pieces = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
                       ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
                       : 1;
  if (pieces > 1)
  {
    RequestPiece(inInfo, outInfo, pieces);
    return 1;
  }
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()),
      6);
  }
  else
  {
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT());
  }
  return 1;
}

namespace
{
using namespace metropolis::sampler;

/// The filter's properties, read once (SamplerExecution::Options).
SamplerOptions ReadOptions(vtkMetropolisPointSampler* self)
{
  SamplerOptions o;
  SetUpOptions& s = o.SetUp;
  if (vtkPiecewiseFunction* tf = self->GetTransferFunction())
  {
    s.HasTransferFunction = true;
    s.Clamping = tf->GetClamping();
    for (int i = 0; i < tf->GetSize(); ++i)
    {
      std::array<double, 4> node;
      tf->GetNodeValue(i, node.data());
      s.Nodes.push_back(node);
    }
  }
  s.PostClassified = self->GetClassification() == vtkMetropolisPointSampler::POST_CLASSIFICATION;
  s.Opacity = self->GetTransferFunctionMode() != vtkMetropolisPointSampler::DENSITY;
  s.LinearOpacity =
    self->GetTransferFunctionMode() == vtkMetropolisPointSampler::UNSTRUCTURED_OPACITY;
  s.UnitDistance = self->GetScalarOpacityUnitDistance();
  s.MaximumOpacity = self->GetMaximumOpacity();
  s.ScalarComponent = self->GetScalarComponent();
  s.UseImageFastPath = self->GetUseImageFastPath();
  s.UseTetrahedralFastPath = self->GetUseTetrahedralFastPath();
  if ((s.Locator = self->GetCellLocator()))
  {
    s.LocatorTime = s.Locator->GetMTime();
    s.LocatorCellsPerNode = s.Locator->GetNumberOfCellsPerNode();
  }
  RunOptions& r = o.Run;
  r.NumberOfPoints = static_cast<std::uint64_t>(self->GetNumberOfPoints());
  r.Seed = static_cast<std::uint64_t>(self->GetSeed());
  r.NumberOfChains = static_cast<std::uint64_t>(self->GetNumberOfChains());
  r.Threads = metropolis::ResolveThreads(self->GetNumberOfThreads());
  r.StepLength = self->GetStepLength();
  r.JumpInterval = self->GetJumpInterval();
  r.BurnIn = static_cast<std::uint64_t>(self->GetBurnIn());
  r.PaperRules = self->GetProposalRules() == vtkMetropolisPointSampler::PAPER;
  r.Independent = self->GetSamplingMethod() == vtkMetropolisPointSampler::INDEPENDENT;
  r.Automatic = self->GetSamplingMethod() == vtkMetropolisPointSampler::AUTOMATIC;
  r.BlockMinimumVertices = static_cast<std::int64_t>(self->GetBlockDrawMinimumVertices());
  r.OutputPointsPrecision = self->GetOutputPointsPrecision();
  r.GenerateVertices = self->GetGenerateVertices();
  r.GenerateNormals = self->GetGenerateNormals();
  r.Colors = self->GetColorTransferFunction();
  r.FilterTime = self->GetMTime();
  const char* name = self->GetInputArrayInformation(0)->Get(vtkDataObject::FIELD_NAME());
  r.HasArrayName = name != nullptr;
  r.ArrayName = name ? name : "";
  return o;
}

/// The execution's inputs and outputs (cleared), its options, its pass and its
/// distribution: the MPI controller when every rank samples the piece it holds.
SamplerExecution Begin(vtkMetropolisPointSampler* self,
  vtkInformationVector* inputVector,
  vtkInformationVector* outputVector)
{
  SamplerExecution e;
  e.Filter = self;
  e.Input = vtkDataObject::GetData(inputVector, 0);
  e.Output = vtkPolyData::GetData(outputVector, 0);
  e.FieldOutput = vtkDataObject::GetData(outputVector, 1);
  if (!e.Input || !e.Output || !e.FieldOutput)
  {
    return e;
  }
  e.Output->Initialize();
  e.FieldOutput->Initialize();
  e.Options = ReadOptions(self);
  int pass[2];
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  static_cast<vtkInformationMetropolisPassKey*>(vtkMetropolisSamplingKeys::PASS())
    ->GetPass(outInfo, pass);
  e.Pass = pass[0];
  e.Passes = pass[1];
  e.Controller = metropolis::DistributedController(outInfo);
  e.Composite = e.Input->IsA("vtkCompositeDataSet") != 0;
  return e;
}

/// The settings that do not depend on the data.
bool CheckSettings(const SamplerExecution& e)
{
  const double step = e.Options.Run.StepLength;
  if (!(step > 0.0) || !std::isfinite(step))
  {
    vtkErrorWithObjectMacro(
      e.Filter, "StepLength must be positive and finite; it is " << step << ".");
    return false;
  }
  if (e.Passes < 1 || e.Pass < 0 || e.Pass >= e.Passes)
  {
    vtkErrorWithObjectMacro(e.Filter,
      "Pass " << e.Pass << " of " << e.Passes << " was requested: passes are 0 to "
              << "NumberOfPasses - 1, and NumberOfPasses is at least 1.");
    return false;
  }
  if (e.Options.SetUp.HasTransferFunction && e.Options.SetUp.Function(0.0, 1.0).HasNegativeValues())
  {
    vtkErrorWithObjectMacro(
      e.Filter, "The transfer function has negative values; densities must be >= 0.");
    return false;
  }
  return true;
}

/// The leaves found become the execution's.
bool AdoptLeaves(SamplerExecution& e, const std::optional<std::vector<Leaf>>& leaves)
{
  if (!leaves)
  {
    return false;
  }
  for (const Leaf& leaf : *leaves)
  {
    e.Leaves.emplace_back(leaf);
  }
  const RunOptions& run = e.Options.Run;
  e.ScalarName =
    OutputScalarName(leaves->empty() ? (run.HasArrayName ? run.ArrayName.c_str() : nullptr)
                                     : leaves->front().Array->GetName());
  return true;
}

/// The set-up of every leaf, kept from the executions before or built now. Without a
/// transfer function the default ramp spans the whole input's range (all leaves, all
/// ranks): distributed, that range is a collective between the scalars and the set-up.
std::optional<SetUpOutcome> SetUp(SamplerExecution& e,
  SetUpCache& cache,
  PendingCollectives& collectives)
{
  SetUpPlan plan = cache.Plan(e);
  RampRange ramp{ true, plan.Low, plan.High };
  if (e.RangeOverRanks())
  {
    collectives.Ranged = true;
    ramp = RangeOverRanks(e, plan.Low, plan.High, false);
    if (!ramp.Ok)
    {
      return std::nullopt;
    }
  }
  return cache.Finish(e, std::move(plan), ramp.Low, ramp.High);
}

/// This piece's share of the points: over the ranks (the one collective), or all of them.
RankShare Share(const SamplerExecution& e, double mass, PendingCollectives& collectives)
{
  collectives.Shared = e.Distributed();
  return e.Distributed() ? ShareOverRanks(e, mass, false) : SerialShare(e, mass);
}

void WriteOutputs(const SamplerExecution& e, RunResult& run, const RankShare& share, double mass)
{
  if (e.Leaves.empty())
  {
    WriteEmptyPiece(e, share);
  }
  else if (e.Composite)
  {
    WriteCompositeOutput(e, run, share, mass);
  }
  else
  {
    WriteDataSetOutput(e, run, share);
  }
}

} // namespace

int vtkMetropolisPointSampler::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  SamplerExecution e = Begin(this, inputVector[0], outputVector);
  e.Vertices = &this->Internals->Vertices;
  e.Arrays = &this->Internals->Arrays;
  // The memory this execution's new arrays take from released outputs; at the end, what
  // it did not take is freed (RecycledMemory).
  const metropolis::RecycledMemory::Round round(*e.Arrays->Memory);
  if (!e.Input || !e.Output || !e.FieldOutput)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  PendingCollectives collectives(e); // made on the way out by a rank that fails before them
  auto arrayOf = [this](vtkDataSet* data, int& association)
  { return this->GetInputArrayToProcess(0, data, association); };
  if (!CheckSettings(e) ||
      !AdoptLeaves(
        e, CollectLeaves(this, arrayOf, e.Input, e.Options.SetUp.ScalarComponent, e.Distributed())))
  {
    return 0;
  }
  SetUpCache& cache = this->Internals->SetUps;
  // After a preview, the full run; else a preview where one is asked for, the set-up is
  // to be built and the input allows it (the full run when it draws nothing).
  const bool previewed = this->PreviewShown;
  this->PreviewShown = false;
  if (!previewed && this->PreviewPoints > 0 && !cache.Matches(e) &&
      PreviewRefusal(e, this->PreviewMinimumVertices).empty())
  {
    if (RunPreview(e, this->PreviewPoints))
    {
      this->PreviewShown = true;
      this->UpdateProgress(1.0);
      return 1;
    }
    e.Output->Initialize();
    e.FieldOutput->Initialize();
    if (this->CheckAbort())
    {
      return 1;
    }
  }
  const std::optional<SetUpOutcome> setUp = SetUp(e, cache, collectives);
  if (!setUp)
  {
    return 0;
  }
  this->NumberOfSetUps += *setUp == SetUpOutcome::Built && !e.Leaves.empty() ? 1 : 0;
  const std::optional<double> mass = PrepareLeaves(e);
  const RankShare share = mass ? Share(e, *mass, collectives) : RankShare();
  if (!share.Ok)
  {
    return 0;
  }
  RunResult run = RunLeaves(e, share);
  cache.Keep(e, run.Ok, *setUp);
  if (!run.Ok)
  {
    e.Output->Initialize();
    e.FieldOutput->Initialize();
    return this->CheckAbort() ? 1 : 0;
  }
  WriteOutputs(e, run, share, *mass);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMetropolisPointSampler::RefinePreview()
{
  if (this->PreviewShown)
  {
    this->Modified();
  }
}

void vtkMetropolisPointSampler::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TransferFunction: " << this->TransferFunction << "\n";
  os << indent << "ColorTransferFunction: " << this->ColorTransferFunction << "\n";
  os << indent << "NumberOfPoints: " << this->NumberOfPoints << "\n";
  os << indent << "StepLength: " << this->StepLength << "\n";
  os << indent << "JumpInterval: " << this->JumpInterval << "\n";
  os << indent << "BurnIn: " << this->BurnIn << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "NumberOfChains: " << this->NumberOfChains << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "SamplingMethod: "
     << (this->SamplingMethod == AUTOMATIC      ? "Automatic"
          : this->SamplingMethod == INDEPENDENT ? "Independent"
                                                : "Metropolis")
     << "\n";
  os << indent << "ProposalRules: " << (this->ProposalRules == PAPER ? "Paper" : "Exact") << "\n";
  os << indent << "Classification: "
     << (this->Classification == PRE_CLASSIFICATION ? "PreClassification" : "PostClassification")
     << "\n";
  os << indent << "TransferFunctionMode: "
     << (this->TransferFunctionMode == OPACITY
            ? "Opacity"
            : (this->TransferFunctionMode == UNSTRUCTURED_OPACITY ? "UnstructuredOpacity"
                                                                  : "Density"))
     << "\n";
  os << indent << "ScalarOpacityUnitDistance: " << this->ScalarOpacityUnitDistance << "\n";
  os << indent << "MaximumOpacity: " << this->MaximumOpacity << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "OutputPointsPrecision: " << this->OutputPointsPrecision << "\n";
  os << indent << "GenerateVertices: " << this->GenerateVertices << "\n";
  os << indent << "GenerateNormals: " << this->GenerateNormals << "\n";
  os << indent << "UseImageFastPath: " << this->UseImageFastPath << "\n";
  os << indent << "PreviewPoints: " << this->PreviewPoints << "\n";
  os << indent << "PreviewMinimumVertices: " << this->PreviewMinimumVertices << "\n";
  os << indent << "BlockDrawMinimumVertices: " << this->BlockDrawMinimumVertices << "\n";
  os << indent << "PreviewShown: " << this->PreviewShown << "\n";
  os << indent << "UseTetrahedralFastPath: " << this->UseTetrahedralFastPath << "\n";
  os << indent << "CellLocator: " << this->CellLocator << "\n";
  os << indent << "NumberOfSetUps: " << this->NumberOfSetUps << "\n";
  os << indent << "NumberOfOutputArraysReused: " << this->GetNumberOfOutputArraysReused() << "\n";
  os << indent << "NumberOfOutputArraysRecycled: " << this->GetNumberOfOutputArraysRecycled()
     << "\n";
}
