/**
 * @class   vtkMetropolisPointSampler
 * @brief   draw a point cloud distributed as a transfer-function density
 *
 * vtkMetropolisPointSampler implements the grid-independent Metropolis
 * sampling of Tanaka et al. (EUROSIM 2007). A transfer function turns the
 * chosen input scalar into a density rho >= 0 and Metropolis chains draw
 * NumberOfPoints points distributed as rho. The input is any vtkDataSet with
 * 3-D cells (image data, rectilinear and structured grids, unstructured grids
 * of tetrahedra, hexahedra, wedges and pyramids, mixed), or a composite of them
 * (vtkMultiBlockDataSet, vtkPartitionedDataSet(Collection), overlapping and
 * non-overlapping AMR): one volume, NumberOfPoints shared over its leaves by
 * mass (as over MPI ranks), one point cloud with the point array
 * CompositeIndex (the leaf's flat index) and the field data Leaf* (one tuple
 * per leaf). Cells flagged DUPLICATECELL, HIDDENCELL or REFINEDCELL (covered
 * by a finer AMR level) carry no density.
 *
 * Density (paper section 2.1). With PreClassification (the default, the
 * paper's order) the transfer function is applied at the vertices and rho is
 * the cell's own interpolant of those values; with PostClassification the
 * scalar is interpolated and the function applied afterwards. Cell data give a
 * density constant over each cell. Without a transfer function rho ramps from
 * 0 at the array's minimum to 1 at its maximum.
 *
 * Chain (section 2.2). A random walk (Rule 1) of step StepLength times the
 * characteristic cell size h (the cube root of the mean volume of the cells
 * where rho is not zero; on image data, the voxel width), and with probability
 * 1/JumpInterval a jump (Rule 3). ProposalRules selects the rules that are
 * exact (every kernel leaves rho invariant; the default) or the paper's
 * heuristics. A rejected step records the current point again. The chains
 * start at exact independent draws from rho, so no burn-in is needed for
 * unbiasedness; BurnIn steps are discarded per chain if requested.
 *
 * Output port 0: the points with one vertex cell each, point arrays "Density"
 * and the interpolated input scalar (under its own name), and field data
 * TotalMass, SourceBounds, AcceptanceRate, EffectiveSampleSize,
 * NumberOfChains, Seed, StepLength (world units) and CharacteristicCellSize.
 * With a ColorTransferFunction, also the point array "Colors" (RGB bytes).
 *
 * Output port 1: the input's structure and arrays (shared, not copied) with
 * one array "Density": rho where it is defined. Pre-classified point data
 * (the default): a point array, rho at the vertices, which the density
 * interpolates; when the scalars are read in place these are the very floats
 * the chains read, stored once. Cell data: a cell array, rho per cell.
 * Post-classified point data, where rho can be positive inside a cell whose
 * corners are all zero: a cell array, each cell's exact mass over its volume
 * (zero exactly where rho vanishes on the whole cell). Cells the input's
 * vtkGhostType marks as owned elsewhere, hidden or refined carry no density.
 * For a composite input, a composite of the same structure. It is what
 * vtkParticleImageAccumulator takes as its Source to find z_max.
 *
 * The output depends on Seed and NumberOfChains only, never on the number of
 * threads. The input is never modified.
 */
#ifndef vtkMetropolisPointSampler_h
#define vtkMetropolisPointSampler_h

#include "MetropolisSamplingFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkTimeStamp.h" // for ColorMapTime

#include <vector> // for ColorMapDigest

class vtkAbstractCellLocator;
class vtkInformationDoubleVectorKey;
class vtkInformationIntegerVectorKey;
class vtkPiecewiseFunction;
class vtkScalarsToColors;

class METROPOLISSAMPLINGFILTERS_EXPORT vtkMetropolisPointSampler : public vtkPolyDataAlgorithm
{
public:
  static vtkMetropolisPointSampler* New();
  vtkTypeMacro(vtkMetropolisPointSampler, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The package's version (METROPOLIS_SAMPLING_VERSION: the plugin's, the CMake
  /// package's and the Debian package's), e.g. "0.1.0".
  static const char* GetVersion();

  /// The density field (output port 1) of the sampler whose points (output port 0) feed
  /// `points`, looking through ParaView's post filter (vtkPVPostFilter), which passes a
  /// source's output on unchanged; null when the points do not come from a sampler. It is
  /// formed in the same execution as the points, so it is current whenever they are.
  static vtkDataObject* DensityFieldOf(vtkAlgorithmOutput* points);

  enum ProposalRulesType
  {
    PAPER = 0,
    EXACT = 1
  };
  enum SamplingMethodType
  {
    METROPOLIS = 0,
    INDEPENDENT = 1,
    AUTOMATIC = 2
  };
  enum ClassificationType
  {
    PRE_CLASSIFICATION = 0,
    POST_CLASSIFICATION = 1
  };

  ///@{
  /// Scalar to density. nullptr: a ramp from 0 at the array minimum to 1 at its maximum.
  virtual void SetTransferFunction(vtkPiecewiseFunction*);
  vtkGetObjectMacro(TransferFunction, vtkPiecewiseFunction);
  ///@}

  ///@{
  /// Optional scalar to colour (for example ParaView's lookup table of the array): each
  /// point gets an RGB point array "Colors" from its interpolated scalar, which the
  /// accumulator's illuminant models average into a colour image. nullptr: no colours.
  virtual void SetColorTransferFunction(vtkScalarsToColors*);
  vtkGetObjectMacro(ColorTransferFunction, vtkScalarsToColors);
  ///@}

  ///@{
  /// Total number of points (all chains together). Default 1,000,000.
  vtkSetClampMacro(NumberOfPoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(NumberOfPoints, vtkIdType);
  ///@}

  ///@{
  /// lambda of Rule 1 in units of the characteristic cell size h. Default 5 (the paper's
  /// 5 voxel widths). Must be positive.
  vtkSetMacro(StepLength, double);
  vtkGetMacro(StepLength, double);
  ///@}

  ///@{
  /// Mean number of steps between jumps (Rule 3); 0 disables jumps. Default 30.
  vtkSetClampMacro(JumpInterval, int, 0, VTK_INT_MAX);
  vtkGetMacro(JumpInterval, int);
  ///@}

  ///@{
  /// Steps discarded at the start of each chain. Default 0.
  vtkSetClampMacro(BurnIn, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(BurnIn, vtkIdType);
  ///@}

  ///@{
  /// Seed of the random streams. Default 0.
  vtkSetMacro(Seed, vtkTypeUInt32);
  vtkGetMacro(Seed, vtkTypeUInt32);
  ///@}

  ///@{
  /// Number of independent chains. Default 16. The output depends on it.
  vtkSetClampMacro(NumberOfChains, int, 1, VTK_INT_MAX);
  vtkGetMacro(NumberOfChains, int);
  ///@}

  ///@{
  /// OpenMP threads; 0 uses all cores. Never changes the output.
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// AUTOMATIC (default), METROPOLIS (the paper's chains) or INDEPENDENT: exact
  /// independent draws, the statistical limit (no correlation); the chain knobs then have
  /// no effect. Where rho is trilinear in each cell (pre-classified point data on image
  /// data) a cell is drawn by its exact mass and a point in it from rho itself (a corner by
  /// its value, then a hat per axis): nothing is rejected (AcceptanceRate 1). Elsewhere a cell by
  /// volume x bound, a uniform point in it, accepted with probability rho / bound. Each chain draws
  /// its candidates in sweeps sorted by cell (all chains' sweeps together, slice by slice of the
  /// volume on all threads) and writes each sweep's points in random order. AUTOMATIC runs a pilot
  /// of each (100,000 points, a fixed seed) and draws with the one that reaches a given image error
  /// sooner: the chains' measured image tau against the independent draws' cost per point (1 /
  /// acceptance times a per-grid candidate cost); under ProposalRules PAPER it keeps the paper's
  /// chains without pilots. The output's field data names the method used (SamplingMethod) and the
  /// pilots' figures; the points are exactly those of that method. Deterministic: the choice does
  /// not depend on Seed or the threads, and is kept with the set-up until a chain setting changes
  /// (a new Seed runs no pilot). INDEPENDENT and AUTOMATIC keep prefix sums over blocks of 8 cells
  /// where rho is not zero with the set-up (1 byte such a cell) and the sweeps' buffers (48 bytes
  /// a candidate, at most 2^20 candidates) with the filter.
  vtkSetClampMacro(SamplingMethod, int, METROPOLIS, AUTOMATIC);
  vtkGetMacro(SamplingMethod, int);
  void SetSamplingMethodToMetropolis() { this->SetSamplingMethod(METROPOLIS); }
  void SetSamplingMethodToIndependent() { this->SetSamplingMethod(INDEPENDENT); }
  void SetSamplingMethodToAutomatic() { this->SetSamplingMethod(AUTOMATIC); }
  ///@}

  ///@{
  /// EXACT (default) or PAPER proposal rules.
  vtkSetClampMacro(ProposalRules, int, PAPER, EXACT);
  vtkGetMacro(ProposalRules, int);
  void SetProposalRulesToPaper() { this->SetProposalRules(PAPER); }
  void SetProposalRulesToExact() { this->SetProposalRules(EXACT); }
  ///@}

  ///@{
  /// PRE_CLASSIFICATION (default, the paper's) or POST_CLASSIFICATION.
  vtkSetClampMacro(Classification, int, PRE_CLASSIFICATION, POST_CLASSIFICATION);
  vtkGetMacro(Classification, int);
  void SetClassificationToPre() { this->SetClassification(PRE_CLASSIFICATION); }
  void SetClassificationToPost() { this->SetClassification(POST_CLASSIFICATION); }
  ///@}

  enum TransferFunctionModeType
  {
    DENSITY = 0,
    OPACITY = 1,
    UNSTRUCTURED_OPACITY = 2
  };

  ///@{
  /// What the transfer function's value is. DENSITY (default, the paper's): rho itself.
  /// OPACITY: an opacity alpha per ScalarOpacityUnitDistance u, as the Volume
  /// representation and VTK's ray casters read the Color Map Editor's opacity: rho is the
  /// extinction coefficient sigma = -ln(1 - min(alpha, MaximumOpacity)) / u per world unit
  /// (a layer of thickness d lets (1 - alpha)^(d / u) of the light through, the casters'
  /// opacity correction), what vtkParticleImageAccumulator's EMISSION_ABSORPTION model
  /// composites. VTK's ray casters interpolate the scalar and then classify it: with
  /// POST_CLASSIFICATION the density is theirs exactly. UNSTRUCTURED_OPACITY: the opacity
  /// as VTK's unstructured-grid mappers read it (vtkProjectedTetrahedraMapper,
  /// vtkUnstructuredGridVolumeRayCastMapper, which the Volume representation uses for
  /// unstructured grids): sigma = alpha / u (measured: a slab of alpha = 0.632 one unit
  /// distance thick shows 0.468 there, 0.632 in the image ray casters; MaximumOpacity
  /// does not apply).
  vtkSetClampMacro(TransferFunctionMode, int, DENSITY, UNSTRUCTURED_OPACITY);
  vtkGetMacro(TransferFunctionMode, int);
  void SetTransferFunctionModeToDensity() { this->SetTransferFunctionMode(DENSITY); }
  void SetTransferFunctionModeToOpacity() { this->SetTransferFunctionMode(OPACITY); }
  void SetTransferFunctionModeToUnstructuredOpacity()
  {
    this->SetTransferFunctionMode(UNSTRUCTURED_OPACITY);
  }
  ///@}

  ///@{
  /// OPACITY mode: u, the length over which the opacity alpha applies (vtkVolumeProperty's
  /// ScalarOpacityUnitDistance). Default 1 world unit; > 0.
  vtkSetClampMacro(ScalarOpacityUnitDistance, double, 1e-300, VTK_DOUBLE_MAX);
  vtkGetMacro(ScalarOpacityUnitDistance, double);
  ///@}

  ///@{
  /// OPACITY mode: the largest opacity used, in [0, 0.999999]. Default 0.999: an opacity of
  /// 1 in the map becomes sigma = ln(1000) / u = 6.9 / u, a layer one unit distance thick
  /// lets 0.1% through (a ray caster lets nothing through: the difference is below half of
  /// one 8-bit level after one unit distance). The clamp keeps sigma finite; the points are
  /// then spent where the map is opaque in proportion to 6.9 / u.
  vtkSetClampMacro(MaximumOpacity, double, 0.0, 0.999999);
  vtkGetMacro(MaximumOpacity, double);
  ///@}

  ///@{
  /// Component of a multi-component array; -1 (default) uses the magnitude.
  vtkSetClampMacro(ScalarComponent, int, -1, VTK_INT_MAX);
  vtkGetMacro(ScalarComponent, int);
  ///@}

  ///@{
  /// vtkAlgorithm::SINGLE_PRECISION, DOUBLE_PRECISION or DEFAULT_PRECISION (default): single
  /// precision where it resolves a thousandth of the cell size h everywhere in the data,
  /// double precision otherwise (data far from the origin).
  vtkSetClampMacro(OutputPointsPrecision, int, SINGLE_PRECISION, DEFAULT_PRECISION);
  vtkGetMacro(OutputPointsPrecision, int);
  ///@}

  ///@{
  /// One vertex cell per point, so the cloud renders as it is. Default on.
  vtkSetMacro(GenerateVertices, bool);
  vtkGetMacro(GenerateVertices, bool);
  vtkBooleanMacro(GenerateVertices, bool);
  ///@}

  ///@{
  /// Each point also carries the gradient of the sampled scalar (the chosen array, its
  /// component or magnitude), from the interpolant of the cell the point lies in: trilinear
  /// on voxels, constant on tetrahedra, VTK's shape-function derivatives through the
  /// Jacobian on other cells. Arrays "Normals" (float, 3 components, unit, the active
  /// normals) = -grad s / |grad s|, the sign VTK's volume mappers shade with (the fixed-point
  /// mapper encodes s(x - d) - s(x + d); the GPU mapper dots +grad with the reversed light
  /// direction): normals point from high scalars to low, out of a bright region; and
  /// "GradientMagnitude" (float) = |grad s| in scalar units per world unit. A zero gradient
  /// gives the normal (0, 0, 0). Cell-data scalars are piecewise constant: their gradient is
  /// that of the point data vtkCellDataToPointData makes of them, interpolated in the same
  /// cell. Computed in a pass after sampling; the points are the same either way. Default
  /// off.
  vtkSetMacro(GenerateNormals, bool);
  vtkGetMacro(GenerateNormals, bool);
  vtkBooleanMacro(GenerateNormals, bool);
  ///@}

  ///@{
  /// A preview before the full run, for the ParaView GUI (its behaviour turns it on) and
  /// scripts that want one. PreviewPoints > 0: an execution that would build a new set-up
  /// (the first one, a new transfer function, a new time step) for an axis-aligned image of
  /// at least PreviewMinimumVertices vertices (one data set, serial, one pass, no ghost
  /// cells, one-component float, double, 8- or 16-bit point scalars, pre-classified,
  /// without normals) instead outputs min(PreviewPoints, NumberOfPoints) exact independent
  /// draws from the same rho, made without the set-up (one pass over the scalars for a bound
  /// of rho on each block of 8^3 cells, then rejection from the blocks). The picture is of
  /// the right density with fewer points: its error is statistical only (about 1 /
  /// sqrt(points in a pixel)). The output's field data has Preview = 1, SamplingMethod
  /// "Preview" and TotalMass estimated from the acceptance (TotalMassStandardError); port 1
  /// holds the input without Density. The next execution runs in full (RefinePreview).
  /// Default 0: no preview (scripts get the full run at once).
  vtkSetClampMacro(PreviewPoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(PreviewPoints, vtkIdType);
  vtkSetClampMacro(PreviewMinimumVertices, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(PreviewMinimumVertices, vtkIdType);
  ///@}
  ///@{
  /// The independent draws of a large image volume, by blocks. On an axis-aligned image of
  /// at least BlockDrawMinimumVertices vertices (one data set, serial, one pass, no ghost or
  /// blanked cells, pre-classified point scalars, without normals or the paper's rules),
  /// SamplingMethod Independent draws its exact independent points by blocks of 8^3 cells
  /// (a block with probability bound x volume, a point uniform in it accepted with
  /// probability rho / bound, rho trilinear from its vertices) instead of by each cell's
  /// mass, and Automatic takes those draws without pilots. No cell table is built: the
  /// set-up is rho's floats and one pass over them for each block's bound (its largest
  /// vertex value) and exact mass, about 2 bytes a vertex and most of the set-up's time less
  /// (Docs/PERFORMANCE.md); a candidate is accepted with probability about 0.8-0.9 instead
  /// of 1. The points are as exact either way; their number assignment differs (the same
  /// for any number of threads). The output's field data has IndependentDraws "ByBlocks".
  /// When the scalars are read in place (finite float, 8- or 16-bit integers) such a set-up
  /// stores no rho (DensityStorage "Computed"): rho's float is computed from the scalar
  /// where it is read, the same float bit for bit, and port 1's Density computes it when it
  /// is read (Filters/MetropolisComputedDensity.h): 4 bytes a vertex less (Docs/Sampler.md).
  /// Default 2^25 (322^3); VTK_ID_MAX: never.
  vtkSetClampMacro(BlockDrawMinimumVertices, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(BlockDrawMinimumVertices, vtkIdType);
  ///@}

  /// Whether the last execution's output is a preview.
  vtkGetMacro(PreviewShown, bool);
  /// After a preview, Modified(), so that the next update runs in full; nothing otherwise.
  void RefinePreview();

  ///@{
  /// Locate cells of vtkImageData by arithmetic instead of the cell locator (same
  /// densities, tested). Default on.
  vtkSetMacro(UseImageFastPath, bool);
  vtkGetMacro(UseImageFastPath, bool);
  vtkBooleanMacro(UseImageFastPath, bool);
  ///@}

  ///@{
  /// Locate cells of unstructured grids made only of tetrahedra by their own barycentric
  /// maps and a bin grid instead of the cell locator (same densities, tested). Default on.
  vtkSetMacro(UseTetrahedralFastPath, bool);
  vtkGetMacro(UseTetrahedralFastPath, bool);
  vtkBooleanMacro(UseTetrahedralFastPath, bool);
  ///@}

  ///@{
  /// The cell locator of the general path. Default vtkStaticCellLocator.
  virtual void SetCellLocator(vtkAbstractCellLocator*);
  vtkGetObjectMacro(CellLocator, vtkAbstractCellLocator);
  ///@}

  ///@{
  /// Information keys published on output port 0 when the input is image data, before any
  /// data flows: the input's bounds, point counts and axes (3 unit vectors). They travel
  /// downstream through other filters; the accumulator reads them to choose its default
  /// resolution.
  static vtkInformationDoubleVectorKey* SOURCE_BOUNDS();
  static vtkInformationDoubleVectorKey* SOURCE_DIMENSIONS();
  static vtkInformationDoubleVectorKey* SOURCE_AXES();
  ///@}

  ///@{
  /// Streamed sampling. A consumer that sets PASS = (k, K) on its request for output port 0
  /// (vtkParticleImageAccumulator does, for its NumberOfPasses) gets pass k of K: of every
  /// chain, the k-th K-th of the points that chain draws in one execution. The chains carry
  /// on between passes, so the K passes together are exactly the one-pass output, point for
  /// point, while only a K-th of the points exists at a time. Passes asked for in order
  /// reuse the set-up (densities, tables) of pass 0; another order is correct but replays
  /// the passes before it. DATA_PASS is the pass an output holds (pipeline meta-data).
  static vtkInformationIntegerVectorKey* PASS();
  static vtkInformationIntegerVectorKey* DATA_PASS();
  ///@}

  /// How many times this filter has built a density set-up (scalars, densities, cell
  /// tables, locator). The set-up is kept between executions and reused while the data
  /// (its arrays, compared by identity and modification time), this filter's settings and
  /// the number of passes are unchanged. A diagnostic, for tests and benchmarks.
  vtkGetMacro(NumberOfSetUps, vtkIdType);

  /// How many output arrays executions have written again instead of allocating new ones:
  /// port 0's coordinates, Density and scalar (the filter keeps its last output's point
  /// arrays, and an execution of the same number of points reuses each), and port 1's
  /// Density floats when a set-up is rebuilt for the same leaf and size (after an edit of
  /// the transfer function, or a time step; the in-place layouts of float, 8- and 16-bit
  /// scalars). An array is reused only where its one reference is the filter's: the
  /// executive has released the old outputs, and no downstream filter, representation or
  /// script kept them, their points or the array; anything that still holds one keeps it
  /// unchanged. This spares touching fresh pages: 28 bytes a point with float coordinates,
  /// 4 a vertex for port 1. A diagnostic, for tests and benchmarks.
  vtkIdType GetNumberOfOutputArraysReused();

  /// How many new port-0 point arrays executions have written into memory that an earlier
  /// output of this filter let go, instead of fresh pages. When something still holds the
  /// last output, the next execution needs new arrays (above); once the holder lets it go
  /// (a representation or filter that took the next output, a script that dropped it), its
  /// blocks wait for this filter's next execution of the same sizes, which writes into
  /// them without the kernel zeroing fresh pages first (about 3% of the default draws).
  /// At most one output's worth waits, the blocks the next execution does not take are
  /// freed, and waiting blocks are advised MADV_FREE: the kernel takes their pages back
  /// under memory pressure. Deleting the filter frees them. A diagnostic, for tests and
  /// benchmarks.
  vtkIdType GetNumberOfOutputArraysRecycled();

  /// Include the transfer functions' modification times.
  vtkMTimeType GetMTime() override;

protected:
  vtkMetropolisPointSampler();
  ~vtkMetropolisPointSampler() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  vtkTypeBool ProcessRequest(vtkInformation*,
    vtkInformationVector**,
    vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkPiecewiseFunction* TransferFunction = nullptr;
  vtkScalarsToColors* ColorTransferFunction = nullptr;
  vtkAbstractCellLocator* CellLocator = nullptr;
  vtkIdType NumberOfPoints = 1000000;
  double StepLength = 5.0;
  int JumpInterval = 30;
  vtkIdType BurnIn = 0;
  vtkTypeUInt32 Seed = 0;
  int NumberOfChains = 16;
  int NumberOfThreads = 0;
  int ProposalRules = EXACT;
  int SamplingMethod = AUTOMATIC;
  int Classification = PRE_CLASSIFICATION;
  int TransferFunctionMode = DENSITY;
  double ScalarOpacityUnitDistance = 1.0;
  double MaximumOpacity = 0.999;
  int ScalarComponent = -1;
  int OutputPointsPrecision = DEFAULT_PRECISION;
  bool GenerateVertices = true;
  bool GenerateNormals = false;
  bool UseImageFastPath = true;
  bool UseTetrahedralFastPath = true;
  vtkIdType PreviewPoints = 0;
  vtkIdType PreviewMinimumVertices = vtkIdType(1) << 25;
  vtkIdType BlockDrawMinimumVertices = vtkIdType(1) << 25;

private:
  bool PreviewShown = false;
  class vtkInternals;
  vtkInternals* Internals; // the set-ups kept between executions
  vtkIdType NumberOfSetUps = 0;
  // The colour map counts by what it maps, not by its MTime (see GetMTime).
  std::vector<double> ColorMapDigest;
  vtkMTimeType ColorMapCheckedTime = 0;
  vtkTimeStamp ColorMapTime;

  vtkMetropolisPointSampler(const vtkMetropolisPointSampler&) = delete;
  void operator=(const vtkMetropolisPointSampler&) = delete;
};

#endif
