#include "vtkMetropolisImageRepresentation.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkActor2D.h>
#include <vtkAlgorithm.h>
#include <vtkAlgorithmOutput.h>
#include <vtkCamera.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataObjectTreeIterator.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkImageMapper.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMapper2D.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPVRenderView.h>
#include <vtkPVView.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarsToColors.h>
#include <vtkUnsignedCharArray.h>
#include <vtkViewport.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace
{
/// Draws the representation's picture over the viewport: asks the representation for the
/// picture of the renderer's camera and hands it to VTK's 2-D image mapper, one image
/// pixel a screen pixel.
class vtkMetropolisPictureMapper : public vtkMapper2D
{
public:
  static vtkMetropolisPictureMapper* New();
  vtkTypeMacro(vtkMetropolisPictureMapper, vtkMapper2D);
  vtkMetropolisImageRepresentation* Owner = nullptr;
  vtkNew<vtkImageMapper> Image;

  void RenderOverlay(vtkViewport* viewport, vtkActor2D* actor) override
  {
    vtkRenderer* renderer = vtkRenderer::SafeDownCast(viewport);
    vtkImageData* picture =
      this->Owner && renderer ? this->Owner->UpdatePicture(renderer) : nullptr;
    if (!picture)
    {
      return;
    }
    this->Image->SetInputData(picture);
    this->Image->SetColorWindow(255.0);
    this->Image->SetColorLevel(127.5);
    this->Image->RenderOverlay(viewport, actor);
  }
  void ReleaseGraphicsResources(vtkWindow* window) override
  {
    this->Image->ReleaseGraphicsResources(window);
  }
};
vtkStandardNewMacro(vtkMetropolisPictureMapper);

/// The first n points of a point set with its point arrays and field data (the sampler's
/// points are in random order: any first n are a random subset).
vtkSmartPointer<vtkPolyData> FirstPoints(vtkPolyData* points, vtkIdType n)
{
  auto subset = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->SetDataType(points->GetPoints()->GetDataType());
  p->SetNumberOfPoints(n);
  p->GetData()->InsertTuples(0, n, 0, points->GetPoints()->GetData());
  subset->SetPoints(p);
  vtkPointData* from = points->GetPointData();
  for (int a = 0; a < from->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = from->GetArray(a);
    if (!array)
    {
      continue;
    }
    vtkSmartPointer<vtkDataArray> part = vtk::TakeSmartPointer(array->NewInstance());
    part->SetName(array->GetName());
    part->SetNumberOfComponents(array->GetNumberOfComponents());
    part->SetNumberOfTuples(n);
    part->InsertTuples(0, n, 0, array);
    subset->GetPointData()->AddArray(part);
  }
  subset->GetFieldData()->ShallowCopy(points->GetFieldData());
  return subset;
}
} // namespace

class vtkMetropolisImageRepresentation::vtkInternals
{
public:
  vtkNew<vtkMetropolisPictureMapper> Mapper;
  vtkNew<vtkImageData> Picture;
  vtkNew<vtkUnsignedCharArray> RGBA; ///< the picture's bytes, kept between frames
  /// What the last picture was formed for: the camera, the viewport, the data, the settings.
  std::array<double, 15> Key{};
  vtkMTimeType SettingsTime = 0;
  bool Valid = false;
  /// The interactive subset and the points it was taken from.
  vtkSmartPointer<vtkPolyData> Subset;
  vtkDataObject* SubsetOf = nullptr;
  vtkMTimeType SubsetTime = 0;
};

vtkStandardNewMacro(vtkMetropolisImageRepresentation);

vtkMetropolisImageRepresentation::vtkMetropolisImageRepresentation()
  : Internals(new vtkInternals)
{
  this->Actor = vtkSmartPointer<vtkActor2D>::New();
  this->Actor->SetMapper(this->Internals->Mapper);
  this->Internals->Mapper->Owner = this;
  this->Accumulator = vtkSmartPointer<vtkParticleImageAccumulator>::New();
  this->Accumulator->SetRenderingModel(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT);
  vtkMath::UninitializeBounds(this->DataBounds);
}

vtkMetropolisImageRepresentation::~vtkMetropolisImageRepresentation()
{
  this->Internals->Mapper->Owner = nullptr;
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
  renderView->GetRenderer()->AddActor2D(this->Actor);
  return this->Superclass::AddToView(view);
}

bool vtkMetropolisImageRepresentation::RemoveFromView(vtkView* view)
{
  vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view);
  if (!renderView)
  {
    return false;
  }
  renderView->GetRenderer()->RemoveActor2D(this->Actor);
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

namespace
{
/// What a render view shows, for the accumulator: the camera's direction and view-up, the
/// window it shows at its focal point (2 x the parallel scale tall; in perspective the
/// window the frustum cuts at the focal point, the paper's model being a parallel
/// projection), the viewport in pixels, and whether the view is being interacted with.
struct ViewFrame
{
  double Direction[3];
  double Up[3];
  double Focal[3];
  double Height = 0.0;
  int Size[2] = { 0, 0 };
  bool Interactive = false;
};

bool FrameOf(vtkRenderer* renderer, ViewFrame& frame)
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
} // namespace

vtkMTimeType vtkMetropolisImageRepresentation::SettingsTime()
{
  return std::max(this->Accumulator->GetMTime(),
    std::max(this->GetMTime(), this->LookupTable ? this->LookupTable->GetMTime() : 0));
}

vtkImageData* vtkMetropolisImageRepresentation::UpdatePicture(vtkRenderer* renderer)
{
  vtkInternals& in = *this->Internals;
  vtkDataObject* data = this->Delivered ? this->Delivered.Get() : this->Points.Get();
  ViewFrame frame;
  if (!data || !FrameOf(renderer, frame))
  {
    return nullptr;
  }
  const vtkIdType total = data->GetNumberOfElements(vtkDataObject::POINT);
  const bool subset = frame.Interactive && this->InteractivePoints > 0 &&
                      total > this->InteractivePoints && vtkPolyData::SafeDownCast(data);
  const std::array<double, 15> key = { frame.Direction[0],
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
    this->Grid ? static_cast<double>(this->Grid->GetMTime()) : 0.0 };
  if (in.Valid && key == in.Key && this->SettingsTime() == in.SettingsTime)
  {
    return in.Picture; // the same camera, viewport, data and settings
  }
  vtkDataObject* points = this->ColoredPoints(data);
  vtkParticleImageAccumulator* accumulator = this->Accumulator;
  accumulator->SetInputData(subset ? this->InteractiveSubset(points) : points);
  // z_max from the grid for still renders only: an oblique view rasterises every support
  // cell, which is too slow to follow a moving camera (interactive renders take z_max
  // from the pixel's points).
  if (this->Grid && !frame.Interactive)
  {
    accumulator->SetInputDataObject(1, this->Grid);
  }
  else
  {
    accumulator->SetInputConnection(1, nullptr);
  }
  accumulator->SetViewDirection(frame.Direction);
  accumulator->SetViewUp(frame.Up);
  accumulator->SetViewCenter(frame.Focal);
  accumulator->SetViewHeight(frame.Height);
  accumulator->SetResolution(frame.Size[0], frame.Size[1]);
  accumulator->Update();
  ++this->NumberOfAccumulations;
  this->LastPointsUsed = subset ? this->InteractivePoints : total;
  in.Key = key;
  in.SettingsTime = this->SettingsTime();
  in.Valid = this->FillPicture(accumulator->GetOutput(), frame.Size);
  return in.Valid ? in.Picture.Get() : nullptr;
}

bool vtkMetropolisImageRepresentation::FillPicture(vtkImageData* image, const int size[2])
{
  // The paper's picture: grey C_p (or the points' colours), empty pixels transparent, in
  // the RGBA array kept from the last frame (no fresh pages for a frame of the same size).
  vtkInternals& in = *this->Internals;
  vtkDataArray* intensity = image->GetPointData()->GetArray("Intensity");
  vtkDataArray* estimate = image->GetPointData()->GetArray("Estimate");
  vtkDataArray* rgb = image->GetPointData()->GetArray("RGB");
  const vtkIdType pixels = static_cast<vtkIdType>(size[0]) * size[1];
  if (!intensity || !estimate || intensity->GetNumberOfTuples() != pixels)
  {
    return false;
  }
  in.Picture->SetDimensions(size[0], size[1], 1);
  in.RGBA->SetNumberOfComponents(4);
  in.RGBA->SetNumberOfTuples(pixels);
  unsigned char* out = in.RGBA->GetPointer(0);
  const double scale = 255.0 / std::max(this->Accumulator->GetMaximumIntensity(), 1e-300);
  for (vtkIdType p = 0; p < pixels; ++p)
  {
    unsigned char* c = out + 4 * p;
    if (!(estimate->GetComponent(p, 0) > 0.0))
    {
      c[0] = c[1] = c[2] = c[3] = 0;
      continue;
    }
    if (rgb)
    {
      for (int k = 0; k < 3; ++k)
      {
        c[k] = static_cast<unsigned char>(std::min(255.0, std::max(0.0, rgb->GetComponent(p, k))));
      }
    }
    else
    {
      const double v = std::min(255.0, std::max(0.0, intensity->GetComponent(p, 0) * scale));
      c[0] = c[1] = c[2] = static_cast<unsigned char>(std::lround(v));
    }
    c[3] = 255;
  }
  in.RGBA->Modified();
  in.Picture->GetPointData()->SetScalars(in.RGBA);
  in.Picture->Modified();
  return true;
}

void vtkMetropolisImageRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "InteractivePoints: " << this->InteractivePoints << "\n";
  os << indent << "NumberOfAccumulations: " << this->NumberOfAccumulations << "\n";
}
