#include "vtkParticleImageAccumulator.h"

#include "Core/ParticleAccumulator.h"
#include "Core/Threads.h"
#include "MetropolisImageGeometry.h"
#include "MetropolisPipelineHelpers.h"
#include "MetropolisSupportDepth.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkAlgorithmOutput.h>
#include <vtkCommunicator.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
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

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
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

/// The union of the bounds of the data sets that have points; false if none has.
template<class T>
bool UnionOfBounds(const std::vector<T*>& sets, double bounds[6])
{
  bool any = false;
  for (T* set : sets)
  {
    if (set->GetNumberOfPoints() == 0)
    {
      continue;
    }
    double b[6];
    set->GetBounds(b);
    for (int a = 0; a < 3; ++a)
    {
      bounds[2 * a] = any ? std::min(bounds[2 * a], b[2 * a]) : b[2 * a];
      bounds[2 * a + 1] = any ? std::max(bounds[2 * a + 1], b[2 * a + 1]) : b[2 * a + 1];
    }
    any = true;
  }
  return any;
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

/// The point sets (or data sets) of a data object: itself, or the leaves of a composite
/// (empty leaves skipped). False, with `error` set, for anything else.
template<class T>
bool LeavesOf(vtkDataObject* data, const char* what, std::vector<T*>& leaves, std::string& error)
{
  const char* type = std::is_same<T, vtkPointSet>::value ? "vtkPointSet" : "vtkDataSet";
  if (auto* one = T::SafeDownCast(data))
  {
    leaves.push_back(one);
    return true;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(data);
  if (!composite)
  {
    error = std::string("The ") + what + " input is a " +
            (data ? data->GetClassName() : "null object") + ", not a " + type +
            " or a composite data set of them.";
    return false;
  }
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(composite->NewIterator());
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    if (auto* one = T::SafeDownCast(leaf))
    {
      leaves.push_back(one);
      continue;
    }
    error = std::string("Leaf ") + std::to_string(it->GetCurrentFlatIndex()) + " of the " + what +
            " input is a " + leaf->GetClassName() + ", not a " + type + ".";
    return false;
  }
  return true;
}

/// Where the sampler's field data (TotalMass, SourceBounds, Pass) is: the point set itself,
/// or for a composite its own field data, else its first leaf's that has TotalMass. Leaves
/// from different samplers (different TotalMass) cannot form one image: nullptr, error set.
vtkDataObject* MetaDataOf(vtkDataObject* data,
  const std::vector<vtkPointSet*>& leaves,
  std::string& error)
{
  if (vtkPointSet::SafeDownCast(data))
  {
    return data;
  }
  vtkDataObject* first = nullptr;
  for (vtkPointSet* leaf : leaves)
  {
    const double mass = FieldScalar(leaf, "TotalMass", -1.0);
    if (mass < 0.0)
    {
      continue;
    }
    if (!first)
    {
      first = leaf;
    }
    else if (mass != FieldScalar(first, "TotalMass", -1.0))
    {
      error = "The leaves of the points input have different TotalMass: they come from "
              "different samplers and do not form one image. Accumulate them separately.";
      return nullptr;
    }
  }
  return FieldScalar(data, "TotalMass", -1.0) >= 0.0 || !first ? data : first;
}

/// One point set of the input with its densities (as doubles) and colours.
struct PointLeaf
{
  vtkPointSet* Data = nullptr;
  vtkIdType Size = 0;
  const double* Density = nullptr;
  metropolis::PointColors Colors;
};

} // namespace

namespace
{

/// Element-wise reduction of a vector over the ranks, in place.
template<class T>
void ReduceVector(vtkMultiProcessController* controller, std::vector<T>& v, int operation)
{
  if (v.empty())
  {
    return;
  }
  std::vector<T> r(v.size());
  controller->AllReduce(v.data(), r.data(), static_cast<vtkIdType>(v.size()), operation);
  v.swap(r);
}

} // namespace

/// What one execution sees: the points and the Source as leaves, the image plane, the
/// MPI controller (null: serial).
class vtkParticleImageAccumulator::vtkExecution
{
public:
  vtkParticleImageAccumulator* Self = nullptr;
  vtkMultiProcessController* Controller = nullptr;
  std::vector<PointLeaf> Parts;
  std::vector<vtkDataSet*> Sources;
  std::vector<vtkPointSet*> PointSets;
  vtkDataObject* Meta = nullptr; ///< where the sampler's field data is
  vtkIdType Points = 0;          ///< this rank's points in this execution
  bool Colors = false;           ///< every point set with points has RGB(A) colours
  metropolis::ImagePlane Plane;
  int Extent[6];
  std::size_t Pixels = 0;
  const char* BoundsFrom = "SourceBounds";
  int Threads = 1;
  std::vector<double> Occluder; ///< per pixel, the opaque surface's depth (empty: none)
};

// A run (one execution, or the passes and sweeps of a streamed run, NumberOfPasses > 1)
// as begin / accumulate a pass / finish, with what it adds up between executions.
class vtkParticleImageAccumulator::vtkInternals
{
public:
  bool Active = false; ///< a run is in progress: the next execution continues it
  int Sweep = 0;       ///< 0: all pixels; 1: the pixels that needed z_max from the points
  int Pass = 0;        ///< the pass the next execution asks the sampler for
  metropolis::PixelSums Sums;
  bool Colored = false;
  std::vector<double> FromGrid;   ///< z_max from the grid, -inf where the line misses it
  std::vector<double> FromPoints; ///< the points' largest depth per pixel so far
  std::uint64_t Points = 0;       ///< this rank's points, all passes
  std::uint64_t Outside = 0;      ///< after the first sweep
  std::int64_t SupportCells = -1;
  const char* ZMaxFrom = nullptr;

  /// A fresh run; the per-pixel buffers keep their memory (a run of the same image size
  /// then touches no new pages: what a render view's picture needs frame after frame).
  void Reset()
  {
    vtkInternals fresh;
    // The buffers move into the fresh state emptied (their memory kept).
    auto keep = [](std::vector<double>& to, std::vector<double>& from)
    {
      to.swap(from);
      to.clear();
    };
    for (auto member : { &metropolis::PixelSums::DensitySum,
           &metropolis::PixelSums::WeightSum,
           &metropolis::PixelSums::WeightedDensitySum,
           &metropolis::PixelSums::ZMax,
           &metropolis::PixelSums::ColorSum })
    {
      keep(fresh.Sums.*member, this->Sums.*member);
    }
    fresh.Sums.Count.swap(this->Sums.Count);
    fresh.Sums.Count.clear();
    keep(fresh.FromGrid, this->FromGrid);
    keep(fresh.FromPoints, this->FromPoints);
    fresh.Arrays = std::move(this->Arrays);
    fresh.Scratch = std::move(this->Scratch);
    fresh.Masks = std::move(this->Masks);
    *this = std::move(fresh);
  }

  /// Per-pixel working space of one execution, kept with its memory between runs.
  struct ScratchBuffers
  {
    std::vector<double> Depth; ///< a leaf's largest point depth per pixel
    std::vector<double> Estimate;
    std::vector<double> Intensity;
    std::vector<double> Opacity;
    std::vector<double> ColorEstimate;
    std::vector<unsigned char> RGB;
    std::vector<std::vector<double>> Densities; ///< a float Density as doubles, per leaf
  };
  ScratchBuffers Scratch;
  /// The Source leaves' support cells, kept while a leaf does not change (a new camera
  /// only rasterises them again).
  std::vector<metropolis::SupportMaskCache> Masks;

  /// The output's arrays of the last image, by name: one that nothing but this holds any
  /// more (the output was re-initialised and nobody kept it) is filled again in place.
  std::map<std::string, vtkSmartPointer<vtkDataArray>> Arrays;

  /// An array for the output named `name`, of `tuples` x `components` values of type A:
  /// the last image's if it is free and alike, else a new one.
  template<class A>
  A* OutputArray(const char* name, vtkIdType tuples, int components)
  {
    vtkSmartPointer<vtkDataArray>& held = this->Arrays[name];
    A* array = A::SafeDownCast(held);
    if (!array || held->GetReferenceCount() != 1 || array->GetNumberOfComponents() != components)
    {
      held = vtkSmartPointer<A>::New();
      array = static_cast<A*>(held.Get());
      array->SetName(name);
      array->SetNumberOfComponents(components);
    }
    array->SetNumberOfTuples(tuples);
    array->Modified();
    return array;
  }

  /// After every execution: continue with the next pass, or end the run (an error, an
  /// abort, the last pass). Other consumers of the sampler must not get the last pass as
  /// if it were the whole output: the whole is asked for again (the sampler re-executes
  /// if they update).
  void EndExecution(vtkInformation* request, vtkInformation* inputInfo, bool continuing)
  {
    if (continuing)
    {
      request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
      return;
    }
    request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
    if (this->Active && inputInfo)
    {
      const int whole[2] = { 0, 1 };
      inputInfo->Set(vtkMetropolisSamplingKeys::PASS(), whole, 2);
    }
    this->Reset();
  }
  bool FirstExecution() const { return this->Sweep == 0 && this->Pass == 0; }

  /// First execution, local part: the model, and z_max from the grid (the largest over the
  /// Source's leaves, as over ranks). False with an error if the Source has no density.
  bool BeginLocal(const vtkExecution& e, int model, bool fastPaths)
  {
    this->Sums.Model = ModelOf(model);
    if (this->Sums.Model != metropolis::RenderingModel::AttenuatedIlluminant)
    {
      return true;
    }
    this->FromGrid.assign(e.Pixels, -INFINITY);
    this->FromPoints.assign(e.Pixels, -INFINITY);
    if (e.Sources.empty())
    {
      this->ZMaxFrom = "Points";
      return true;
    }
    this->SupportCells = 0;
    this->ZMaxFrom = "Grid";
    this->Masks.resize(e.Sources.size());
    for (std::size_t leafIndex = 0; leafIndex < e.Sources.size(); ++leafIndex)
    {
      vtkDataSet* leaf = e.Sources[leafIndex];
      if (leaf->GetNumberOfCells() == 0)
      {
        continue;
      }
      metropolis::SupportDepthResult depth;
      std::string error;
      if (!metropolis::ComputeSupportDepth(
            leaf, e.Plane, fastPaths, e.Threads, depth, error, &this->Masks[leafIndex]))
      {
        vtkErrorWithObjectMacro(e.Self, << error);
        return false;
      }
      for (std::size_t p = 0; p < e.Pixels; ++p)
      {
        if (!std::isnan(depth.ZMax[p]))
        {
          this->FromGrid[p] = std::max(this->FromGrid[p], depth.ZMax[p]);
        }
      }
      this->SupportCells += depth.SupportCells;
      this->ZMaxFrom = e.Sources.size() == 1 ? depth.Method : "Grid (composite)";
    }
    return true;
  }

  /// First execution, after the checkpoint: z_max and the colour decision reduced over
  /// the ranks, fresh sums; the first sweep weights the pixels whose line meets the
  /// support, the others (NaN) wait for the points' z_max.
  void BeginShared(vtkExecution& e)
  {
    this->Colored = e.Colors;
    if (e.Controller)
    {
      if (this->Sums.Model == metropolis::RenderingModel::AttenuatedIlluminant)
      {
        ReduceVector(e.Controller, this->FromGrid, vtkCommunicator::MAX_OP);
        const long long local = this->SupportCells;
        long long total = 0;
        e.Controller->AllReduce(&local, &total, 1, vtkCommunicator::SUM_OP);
        this->SupportCells = this->SupportCells >= 0 ? total : -1;
      }
      // A colour image only if every rank that has points has colours.
      const int local = (e.Points == 0 || this->Colored) ? 1 : 0;
      int all = 0;
      e.Controller->AllReduce(&local, &all, 1, vtkCommunicator::MIN_OP);
      this->Colored = all == 1;
    }
    this->Sums.Occluder = std::move(e.Occluder);
    this->Sums.CountAttenuated = e.Self->GetComputeOpacity();
    metropolis::ResetSums(e.Plane, this->Sums, this->Colored);
    if (this->Sums.Model == metropolis::RenderingModel::AttenuatedIlluminant)
    {
      this->Sums.ZMax.assign(e.Pixels, std::nan(""));
      for (std::size_t p = 0; p < e.Pixels; ++p)
      {
        if (std::isfinite(this->FromGrid[p]))
        {
          this->Sums.ZMax[p] = this->FromGrid[p];
        }
      }
    }
  }

  /// Add this execution's points: in the first sweep all of them (and their depths); in
  /// the second only the pixels waiting for z_max gain weight, and Outside is not
  /// counted again.
  void AccumulatePass(const vtkExecution& e, double attenuation)
  {
    const bool attenuated = this->Sums.Model == metropolis::RenderingModel::AttenuatedIlluminant;
    if (this->Sweep == 0)
    {
      for (const PointLeaf& part : e.Parts)
      {
        if (!attenuated || part.Size == 0)
        {
          continue;
        }
        WithPointAccess(part.Data->GetPoints(),
          [&](auto&& point)
          {
            std::vector<double>& z = this->Scratch.Depth;
            metropolis::ZMaxFromPoints(e.Plane,
              static_cast<std::uint64_t>(part.Size),
              point,
              z,
              -INFINITY,
              this->Sums.Occluder.empty() ? nullptr : this->Sums.Occluder.data());
            for (std::size_t p = 0; p < e.Pixels; ++p)
            {
              this->FromPoints[p] = std::max(this->FromPoints[p], z[p]);
            }
          });
      }
      this->AccumulatePoints(e, attenuation);
      this->Points += static_cast<std::uint64_t>(e.Points);
      return;
    }
    const std::uint64_t outside = this->Sums.Outside;
    const std::uint64_t occluded = this->Sums.Occluded;
    this->AccumulatePoints(e, attenuation);
    this->Sums.Outside = outside;
    this->Sums.Occluded = occluded;
  }

  void AccumulatePoints(const vtkExecution& e, double attenuation)
  {
    for (const PointLeaf& part : e.Parts)
    {
      if (part.Size == 0)
      {
        continue;
      }
      const metropolis::PointColors colors =
        this->Colored ? part.Colors : metropolis::PointColors();
      WithPointAccess(part.Data->GetPoints(),
        [&](auto&& point)
        {
          metropolis::AccumulateMore(e.Plane,
            static_cast<std::uint64_t>(part.Size),
            point,
            part.Density,
            attenuation,
            this->Sums,
            colors);
        });
    }
  }

  enum class Next
  {
    Pass,  ///< the pipeline executes again with the next pass of this sweep
    Sweep, ///< again from pass 0, for the pixels that need the points' z_max
    Image  ///< all points are in: write the image
  };

  /// After a pass: the next pass, the second sweep (streamed; unstreamed it runs now, all
  /// points being here) or the image, with each pixel's final z_max.
  Next FinishPass(const vtkExecution& e, int passes, double attenuation)
  {
    if (this->Pass + 1 < passes)
    {
      ++this->Pass;
      return Next::Pass;
    }
    const bool attenuated = this->Sums.Model == metropolis::RenderingModel::AttenuatedIlluminant;
    if (this->Sweep == 0 && attenuated)
    {
      if (e.Controller)
      {
        ReduceVector(e.Controller, this->FromPoints, vtkCommunicator::MAX_OP);
      }
      // Pixels with points but no z_max from the grid: weight their points with the
      // points' z_max.
      bool pending = false;
      for (std::size_t p = 0; p < e.Pixels; ++p)
      {
        const bool waiting = std::isnan(this->Sums.ZMax[p]) && std::isfinite(this->FromPoints[p]);
        pending = pending || waiting;
        this->Sums.ZMax[p] = waiting ? this->FromPoints[p] : std::nan("");
      }
      if (pending)
      {
        this->Sweep = 1;
        this->Pass = 0;
        if (passes > 1)
        {
          return Next::Sweep;
        }
        this->AccumulatePass(e, attenuation);
      }
    }
    if (attenuated)
    {
      // Lines that miss the support keep the points' depth (edge pixels) or 0 (empty).
      for (std::size_t p = 0; p < e.Pixels; ++p)
      {
        this->Sums.ZMax[p] = std::isfinite(this->FromGrid[p])
                               ? this->FromGrid[p]
                               : (std::isfinite(this->FromPoints[p]) ? this->FromPoints[p] : 0.0);
      }
    }
    return Next::Image;
  }

  /// The per-pixel sums and the point counts added over the ranks (every rank then holds
  /// the whole image); returns the number of points of all ranks.
  std::uint64_t ReduceOverRanks(const vtkExecution& e)
  {
    metropolis::PixelSums& sums = this->Sums;
    if (!e.Controller)
    {
      return this->Points;
    }
    if (sums.Model != metropolis::RenderingModel::XRay && this->Colored && sums.ColorSum.empty())
    {
      sums.ColorSum.assign(3 * e.Pixels, 0.0);
    }
    ReduceVector(e.Controller, sums.Count, vtkCommunicator::SUM_OP);
    for (std::vector<double>* v :
      { &sums.DensitySum, &sums.WeightSum, &sums.WeightedDensitySum, &sums.ColorSum })
    {
      ReduceVector(e.Controller, *v, vtkCommunicator::SUM_OP);
    }
    const std::uint64_t local[3] = { this->Points, sums.Outside, sums.Occluded };
    std::uint64_t total[3] = { 0, 0, 0 };
    e.Controller->AllReduce(local, total, 3, vtkCommunicator::SUM_OP);
    sums.Outside = total[1];
    sums.Occluded = total[2];
    return total[0];
  }
};

/// The image from the sums: Intensity (the scalars), Estimate, the model's sums, colours,
/// and field data saying how it was formed.
void vtkParticleImageAccumulator::WriteImage(const vtkExecution& e,
  std::uint64_t totalPoints,
  vtkImageData* output)
{
  vtkParticleImageAccumulator* self = this;
  metropolis::PixelSums& sums = this->Internals->Sums;
  const char* zmaxFrom = this->Internals->ZMaxFrom;
  const std::int64_t supportCells = this->Internals->SupportCells;
  const metropolis::ImagePlane& plane = e.Plane;
  const double totalMass = FieldScalar(e.Meta, "TotalMass", 1.0);
  std::vector<double>& estimate = this->Internals->Scratch.Estimate;
  std::vector<double>& intensity = this->Internals->Scratch.Intensity;
  metropolis::FinishImage(sums,
    totalPoints,
    totalMass,
    plane.Du * plane.Dv,
    self->GetMaximumIntensity(),
    estimate,
    intensity);
  self->UpdateProgress(0.9);

  output->SetExtent(const_cast<int*>(e.Extent));
  output->SetOrigin(plane.U0 + 0.5 * plane.Du, plane.V0 + 0.5 * plane.Dv, 0.0);
  output->SetSpacing(plane.Du, plane.Dv, 1.0);
  vtkPointData* pd = output->GetPointData();
  vtkInternals& in = *this->Internals;
  auto addDoubles = [&](const char* name, const std::vector<double>& values, int components)
  {
    auto* array = in.OutputArray<vtkDoubleArray>(
      name, static_cast<vtkIdType>(values.size() / components), components);
    std::copy(values.begin(), values.end(), array->GetPointer(0));
    pd->AddArray(array);
    return array;
  };
  pd->SetScalars(addDoubles("Intensity", intensity, 1));
  addDoubles("Estimate", estimate, 1);
  if (self->GetComputeOpacity())
  {
    double unit = self->GetOpacityUnitDistance();
    if (!(unit > 0.0))
    {
      const double h = FieldScalar(e.Meta, "CharacteristicCellSize", 0.0);
      unit = h > 0.0 && std::isfinite(h) ? h : 1.0;
    }
    std::vector<double>& opacity = this->Internals->Scratch.Opacity;
    metropolis::FinishOpacity(sums, totalPoints, totalMass, plane.Du * plane.Dv, unit, opacity);
    addDoubles("Opacity", opacity, 1);
    AddScalar(output->GetFieldData(), "OpacityUnitDistance", unit);
  }
  if (!sums.Count.empty())
  {
    auto* count =
      in.OutputArray<vtkTypeUInt64Array>("Count", static_cast<vtkIdType>(e.Pixels), 1);
    std::copy(sums.Count.begin(), sums.Count.end(), count->GetPointer(0));
    pd->AddArray(count);
  }
  if (!sums.DensitySum.empty())
  {
    addDoubles("DensitySum", sums.DensitySum, 1);
  }
  if (!sums.WeightSum.empty())
  {
    addDoubles("WeightSum", sums.WeightSum, 1);
    addDoubles("WeightedDensitySum", sums.WeightedDensitySum, 1);
    addDoubles("ZMax", sums.ZMax, 1);
  }
  if (!sums.ColorSum.empty())
  {
    std::vector<double>& colorEstimate = this->Internals->Scratch.ColorEstimate;
    std::vector<unsigned char>& rgb = this->Internals->Scratch.RGB;
    metropolis::FinishColors(sums, estimate, colorEstimate, rgb);
    addDoubles("ColorSum", sums.ColorSum, 3);
    addDoubles("ColorEstimate", colorEstimate, 3);
    auto* rgbArray =
      in.OutputArray<vtkUnsignedCharArray>("RGB", static_cast<vtkIdType>(e.Pixels), 3);
    std::copy(rgb.begin(), rgb.end(), rgbArray->GetPointer(0));
    pd->AddArray(rgbArray);
  }

  vtkFieldData* fd = output->GetFieldData();
  AddString(fd, "RenderingModel", ModelName(self->GetRenderingModel()));
  AddScalar(fd, "NumberOfPoints", static_cast<double>(totalPoints));
  AddScalar(fd, "OutsidePoints", static_cast<double>(sums.Outside));
  if (!sums.Occluder.empty())
  {
    AddScalar(fd, "OccludedPoints", static_cast<double>(sums.Occluded));
  }
  AddScalar(fd, "TotalMass", totalMass);
  double peak = 0.0;
  for (double v : estimate)
  {
    peak = std::max(peak, v);
  }
  AddScalar(fd, "MaximumEstimate", peak);
  AddVector(fd, "ViewDirection", plane.Direction);
  AddVector(fd, "ViewRight", plane.Right);
  AddVector(fd, "ViewUp", plane.Up);
  AddString(fd, "PlaneBoundsFrom", e.BoundsFrom);
  if (zmaxFrom)
  {
    AddString(fd, "ZMaxSource", zmaxFrom);
    AddScalar(fd, "AttenuationA", self->GetAttenuationA());
    if (supportCells >= 0)
    {
      AddScalar(fd, "SupportCells", static_cast<double>(supportCells));
    }
  }
}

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
  struct Guard
  {
    bool& Flag;
    explicit Guard(bool& flag)
      : Flag(flag)
    {
      this->Flag = true;
    }
    ~Guard() { this->Flag = false; }
  } guard(this->UpdatingInput);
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
  if (SourceBoundsOf(points, bounds))
  {
    return true;
  }
  std::vector<vtkPointSet*> leaves;
  std::string error;
  if (!points || !LeavesOf(points, "points", leaves, error))
  {
    return false;
  }
  std::vector<vtkPointSet*> withBounds;
  for (vtkPointSet* leaf : leaves)
  {
    if (SourceBoundsOf(leaf, bounds))
    {
      return true;
    }
  }
  return UnionOfBounds(leaves, bounds);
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
  else if (inInfo->Has(vtkMetropolisSamplingKeys::SOURCE_BOUNDS()))
  {
    inInfo->Get(vtkMetropolisSamplingKeys::SOURCE_BOUNDS(), geometry.Bounds);
    haveBounds = true;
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
  if ((haveBounds || this->ViewHeight > 0.0) &&
      this->MakePlane(plane, geometry.Bounds, width, height))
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

bool vtkParticleImageAccumulator::CheckDensities(vtkPointSet* input,
  bool allowEmpty,
  const double*& density,
  std::vector<double>& converted)
{
  const vtkIdType n = input->GetNumberOfPoints();
  vtkDataArray* densityArray = input->GetPointData()->GetArray("Density");
  density = nullptr;
  if (n == 0 && allowEmpty)
  {
    return true; // an empty MPI piece or composite leaf adds nothing
  }
  if (!densityArray)
  {
    vtkErrorMacro("The input points have no point array \"Density\" (rho at each point): use "
                  "the output of the Metropolis Point Sampler, or add the array.");
    return false;
  }
  if (densityArray->GetNumberOfComponents() != 1 || densityArray->GetNumberOfTuples() != n)
  {
    vtkErrorMacro("The point array \"Density\" must have one component and one value per "
                  "point; it has "
                  << densityArray->GetNumberOfComponents() << " components and "
                  << densityArray->GetNumberOfTuples() << " tuples for " << n << " points.");
    return false;
  }
  if (auto* doubles = vtkDoubleArray::FastDownCast(densityArray))
  {
    density = doubles->GetPointer(0);
  }
  else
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
      return false;
    }
  }
  return true;
}

bool vtkParticleImageAccumulator::GatherInputs(vtkDataObject* input,
  vtkDataObject* source,
  vtkExecution& e)
{
  // The points: a point set, or the leaves of a composite, reduced exactly as ranks are.
  std::string error;
  if (!LeavesOf(input, "points", e.PointSets, error) ||
      (source && !LeavesOf(source, "Source", e.Sources, error)) ||
      !(e.Meta = MetaDataOf(input, e.PointSets, error)))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  // A Source must hold cells: it is there to find z_max (and the plane) from. (Under MPI a
  // rank's piece of it may be empty.)
  if (source && !e.Controller &&
      std::none_of(e.Sources.begin(),
        e.Sources.end(),
        [](vtkDataSet* leaf) { return leaf->GetNumberOfCells() > 0; }))
  {
    vtkErrorMacro("The Source (a " << source->GetClassName()
                                   << ") has no cells: nothing to find z_max from. Connect the "
                                      "sampler's Density Field, or no Source.");
    return false;
  }
  const bool allowEmpty = e.Controller || input->IsA("vtkCompositeDataSet");
  e.Parts.resize(e.PointSets.size());
  e.Colors = this->UseColors;
  bool badColors = false;
  for (std::size_t k = 0; k < e.PointSets.size(); ++k)
  {
    PointLeaf& part = e.Parts[k];
    part.Data = e.PointSets[k];
    part.Size = part.Data->GetNumberOfPoints();
    e.Points += part.Size;
    // (a float Density is converted into doubles kept between executions, leaf by leaf)
    std::vector<std::vector<double>>& converted = this->Internals->Scratch.Densities;
    converted.resize(std::max(converted.size(), e.PointSets.size()));
    if (!this->CheckDensities(part.Data, allowEmpty, part.Density, converted[k]))
    {
      return false;
    }
    // Colours: only if every point set with points has them.
    vtkUnsignedCharArray* colorArray =
      vtkUnsignedCharArray::SafeDownCast(part.Data->GetPointData()->GetArray("Colors"));
    if (colorArray && colorArray->GetNumberOfTuples() == part.Size &&
        (colorArray->GetNumberOfComponents() == 3 || colorArray->GetNumberOfComponents() == 4))
    {
      part.Colors.Data = colorArray->GetPointer(0);
      part.Colors.Stride = colorArray->GetNumberOfComponents();
    }
    else if (part.Size > 0)
    {
      e.Colors = false;
      badColors = badColors || part.Data->GetPointData()->GetArray("Colors");
    }
  }
  e.Colors = e.Colors && e.Points > 0;
  if (this->UseColors && badColors && this->Internals->FirstExecution())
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
  vtkDataArray* depth = occluder->GetPointData()->GetScalars();
  const int* dims = occluder->GetDimensions();
  const std::size_t width = static_cast<std::size_t>(e.Extent[1] - e.Extent[0] + 1);
  if (!depth || depth->GetNumberOfComponents() != 1 ||
      static_cast<std::size_t>(depth->GetNumberOfTuples()) != e.Pixels ||
      static_cast<std::size_t>(dims[0]) != width)
  {
    vtkErrorMacro("The Occluder must be image data of the output's "
      << width << " x " << (width ? e.Pixels / width : 0)
      << " points with one depth per point (scalars); it has " << dims[0] << " x " << dims[1]
      << " points and " << (depth ? depth->GetNumberOfTuples() : 0) << " scalars.");
    return false;
  }
  e.Occluder.resize(e.Pixels);
  if (auto* doubles = vtkDoubleArray::FastDownCast(depth))
  {
    std::copy(doubles->GetPointer(0), doubles->GetPointer(0) + e.Pixels, e.Occluder.begin());
  }
  else
  {
    for (std::size_t p = 0; p < e.Pixels; ++p)
    {
      e.Occluder[p] = depth->GetComponent(static_cast<vtkIdType>(p), 0);
    }
  }
  for (double& z : e.Occluder)
  {
    z = std::isnan(z) ? -INFINITY : z;
  }
  return true;
}

bool vtkParticleImageAccumulator::SetUpPlane(vtkInformation* outInfo, vtkExecution& e)
{
  double bounds[6];
  if (!SourceBoundsOf(e.Meta, bounds))
  {
    if (UnionOfBounds(e.Sources, bounds))
    {
      e.BoundsFrom = "Source";
    }
    else if (UnionOfBounds(e.PointSets, bounds))
    {
      e.BoundsFrom = "Points";
    }
    else
    {
      vtkErrorMacro("No SourceBounds, no Source and no points: nothing defines the image plane.");
      return false;
    }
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

namespace
{
/// Every rank of a distributed execution passes this once, with whether it failed: all
/// fail if one does. A rank that leaves before it (an error) passes it on its way out.
class RankCheckpoint
{
public:
  RankCheckpoint(vtkObject* self, vtkMultiProcessController* controller)
    : Self(self)
    , Controller(controller)
  {
  }
  ~RankCheckpoint()
  {
    if (this->Controller && !this->Checked)
    {
      this->Pass(true);
    }
  }
  RankCheckpoint(const RankCheckpoint&) = delete;
  RankCheckpoint& operator=(const RankCheckpoint&) = delete;
  /// True when no rank failed.
  bool Pass(bool failed)
  {
    this->Checked = true;
    const int local = failed ? 1 : 0;
    int global = 0;
    this->Controller->AllReduce(&local, &global, 1, vtkCommunicator::MAX_OP);
    if (global && !failed)
    {
      vtkErrorWithObjectMacro(this->Self, "Another rank failed: no image (see its message).");
    }
    return global == 0;
  }

private:
  vtkObject* Self;
  vtkMultiProcessController* Controller;
  bool Checked = false;
};
} // namespace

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

  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* source = this->GetNumberOfInputConnections(1) > 0
                            ? vtkDataObject::GetData(inputVector[1], 0)
                            : this->SamplerDensityField();
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!input || !output)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  output->Initialize();

  // Distributed (MPI pieces): each rank projects its own points; the per-pixel sums (and
  // z_max, by maximum) are reduced over all ranks, which all hold the whole image.
  vtkExecution e;
  e.Self = this;
  e.Controller = this->Controller && this->Controller->GetNumberOfProcesses() > 1
    ? this->Controller
    : metropolis::DistributedController(outputVector->GetInformationObject(0));
  RankCheckpoint checkpoint(this, e.Controller);

  if (!this->CheckParameters() || !this->GatherInputs(input, source, e) ||
      !this->SetUpPlane(outputVector->GetInformationObject(0), e) ||
      !this->CheckPass(e.Meta, passes) ||
      !this->GatherOccluder(this->GetNumberOfInputConnections(2) > 0
                              ? vtkImageData::GetData(inputVector[2], 0)
                              : nullptr,
        e))
  {
    return 0;
  }
  this->UpdateProgress(0.05);
  e.Threads = metropolis::ResolveThreads(this->NumberOfThreads);
  const bool first = run.FirstExecution();
  if (first && !run.BeginLocal(e, this->RenderingModel, this->UseImageFastPath))
  {
    return 0;
  }
  if (e.Controller && !checkpoint.Pass(false))
  {
    return 0;
  }
  if (first)
  {
    run.BeginShared(e);
  }
  if (run.Colored && e.Points > 0 && !e.Colors)
  {
    vtkErrorMacro("The points of one pass have colours and those of another do not.");
    return 0;
  }
  this->UpdateProgress(0.3);
  if (!e.Controller && this->CheckAbort())
  {
    return 1;
  }

  run.AccumulatePass(e, this->AttenuationA);
  switch (run.FinishPass(e, passes, this->AttenuationA))
  {
    case vtkInternals::Next::Pass:
    case vtkInternals::Next::Sweep:
      continuing = true; // the pipeline executes again with the next pass
      return 1;
    case vtkInternals::Next::Image:
      break;
  }
  const std::uint64_t totalPoints = run.ReduceOverRanks(e);
  if (run.Sums.Outside > 0 && this->ViewHeight <= 0.0) // a window leaves points out by design
  {
    vtkWarningMacro(<< run.Sums.Outside << " of " << totalPoints
                    << " points lie outside the image plane (outside SourceBounds) and "
                       "were not counted.");
  }
  this->WriteImage(e, totalPoints, output);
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
  os << indent << "ViewCenter: " << this->ViewCenter[0] << " " << this->ViewCenter[1] << " "
     << this->ViewCenter[2] << "\n";
  os << indent << "ViewHeight: " << this->ViewHeight << "\n";
  os << indent << "UseSamplerDensityField: " << this->UseSamplerDensityField << "\n";
  os << indent << "Resolution: " << this->Resolution[0] << " " << this->Resolution[1] << "\n";
  os << indent << "UseImageFastPath: " << this->UseImageFastPath << "\n";
  os << indent << "UseColors: " << this->UseColors << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ComputeOpacity: " << this->ComputeOpacity << "\n";
  os << indent << "OpacityUnitDistance: " << this->OpacityUnitDistance << "\n";
}
