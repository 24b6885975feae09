/**
 * @class   vtkParticleImageAccumulator
 * @brief   project a point cloud into an image under the paper's rendering models
 *
 * vtkParticleImageAccumulator forms the images of section 2.3 of Tanaka et al.
 * (EUROSIM 2007) from points distributed as a density rho (the output of
 * vtkMetropolisPointSampler, or any point set with a point array "Density"):
 *
 * - XRAY (eq. 4): C_p = N_p I_max / N_max. Estimate: the column integral of
 *   rho per unit pixel area, (N_p / N) TotalMass / pixel area.
 * - ILLUMINANT (eq. 5): c_p = sum rho_j / N_p, which tends to
 *   int rho^2 dl / int rho dl over the pixel's column.
 * - ATTENUATED_ILLUMINANT (eqs. 6-7): c_p = sum w rho / sum w with
 *   w = a / ((z_max - z)^2 + a); z_max is the depth of the front face of the
 *   region where rho > 0 on the line through the pixel's centre.
 * - EMISSION_ABSORPTION: the integral a volume ray caster computes, with rho the
 *   extinction coefficient sigma per world unit (the sampler's TransferFunctionMode
 *   OPACITY makes it the extinction the Color Map Editor's opacity gives): per pixel
 *   C = int c sigma T dl and Alpha = 1 - T(back), T the transmittance in front, c the
 *   points' colours ("Colors"; white without them). The pixel's points, in depth order,
 *   each absorb Delta = M / (N A) (M TotalMass, N the points, A the pixel's area: the
 *   optical depth a point stands for) and emit their colour with it, front to back. For
 *   independent draws the mean is exact up to tau^2 / (2 N) (tau the column's optical
 *   depth) and the standard deviation about T sqrt(tau Delta); Delta > 1 (fewer points
 *   in a pixel than optical depths in its column) is biased and warned about. Chains'
 *   correlated points raise T by about tau Delta (t - 1) / 2, t their autocorrelation
 *   time. Streamed passes are averaged, each with its own Delta (the same mean, about the
 *   same noise); under MPI each rank's picture of its own piece (Delta from its
 *   PieceMass) is composited per pixel in the order of the ranks' nearest points: exact
 *   where the ranks' points do not interleave in depth inside a pixel (bricks). Point
 *   arrays Opacity (Alpha, also Estimate), ColorEstimate (C, premultiplied), RGB
 *   (255 C: the picture over black) and Intensity (I_max times C's mean channel); field
 *   data OpticalDepthPerPoint (the largest Delta). The derivation is in
 *   Filters/Core/EmissionAbsorption.h.
 *
 * Only the sums the chosen model needs are accumulated and stored.
 *
 * z_max comes from the grid when the optional second input (port 1,
 * SetSourceConnection) is connected: the sampler's second output (the input
 * with rho as "Density"), or any data set with a cell or point array
 * "Density" (a cell is in the support where its cell value, or one of its
 * corners' point values, is > 0, unless vtkGhostType marks it as owned
 * elsewhere, hidden or refined). Rays through the pixel centres are intersected with the cells
 * where rho > 0 by VTK's cell intersection (any cell type; image data walks
 * its columns or meets voxels in closed form, tetrahedra in closed form, with the
 * same results: UseImageFastPath). A pixel
 * whose centre line misses the support but which holds points (an edge
 * pixel) takes the points' largest depth. Without the Source, z_max is the
 * largest depth of the pixel's points: it lies behind the true face by about
 * the points' spacing along the ray, so the front points weigh slightly more
 * than the paper's model gives (field data ZMaxSource says which was used).
 *
 * Image plane (parallel projection; the one definition is metropolis::ImagePlane):
 * the viewer looks along ViewDirection d; right = d x ViewUp (normalised),
 * up = right x d, depth z = -d.x (larger is nearer the viewer). The plane
 * covers the projection of the sampler's SourceBounds (field data), so images
 * of the same scene align pixel for pixel whatever the seed or the number of
 * points. The output is W x H x 1 image data with origin at the centre of
 * pixel (0,0) and spacing the pixel size, in plane coordinates (u, v) =
 * (right.x, up.x): for the default view world x and y. Field data ViewRight,
 * ViewUp and ViewDirection give the axes. Point i + W j covers
 * u in [U0 + i du, U0 + (i+1) du).
 *
 * Resolution (W, H); 0 (the default) chooses: image data seen along one of
 * its axes gets its point counts along the two image axes, anything else 512
 * pixels along the longer projected side, keeping the aspect. For image data
 * the choice is made from pipeline information; for other data the input is
 * brought up to date during RequestInformation to read its SourceBounds.
 *
 * Point arrays: Intensity (C_p in [0, MaximumIntensity], the active scalars),
 * Estimate (the model's unnormalised limit), and the raw sums of the model:
 * Count (64-bit; X-ray and illuminant), DensitySum (illuminant), WeightSum,
 * WeightedDensitySum and ZMax (attenuated). Empty pixels are 0. With point
 * colours (UseColors), the illuminant models add ColorSum, ColorEstimate and RGB.
 */
#ifndef vtkParticleImageAccumulator_h
#define vtkParticleImageAccumulator_h

#include "MetropolisSamplingFiltersModule.h"
#include "vtkImageAlgorithm.h"

namespace metropolis
{
class ImagePlane;              // Filters/Core/ImagePlane.h (private)
struct ImageGeometry;          // Filters/MetropolisImageGeometry.h
class ParticleImageRun;        // Filters/ParticleImageRun.h
struct ParticleImageExecution; // Filters/ParticleImageInputs.h
class RankCheckpoint;          // Filters/ParticleImageReduction.h
}

class vtkMultiProcessController;
class vtkPointSet;
class vtkDataObject;
class vtkImageData;

class METROPOLISSAMPLINGFILTERS_EXPORT vtkParticleImageAccumulator : public vtkImageAlgorithm
{
public:
  static vtkParticleImageAccumulator* New();
  vtkTypeMacro(vtkParticleImageAccumulator, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum RenderingModelType
  {
    XRAY = 0,
    ILLUMINANT = 1,
    ATTENUATED_ILLUMINANT = 2,
    EMISSION_ABSORPTION = 3
  };

  ///@{
  /// XRAY (default), ILLUMINANT, ATTENUATED_ILLUMINANT or EMISSION_ABSORPTION.
  vtkSetClampMacro(RenderingModel, int, XRAY, EMISSION_ABSORPTION);
  vtkGetMacro(RenderingModel, int);
  void SetRenderingModelToXRay() { this->SetRenderingModel(XRAY); }
  void SetRenderingModelToIlluminant() { this->SetRenderingModel(ILLUMINANT); }
  void SetRenderingModelToAttenuatedIlluminant() { this->SetRenderingModel(ATTENUATED_ILLUMINANT); }
  void SetRenderingModelToEmissionAbsorption() { this->SetRenderingModel(EMISSION_ABSORPTION); }
  ///@}

  ///@{
  /// a of eq. 7 (squared world units), > 0. Default 50 (the paper uses 50, 100, 300 on
  /// grids of unit spacing): light falls to half at depth sqrt(a) behind z_max.
  vtkSetMacro(AttenuationA, double);
  vtkGetMacro(AttenuationA, double);
  ///@}

  ///@{
  /// I_max, the intensity of the brightest pixel. Default 255.
  vtkSetMacro(MaximumIntensity, double);
  vtkGetMacro(MaximumIntensity, double);
  ///@}

  ///@{
  /// The direction the viewer looks along. Default (0, 0, -1).
  vtkSetVector3Macro(ViewDirection, double);
  vtkGetVector3Macro(ViewDirection, double);
  ///@}

  ///@{
  /// Up in the image. Default (0, 1, 0). Must not be parallel to ViewDirection.
  vtkSetVector3Macro(ViewUp, double);
  vtkGetVector3Macro(ViewUp, double);
  ///@}

  ///@{
  /// The part of the plane the image covers. ViewHeight 0 (default): the projection of the
  /// sampler's SourceBounds (images of one scene align pixel for pixel). ViewHeight > 0: a
  /// window ViewHeight world units tall, with square pixels, centred on the projection of
  /// ViewCenter: what a render view with parallel projection shows for focal point
  /// ViewCenter and parallel scale ViewHeight / 2 (points outside it are left out and
  /// counted in OutsidePoints without a warning).
  vtkSetVector3Macro(ViewCenter, double);
  vtkGetVector3Macro(ViewCenter, double);
  vtkSetClampMacro(ViewHeight, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(ViewHeight, double);
  ///@}

  ///@{
  /// Without a Source connection, take the grid for z_max from the Metropolis Point
  /// Sampler the points come from (its second output, formed with the points), so that
  /// an accumulator on the sampler's points needs no second input. Default on; off: z_max
  /// from the pixels' points.
  vtkSetMacro(UseSamplerDensityField, bool);
  vtkGetMacro(UseSamplerDensityField, bool);
  vtkBooleanMacro(UseSamplerDensityField, bool);
  ///@}

  ///@{
  /// Image size (W, H); a 0 chooses automatically (see the class description).
  vtkSetVector2Macro(Resolution, int);
  vtkGetVector2Macro(Resolution, int);
  ///@}

  ///@{
  /// When the points carry an RGB(A) byte array "Colors" (the sampler's
  /// ColorTransferFunction), the illuminant models also form a colour image: point arrays
  /// ColorSum (sum rho c, or sum w rho c), ColorEstimate (the colour the pixel converges
  /// to, normalised as Estimate is) and RGB (bytes, 255 ColorEstimate / max Estimate: the
  /// grey Intensity for white particles). X-ray ignores colours. Default on.
  vtkSetMacro(UseColors, bool);
  vtkGetMacro(UseColors, bool);
  vtkBooleanMacro(UseColors, bool);
  ///@}

  ///@{
  /// Fast z_max paths (same depths as VTK's cell intersection, tested): image data seen
  /// along an axis walks its cell columns; image data seen from any other direction and
  /// all-tetrahedra grids meet each pixel's line in closed form (a voxel's slabs, a
  /// tetrahedron's barycentric coordinates). Off: every support cell through its
  /// IntersectWithLine. Default on.
  vtkSetMacro(UseImageFastPath, bool);
  vtkGetMacro(UseImageFastPath, bool);
  vtkBooleanMacro(UseImageFastPath, bool);
  ///@}

  ///@{
  /// OpenMP threads for z_max; 0 uses all cores. Never changes the output.
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Streaming: form the image from the sampler's points in this many passes, each drawing
  /// and accumulating 1/NumberOfPasses of them, so that only that fraction of the points
  /// exists at any time (memory: the grid, the image and N / NumberOfPasses points). The
  /// image is the one-pass image: the sampler's chains carry on between passes, so the
  /// points are the same; counts are equal exactly, sums to rounding. Costs: the sampler's
  /// per-pass overhead (small: its set-up is kept between passes), and for the attenuated
  /// model a second sweep over the passes when pixels need z_max from the points (no grid
  /// connected, or edge pixels the grid's support misses). Needs a
  /// vtkMetropolisPointSampler upstream. Default 1 (all points at once).
  vtkSetClampMacro(NumberOfPasses, int, 1, VTK_INT_MAX);
  vtkGetMacro(NumberOfPasses, int);
  ///@}

  ///@{
  /// Opacity: also write a point array Opacity, each pixel's column seen as a medium whose
  /// extinction is rho per OpacityUnitDistance: 1 - exp(-int rho dl / OpacityUnitDistance)
  /// over the visible part of the column (estimated from the pixel's count, as X-ray's
  /// Estimate is). The Metropolis Image representation blends its picture over the
  /// geometry behind the cloud with it. OpacityUnitDistance 0 (default): the sampler's
  /// CharacteristicCellSize (field data), else 1 world unit. The attenuated model then
  /// counts its points too (Count). Default off.
  vtkSetMacro(ComputeOpacity, bool);
  vtkGetMacro(ComputeOpacity, bool);
  vtkBooleanMacro(ComputeOpacity, bool);
  vtkSetClampMacro(OpacityUnitDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(OpacityUnitDistance, double);
  ///@}

  ///@{
  /// SumArrays: also write the per-pixel sums the estimates are formed from (Count,
  /// DensitySum; WeightSum, WeightedDensitySum and ZMax for the illuminant models; ColorSum
  /// with colours), for checks and for combining images by hand. Off, the image holds what
  /// a picture needs (Intensity, Estimate, Opacity, ColorEstimate, RGB, field data), the
  /// same values bit for bit: 8 to 48 bytes a pixel fewer (2 to 12 MB at 512 x 512) to
  /// allocate and copy on each execution. The Metropolis Image representation turns it off
  /// (its first picture of a preview 0.03 s sooner at 512 x 512). Default on.
  vtkSetMacro(SumArrays, bool);
  vtkGetMacro(SumArrays, bool);
  vtkBooleanMacro(SumArrays, bool);
  ///@}

  ///@{
  /// Shading (the Volume representation's Shade): each point's colour is lit by a headlight
  /// from its normal (point array "Normals", floats: the sampler's GenerateNormals), Phong,
  /// two-sided: c (Ambient + Diffuse |n . l|) + Specular |n . l|^SpecularPower, clamped to
  /// [0, 1], l minus ViewDirection (Filters/Core/PointShading.h). Used by the models that
  /// have colour: EmissionAbsorption (white points without colours) and the illuminant
  /// models' colour image (points with colours). Without normals on the points: a warning,
  /// and no shading. Default off; Ambient 0, Diffuse 1, Specular 0, SpecularPower 100 (the
  /// render view's surface defaults).
  vtkSetMacro(Shade, bool);
  vtkGetMacro(Shade, bool);
  vtkBooleanMacro(Shade, bool);
  vtkSetClampMacro(Ambient, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Ambient, double);
  vtkSetClampMacro(Diffuse, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Diffuse, double);
  vtkSetClampMacro(Specular, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Specular, double);
  vtkSetClampMacro(SpecularPower, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SpecularPower, double);
  ///@}

  ///@{
  /// The ranks whose points form one image when the pipeline does not say so (an
  /// accumulator updated as one whole piece on each rank, as the Metropolis Image
  /// representation is while the view renders in parallel): each rank accumulates its own
  /// points, and the sums and z_max are reduced over these ranks, as over the pieces of a
  /// distributed pipeline. Null (default): the pipeline's pieces decide.
  void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  /// The grid (port 1, optional) for z_max: the sampler's second output port.
  void SetSourceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  /// Opaque geometry in front of the points (port 2, optional): image data of the output's
  /// W x H points whose point scalars are, per pixel, the depth z (as the image plane
  /// defines it: larger is nearer the viewer) of the nearest opaque surface, -inf or NaN
  /// where there is none. Points behind it (smaller z) are left out of every sum and of
  /// z_max from the points, and counted in field data OccludedPoints: the image is that of
  /// the points in front of the surface. The Metropolis Image representation passes the
  /// render view's depth buffer here.
  void SetOccluderData(vtkImageData* occluder);

protected:
  vtkParticleImageAccumulator();
  ~vtkParticleImageAccumulator() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The density field of the sampler upstream of the points (no Source connected), or null.
  vtkDataObject* SamplerDensityField();
  /// The plane for this view: SourceBounds' projection or the ViewHeight window.
  bool MakePlane(metropolis::ImagePlane& plane,
    const double bounds[6],
    int width,
    int height) const;

  int RenderingModel = XRAY;
  double AttenuationA = 50.0;
  double MaximumIntensity = 255.0;
  double ViewDirection[3] = { 0.0, 0.0, -1.0 };
  double ViewUp[3] = { 0.0, 1.0, 0.0 };
  double ViewCenter[3] = { 0.0, 0.0, 0.0 };
  double ViewHeight = 0.0;
  bool UseSamplerDensityField = true;
  int Resolution[2] = { 0, 0 };
  bool UseImageFastPath = true;
  bool UseColors = true;
  int NumberOfThreads = 0;
  int NumberOfPasses = 1;
  bool ComputeOpacity = false;
  bool SumArrays = true;
  double OpacityUnitDistance = 0.0;
  bool Shade = false;
  double Ambient = 0.0;
  double Diffuse = 1.0;
  double Specular = 0.0;
  double SpecularPower = 100.0;
  vtkMultiProcessController* Controller = nullptr;

private:
  // The run in progress: begin, accumulate a pass, finish.
  using vtkInternals = metropolis::ParticleImageRun;
  vtkInternals* Internals;

  vtkParticleImageAccumulator(const vtkParticleImageAccumulator&) = delete;
  void operator=(const vtkParticleImageAccumulator&) = delete;

  bool BoundsFromUpdatedInput(double bounds[6]);
  /// Resolution 0: the size from the source's geometry, or from the updated input's bounds.
  bool AutomaticResolution(metropolis::ImageGeometry& geometry,
    bool haveBounds,
    bool haveImage,
    int size[2]);
  bool UpdatingInput = false; ///< BoundsFromUpdatedInput is updating the input
  // The steps of RequestData.
  // What one execution sees: its inputs as leaves, the image plane.
  using vtkExecution = metropolis::ParticleImageExecution;
  bool SetUpExecution(vtkInformationVector** inputVector, vtkInformation* outInfo, vtkExecution& e);
  bool CheckParameters(); ///< AttenuationA and MaximumIntensity positive and finite
  bool CheckEmission(const vtkExecution& e); ///< EmissionAbsorption has a TotalMass
  bool GatherInputs(vtkDataObject* input, vtkDataObject* source, vtkExecution& e);
  bool SetUpPlane(vtkInformation* outInfo, vtkExecution& e);
  bool CheckPass(vtkDataObject* meta, int passes);
  bool GatherOccluder(vtkImageData* occluder, vtkExecution& e);
  bool BeginRun(vtkExecution& e, metropolis::RankCheckpoint& checkpoint);
  void FinishImage(const vtkExecution& e, vtkImageData* output);
};

#endif
