#include "vtkParticleImageAccumulator.h"

#include "Core/Threads.h"
#include "MetropolisImageGeometry.h"
#include "MetropolisPipelineHelpers.h"
#include "ParticleImageRun.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkAlgorithmOutput.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkParticleImageAccumulator);

namespace
{

// Pixels above this count are refused (8 bytes and more per pixel per array).
constexpr std::int64_t MaximumPixels = std::int64_t(1) << 28;

metropolis::RenderingModel ModelOf(int model)
{
  switch (model)
  {
    case vtkParticleImageAccumulator::ILLUMINANT:
      return metropolis::RenderingModel::Illuminant;
    case vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT:
      return metropolis::RenderingModel::AttenuatedIlluminant;
    case vtkParticleImageAccumulator::EMISSION_ABSORPTION:
      return metropolis::RenderingModel::EmissionAbsorption;
    default:
      return metropolis::RenderingModel::XRay;
  }
}

/// The source's geometry as pipeline information gives it, before any data flows: the
/// Source port's image data (sourceInfo, null when not connected), or the keys the
/// sampler publishes for image inputs.
struct KnownGeometry
{
  metropolis::ImageGeometry Geometry;
  bool HaveBounds = false;
  bool HaveImage = false;
};

KnownGeometry GeometryFromInformation(vtkInformation* sourceInfo, vtkInformation* inInfo)
{
  KnownGeometry known;
  metropolis::ImageGeometry& geometry = known.Geometry;
  if (sourceInfo && metropolis::ImageGeometryFromInformation(sourceInfo, geometry))
  {
    known.HaveBounds = known.HaveImage = true;
  }
  else if (inInfo->Has(vtkMetropolisSamplingKeys::SOURCE_BOUNDS()))
  {
    inInfo->Get(vtkMetropolisSamplingKeys::SOURCE_BOUNDS(), geometry.Bounds);
    known.HaveBounds = true;
    if (inInfo->Has(vtkMetropolisSamplingKeys::SOURCE_DIMENSIONS()) &&
        inInfo->Has(vtkMetropolisSamplingKeys::SOURCE_AXES()))
    {
      double dims[3];
      inInfo->Get(vtkMetropolisSamplingKeys::SOURCE_DIMENSIONS(), dims);
      for (int a = 0; a < 3; ++a)
      {
        geometry.Dimensions[a] = static_cast<int>(dims[a]);
      }
      inInfo->Get(vtkMetropolisSamplingKeys::SOURCE_AXES(), geometry.Axes);
      known.HaveImage = true;
    }
  }
  return known;
}

/// The opacity's unit distance: the property, else the sampler's CharacteristicCellSize
/// (field data), else 1 world unit.
double OpacityUnit(double property, vtkDataObject* meta)
{
  if (property > 0.0)
  {
    return property;
  }
  const double h = metropolis::FieldScalar(meta, "CharacteristicCellSize", 0.0);
  return h > 0.0 && std::isfinite(h) ? h : 1.0;
}

} // namespace

vtkParticleImageAccumulator::vtkParticleImageAccumulator()
  : Internals(new vtkInternals)
{
  this->SetNumberOfInputPorts(3);
}

vtkParticleImageAccumulator::~vtkParticleImageAccumulator()
{
  this->SetController(nullptr);
  delete this->Internals;
}

vtkCxxSetObjectMacro(vtkParticleImageAccumulator, Controller, vtkMultiProcessController);

int vtkParticleImageAccumulator::FillInputPortInformation(int port, vtkInformation* info)
{
  // Composites are taken whole (their leaves are reduced like ranks), never per block.
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
    return 1;
  }
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

void vtkParticleImageAccumulator::SetOccluderData(vtkImageData* occluder)
{
  if (occluder)
  {
    this->SetInputDataObject(2, occluder);
  }
  else
  {
    this->SetInputConnection(2, nullptr);
  }
}

bool vtkParticleImageAccumulator::BoundsFromUpdatedInput(double bounds[6])
{
  // Only reached for an automatic resolution on data whose bounds the pipeline
  // information does not carry: the points must exist to size the image. The same piece
  // is requested as the data pass will, so the producer does not execute twice.
  vtkAlgorithm* producer = this->GetInputAlgorithm(0, 0);
  vtkAlgorithmOutput* connection = this->GetInputConnection(0, 0);
  if (!producer || !connection || this->UpdatingInput)
  {
    return false; // never re-entered: an update that leads back here gives up
  }
  this->UpdatingInput = true;
  metropolis::OnExit updated([this]() { this->UpdatingInput = false; });
  int piece = 0;
  int pieces = 1;
  if (vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController())
  {
    piece = controller->GetLocalProcessId();
    pieces = controller->GetNumberOfProcesses();
  }
  vtkNew<vtkInformationVector> requests;
  requests->SetNumberOfInformationObjects(producer->GetNumberOfOutputPorts());
  vtkInformation* request = requests->GetInformationObject(connection->GetIndex());
  request->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece);
  request->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), pieces);
  request->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  // Streaming: the first pass (a sampler upstream would otherwise draw all points at once).
  const int first[2] = { 0, this->NumberOfPasses };
  request->Set(vtkMetropolisSamplingKeys::PASS(), first, 2);
  producer->Update(connection->GetIndex(), requests);
  vtkDataObject* points = producer->GetOutputDataObject(connection->GetIndex());
  if (metropolis::SourceBoundsOf(points, bounds))
  {
    return true;
  }
  std::vector<vtkPointSet*> leaves;
  std::string error;
  if (!points || !metropolis::LeavesOf(points, "points", leaves, error))
  {
    return false;
  }
  for (vtkPointSet* leaf : leaves)
  {
    if (metropolis::SourceBoundsOf(leaf, bounds))
    {
      return true;
    }
  }
  return metropolis::UnionOfBounds(leaves, bounds);
}

bool vtkParticleImageAccumulator::AutomaticResolution(metropolis::ImageGeometry& geometry,
  bool haveBounds,
  bool haveImage,
  int size[2])
{
  if (!haveBounds && !this->BoundsFromUpdatedInput(geometry.Bounds))
  {
    vtkErrorMacro("Cannot choose a resolution: the input has no SourceBounds and no points. "
                  "Set Resolution explicitly.");
    return false;
  }
  const glm::dvec3 direction(
    this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2]);
  const glm::dvec3 up(this->ViewUp[0], this->ViewUp[1], this->ViewUp[2]);
  if (!metropolis::DefaultResolution(direction,
        up,
        geometry.Bounds,
        haveImage ? geometry.Dimensions : nullptr,
        haveImage ? geometry.Axes : nullptr,
        size[0],
        size[1]))
  {
    vtkErrorMacro("ViewDirection must be non-zero and not parallel to ViewUp.");
    return false;
  }
  return true;
}

int vtkParticleImageAccumulator::RequestInformation(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  KnownGeometry known = GeometryFromInformation(
    this->GetNumberOfInputConnections(1) > 0 ? inputVector[1]->GetInformationObject(0) : nullptr,
    inputVector[0]->GetInformationObject(0));
  int size[2] = { this->Resolution[0], this->Resolution[1] };
  if (size[0] < 0 || size[1] < 0)
  {
    vtkErrorMacro("Resolution must be positive (or 0 for automatic); it is " << size[0] << " x "
                                                                             << size[1] << ".");
    return 0;
  }
  if (size[0] == 0 || size[1] == 0)
  {
    if (!this->AutomaticResolution(known.Geometry, known.HaveBounds, known.HaveImage, size))
    {
      return 0;
    }
    known.HaveBounds = true;
  }
  const int width = size[0];
  const int height = size[1];
  if (static_cast<std::int64_t>(width) * height > MaximumPixels)
  {
    vtkErrorMacro(
      "Resolution " << width << " x " << height << " is more than " << MaximumPixels << " pixels.");
    return 0;
  }
  const int extent[6] = { 0, width - 1, 0, height - 1, 0, 0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  metropolis::ImagePlane plane;
  if ((known.HaveBounds || this->ViewHeight > 0.0) &&
      this->MakePlane(plane, known.Geometry.Bounds, width, height))
  {
    const double origin[3] = { plane.U0 + 0.5 * plane.Du, plane.V0 + 0.5 * plane.Dv, 0.0 };
    const double spacing[3] = { plane.Du, plane.Dv, 1.0 };
    outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
    outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  }
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_DOUBLE, 1);
  return 1;
}

int vtkParticleImageAccumulator::RequestUpdateExtent(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // The whole image is formed from all the points, and z_max needs the whole grid.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  int piece = 0;
  int pieces = 1;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()))
  {
    piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
    pieces = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  }
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), pieces);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  if (pieces == 1 && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    // Structured points (a structured grid as a point set): all of them, never the
    // image's own extent.
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()),
      6);
  }
  // Streaming: the pass this execution forms (the first, unless a run is in progress).
  const int pass = this->Internals->Active ? this->Internals->Pass : 0;
  const int passRequest[2] = { pass, this->NumberOfPasses };
  inInfo->Set(vtkMetropolisSamplingKeys::PASS(), passRequest, 2);
  if (this->GetNumberOfInputConnections(1) > 0)
  {
    vtkInformation* sourceInfo = inputVector[1]->GetInformationObject(0);
    sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece);
    sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), pieces);
    sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    if (pieces == 1 && sourceInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
        sourceInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()),
        6);
    }
  }
  return 1;
}

bool vtkParticleImageAccumulator::GatherInputs(vtkDataObject* input,
  vtkDataObject* source,
  vtkExecution& e)
{
  const metropolis::GatherReport report =
    metropolis::GatherInputs(input, source, this->UseColors, this->Internals->Scratch.Densities, e);
  if (!report.Error.empty())
  {
    vtkErrorMacro(<< report.Error);
    return false;
  }
  if (this->UseColors && report.BadColors && this->Internals->FirstExecution())
  {
    vtkWarningMacro("The point array \"Colors\" is not RGB or RGBA bytes, one per point: "
                    "no colour image.");
  }
  return true;
}

bool vtkParticleImageAccumulator::GatherOccluder(vtkImageData* occluder, vtkExecution& e)
{
  if (!occluder)
  {
    return true;
  }
  metropolis::OccluderDepths depths = metropolis::ReadOccluder(occluder, e);
  if (!depths.Error.empty())
  {
    vtkErrorMacro(<< depths.Error);
    return false;
  }
  e.Occluder = std::move(depths.Depth);
  return true;
}

bool vtkParticleImageAccumulator::SetUpPlane(vtkInformation* outInfo, vtkExecution& e)
{
  double bounds[6];
  if (!(e.BoundsFrom = metropolis::PlaneBounds(e, bounds)))
  {
    vtkErrorMacro("No SourceBounds, no Source and no points: nothing defines the image plane.");
    return false;
  }
  outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), e.Extent);
  const int width = e.Extent[1] - e.Extent[0] + 1;
  const int height = e.Extent[3] - e.Extent[2] + 1;
  e.Pixels = static_cast<std::size_t>(width) * height;
  if (!this->MakePlane(e.Plane, bounds, width, height))
  {
    vtkErrorMacro("ViewDirection must be non-zero and not parallel to ViewUp.");
    return false;
  }
  return true;
}

vtkDataObject* vtkParticleImageAccumulator::SamplerDensityField()
{
  if (!this->UseSamplerDensityField || this->GetNumberOfInputConnections(0) < 1)
  {
    return nullptr;
  }
  return metropolis::SamplerDensityField(this->GetInputConnection(0, 0));
}

bool vtkParticleImageAccumulator::MakePlane(metropolis::ImagePlane& plane,
  const double bounds[6],
  int width,
  int height) const
{
  const glm::dvec3 direction(
    this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2]);
  const glm::dvec3 up(this->ViewUp[0], this->ViewUp[1], this->ViewUp[2]);
  if (this->ViewHeight > 0.0)
  {
    const glm::dvec3 center(this->ViewCenter[0], this->ViewCenter[1], this->ViewCenter[2]);
    return plane.SetWindow(direction, up, center, this->ViewHeight, width, height);
  }
  return plane.Set(direction, up, bounds, width, height);
}

bool vtkParticleImageAccumulator::CheckPass(vtkDataObject* meta, int passes)
{
  // Streaming: the input must be the pass asked for (the sampler says which it holds).
  if (passes == 1)
  {
    return true;
  }
  const int expected = this->Internals->Pass;
  vtkIntArray* held = vtkIntArray::SafeDownCast(meta->GetFieldData()->GetArray("Pass"));
  if (!held || held->GetNumberOfComponents() != 2 || held->GetNumberOfTuples() != 1 ||
      held->GetValue(0) != expected || held->GetValue(1) != passes)
  {
    vtkErrorMacro("NumberOfPasses " << passes << " streams the points of a Metropolis Point "
                                    << "Sampler upstream, pass by pass; this input is not pass "
                                    << expected << " of " << passes
                                    << " (is the sampler upstream?). Set NumberOfPasses to 1 "
                                       "for other point sets.");
    return false;
  }
  return true;
}

bool vtkParticleImageAccumulator::CheckParameters()
{
  if (!(this->AttenuationA > 0.0) || !std::isfinite(this->AttenuationA))
  {
    vtkErrorMacro("AttenuationA must be positive and finite; it is " << this->AttenuationA << ".");
    return false;
  }
  if (!(this->MaximumIntensity > 0.0) || !std::isfinite(this->MaximumIntensity))
  {
    vtkErrorMacro(
      "MaximumIntensity must be positive and finite; it is " << this->MaximumIntensity << ".");
    return false;
  }
  return true;
}

bool vtkParticleImageAccumulator::CheckEmission(const vtkExecution& e)
{
  // The optical depth a point stands for needs the mass its cloud was drawn from.
  if (this->RenderingModel == EMISSION_ABSORPTION &&
      !(metropolis::FieldScalar(e.Meta, "TotalMass", -1.0) >= 0.0))
  {
    vtkErrorMacro("EmissionAbsorption needs the points' TotalMass (field data, written by "
                  "the Metropolis Point Sampler): the optical depth each point stands for "
                  "is TotalMass / (points x pixel area).");
    return false;
  }
  return true;
}

bool vtkParticleImageAccumulator::SetUpExecution(vtkInformationVector** inputVector,
  vtkInformation* outInfo,
  vtkExecution& e)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* source = this->GetNumberOfInputConnections(1) > 0
                            ? vtkDataObject::GetData(inputVector[1], 0)
                            : this->SamplerDensityField();
  vtkImageData* occluder =
    this->GetNumberOfInputConnections(2) > 0 ? vtkImageData::GetData(inputVector[2], 0) : nullptr;
  if (!this->CheckParameters() || !this->GatherInputs(input, source, e) ||
      !this->CheckEmission(e) || !this->SetUpPlane(outInfo, e) ||
      !this->CheckPass(e.Meta, this->NumberOfPasses) || !this->GatherOccluder(occluder, e))
  {
    return false;
  }
  e.Threads = metropolis::ResolveThreads(this->NumberOfThreads);
  e.Shading.On = this->Shade;
  e.Shading.Ambient = this->Ambient;
  e.Shading.Diffuse = this->Diffuse;
  e.Shading.Specular = this->Specular;
  e.Shading.SpecularPower = this->SpecularPower;
  e.Shading.Light = -e.Plane.Direction; // a headlight
  if (this->Shade && !e.Normals && e.Points > 0)
  {
    vtkWarningMacro("Shade needs the points' Normals (float, 3 components: the Metropolis "
                    "Point Sampler's GenerateNormals); the picture is not shaded.");
  }
  return true;
}

bool vtkParticleImageAccumulator::BeginRun(vtkExecution& e, metropolis::RankCheckpoint& checkpoint)
{
  vtkInternals& run = *this->Internals;
  const bool first = run.FirstExecution();
  std::string error;
  if (first && !run.BeginLocal(e, ModelOf(this->RenderingModel), this->UseImageFastPath, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  if (first && run.ObliqueSources > 0)
  {
    vtkWarningMacro(<< run.ObliqueSources
                    << " Source leaves are image data with a direction matrix, whose voxels "
                       "VTK intersects as if axis-aligned: their pixels take z_max from the "
                       "points instead.");
  }
  if (e.Controller && !checkpoint.Pass(false))
  {
    return false;
  }
  if (first)
  {
    run.BeginShared(e, this->ComputeOpacity);
  }
  if (run.Colored && e.Points > 0 && !e.Colors)
  {
    vtkErrorMacro("The points of one pass have colours and those of another do not.");
    return false;
  }
  return true;
}

void vtkParticleImageAccumulator::FinishImage(const vtkExecution& e, vtkImageData* output)
{
  vtkInternals& run = *this->Internals;
  const metropolis::PointTally total = run.ReduceOverRanks(e);
  if (total.Outside > 0 && this->ViewHeight <= 0.0) // a window leaves points out by design
  {
    vtkWarningMacro(<< total.Outside << " of " << total.Points
                    << " points lie outside the image plane (outside SourceBounds) and "
                       "were not counted.");
  }
  if (this->RenderingModel == EMISSION_ABSORPTION && run.LargestShare > 1.0)
  {
    vtkWarningMacro(
      "EmissionAbsorption: each point stands for an optical depth of "
      << run.LargestShare
      << " in a pixel, more than 1: too few points for this image (each absorbs all the "
         "light that reaches it), so the picture is too opaque where points fall and too "
         "clear between. Use more points or fewer pixels.");
  }
  metropolis::ImageOptions options;
  options.TotalMass = metropolis::FieldScalar(e.Meta, "TotalMass", 1.0);
  options.MaximumIntensity = this->MaximumIntensity;
  options.ComputeOpacity = this->ComputeOpacity;
  options.SumArrays = this->SumArrays;
  options.OpacityUnitDistance = OpacityUnit(this->OpacityUnitDistance, e.Meta);
  options.AttenuationA = this->AttenuationA;
  const metropolis::ImageSums image = run.Finished(total);
  metropolis::FinishEstimates(e.Plane, image, options, run.Image);
  this->UpdateProgress(0.9);
  metropolis::WriteImage(e, image, options, run.Image, output);
}

int vtkParticleImageAccumulator::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // A streamed run continues only when this execution asks for the next pass; any other
  // way out (an error, an abort, the last pass) ends it.
  vtkInternals& run = *this->Internals;
  bool continuing = false;
  metropolis::OnExit endRun(
    [&]() { run.EndExecution(request, inputVector[0]->GetInformationObject(0), continuing); });
  const int passes = this->NumberOfPasses;
  if (!run.Active)
  {
    run.Reset();
    run.Active = passes > 1;
  }

  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!vtkDataObject::GetData(inputVector[0], 0) || !output)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  output->Initialize();

  // Distributed (MPI pieces): each rank projects its own points; the per-pixel sums (and
  // z_max, by maximum) are reduced over all ranks, which all hold the whole image.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkExecution e;
  e.Controller = this->Controller && this->Controller->GetNumberOfProcesses() > 1
                   ? this->Controller
                   : metropolis::DistributedController(outInfo);
  metropolis::RankCheckpoint checkpoint(this, e.Controller);
  if (!this->SetUpExecution(inputVector, outInfo, e))
  {
    return 0;
  }
  this->UpdateProgress(0.05);
  if (!this->BeginRun(e, checkpoint))
  {
    return 0;
  }
  this->UpdateProgress(0.3);
  if (!e.Controller && this->CheckAbort())
  {
    return 1;
  }
  run.AccumulatePass(e, this->AttenuationA);
  if (run.FinishPass(e, passes, this->AttenuationA) != vtkInternals::Next::Image)
  {
    continuing = true; // the pipeline executes again with the next pass (or sweep)
    return 1;
  }
  this->FinishImage(e, output);
  return 1;
}

void vtkParticleImageAccumulator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RenderingModel: " << metropolis::ModelName(ModelOf(this->RenderingModel))
     << "\n";
  os << indent << "AttenuationA: " << this->AttenuationA << "\n";
  os << indent << "MaximumIntensity: " << this->MaximumIntensity << "\n";
  os << indent << "ViewDirection: " << this->ViewDirection[0] << " " << this->ViewDirection[1]
     << " " << this->ViewDirection[2] << "\n";
  os << indent << "ViewUp: " << this->ViewUp[0] << " " << this->ViewUp[1] << " " << this->ViewUp[2]
     << "\n";
  os << indent << "ViewCenter: " << this->ViewCenter[0] << " " << this->ViewCenter[1] << " "
     << this->ViewCenter[2] << "\n";
  os << indent << "ViewHeight: " << this->ViewHeight << "\n";
  os << indent << "UseSamplerDensityField: " << this->UseSamplerDensityField << "\n";
  os << indent << "Resolution: " << this->Resolution[0] << " " << this->Resolution[1] << "\n";
  os << indent << "UseImageFastPath: " << this->UseImageFastPath << "\n";
  os << indent << "UseColors: " << this->UseColors << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ComputeOpacity: " << this->ComputeOpacity << "\n";
  os << indent << "SumArrays: " << this->SumArrays << "\n";
  os << indent << "OpacityUnitDistance: " << this->OpacityUnitDistance << "\n";
  os << indent << "Shade: " << this->Shade << " (Ambient " << this->Ambient << ", Diffuse "
     << this->Diffuse << ", Specular " << this->Specular << ", SpecularPower "
     << this->SpecularPower << ")\n";
}
