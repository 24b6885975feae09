#include "vtkMetropolisImageRepresentation.h"

#include "MetropolisPictureCompositing.h"
#include "MetropolisPictureRefinement.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkAbstractArray.h>
#include <vtkAlgorithm.h>
#include <vtkAlgorithmOutput.h>
#include <vtkCamera.h>
#include <vtkCommunicator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataObjectTreeIterator.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMath.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPVRenderView.h>
#include <vtkPVView.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProcessModule.h>
#include <vtkProp.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarsToColors.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVariant.h>
#include <vtkViewport.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace
{
/// The representation's picture in the render view: drawn in the volumetric pass, after
/// the opaque geometry, so that the depth buffer holds what lies in front of the cloud.
/// No bounds (the representation gives the view its bounds), nothing to draw elsewhere.
class vtkMetropolisPictureProp : public vtkProp
{
public:
  static vtkMetropolisPictureProp* New();
  vtkTypeMacro(vtkMetropolisPictureProp, vtkProp);
  vtkMetropolisImageRepresentation* Owner = nullptr;

  int RenderVolumetricGeometry(vtkViewport* viewport) override
  {
    vtkRenderer* renderer = vtkRenderer::SafeDownCast(viewport);
    // Not in hardware selection passes: the picture has no cells to pick.
    if (!this->Owner || !renderer || renderer->GetSelector())
    {
      return 0;
    }
    return this->Owner->RenderPicture(renderer) ? 1 : 0;
  }
  vtkTypeBool HasTranslucentPolygonalGeometry() override { return 0; }
};
vtkStandardNewMacro(vtkMetropolisPictureProp);

/// The first n points of a point set with its point arrays and field data (the sampler's
/// points are in random order: any first n are a random subset).
/// EmissionAbsorption's picture, premultiplied already: its colour C and alpha as bytes
/// (rounded half up, as the tests expect).
void EmittedBytes(const double* color, const double* alpha, vtkIdType pixels, unsigned char* out)
{
  for (vtkIdType p = 0; p < pixels; ++p)
  {
    unsigned char* o = out + 4 * p;
    for (int k = 0; k < 3; ++k)
    {
      o[k] =
        static_cast<unsigned char>(std::min(1.0, std::max(0.0, color[3 * p + k])) * 255.0 + 0.5);
    }
    o[3] = static_cast<unsigned char>(std::min(1.0, std::max(0.0, alpha[p])) * 255.0 + 0.5);
  }
}

vtkSmartPointer<vtkPolyData> FirstPoints(vtkPolyData* points, vtkIdType n)
{
  return metropolis::picture::PointRange(points, 0, n);
}
} // namespace

class vtkMetropolisImageRepresentation::vtkInternals
{
public:
  vtkNew<vtkMetropolisPictureProp> Prop;
  vtkNew<vtkImageData> Picture;
  vtkNew<vtkUnsignedCharArray> RGBA; ///< the picture's bytes, kept between frames
  /// The view's depth buffer for the frame (reduced over ranks), the one the last picture
  /// was formed with, and the same as the accumulator's Occluder (depth z per pixel).
  std::vector<float> Depth;
  std::vector<float> PictureDepth;
  vtkNew<vtkImageData> Occluder;
  vtkNew<vtkDoubleArray> OccluderDepth;
  /// This rank's own depth buffer and what it draws (distributed renders).
  std::vector<float> LocalDepth;
  std::vector<unsigned char> Blended;
  bool WarnedDepth = false;
  /// What the last picture was formed for: the camera, the viewport, the data, the settings.
  std::array<double, 15> Key{};
  vtkMTimeType SettingsTime = 0;
  bool Valid = false;
  /// Refinement (EmissionAbsorption, RefinementSteps > 1): the steps the picture holds, and
  /// their pictures' running mean (premultiplied colour, alpha).
  metropolis::picture::StepMean Steps;
  /// The interactive subset and the points it was taken from.
  vtkSmartPointer<vtkPolyData> Subset;
  vtkDataObject* SubsetOf = nullptr;
  vtkMTimeType SubsetTime = 0;
};

vtkStandardNewMacro(vtkMetropolisImageRepresentation);

vtkMetropolisImageRepresentation::vtkMetropolisImageRepresentation()
  : Internals(new vtkInternals)
{
  this->Actor = this->Internals->Prop.Get();
  this->Internals->Prop->Owner = this;
  this->Accumulator = vtkSmartPointer<vtkParticleImageAccumulator>::New();
  this->Accumulator->SetRenderingModel(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT);
  vtkMath::UninitializeBounds(this->DataBounds);
}

vtkMetropolisImageRepresentation::~vtkMetropolisImageRepresentation()
{
  this->Internals->Prop->Owner = nullptr;
  delete this->Internals;
}

void vtkMetropolisImageRepresentation::SetRenderingModel(int model)
{
  this->Accumulator->SetRenderingModel(model);
  this->Modified();
}
int vtkMetropolisImageRepresentation::GetRenderingModel()
{
  return this->Accumulator->GetRenderingModel();
}
void vtkMetropolisImageRepresentation::SetAttenuationA(double a)
{
  this->Accumulator->SetAttenuationA(a);
}
void vtkMetropolisImageRepresentation::SetMaximumIntensity(double intensity)
{
  this->Accumulator->SetMaximumIntensity(intensity);
}
void vtkMetropolisImageRepresentation::SetUseColors(bool use)
{
  this->Accumulator->SetUseColors(use);
}
void vtkMetropolisImageRepresentation::SetNumberOfThreads(int threads)
{
  this->Accumulator->SetNumberOfThreads(threads);
}
void vtkMetropolisImageRepresentation::SetShade(bool shade)
{
  this->Accumulator->SetShade(shade);
}
void vtkMetropolisImageRepresentation::SetAmbient(double value)
{
  this->Accumulator->SetAmbient(value);
}
void vtkMetropolisImageRepresentation::SetDiffuse(double value)
{
  this->Accumulator->SetDiffuse(value);
}
void vtkMetropolisImageRepresentation::SetSpecular(double value)
{
  this->Accumulator->SetSpecular(value);
}
void vtkMetropolisImageRepresentation::SetSpecularPower(double value)
{
  this->Accumulator->SetSpecularPower(value);
}

void vtkMetropolisImageRepresentation::SetLookupTable(vtkScalarsToColors* table)
{
  if (this->LookupTable != table)
  {
    this->LookupTable = table;
    this->Modified();
  }
}

void vtkMetropolisImageRepresentation::SetVisibility(bool visible)
{
  this->Superclass::SetVisibility(visible);
  this->Actor->SetVisibility(visible ? 1 : 0);
}

int vtkMetropolisImageRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkMetropolisImageRepresentation::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  this->Points = nullptr;
  this->Grid = nullptr;
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
    if (input)
    {
      this->Points = vtk::TakeSmartPointer(input->NewInstance());
      this->Points->ShallowCopy(input);
      // The sampler's density field, where the sampler runs in this process: z_max from
      // the grid.
      if (vtkDataObject* grid =
            vtkMetropolisPointSampler::DensityFieldOf(this->GetInputConnection(0, 0)))
      {
        this->Grid = vtk::TakeSmartPointer(grid->NewInstance());
        this->Grid->ShallowCopy(grid);
      }
      // The view's bounds: the sampled grid's (SourceBounds), else the points'.
      vtkDataArray* bounds =
        input->GetFieldData() ? input->GetFieldData()->GetArray("SourceBounds") : nullptr;
      if (bounds && bounds->GetNumberOfValues() == 6)
      {
        for (int k = 0; k < 6; ++k)
        {
          this->DataBounds[k] = bounds->GetComponent(0, k);
        }
      }
      else if (auto* set = vtkDataSet::SafeDownCast(input))
      {
        set->GetBounds(this->DataBounds);
      }
    }
  }
  if (!this->Points)
  {
    // A process without the input (the client, a separate render server) still needs a
    // data object of the delivered type: vtkPVDataDeliveryManager::Deliver skips a
    // representation whose piece is null, and the data server's vtkMPIMoveData would then
    // send the points to a client that never receives them (it aborts on the wrong tag).
    // The sampler's points are a vtkPolyData, the type vtkMPIMoveData delivers.
    this->Points = vtkSmartPointer<vtkPolyData>::New();
  }
  this->Internals->Valid = false;
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

int vtkMetropolisImageRepresentation::ProcessViewRequest(vtkInformationRequestKey* request_type,
  vtkInformation* inInfo,
  vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    // The picture's sums and depths are reduced over the ranks while rendering: every rank
    // must render, also one whose piece is empty (no IceT empty-image shortcut).
    outInfo->Set(vtkPVRenderView::RENDER_EMPTY_IMAGES(), 1);
    vtkPVView::SetPiece(inInfo, this, this->Points);
    if (vtkMath::AreBoundsInitialized(this->DataBounds))
    {
      vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds);
    }
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    vtkDataObject* delivered = vtkPVView::GetDeliveredPiece(inInfo, this);
    if (delivered != this->Delivered.Get())
    {
      this->Delivered = delivered;
      this->Internals->Valid = false;
    }
  }
  return 1;
}

bool vtkMetropolisImageRepresentation::AddToView(vtkView* view)
{
  vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
  {
    return false;
  }
  renderView->GetRenderer()->AddViewProp(this->Actor);
  this->View = view;
  return this->Superclass::AddToView(view);
}

bool vtkMetropolisImageRepresentation::RemoveFromView(vtkView* view)
{
  vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
  {
    return false;
  }
  renderView->GetRenderer()->RemoveViewProp(this->Actor);
  this->View = nullptr;
  return this->Superclass::RemoveFromView(view);
}

vtkImageData* vtkMetropolisImageRepresentation::GetLastImage()
{
  return this->Internals->Valid ? this->Accumulator->GetOutput() : nullptr;
}

vtkDataObject* vtkMetropolisImageRepresentation::ColoredPoints(vtkDataObject* data)
{
  vtkPolyData* points = vtkPolyData::SafeDownCast(data);
  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* name = info && info->Has(vtkDataObject::FIELD_NAME())
                       ? info->Get(vtkDataObject::FIELD_NAME())
                       : nullptr;
  // Coloured by Colors: the sampler's own colours as they are.
  const bool own = name && std::string(name) == "Colors";
  vtkDataArray* array =
    points && name && !own && this->LookupTable ? points->GetPointData()->GetArray(name) : nullptr;
  if (!points || own || (!array && !points->GetPointData()->GetArray("Colors")))
  {
    return data;
  }
  // With an array: each point's colour from the colour map. Without (Solid Color): no
  // colours, the grey picture (the sampler's belong to its ColorTransferFunction).
  const vtkMTimeType from[3] = {
    data->GetMTime(), array ? this->LookupTable->GetMTime() : 0, array ? array->GetMTime() : 0
  };
  if (this->Colored && array == this->ColoredArray && std::equal(from, from + 3, this->ColoredFrom))
  {
    return this->Colored;
  }
  auto colored = vtkSmartPointer<vtkPolyData>::New();
  colored->ShallowCopy(points);
  if (array)
  {
    vtkSmartPointer<vtkUnsignedCharArray> colors =
      vtk::TakeSmartPointer(this->LookupTable->MapScalars(array, VTK_COLOR_MODE_MAP_SCALARS, -1));
    colors->SetName("Colors");
    colored->GetPointData()->AddArray(colors);
  }
  else
  {
    colored->GetPointData()->RemoveArray("Colors");
  }
  this->Colored = colored;
  this->ColoredArray = array;
  std::copy(from, from + 3, this->ColoredFrom);
  return this->Colored;
}

vtkDataObject* vtkMetropolisImageRepresentation::InteractiveSubset(vtkDataObject* points)
{
  // The first InteractivePoints points (a random subset), kept between the frames of one
  // interaction instead of copied again each frame.
  vtkInternals& in = *this->Internals;
  auto* polyData = vtkPolyData::SafeDownCast(points);
  if (!polyData)
  {
    return points;
  }
  if (in.Subset && in.SubsetOf == points && in.SubsetTime == points->GetMTime() &&
      in.Subset->GetNumberOfPoints() == this->InteractivePoints)
  {
    return in.Subset;
  }
  in.Subset = FirstPoints(polyData, this->InteractivePoints);
  in.SubsetOf = points;
  in.SubsetTime = points->GetMTime();
  return in.Subset;
}

/// What a render view shows, for the accumulator: the camera's direction and view-up, the
/// window it shows at its focal point (2 x the parallel scale tall; in perspective the
/// window the frustum cuts at the focal point, the paper's model being a parallel
/// projection), the viewport in pixels, and whether the view is being interacted with.
struct vtkMetropolisImageRepresentation::ViewFrame
{
  double Direction[3];
  double Up[3];
  double Focal[3];
  double Height = 0.0;
  int Size[2] = { 0, 0 };
  bool Interactive = false;
};

bool vtkMetropolisImageRepresentation::FrameOf(vtkRenderer* renderer, ViewFrame& frame)
{
  vtkCamera* camera = renderer->GetActiveCamera();
  const int* size = renderer->GetSize();
  if (!camera || size[0] < 1 || size[1] < 1)
  {
    return false;
  }
  double position[3];
  camera->GetPosition(position);
  camera->GetFocalPoint(frame.Focal);
  camera->GetViewUp(frame.Up);
  for (int k = 0; k < 3; ++k)
  {
    frame.Direction[k] = frame.Focal[k] - position[k];
  }
  const double distance = vtkMath::Normalize(frame.Direction);
  if (!(distance > 0.0))
  {
    return false;
  }
  frame.Height =
    camera->GetParallelProjection()
      ? 2.0 * camera->GetParallelScale()
      : 2.0 * distance * std::tan(vtkMath::RadiansFromDegrees(camera->GetViewAngle()) / 2.0);
  frame.Size[0] = size[0];
  frame.Size[1] = size[1];
  frame.Interactive =
    renderer->GetRenderWindow() && renderer->GetRenderWindow()->GetDesiredUpdateRate() > 1.0;
  return true;
}

vtkMTimeType vtkMetropolisImageRepresentation::SettingsTime()
{
  return std::max(this->Accumulator->GetMTime(),
    std::max(this->GetMTime(), this->LookupTable ? this->LookupTable->GetMTime() : 0));
}

bool vtkMetropolisImageRepresentation::DistributedRender() const
{
  // Server ranks (pvserver, pvbatch) render together only when the view composites their
  // images (remote rendering): then every one of them draws each frame.
  auto* view = vtkPVRenderView::SafeDownCast(this->View);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const auto type = vtkProcessModule::GetProcessType();
  const bool server = type == vtkProcessModule::PROCESS_SERVER ||
                      type == vtkProcessModule::PROCESS_BATCH ||
                      type == vtkProcessModule::PROCESS_RENDER_SERVER;
  if (!view || !server || !controller || controller->GetNumberOfProcesses() < 2)
  {
    return false;
  }
  // Only when the view composites this frame over the ranks: a frame rendered by one
  // process alone (the data delivered to it) has no partner for the collectives. The
  // view's own choice for this render, made alike on every rank (not this rank's window's
  // update rate, which the compositor's ranks may keep from an earlier render).
  return view->GetUsedLODForLastRender() ? view->GetUseDistributedRenderingForLODRender()
                                         : view->GetUseDistributedRenderingForRender();
}

bool vtkMetropolisImageRepresentation::RenderPicture(vtkRenderer* renderer)
{
  namespace picture = metropolis::picture;
  vtkInternals& in = *this->Internals;
  picture::Viewport view;
  view.Window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  const bool distributed = this->DistributedRender();
  vtkDataObject* data = this->Delivered ? this->Delivered.Get() : this->Points.Get();
  ViewFrame frame;
  // Under MPI every rank reaches the collectives below, whatever it holds (the frame is
  // the same on all: one camera, one window size).
  const bool empty = !data || data->GetNumberOfElements(vtkDataObject::POINT) == 0;
  if (!view.Window || !FrameOf(renderer, frame) || (empty && !distributed))
  {
    return false; // e.g. the client while the server renders: nothing delivered here
  }
  renderer->GetTiledSizeAndOrigin(&view.Size[0], &view.Size[1], &view.Origin[0], &view.Origin[1]);
  if (view.Size[0] != frame.Size[0] || view.Size[1] != frame.Size[1])
  {
    return false;
  }
  if (!picture::ReadDepth(view, in.LocalDepth) && !in.WarnedDepth)
  {
    in.WarnedDepth = true;
    vtkWarningMacro("The view's depth buffer cannot be read (multisampling?): the Metropolis "
                    "Image is drawn without hiding the particles behind other objects.");
  }
  vtkMultiProcessController* controller =
    distributed ? vtkMultiProcessController::GetGlobalController() : nullptr;
  this->ShareFrame(controller, frame);
  if (!this->UpdatePicture(renderer, frame, data, controller))
  {
    return false;
  }
  unsigned char* rgba = in.RGBA->GetPointer(0);
  if (!controller)
  {
    picture::BlendPicture(view, rgba);
    return true;
  }
  picture::RankDepths depths;
  depths.Local = &in.LocalDepth;
  depths.Global = &in.Depth;
  depths.Blended = &in.Blended;
  depths.First = controller->GetLocalProcessId() == 0;
  picture::BlendOverRanks(view, depths, rgba);
  return true;
}

void vtkMetropolisImageRepresentation::ShareFrame(vtkMultiProcessController* controller,
  ViewFrame& frame)
{
  vtkInternals& in = *this->Internals;
  if (!controller)
  {
    in.Depth = in.LocalDepth;
    return;
  }
  // Interactive or still as the first rank says: the others' render windows are driven by
  // the compositor and may keep the rate of an earlier render (a picture formed from the
  // grid on one rank and from the points on another would be neither). The depth in
  // front: the nearest over the ranks.
  int interactive = frame.Interactive ? 1 : 0;
  controller->Broadcast(&interactive, 1, 0);
  frame.Interactive = interactive != 0;
  in.Depth.resize(in.LocalDepth.size());
  controller->AllReduce(in.LocalDepth.data(),
    in.Depth.data(),
    static_cast<vtkIdType>(in.LocalDepth.size()),
    vtkCommunicator::MIN_OP);
}

std::array<double, 15> vtkMetropolisImageRepresentation::PictureKey(const ViewFrame& frame,
  vtkDataObject* data,
  vtkDataObject* grid)
{
  // What the picture is formed for: the camera, the viewport, the data, the grid.
  return { frame.Direction[0],
    frame.Direction[1],
    frame.Direction[2],
    frame.Up[0],
    frame.Up[1],
    frame.Up[2],
    frame.Focal[0],
    frame.Focal[1],
    frame.Focal[2],
    frame.Height,
    static_cast<double>(frame.Size[0]),
    static_cast<double>(frame.Size[1]),
    frame.Interactive ? 1.0 : 0.0,
    static_cast<double>(data->GetMTime()),
    grid ? static_cast<double>(grid->GetMTime()) : 0.0 };
}

bool vtkMetropolisImageRepresentation::UpdatePicture(vtkRenderer* renderer,
  const ViewFrame& frame,
  vtkDataObject* data,
  vtkMultiProcessController* controller)
{
  vtkInternals& in = *this->Internals;
  vtkNew<vtkPolyData> nothing; // a rank without points still takes part
  if (!data)
  {
    data = nothing;
  }
  const vtkIdType total = data->GetNumberOfElements(vtkDataObject::POINT);
  if (!controller && total == 0)
  {
    return false;
  }
  const std::array<double, 15> key = PictureKey(frame, data, this->Grid);
  // The same camera, viewport, data, settings and geometry in front: the same picture.
  int changed = in.Valid && key == in.Key && this->SettingsTime() == in.SettingsTime &&
                    in.Depth == in.PictureDepth
                  ? 0
                  : 1;
  if (controller)
  {
    // The ranks' keys differ (modification times are per process): all form the picture
    // again if any must, since forming it is collective.
    int any = 0;
    controller->AllReduce(&changed, &any, 1, vtkCommunicator::MAX_OP);
    changed = any;
  }
  // Refinement: the same picture with fewer steps in it than asked for takes the next step
  // (the ranks take their steps together: every rank renders every frame).
  const int steps = this->RefinementSteps;
  const bool refining =
    steps > 1 && !frame.Interactive && vtkPolyData::SafeDownCast(data) &&
    this->Accumulator->GetRenderingModel() == vtkParticleImageAccumulator::EMISSION_ABSORPTION;
  if (!changed && !(refining && in.Steps.Steps < steps))
  {
    return true;
  }
  if (changed)
  {
    in.Steps.Reset();
  }
  vtkIdType used = total;
  vtkSmartPointer<vtkDataObject> points = this->PicturePoints(frame, data, refining, used);
  this->SetUpAccumulator(renderer, frame, points);
  // Each rank its points; with a controller the accumulator adds the sums over the ranks.
  // Then every rank must execute it (its reductions are collective), also one whose own
  // inputs did not change since the last picture: the decision above is the ranks'.
  vtkParticleImageAccumulator* accumulator = this->Accumulator;
  accumulator->SetController(controller);
  if (controller || refining)
  {
    accumulator->Modified();
  }
  accumulator->Update();
  in.Key = key;
  return this->KeepPicture(frame, used, refining);
}

bool vtkMetropolisImageRepresentation::KeepPicture(const ViewFrame& frame,
  vtkIdType used,
  bool refining)
{
  // What the picture was formed for and from, and the picture itself (a refinement step's
  // joins the mean of the steps so far).
  vtkInternals& in = *this->Internals;
  vtkImageData* image = this->Accumulator->GetOutput();
  ++this->NumberOfAccumulations;
  this->LastPointsUsed = used;
  in.SettingsTime = this->SettingsTime();
  in.PictureDepth = in.Depth;
  vtkAbstractArray* zmaxFrom = image->GetFieldData()->GetAbstractArray("ZMaxSource");
  this->LastZMaxSource = zmaxFrom ? zmaxFrom->GetVariantValue(0).ToString() : std::string();
  if (refining)
  {
    in.Steps.Add(image);
  }
  else
  {
    in.Steps.Reset();
  }
  this->RefinementStep = in.Steps.Steps;
  in.Valid = this->FillPicture(image, frame.Size);
  return in.Valid;
}

vtkSmartPointer<vtkDataObject> vtkMetropolisImageRepresentation::PicturePoints(
  const ViewFrame& frame,
  vtkDataObject* data,
  bool refining,
  vtkIdType& used)
{
  vtkInternals& in = *this->Internals;
  const vtkIdType total = data->GetNumberOfElements(vtkDataObject::POINT);
  vtkSmartPointer<vtkDataObject> points = this->ColoredPoints(data);
  if (refining)
  {
    // Step k of K: the k-th of K equal runs of the points (a random subset each: the
    // sampler's output is in random order).
    const int steps = this->RefinementSteps;
    const vtkIdType begin = total * in.Steps.Steps / steps;
    const vtkIdType end = total * (in.Steps.Steps + 1) / steps;
    used = end - begin;
    return metropolis::picture::PointRange(vtkPolyData::SafeDownCast(points), begin, end);
  }
  if (frame.Interactive && this->InteractivePoints > 0 && total > this->InteractivePoints &&
      vtkPolyData::SafeDownCast(data))
  {
    used = this->InteractivePoints;
    return this->InteractiveSubset(points);
  }
  used = total;
  return points;
}

void vtkMetropolisImageRepresentation::SetUpAccumulator(vtkRenderer* renderer,
  const ViewFrame& frame,
  vtkDataObject* points)
{
  vtkInternals& in = *this->Internals;
  vtkParticleImageAccumulator* accumulator = this->Accumulator;
  accumulator->SetInputData(points);
  // z_max from the grid for still renders only: an oblique view rasterises the support's
  // front cells, too slow to follow a moving camera (interactive renders take z_max from
  // the pixel's points).
  if (this->Grid && !frame.Interactive)
  {
    accumulator->SetInputDataObject(1, this->Grid);
  }
  else
  {
    accumulator->SetInputConnection(1, nullptr);
  }
  // The geometry in front: the depth buffer as the accumulator's depths, where any.
  if (std::any_of(in.Depth.begin(), in.Depth.end(), [](float d) { return d < 1.0f; }))
  {
    in.OccluderDepth->SetNumberOfTuples(static_cast<vtkIdType>(in.Depth.size()));
    metropolis::picture::OccluderFrom(
      renderer, frame.Direction, frame.Size, in.Depth, in.OccluderDepth->GetPointer(0));
    in.OccluderDepth->Modified();
    in.Occluder->SetDimensions(frame.Size[0], frame.Size[1], 1);
    in.Occluder->GetPointData()->SetScalars(in.OccluderDepth);
    in.Occluder->Modified();
    accumulator->SetOccluderData(in.Occluder);
  }
  else
  {
    accumulator->SetOccluderData(nullptr);
  }
  accumulator->SetComputeOpacity(true);
  accumulator->SetSumArrays(false); // the picture's arrays only (FillPicture, refinement)
  accumulator->SetViewDirection(frame.Direction);
  accumulator->SetViewUp(frame.Up);
  accumulator->SetViewCenter(frame.Focal);
  accumulator->SetViewHeight(frame.Height);
  accumulator->SetResolution(frame.Size[0], frame.Size[1]);
}

bool vtkMetropolisImageRepresentation::FillPicture(vtkImageData* image, const int size[2])
{
  // The paper's picture: grey C_p (or the points' colours) with the pixel's opacity,
  // premultiplied, empty pixels transparent, in the RGBA array kept from the last frame
  // (no fresh pages for a frame of the same size).
  vtkInternals& in = *this->Internals;
  auto* intensity = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("Intensity"));
  auto* estimate = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("Estimate"));
  auto* opacity = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("Opacity"));
  auto* rgb = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetArray("RGB"));
  const vtkIdType pixels = static_cast<vtkIdType>(size[0]) * size[1];
  if (!intensity || !estimate || !opacity || intensity->GetNumberOfTuples() != pixels)
  {
    return false;
  }
  in.Picture->SetDimensions(size[0], size[1], 1);
  in.RGBA->SetNumberOfComponents(4);
  in.RGBA->SetNumberOfTuples(pixels);
  unsigned char* out = in.RGBA->GetPointer(0);
  const double* c = intensity->GetPointer(0);
  const double* e = estimate->GetPointer(0);
  const double* alpha = opacity->GetPointer(0);
  const unsigned char* colour = rgb ? rgb->GetPointer(0) : nullptr;
  const double scale = 255.0 / std::max(this->Accumulator->GetMaximumIntensity(), 1e-300);
  auto* emitted =
    this->Accumulator->GetRenderingModel() == vtkParticleImageAccumulator::EMISSION_ABSORPTION
      ? vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray("ColorEstimate"))
      : nullptr;
  if (emitted)
  {
    EmittedBytes(emitted->GetPointer(0), alpha, pixels, out);
  }
  for (vtkIdType p = 0; p < pixels && !emitted; ++p)
  {
    unsigned char* o = out + 4 * p;
    const double a = alpha[p];
    if (!(e[p] > 0.0) || !(a > 0.0))
    {
      o[0] = o[1] = o[2] = o[3] = 0;
      continue;
    }
    // Rounded half up (all values >= 0: floor(x + 1/2), as the tests expect).
    for (int k = 0; k < 3; ++k)
    {
      const double v = colour ? colour[3 * p + k] : std::min(255.0, std::max(0.0, c[p] * scale));
      o[k] = static_cast<unsigned char>(v * a + 0.5);
    }
    o[3] = static_cast<unsigned char>(255.0 * a + 0.5);
  }
  in.RGBA->Modified();
  in.Picture->GetPointData()->SetScalars(in.RGBA);
  in.Picture->Modified();
  return true;
}

void vtkMetropolisImageRepresentation::SetOpacityUnitDistance(double distance)
{
  this->Accumulator->SetOpacityUnitDistance(distance);
}

void vtkMetropolisImageRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "InteractivePoints: " << this->InteractivePoints << "\n";
  os << indent << "RefinementSteps: " << this->RefinementSteps << "\n";
  os << indent << "NumberOfAccumulations: " << this->NumberOfAccumulations << "\n";
}
