/**
 * @class vtkMetropolisImageRepresentation
 * @brief The particle image of a Metropolis point cloud, drawn for the render view's camera.
 *
 * The representation "Metropolis Image" of a Metropolis Point Sampler's points in a
 * ParaView render view (listed in the Representation menu beside Points and Point
 * Gaussian, and the sampler's default there). On every render it forms the paper's
 * image (vtkParticleImageAccumulator: X-ray, illuminant or attenuated illuminant) from the
 * points already sampled, for the view's own camera: its direction and view-up, the
 * viewport's size in pixels, one image pixel a screen pixel, and the window the view
 * shows (2 x the parallel scale tall around the focal point; in perspective the window
 * the frustum cuts at the focal point, the paper's model being a parallel projection),
 * and draws it over the view, empty pixels transparent. Nothing upstream re-executes: a
 * new camera re-accumulates the points only.
 *
 * While the view is being interacted with, at most InteractivePoints of the points (the
 * first ones, which are a random subset: the sampler's output is in random order) form
 * the image; the still render that follows uses them all.
 *
 * z_max (attenuated model): in still renders, from the sampler's density field (its
 * second output) when the sampler runs in the same process (the built-in server, or a
 * render server that is the data server); in interactive renders, or without the grid,
 * from the points of each pixel, as the accumulator does without a Source
 * (Docs/Accumulator.md, "z_max").
 */
#ifndef vtkMetropolisImageRepresentation_h
#define vtkMetropolisImageRepresentation_h

#include "MetropolisSamplingRepresentationsModule.h"
#include "vtkPVDataRepresentation.h"
#include "vtkSmartPointer.h" // for the cached data

class vtkActor2D;
class vtkDataArray;
class vtkDataObject;
class vtkImageData;
class vtkParticleImageAccumulator;
class vtkRenderer;
class vtkScalarsToColors;

class METROPOLISSAMPLINGREPRESENTATIONS_EXPORT vtkMetropolisImageRepresentation
  : public vtkPVDataRepresentation
{
public:
  static vtkMetropolisImageRepresentation* New();
  vtkTypeMacro(vtkMetropolisImageRepresentation, vtkPVDataRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type,
    vtkInformation* inInfo,
    vtkInformation* outInfo) override;
  void SetVisibility(bool visible) override;

  ///@{
  /// The accumulator's settings (vtkParticleImageAccumulator): XRAY (0), ILLUMINANT (1)
  /// or ATTENUATED_ILLUMINANT (2, default); a; I_max; the points' colours (RGB) when they
  /// carry them.
  void SetRenderingModel(int model);
  int GetRenderingModel();
  void SetAttenuationA(double a);
  void SetMaximumIntensity(double intensity);
  void SetUseColors(bool use);
  void SetNumberOfThreads(int threads);
  ///@}

  ///@{
  /// The display's colour map and the point array it colours by (ParaView's LookupTable
  /// and ColorArrayName). With both, each point takes the colour of its value of that
  /// array, and the illuminant models draw the mean colour of each pixel's points (the
  /// paper's colour extension): the legend of that array describes the particles' colours
  /// (X-ray stays grey). Without (Solid Color): the paper's grey picture.
  void SetLookupTable(vtkScalarsToColors* table);
  ///@}

  ///@{
  /// Points used while the view is interacted with (0: all). Default 1,000,000.
  vtkSetClampMacro(InteractivePoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(InteractivePoints, vtkIdType);
  ///@}

  ///@{
  /// Renders so far that accumulated the points (for tests: a render with an unchanged
  /// camera and data reuses the last image), and the points the last one used.
  vtkGetMacro(NumberOfAccumulations, vtkIdType);
  vtkGetMacro(LastPointsUsed, vtkIdType);
  ///@}

  /// The last image formed (the accumulator's output: Intensity, Estimate, ...), or null.
  vtkImageData* GetLastImage();

  /// Forms (or reuses) the picture for this renderer's camera and viewport: RGBA bytes,
  /// one pixel a screen pixel; null when there is nothing to draw. Called while rendering.
  vtkImageData* UpdatePicture(vtkRenderer* renderer);

protected:
  vtkMetropolisImageRepresentation();
  ~vtkMetropolisImageRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;
  /// The points to accumulate: with Colors from LookupTable for the colouring array, or
  /// without any Colors (Solid Color), kept while nothing they are made of changes.
  vtkDataObject* ColoredPoints(vtkDataObject* data);
  /// The first InteractivePoints of the points, kept while they do not change.
  vtkDataObject* InteractiveSubset(vtkDataObject* points);
  /// The accumulator's, this one's and the colour map's latest modification.
  vtkMTimeType SettingsTime();
  /// The picture's RGBA bytes from the accumulator's image; false if it has none.
  bool FillPicture(vtkImageData* image, const int size[2]);

  vtkIdType InteractivePoints = 1000000;
  vtkIdType NumberOfAccumulations = 0;
  vtkIdType LastPointsUsed = 0;

private:
  vtkMetropolisImageRepresentation(const vtkMetropolisImageRepresentation&) = delete;
  void operator=(const vtkMetropolisImageRepresentation&) = delete;

  class vtkInternals;
  vtkInternals* Internals;
  vtkSmartPointer<vtkDataObject> Points;    ///< the input, as delivered to the view
  vtkSmartPointer<vtkDataObject> Grid;      ///< the sampler's density field, if local
  vtkSmartPointer<vtkDataObject> Delivered; ///< what the view delivered for rendering
  vtkSmartPointer<vtkActor2D> Actor;
  vtkSmartPointer<vtkParticleImageAccumulator> Accumulator;
  vtkSmartPointer<vtkScalarsToColors> LookupTable;
  /// The points with each one's colour from LookupTable (Colors), and what they were made of.
  vtkSmartPointer<vtkDataObject> Colored;
  vtkMTimeType ColoredFrom[3] = { 0, 0, 0 };
  vtkDataArray* ColoredArray = nullptr; ///< the array the colours were mapped from
  double DataBounds[6];
};

#endif
