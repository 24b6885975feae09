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
 * and composites it with the rest of the view by depth (see "Depth" below). Nothing
 * upstream re-executes: a new camera re-accumulates the points only.
 *
 * Depth: the picture is formed in the view's volumetric pass, after the opaque geometry
 * (slices, isosurfaces, outlines, widgets) is drawn, from the view's depth buffer. A
 * particle behind the opaque surface at its pixel contributes nothing (the accumulator's
 * Occluder): X-ray integrates, and the illuminant models average, only what lies in
 * front, and z_max from the points is taken in front of the surface. The picture is then
 * blended over what is drawn with each pixel's own opacity, the column's emission-
 * absorption opacity 1 - exp(-int rho dl / u) over its visible part (the accumulator's
 * Opacity; u: OpacityUnitDistance, by default the sampled grid's characteristic cell
 * size): a thin cloud lets the geometry behind it show through, a dense one covers it.
 * Translucent geometry is treated as ParaView treats it for volumes: drawn before the
 * picture, which is blended over it without hiding the particles behind it. In
 * perspective the surface's depth is that of the pixel centre's ray, the particles' the
 * picture's parallel projection (see above).
 *
 * Several ranks (pvserver rendering on the server, pvbatch under MPI): the depth buffers
 * are reduced (nearest) and each rank's points are accumulated against it; the pixels'
 * sums are then added over the ranks (the accumulator's reduction), so every rank holds
 * the picture of all the points; each rank blends it where its own geometry is the
 * nearest, and the first rank where the view shows only background, so that IceT's
 * depth compositing keeps the blended pixels.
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

#include <array>  // for PictureKey
#include <string> // for LastZMaxSource

class vtkDataArray;
class vtkProp;
class vtkDataObject;
class vtkImageData;
class vtkMultiProcessController;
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
  /// The accumulator's settings (vtkParticleImageAccumulator): XRAY (0), ILLUMINANT (1),
  /// ATTENUATED_ILLUMINANT (2, default) or EMISSION_ABSORPTION (3: the ray casters'
  /// picture, its colour and alpha blended as they are); a; I_max; the points' colours (RGB) when
  /// they carry them.
  void SetRenderingModel(int model);
  int GetRenderingModel();
  void SetAttenuationA(double a);
  void SetMaximumIntensity(double intensity);
  void SetUseColors(bool use);
  void SetNumberOfThreads(int threads);
  /// Shading from the points' Normals (the accumulator's Shade): the Volume
  /// representation's Shade; the coefficients are the display's Lighting (shared with the
  /// Surface representation's Ambient, Diffuse, Specular and Specular Power).
  void SetShade(bool shade);
  void SetAmbient(double value);
  void SetDiffuse(double value);
  void SetSpecular(double value);
  void SetSpecularPower(double value);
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
  /// The length over which a column of density 1 reaches opacity 1 - 1/e when the picture
  /// is blended over the geometry behind it; 0 (default): the sampled grid's
  /// characteristic cell size (the points' CharacteristicCellSize), else 1.
  void SetOpacityUnitDistance(double distance);
  ///@}

  ///@{
  /// Points used while the view is interacted with (0: all). Default 1,000,000.
  vtkSetClampMacro(InteractivePoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(InteractivePoints, vtkIdType);
  ///@}

  ///@{
  /// Views that refine (EmissionAbsorption): with K > 1 still renders of an unchanged view
  /// each add one more of K equal runs of the points, and the picture is the mean of the
  /// steps' pictures so far: a first picture from N / K points at 1 / K of the cost, the
  /// whole after K renders at the cost of one picture of all of them (each step's work is
  /// kept), with the same exact mean and about the same noise as one picture of all the
  /// points. A new camera, new data or a setting starts again at step 1. Interactive
  /// renders keep using InteractivePoints. The ParaView GUI renders again until the last
  /// step; a script calls Render() K times. Default 1 (off); the other models ignore it.
  vtkSetClampMacro(RefinementSteps, int, 1, 4096);
  vtkGetMacro(RefinementSteps, int);
  /// The steps the last picture holds (0: not refining).
  vtkGetMacro(RefinementStep, int);
  ///@}

  ///@{
  /// Renders so far that accumulated the points (for tests: a render with an unchanged
  /// camera and data reuses the last image), and the points the last one used.
  vtkGetMacro(NumberOfAccumulations, vtkIdType);
  vtkGetMacro(LastPointsUsed, vtkIdType);
  /// Where the last picture's z_max came from (the attenuated model): "Grid (...)" from the
  /// sampler's density field, "Points" from the pixels' points; "" for the other models.
  const char* GetLastZMaxSource() { return this->LastZMaxSource.c_str(); }
  ///@}

  /// The last image formed (the accumulator's output: Intensity, Estimate, ...), or null.
  vtkImageData* GetLastImage();

  /// Forms (or reuses) the picture for this renderer's camera, viewport and depth buffer,
  /// and blends it into the frame being drawn; false when there is nothing to draw.
  /// Called in the view's volumetric pass.
  bool RenderPicture(vtkRenderer* renderer);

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
  /// The picture's premultiplied RGBA bytes from the accumulator's image; false if it has
  /// none.
  bool FillPicture(vtkImageData* image, const int size[2]);
  /// Whether this render is shared by several ranks (IceT): the collectives run then.
  bool DistributedRender() const;

  vtkIdType InteractivePoints = 1000000;
  int RefinementSteps = 1;
  int RefinementStep = 0;
  vtkIdType NumberOfAccumulations = 0;
  vtkIdType LastPointsUsed = 0;
  std::string LastZMaxSource;

private:
  vtkMetropolisImageRepresentation(const vtkMetropolisImageRepresentation&) = delete;
  void operator=(const vtkMetropolisImageRepresentation&) = delete;

  class vtkInternals;
  vtkInternals* Internals;
  struct ViewFrame; ///< what the view shows, for the accumulator
  /// The points this picture is formed from: a refinement step's run of them, the
  /// interactive subset, or all (coloured by ColoredPoints); `used` their number.
  vtkSmartPointer<vtkDataObject> PicturePoints(const ViewFrame& frame,
    vtkDataObject* data,
    bool refining,
    vtkIdType& used);
  /// After the accumulator ran: the picture kept, with what it was formed for and from.
  bool KeepPicture(const ViewFrame& frame, vtkIdType used, bool refining);
  static bool FrameOf(vtkRenderer* renderer, ViewFrame& frame);
  /// Forms the picture (premultiplied RGBA) for the frame, the points and the reduced
  /// depth buffer, or keeps the last one when none of them changed; false: nothing to draw.
  bool UpdatePicture(vtkRenderer* renderer,
    const ViewFrame& frame,
    vtkDataObject* data,
    vtkMultiProcessController* controller);
  /// Under MPI: the first rank's interactive flag for all, and the depth buffer reduced to
  /// the nearest over the ranks (Internals' Depth; LocalDepth is this rank's).
  void ShareFrame(vtkMultiProcessController* controller, ViewFrame& frame);
  /// The accumulator set for the frame: the points, the grid (still renders), the depth
  /// buffer as its Occluder, the opacity, the view's window.
  void SetUpAccumulator(vtkRenderer* renderer, const ViewFrame& frame, vtkDataObject* points);
  /// What a picture is formed for (the camera, the viewport, the data, the grid).
  static std::array<double, 15> PictureKey(const ViewFrame& frame,
    vtkDataObject* data,
    vtkDataObject* grid);
  vtkSmartPointer<vtkDataObject> Points;    ///< the input, as delivered to the view
  vtkSmartPointer<vtkDataObject> Grid;      ///< the sampler's density field, if local
  vtkSmartPointer<vtkDataObject> Delivered; ///< what the view delivered for rendering
  vtkSmartPointer<vtkProp> Actor;
  vtkView* View = nullptr; ///< the render view this is in (not held)
  vtkSmartPointer<vtkParticleImageAccumulator> Accumulator;
  vtkSmartPointer<vtkScalarsToColors> LookupTable;
  /// The points with each one's colour from LookupTable (Colors), and what they were made of.
  vtkSmartPointer<vtkDataObject> Colored;
  vtkMTimeType ColoredFrom[3] = { 0, 0, 0 };
  vtkDataArray* ColoredArray = nullptr; ///< the array the colours were mapped from
  double DataBounds[6];
};

#endif
