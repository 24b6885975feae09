#include "vtkParticleImageAccumulator.h"

#include "Core/MetropolisChain.h"
#include "Core/ParticleAccumulator.h"
#include "MetropolisImageGeometry.h"
#include "MetropolisSupportDepth.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkAlgorithmOutput.h>
#include <vtkCommunicator.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include <cmath>
#include <functional>
#include <vector>

vtkStandardNewMacro(vtkParticleImageAccumulator);

namespace
{

// Pixels above this count are refused (8 bytes and more per pixel per array).
constexpr std::int64_t MaximumPixels = std::int64_t(1) << 28;

bool SourceBoundsOf(vtkDataObject* data, double bounds[6])
{
  if (!data)
  {
    return false;
  }
  vtkDataArray* array =
    data->GetFieldData() ? data->GetFieldData()->GetArray("SourceBounds") : nullptr;
  if (!array || array->GetNumberOfValues() != 6)
  {
    return false;
  }
  for (int i = 0; i < 6; ++i)
  {
    bounds[i] =
      array->GetComponent(i / array->GetNumberOfComponents(), i % array->GetNumberOfComponents());
  }
  return bounds[0] <= bounds[1] && bounds[2] <= bounds[3] && bounds[4] <= bounds[5];
}

double FieldScalar(vtkDataObject* data, const char* name, double fallback)
{
  vtkDataArray* array = data->GetFieldData() ? data->GetFieldData()->GetArray(name) : nullptr;
  return array && array->GetNumberOfTuples() > 0 ? array->GetComponent(0, 0) : fallback;
}

metropolis::RenderingModel ModelOf(int model)
{
  switch (model)
  {
    case vtkParticleImageAccumulator::ILLUMINANT:
      return metropolis::RenderingModel::Illuminant;
    case vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT:
      return metropolis::RenderingModel::AttenuatedIlluminant;
    default:
      return metropolis::RenderingModel::XRay;
  }
}

const char* ModelName(int model)
{
  switch (model)
  {
    case vtkParticleImageAccumulator::ILLUMINANT:
      return "Illuminant";
    case vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT:
      return "AttenuatedIlluminant";
    default:
      return "XRay";
  }
}

// Call f with a functor giving point i as a dvec3, for the points' storage type.
template<class F>
void WithPointAccess(vtkPoints* points, F&& f)
{
  vtkDataArray* data = points->GetData();
  if (auto* floats = vtkFloatArray::FastDownCast(data))
  {
    const float* x = floats->GetPointer(0);
    f([x](std::uint64_t i) { return glm::dvec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]); });
  }
  else if (auto* doubles = vtkDoubleArray::FastDownCast(data))
  {
    const double* x = doubles->GetPointer(0);
    f([x](std::uint64_t i) { return glm::dvec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]); });
  }
  else
  {
    f(
      [data](std::uint64_t i)
      {
        double x[3];
        data->GetTuple(static_cast<vtkIdType>(i), x);
        return glm::dvec3(x[0], x[1], x[2]);
      });
  }
}

vtkSmartPointer<vtkDoubleArray> DoubleArray(const char* name,
  const std::vector<double>& values,
  int components = 1)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  return array;
}

void AddVector(vtkFieldData* fd, const char* name, const glm::dvec3& v)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(3);
  array->InsertNextTuple3(v.x, v.y, v.z);
  fd->AddArray(array);
}

void AddScalar(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

void AddString(vtkFieldData* fd, const char* name, const char* value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

} // namespace

vtkParticleImageAccumulator::vtkParticleImageAccumulator()
{
  this->SetNumberOfInputPorts(2);
}

int vtkParticleImageAccumulator::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

bool vtkParticleImageAccumulator::BoundsFromUpdatedInput(double bounds[6])
{
  // Only reached for an automatic resolution on data whose bounds the pipeline
  // information does not carry: the points must exist to size the image. The same piece
  // is requested as the data pass will, so the producer does not execute twice.
  vtkAlgorithm* producer = this->GetInputAlgorithm(0, 0);
  vtkAlgorithmOutput* connection = this->GetInputConnection(0, 0);
  if (!producer || !connection)
  {
    return false;
  }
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
  producer->Update(connection->GetIndex(), requests);
  vtkDataObject* points = producer->GetOutputDataObject(connection->GetIndex());
  if (SourceBoundsOf(points, bounds))
  {
    return true;
  }
  vtkDataSet* data = vtkDataSet::SafeDownCast(points);
  if (data && data->GetNumberOfPoints() > 0)
  {
    data->GetBounds(bounds);
    return true;
  }
  return false;
}

int vtkParticleImageAccumulator::RequestInformation(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  const glm::dvec3 direction(
    this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2]);
  const glm::dvec3 up(this->ViewUp[0], this->ViewUp[1], this->ViewUp[2]);

  // The source's geometry from information: the Source port's image data, or the keys
  // the sampler publishes for image inputs.
  metropolis::ImageGeometry geometry;
  bool haveBounds = false;
  bool haveImage = false;
  if (this->GetNumberOfInputConnections(1) > 0 &&
      metropolis::ImageGeometryFromInformation(inputVector[1]->GetInformationObject(0), geometry))
  {
    haveBounds = haveImage = true;
  }
  else if (inInfo->Has(vtkMetropolisPointSampler::SOURCE_BOUNDS()))
  {
    inInfo->Get(vtkMetropolisPointSampler::SOURCE_BOUNDS(), geometry.Bounds);
    haveBounds = true;
    if (inInfo->Has(vtkMetropolisPointSampler::SOURCE_DIMENSIONS()) &&
        inInfo->Has(vtkMetropolisPointSampler::SOURCE_AXES()))
    {
      double dims[3];
      inInfo->Get(vtkMetropolisPointSampler::SOURCE_DIMENSIONS(), dims);
      for (int a = 0; a < 3; ++a)
      {
        geometry.Dimensions[a] = static_cast<int>(dims[a]);
      }
      inInfo->Get(vtkMetropolisPointSampler::SOURCE_AXES(), geometry.Axes);
      haveImage = true;
    }
  }

  int width = this->Resolution[0];
  int height = this->Resolution[1];
  if (width < 0 || height < 0)
  {
    vtkErrorMacro("Resolution must be positive (or 0 for automatic); it is " << width << " x "
                                                                             << height << ".");
    return 0;
  }
  if (width == 0 || height == 0)
  {
    if (!haveBounds && !this->BoundsFromUpdatedInput(geometry.Bounds))
    {
      vtkErrorMacro("Cannot choose a resolution: the input has no SourceBounds and no points. "
                    "Set Resolution explicitly.");
      return 0;
    }
    haveBounds = true;
    if (!metropolis::DefaultResolution(direction,
          up,
          geometry.Bounds,
          haveImage ? geometry.Dimensions : nullptr,
          haveImage ? geometry.Axes : nullptr,
          width,
          height))
    {
      vtkErrorMacro("ViewDirection must be non-zero and not parallel to ViewUp.");
      return 0;
    }
  }
  if (static_cast<std::int64_t>(width) * height > MaximumPixels)
  {
    vtkErrorMacro(
      "Resolution " << width << " x " << height << " is more than " << MaximumPixels << " pixels.");
    return 0;
  }
  const int extent[6] = { 0, width - 1, 0, height - 1, 0, 0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  metropolis::ImagePlane plane;
  if (haveBounds && plane.Set(direction, up, geometry.Bounds, width, height))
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

int vtkParticleImageAccumulator::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkDataSet* source =
    this->GetNumberOfInputConnections(1) > 0 ? vtkDataSet::GetData(inputVector[1], 0) : nullptr;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!input || !output)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  output->Initialize();

  // Distributed (MPI pieces): each rank projects its own points; the per-pixel sums (and
  // z_max, by maximum) are reduced over all ranks, which all hold the whole image. Every
  // rank passes the checkpoint once, on its way out if it failed before it.
  vtkMultiProcessController* controller =
    metropolis::DistributedController(outputVector->GetInformationObject(0));
  const bool distributed = controller != nullptr;
  bool checked = false;
  auto checkpoint = [&](bool failed)
  {
    checked = true;
    const int local = failed ? 1 : 0;
    int global = 0;
    controller->AllReduce(&local, &global, 1, vtkCommunicator::MAX_OP);
    if (global && !failed)
    {
      vtkErrorMacro("Another rank failed: no image (see its message).");
    }
    return global == 0;
  };
  struct ExitCheckpoint
  {
    std::function<void()> Run;
    ~ExitCheckpoint() { this->Run(); }
  } exitCheckpoint{ [&]()
    {
      if (distributed && !checked)
      {
        checkpoint(true);
      }
    } };

  if (!(this->AttenuationA > 0.0) || !std::isfinite(this->AttenuationA))
  {
    vtkErrorMacro("AttenuationA must be positive and finite; it is " << this->AttenuationA << ".");
    return 0;
  }
  if (!(this->MaximumIntensity > 0.0) || !std::isfinite(this->MaximumIntensity))
  {
    vtkErrorMacro(
      "MaximumIntensity must be positive and finite; it is " << this->MaximumIntensity << ".");
    return 0;
  }
  const vtkIdType n = input->GetNumberOfPoints();
  vtkDataArray* densityArray = input->GetPointData()->GetArray("Density");
  if (!densityArray && !(distributed && n == 0))
  {
    vtkErrorMacro("The input points have no point array \"Density\" (rho at each point): use "
                  "the output of the Metropolis Point Sampler, or add the array.");
    return 0;
  }
  if (densityArray &&
      (densityArray->GetNumberOfComponents() != 1 || densityArray->GetNumberOfTuples() != n))
  {
    vtkErrorMacro("The point array \"Density\" must have one component and one value per "
                  "point; it has "
                  << densityArray->GetNumberOfComponents() << " components and "
                  << densityArray->GetNumberOfTuples() << " tuples for " << n << " points.");
    return 0;
  }
  std::vector<double> converted;
  const double* density = nullptr;
  if (auto* doubles = vtkDoubleArray::FastDownCast(densityArray))
  {
    density = doubles->GetPointer(0);
  }
  else if (densityArray)
  {
    converted.resize(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      converted[static_cast<std::size_t>(i)] = densityArray->GetComponent(i, 0);
    }
    density = converted.data();
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (!(density[i] >= 0.0) || !std::isfinite(density[i]))
    {
      vtkErrorMacro(
        "Point " << i << " has Density " << density[i] << ": densities must be finite and >= 0.");
      return 0;
    }
  }

  double bounds[6];
  const char* boundsFrom = "SourceBounds";
  if (!SourceBoundsOf(input, bounds))
  {
    if (source && source->GetNumberOfPoints() > 0)
    {
      source->GetBounds(bounds);
      boundsFrom = "Source";
    }
    else if (n > 0)
    {
      input->GetBounds(bounds);
      boundsFrom = "Points";
    }
    else
    {
      vtkErrorMacro("No SourceBounds, no Source and no points: nothing defines the image plane.");
      return 0;
    }
  }
  int extent[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  const int width = extent[1] - extent[0] + 1;
  const int height = extent[3] - extent[2] + 1;
  metropolis::ImagePlane plane;
  const glm::dvec3 direction(
    this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2]);
  const glm::dvec3 up(this->ViewUp[0], this->ViewUp[1], this->ViewUp[2]);
  if (!plane.Set(direction, up, bounds, width, height))
  {
    vtkErrorMacro("ViewDirection must be non-zero and not parallel to ViewUp.");
    return 0;
  }
  this->UpdateProgress(0.05);

  const int threads = metropolis::ResolveThreads(this->NumberOfThreads);
  metropolis::PixelSums sums;
  sums.Model = ModelOf(this->RenderingModel);
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const char* zmaxFrom = nullptr;
  std::int64_t supportCells = -1;
  if (sums.Model == metropolis::RenderingModel::AttenuatedIlluminant)
  {
    // The points' largest depth per pixel (-inf where a pixel has none).
    std::vector<double> fromPoints(pixels, -INFINITY);
    if (n > 0)
    {
      WithPointAccess(input->GetPoints(),
        [&](auto&& point)
        {
          fromPoints =
            metropolis::ZMaxFromPoints(plane, static_cast<std::uint64_t>(n), point, -INFINITY);
        });
    }
    std::vector<double> fromGrid(pixels, -INFINITY);
    if (source)
    {
      metropolis::SupportDepthResult depth;
      std::string error;
      if (!metropolis::ComputeSupportDepth(
            source, plane, this->UseImageFastPath, threads, depth, error))
      {
        vtkErrorMacro(<< error);
        return 0;
      }
      for (std::size_t p = 0; p < pixels; ++p)
      {
        fromGrid[p] = std::isnan(depth.ZMax[p]) ? -INFINITY : depth.ZMax[p];
      }
      supportCells = depth.SupportCells;
      zmaxFrom = depth.UsedImagePath ? "Grid (image columns)" : "Grid (cell intersection)";
    }
    else
    {
      zmaxFrom = "Points";
    }
    if (distributed)
    {
      if (!checkpoint(false))
      {
        return 0;
      }
      std::vector<double> reduced(pixels);
      controller->AllReduce(
        fromGrid.data(), reduced.data(), static_cast<vtkIdType>(pixels), vtkCommunicator::MAX_OP);
      fromGrid.swap(reduced);
      controller->AllReduce(
        fromPoints.data(), reduced.data(), static_cast<vtkIdType>(pixels), vtkCommunicator::MAX_OP);
      fromPoints.swap(reduced);
      const long long local = supportCells;
      long long total = 0;
      controller->AllReduce(&local, &total, 1, vtkCommunicator::SUM_OP);
      supportCells = supportCells >= 0 ? total : -1;
    }
    // Lines that miss the support keep the points' depth (edge pixels) or 0 (empty).
    sums.ZMax.assign(pixels, 0.0);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      sums.ZMax[p] = std::isfinite(fromGrid[p])
                       ? fromGrid[p]
                       : (std::isfinite(fromPoints[p]) ? fromPoints[p] : 0.0);
    }
  }
  if (distributed && !checked && !checkpoint(false))
  {
    return 0;
  }
  this->UpdateProgress(0.3);
  if (!distributed && this->CheckAbort())
  {
    return 1;
  }
  metropolis::PointColors colors;
  vtkUnsignedCharArray* colorArray =
    vtkUnsignedCharArray::SafeDownCast(input->GetPointData()->GetArray("Colors"));
  if (this->UseColors && colorArray && colorArray->GetNumberOfTuples() == n &&
      (colorArray->GetNumberOfComponents() == 3 || colorArray->GetNumberOfComponents() == 4))
  {
    colors.Data = colorArray->GetPointer(0);
    colors.Stride = colorArray->GetNumberOfComponents();
  }
  else if (this->UseColors && input->GetPointData()->GetArray("Colors"))
  {
    vtkWarningMacro("The point array \"Colors\" is not RGB or RGBA bytes, one per point: "
                    "no colour image.");
  }
  bool colored = static_cast<bool>(colors);
  if (distributed)
  {
    // A colour image only if every rank that has points has colours.
    const int local = (n == 0 || colored) ? 1 : 0;
    int all = 0;
    controller->AllReduce(&local, &all, 1, vtkCommunicator::MIN_OP);
    colored = all == 1;
    if (!colored)
    {
      colors = metropolis::PointColors();
    }
  }
  if (n > 0)
  {
    WithPointAccess(input->GetPoints(),
      [&](auto&& point)
      {
        metropolis::Accumulate(
          plane, static_cast<std::uint64_t>(n), point, density, this->AttenuationA, sums, colors);
      });
  }
  else
  {
    metropolis::Accumulate(
      plane, 0, [](std::uint64_t) { return glm::dvec3(0.0); }, density, this->AttenuationA, sums);
  }
  if (distributed && sums.Model != metropolis::RenderingModel::XRay && colored &&
      sums.ColorSum.empty())
  {
    sums.ColorSum.assign(3 * pixels, 0.0);
  }
  std::uint64_t totalPoints = static_cast<std::uint64_t>(n);
  if (distributed)
  {
    if (!sums.Count.empty())
    {
      std::vector<std::uint64_t> r(sums.Count.size());
      controller->AllReduce(
        sums.Count.data(), r.data(), static_cast<vtkIdType>(r.size()), vtkCommunicator::SUM_OP);
      sums.Count.swap(r);
    }
    for (std::vector<double>* v :
      { &sums.DensitySum, &sums.WeightSum, &sums.WeightedDensitySum, &sums.ColorSum })
    {
      if (!v->empty())
      {
        std::vector<double> r(v->size());
        controller->AllReduce(
          v->data(), r.data(), static_cast<vtkIdType>(r.size()), vtkCommunicator::SUM_OP);
        v->swap(r);
      }
    }
    const std::uint64_t local[2] = { static_cast<std::uint64_t>(n), sums.Outside };
    std::uint64_t total[2] = { 0, 0 };
    controller->AllReduce(local, total, 2, vtkCommunicator::SUM_OP);
    totalPoints = total[0];
    sums.Outside = total[1];
  }
  if (sums.Outside > 0)
  {
    vtkWarningMacro(<< sums.Outside << " of " << n
                    << " points lie outside the image plane (outside SourceBounds) and "
                       "were not counted.");
  }
  const double totalMass = FieldScalar(input, "TotalMass", 1.0);
  std::vector<double> estimate;
  std::vector<double> intensity;
  metropolis::FinishImage(
    sums, totalPoints, totalMass, plane.Du * plane.Dv, this->MaximumIntensity, estimate, intensity);
  this->UpdateProgress(0.9);

  output->SetExtent(extent);
  output->SetOrigin(plane.U0 + 0.5 * plane.Du, plane.V0 + 0.5 * plane.Dv, 0.0);
  output->SetSpacing(plane.Du, plane.Dv, 1.0);
  vtkPointData* pd = output->GetPointData();
  vtkSmartPointer<vtkDoubleArray> intensityArray = DoubleArray("Intensity", intensity);
  pd->AddArray(intensityArray);
  pd->SetScalars(intensityArray);
  pd->AddArray(DoubleArray("Estimate", estimate));
  if (!sums.Count.empty())
  {
    vtkNew<vtkTypeUInt64Array> count;
    count->SetName("Count");
    count->SetNumberOfValues(static_cast<vtkIdType>(pixels));
    std::copy(sums.Count.begin(), sums.Count.end(), count->GetPointer(0));
    pd->AddArray(count);
  }
  if (!sums.DensitySum.empty())
  {
    pd->AddArray(DoubleArray("DensitySum", sums.DensitySum));
  }
  if (!sums.WeightSum.empty())
  {
    pd->AddArray(DoubleArray("WeightSum", sums.WeightSum));
    pd->AddArray(DoubleArray("WeightedDensitySum", sums.WeightedDensitySum));
    pd->AddArray(DoubleArray("ZMax", sums.ZMax));
  }
  if (!sums.ColorSum.empty())
  {
    std::vector<double> colorEstimate;
    std::vector<unsigned char> rgb;
    metropolis::FinishColors(sums, estimate, colorEstimate, rgb);
    pd->AddArray(DoubleArray("ColorSum", sums.ColorSum, 3));
    pd->AddArray(DoubleArray("ColorEstimate", colorEstimate, 3));
    vtkNew<vtkUnsignedCharArray> rgbArray;
    rgbArray->SetName("RGB");
    rgbArray->SetNumberOfComponents(3);
    rgbArray->SetNumberOfTuples(static_cast<vtkIdType>(pixels));
    std::copy(rgb.begin(), rgb.end(), rgbArray->GetPointer(0));
    pd->AddArray(rgbArray);
  }

  vtkFieldData* fd = output->GetFieldData();
  AddString(fd, "RenderingModel", ModelName(this->RenderingModel));
  AddScalar(fd, "NumberOfPoints", static_cast<double>(totalPoints));
  AddScalar(fd, "OutsidePoints", static_cast<double>(sums.Outside));
  AddScalar(fd, "TotalMass", totalMass);
  double peak = 0.0;
  for (double e : estimate)
  {
    peak = std::max(peak, e);
  }
  AddScalar(fd, "MaximumEstimate", peak);
  AddVector(fd, "ViewDirection", plane.Direction);
  AddVector(fd, "ViewRight", plane.Right);
  AddVector(fd, "ViewUp", plane.Up);
  AddString(fd, "PlaneBoundsFrom", boundsFrom);
  if (zmaxFrom)
  {
    AddString(fd, "ZMaxSource", zmaxFrom);
    AddScalar(fd, "AttenuationA", this->AttenuationA);
    if (supportCells >= 0)
    {
      AddScalar(fd, "SupportCells", static_cast<double>(supportCells));
    }
  }
  return 1;
}

void vtkParticleImageAccumulator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RenderingModel: " << ModelName(this->RenderingModel) << "\n";
  os << indent << "AttenuationA: " << this->AttenuationA << "\n";
  os << indent << "MaximumIntensity: " << this->MaximumIntensity << "\n";
  os << indent << "ViewDirection: " << this->ViewDirection[0] << " " << this->ViewDirection[1]
     << " " << this->ViewDirection[2] << "\n";
  os << indent << "ViewUp: " << this->ViewUp[0] << " " << this->ViewUp[1] << " " << this->ViewUp[2]
     << "\n";
  os << indent << "Resolution: " << this->Resolution[0] << " " << this->Resolution[1] << "\n";
  os << indent << "UseImageFastPath: " << this->UseImageFastPath << "\n";
  os << indent << "UseColors: " << this->UseColors << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
