#include "vtkMetropolisPointSampler.h"
#include "MetropolisSamplingVersion.h"
#include <vtkAlgorithmOutput.h>

#include "Core/MethodChoice.h"
#include "Core/MetropolisChain.h"
#include "Core/PointShare.h"
#include "Core/RegularGridDensity.h"
#include "Core/TetrahedralMeshDensity.h"
#include "MetropolisDataSetDensity.h"
#include "MetropolisImageGeometry.h"
#include "MetropolisLargeArrays.h"
#include "MetropolisPipelineHelpers.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkArrayDispatch.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommunicator.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArrayRange.h>
#include <vtkDataSet.h>
#include <vtkDiscretizableColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkExtentTranslator.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationIntegerVectorKey.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkScalarsToColors.h>
#include <vtkStaticCellLocator.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedIntArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <unistd.h>
#include <utility>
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

namespace
{

// The chosen component of any array (or its magnitude) as doubles.
struct ExtractScalars
{
  /// The chosen component (or the magnitude) of every tuple as a double, written to
  /// out[stride * i] (stride 2: straight into the (rho, scalar) pairs of a pre-classified
  /// field); in the same pass, the finite values' range and the non-finite count.
  struct Range
  {
    double Low = std::numeric_limits<double>::infinity();
    double High = -std::numeric_limits<double>::infinity();
    std::int64_t NonFinite = 0;
  };

  template<typename ArrayT, typename Out>
  void operator()(ArrayT* array, int component, int threads, Out* out, int stride, Range& range)
    const
  {
    const auto tuples = vtk::DataArrayTupleRange(array);
    const vtkIdType n = tuples.size();
    const int width = tuples.GetTupleSize();
    double lo = range.Low, hi = range.High;
    std::int64_t bad = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : lo) \
  reduction(max : hi) reduction(+ : bad)
    for (vtkIdType i = 0; i < n; ++i)
    {
      const auto tuple = tuples[i];
      double value;
      if (component >= 0)
      {
        value = static_cast<double>(tuple[component]);
      }
      else if (width == 1)
      {
        value = static_cast<double>(tuple[0]);
      }
      else
      {
        double sum = 0.0;
        for (int c = 0; c < width; ++c)
        {
          const double v = static_cast<double>(tuple[c]);
          sum += v * v;
        }
        value = std::sqrt(sum);
      }
      if (out) // null: the range only
      {
        out[static_cast<std::size_t>(stride) * static_cast<std::size_t>(i)] =
          static_cast<Out>(value);
      }
      if (std::isfinite(value))
      {
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
      else
      {
        ++bad;
      }
    }
    range.Low = lo;
    range.High = hi;
    range.NonFinite += bad;
  }
};

metropolis::TransferFunction ConvertTransferFunction(vtkPiecewiseFunction* function)
{
  std::vector<metropolis::TransferFunctionNode> nodes;
  for (int i = 0; i < function->GetSize(); ++i)
  {
    double v[4];
    function->GetNodeValue(i, v);
    nodes.push_back({ v[0], v[1], v[2], v[3] });
  }
  return metropolis::TransferFunction(std::move(nodes), function->GetClamping() != 0);
}

// One vertex cell per point, in the smallest index type that holds n.
template<typename IdArray>
void SetIdentityVertices(vtkCellArray* verts, vtkIdType n, int threads)
{
  vtkNew<IdArray> offsets;
  vtkNew<IdArray> connectivity;
  metropolis::AllocateLargeTuples(offsets.GetPointer(), n + 1);
  metropolis::AllocateLargeTuples(connectivity.GetPointer(), n);
  auto* o = offsets->GetPointer(0);
  auto* c = connectivity->GetPointer(0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (vtkIdType i = 0; i < n; ++i)
  {
    o[i] = static_cast<typename IdArray::ValueType>(i);
    c[i] = static_cast<typename IdArray::ValueType>(i);
  }
  o[n] = static_cast<typename IdArray::ValueType>(n);
  verts->SetData(offsets, connectivity);
}

// The input as an unstructured grid of tetrahedra only (and few enough for 32-bit cell
// lists), or nullptr.
vtkUnstructuredGrid* TetrahedraOnly(vtkDataSet* input, bool allowed)
{
  vtkUnstructuredGrid* grid = allowed ? metropolis::TetrahedralGrid(input) : nullptr;
  return grid && grid->GetNumberOfCells() < std::numeric_limits<std::int32_t>::max() ? grid
                                                                                     : nullptr;
}

// What identifies the data a set-up was built from, shared by shallow copies: the scalar
// array, the geometry and the cells (the arrays themselves and their modification times),
// the ghost array.
std::vector<std::uint64_t> Fingerprint(vtkDataSet* input, vtkDataArray* scalars)
{
  std::vector<std::uint64_t> f;
  auto add = [&f](vtkObject* o)
  {
    f.push_back(reinterpret_cast<std::uintptr_t>(o));
    f.push_back(o ? static_cast<std::uint64_t>(o->GetMTime()) : 0);
  };
  f.push_back(static_cast<std::uint64_t>(input->GetDataObjectType()));
  f.push_back(static_cast<std::uint64_t>(input->GetNumberOfPoints()));
  f.push_back(static_cast<std::uint64_t>(input->GetNumberOfCells()));
  add(scalars);
  add(input->GetCellGhostArray());
  if (auto* image = vtkImageData::SafeDownCast(input))
  {
    const int* extent = image->GetExtent();
    const double* origin = image->GetOrigin();
    const double* spacing = image->GetSpacing();
    const double* direction = image->GetDirectionMatrix()->GetData();
    for (int i = 0; i < 6; ++i)
    {
      f.push_back(static_cast<std::uint64_t>(static_cast<std::int64_t>(extent[i])));
    }
    auto bits = [&f](double v)
    {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      f.push_back(b);
    };
    for (int i = 0; i < 3; ++i)
    {
      bits(origin[i]);
      bits(spacing[i]);
    }
    for (int i = 0; i < 9; ++i)
    {
      bits(direction[i]);
    }
  }
  else if (auto* points = vtkPointSet::SafeDownCast(input))
  {
    add(points->GetPoints() ? points->GetPoints()->GetData() : nullptr);
    if (auto* grid = vtkUnstructuredGrid::SafeDownCast(input))
    {
      add(grid->GetCells() ? grid->GetCells()->GetConnectivityArray() : nullptr);
      add(grid->GetCellTypesArray());
    }
    else
    {
      f.push_back(static_cast<std::uint64_t>(input->GetMTime())); // other point sets
    }
  }
  else
  {
    f.push_back(static_cast<std::uint64_t>(input->GetMTime())); // other data sets
  }
  return f;
}

bool HasThreeDimensionalCells(vtkDataSet* input)
{
  if (auto image = vtkImageData::SafeDownCast(input))
  {
    const int* dims = image->GetDimensions();
    return dims[0] > 1 && dims[1] > 1 && dims[2] > 1;
  }
  const vtkIdType n = input->GetNumberOfCells();
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (vtkCellTypes::GetDimension(static_cast<unsigned char>(input->GetCellType(i))) == 3)
    {
      return true;
    }
  }
  return false;
}

/// Double-precision output points when asked for, or by default when float cannot resolve
/// a thousandth of a cell (h) at the largest coordinate.
bool UseDoublePoints(int precision, const double bounds[6], double h)
{
  if (precision != vtkAlgorithm::DEFAULT_PRECISION)
  {
    return precision == vtkAlgorithm::DOUBLE_PRECISION;
  }
  double maxAbs = 0.0;
  for (int i = 0; i < 6; ++i)
  {
    maxAbs = std::max(maxAbs, std::abs(bounds[i]));
  }
  return maxAbs * std::ldexp(1.0, -23) > 1e-3 * h;
}

/// Refuse what cannot fit before allocating it (the outputs are the bulk).
bool FitsInMemory(vtkObject* self,
  vtkIdType n,
  bool useDouble,
  bool vertices,
  bool colors,
  int passes)
{
  const double bytesPerPoint =
    (useDouble ? 24.0 : 12.0) + 16.0 +
    (vertices ? (n < std::numeric_limits<vtkTypeInt32>::max() ? 8.0 : 16.0) : 0.0) +
    (colors ? 3.0 : 0.0);
  const double required = bytesPerPoint * static_cast<double>(n);
  const double physical =
    static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (physical > 0.0 && required > physical)
  {
    vtkErrorWithObjectMacro(self,
      << (passes > 1 ? "One pass of " : "NumberOfPoints ") << n << (passes > 1 ? " points" : "")
      << " needs " << required / 1e9 << " GB for the output; this machine has " << physical / 1e9
      << " GB of memory. Lower NumberOfPoints, or stream them in more passes (the "
         "accumulator's NumberOfPasses).");
    return false;
  }
  return true;
}

/// The point arrays a pass writes into (coordinates, Density, the scalar), and how they
/// become the output (colours through the lookup table, one vertex per point).
struct PointArrays
{
  vtkSmartPointer<vtkDataArray> Coordinates;
  vtkNew<vtkDoubleArray> Densities;
  vtkNew<vtkDoubleArray> Scalars;
  double* Doubles = nullptr;
  float* Floats = nullptr;
  double* Rho = nullptr;
  double* S = nullptr;
  float Lower[3], Upper[3]; ///< the largest float box inside the bounds
  vtkIdType Size;

  PointArrays(vtkIdType n, bool useDouble, const std::string& scalarName, const double bounds[6])
    : Size(n)
  {
    if (useDouble)
    {
      auto doubles = vtkSmartPointer<vtkDoubleArray>::New();
      doubles->SetNumberOfComponents(3);
      metropolis::AllocateLargeTuples(doubles.GetPointer(), n);
      this->Doubles = doubles->GetPointer(0);
      this->Coordinates = doubles;
    }
    else
    {
      auto floats = vtkSmartPointer<vtkFloatArray>::New();
      floats->SetNumberOfComponents(3);
      metropolis::AllocateLargeTuples(floats.GetPointer(), n);
      this->Floats = floats->GetPointer(0);
      this->Coordinates = floats;
    }
    this->Densities->SetName("Density");
    metropolis::AllocateLargeTuples(this->Densities.GetPointer(), n);
    this->Scalars->SetName(scalarName.c_str());
    metropolis::AllocateLargeTuples(this->Scalars.GetPointer(), n);
    this->Rho = this->Densities->GetPointer(0);
    this->S = this->Scalars->GetPointer(0);
    for (int a = 0; a < 3; ++a)
    {
      this->Lower[a] = static_cast<float>(bounds[2 * a]);
      if (static_cast<double>(this->Lower[a]) < bounds[2 * a])
      {
        this->Lower[a] = std::nextafter(this->Lower[a], std::numeric_limits<float>::infinity());
      }
      this->Upper[a] = static_cast<float>(bounds[2 * a + 1]);
      if (static_cast<double>(this->Upper[a]) > bounds[2 * a + 1])
      {
        this->Upper[a] = std::nextafter(this->Upper[a], -std::numeric_limits<float>::infinity());
      }
      this->Upper[a] = std::max(this->Upper[a], this->Lower[a]);
    }
  }

  void Write(std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& e)
  {
    if (this->Doubles)
    {
      this->Doubles[3 * i] = x.x;
      this->Doubles[3 * i + 1] = x.y;
      this->Doubles[3 * i + 2] = x.z;
    }
    else
    {
      // Rounded to float, a point on the data's boundary (the Paper rules jump to
      // vertices) could land an ulp outside: keep it within the float-rounded bounds.
      for (int a = 0; a < 3; ++a)
      {
        this->Floats[3 * i + a] =
          std::min(std::max(static_cast<float>(x[a]), this->Lower[a]), this->Upper[a]);
      }
    }
    this->Rho[i] = e.Density;
    this->S[i] = e.Scalar;
  }

  void Attach(vtkPolyData* output, vtkScalarsToColors* lut, bool vertices, int threads)
  {
    vtkNew<vtkPoints> points;
    points->SetData(this->Coordinates);
    output->SetPoints(points);
    output->GetPointData()->AddArray(this->Densities);
    output->GetPointData()->SetScalars(this->Densities);
    output->GetPointData()->AddArray(this->Scalars);
    if (lut)
    {
      // The lookup table's own mapping (range, log scale, NaN colour), once for all points.
      vtkSmartPointer<vtkUnsignedCharArray> colors = vtk::TakeSmartPointer(
        lut->MapScalars(this->Scalars, VTK_COLOR_MODE_MAP_SCALARS, -1, VTK_RGB));
      colors->SetName("Colors");
      output->GetPointData()->AddArray(colors);
    }
    if (vertices)
    {
      vtkNew<vtkCellArray> verts;
      if (this->Size < std::numeric_limits<vtkTypeInt32>::max())
      {
        SetIdentityVertices<vtkTypeInt32Array>(verts, this->Size, threads);
      }
      else
      {
        SetIdentityVertices<vtkTypeInt64Array>(verts, this->Size, threads);
      }
      output->SetVerts(verts);
    }
  }
};

} // namespace

namespace metropolis
{
namespace detail
{

struct Job;

/// What one pass leaves for the next (streamed sampling): the tables from the cell
/// summaries, the chains' state, and port 1's cell means when it needs them.
template<class Density>
struct PassState
{
  bool HaveTables = false;
  metropolis::SamplingTables Tables;
  metropolis::SamplerState<Density> Chains;
  vtkSmartPointer<vtkFloatArray> CellMeans; ///< built with the tables when needed
  /// SamplingMethod Automatic: the pilots' verdict, kept while the settings the pilots
  /// used are the same (ChoiceKey: not Seed, not the number of points beyond the pilots').
  std::vector<double> ChoiceKey;
  metropolis::MethodChoice Choice;
};

/// Port 1's "Density" on points or cells, replacing any array of that name the input
/// passed through on either (so that a reader finds one, the sampler's).
inline void SetPortDensity(vtkDataSet* fieldOutput, vtkDataArray* density, bool onPoints)
{
  fieldOutput->GetPointData()->RemoveArray("Density");
  fieldOutput->GetCellData()->RemoveArray("Density");
  (onPoints ? static_cast<vtkDataSetAttributes*>(fieldOutput->GetPointData())
            : fieldOutput->GetCellData())
    ->AddArray(density);
}

/// A density set-up with everything it refers to, kept alive between executions.
struct Session
{
  virtual ~Session() = default;
  /// The cell tables (built on the first call): the mass, the cells, the cell size.
  virtual const metropolis::SamplingTables& Tables(Job& job, int threads) = 0;
  /// Port 1's density (FieldDensity, or the cell means built with the tables).
  virtual vtkDataArray* PortDensity() = 0;
  /// Whether PortDensity is point data (rho at the vertices, pre-classified) or cell data.
  bool PortDensityOnPoints = false;
  /// rho at the vertices (pre-classified) or cells (cell data), as port 1 shows it: the
  /// very floats the chains read when the scalars are read in place, else a copy. Null:
  /// post-classified, where rho can be positive inside a cell whose corners are all zero;
  /// port 1 then gets the cell means from the tables.
  vtkSmartPointer<vtkDataArray> FieldDensity;
  /// Run pass `pass` of `passes` with job.Settings (after Tables), replaying earlier
  /// passes (without output) if needed.
  virtual bool Pass(Job& job, int pass, int passes) = 0;

  /// Back to the first pass: the chains restart (the tables are kept).
  virtual void ResetChains() = 0;

  // What the set-up was built from: the input (Fingerprint) and the settings the field and
  // the tables depend on (SetUpDigest); reused whatever the chains' knobs. The chains'
  // state is kept only for the same filter settings and number of passes.
  std::vector<std::uint64_t> Fingerprint;
  std::vector<double> SetUpDigest;
  vtkMTimeType FilterTime = 0;
  int Passes = 0;
  double ScalarLow = 0.0, ScalarHigh = 0.0; ///< this leaf's finite scalar range
  double RampLow = 0.0, RampHigh = 0.0;     ///< the default ramp's range (all leaves, ranks)
  metropolis::DensityField Field;
  /// The input's scalar array, which Field may read in place (ScalarInPlace).
  vtkSmartPointer<vtkDataArray> Scalars;
  vtkSmartPointer<vtkDataSet> Data;
  vtkSmartPointer<vtkAbstractCellLocator> Locator;
  metropolis::LargeVector<double> Points;
  metropolis::LargeVector<std::int64_t> Ids;
};

// Everything one execution needs once the density is chosen.
struct Job
{
  vtkMetropolisPointSampler* Self;
  vtkPolyData* Output;
  /// Composite inputs: every leaf writes its points into its slice of one set of arrays
  /// (from Offset), so that no second copy is made; null: the job owns its arrays.
  PointArrays* Shared = nullptr;
  vtkIdType Offset = 0;
  vtkDataSet* FieldOutput; // port 1: the input with rho (Density)
  std::string ScalarName;
  double Bounds[6];
  int Precision;
  bool Vertices;
  metropolis::SamplerSettings Settings;
  double RelativeStep;
  bool Independent = false;
  bool Automatic = false; ///< choose Independent by pilots (MethodChoice.h)
  std::function<bool(double)> Progress;
  double GlobalMass = -1.0; ///< distributed: the mass of all pieces; -1: not distributed
  int Pass = 0;             ///< streamed: this execution's pass of Passes
  int Passes = 1;

  void AddFieldData(double pieceMass, double acceptance, double ess, double stepLength, double h)
  {
    vtkFieldData* fd = this->Output->GetFieldData();
    auto addScalar = [fd](const char* name, double value)
    {
      vtkNew<vtkDoubleArray> a;
      a->SetName(name);
      a->InsertNextValue(value);
      fd->AddArray(a);
    };
    addScalar("TotalMass", this->GlobalMass >= 0.0 ? this->GlobalMass : pieceMass);
    if (this->GlobalMass >= 0.0)
    {
      addScalar("PieceMass", pieceMass);
    }
    vtkNew<vtkDoubleArray> bounds;
    bounds->SetName("SourceBounds");
    bounds->SetNumberOfValues(6);
    for (int i = 0; i < 6; ++i)
    {
      bounds->SetValue(i, this->Bounds[i]);
    }
    fd->AddArray(bounds);
    addScalar("AcceptanceRate", acceptance);
    addScalar("EffectiveSampleSize", ess);
    addScalar("StepLength", stepLength);
    addScalar("CharacteristicCellSize", h);
    vtkNew<vtkIdTypeArray> chains;
    chains->SetName("NumberOfChains");
    chains->InsertNextValue(static_cast<vtkIdType>(this->Settings.NumberOfChains));
    fd->AddArray(chains);
    vtkNew<vtkTypeUInt64Array> seed;
    seed->SetName("Seed");
    seed->InsertNextValue(this->Settings.Seed);
    fd->AddArray(seed);
    if (this->Passes > 1)
    {
      // Streamed: which pass of how many these points are (the accumulator checks it).
      vtkNew<vtkIntArray> passArray;
      passArray->SetName("Pass");
      passArray->SetNumberOfComponents(2);
      passArray->InsertNextTuple2(this->Pass, this->Passes);
      fd->AddArray(passArray);
    }
  }

  /// Which method drew the points ("SamplingMethod": Metropolis or Independent) and, when
  /// Automatic chose it, the pilots' figures.
  void AddMethodData(const metropolis::MethodChoice* choice)
  {
    vtkFieldData* fd = this->Output->GetFieldData();
    vtkNew<vtkStringArray> method;
    method->SetName("SamplingMethod");
    method->InsertNextValue(this->Independent ? "Independent" : "Metropolis");
    fd->AddArray(method);
    if (!choice)
    {
      return;
    }
    auto addScalar = [fd](const char* name, double value)
    {
      vtkNew<vtkDoubleArray> a;
      a->SetName(name);
      a->InsertNextValue(value);
      fd->AddArray(a);
    };
    addScalar("AutomaticChainTau", choice->ChainTau);
    addScalar("AutomaticIndependentAcceptance", choice->IndependentAcceptance);
    addScalar("AutomaticCandidateCost", choice->CandidateCost);
  }

  /// Port 1: rho where the density is defined, so that downstream filters (the
  /// accumulator's z_max) see exactly where it is not zero: at the points when
  /// pre-classified (what the chains interpolate), else the cell averages (mass / volume;
  /// 0 off the support). Built once per set-up.
  void AddPortDensity(vtkDataArray* density, bool onPoints)
  {
    SetPortDensity(this->FieldOutput, density, onPoints);
    this->FieldOutput->GetFieldData()->AddArray(
      this->Output->GetFieldData()->GetAbstractArray("TotalMass"));
  }

  /// A piece that gets no points: empty arrays of the right names, the field data.
  void EmptyPiece(const metropolis::SamplingTables* tables, vtkDataArray* density, bool onPoints)
  {
    vtkNew<vtkPoints> points;
    this->Output->SetPoints(points);
    vtkNew<vtkDoubleArray> densities;
    densities->SetName("Density");
    this->Output->GetPointData()->AddArray(densities);
    this->Output->GetPointData()->SetScalars(densities);
    vtkNew<vtkDoubleArray> scalars;
    scalars->SetName(this->ScalarName.c_str());
    this->Output->GetPointData()->AddArray(scalars);
    this->AddFieldData(tables ? std::max(0.0, tables->TotalMass) : 0.0, 0.0, 0.0, 0.0, 0.0);
    if (tables && density)
    {
      this->AddPortDensity(density, onPoints);
    }
    else
    {
      vtkNew<vtkFloatArray> zero;
      zero->SetName("Density");
      zero->SetNumberOfTuples(
        onPoints ? this->FieldOutput->GetNumberOfPoints() : this->FieldOutput->GetNumberOfCells());
      zero->Fill(0.0);
      SetPortDensity(this->FieldOutput, zero, onPoints);
    }
  }

  /// The tables from the cell summaries, once per set-up; with port 1's cell means when
  /// the session has no FieldDensity (cellMeans).
  template<class TableDensity, class Density>
  const metropolis::SamplingTables& Tables(const TableDensity& summaries,
    PassState<Density>& state,
    int threads,
    bool cellMeans)
  {
    if (!state.HaveTables)
    {
      float* means = nullptr;
      if (cellMeans)
      {
        state.CellMeans = vtkSmartPointer<vtkFloatArray>::New();
        state.CellMeans->SetName("Density");
        const vtkIdType cells = summaries.NumberOfCells();
        metropolis::AllocateLargeTuples(state.CellMeans.GetPointer(), cells);
        means = state.CellMeans->GetPointer(0);
        // Zeroed by all threads: the first touch of fresh pages is much of the set-up's cost.
#pragma omp parallel for schedule(static) num_threads(threads)
        for (vtkIdType c = 0; c < cells; ++c)
        {
          means[c] = 0.0f;
        }
      }
      state.Tables = metropolis::BuildSamplingTables(summaries, threads, means);
      state.HaveTables = true;
      if (state.Tables.DegenerateCells > 0)
      {
        vtkWarningWithObjectMacro(this->Self,
          << state.Tables.DegenerateCells << " cells with zero or non-finite volume were skipped.");
      }
    }
    if (this->Settings.Chain.Rules == metropolis::ProposalRules::Paper)
    {
      metropolis::BuildSites(summaries, state.Tables, threads); // once, when first needed
    }
    return state.Tables;
  }

  /// SamplingMethod Automatic: a chains' pilot and an independent pilot of PilotPoints
  /// (fewer if the run asks for fewer) with the fixed PilotSeed, so that the choice
  /// depends on the data and the chain settings only; their points are discarded.
  template<class Density>
  metropolis::MethodChoice Pilots(const Density& density, const metropolis::SamplingTables& tables)
  {
    metropolis::MethodChoice choice;
    // A candidate's cost against a chain step, measured with MetropolisMethodTime and
    // methods-style runs (PERFORMANCE.md, "Automatic"): on image data 0.7-0.93 drawn by
    // mass (the time ratio, nothing rejected) and 0.74-1.02 by bound (the time ratio x the
    // acceptance, post-classified) on the brain MRI, its labels and the tornado, taken as 1;
    // on tetrahedra 0.2-0.35 (a chain step searches for its cell, a candidate knows it).
    choice.CandidateCost = std::is_same_v<Density, metropolis::TetrahedralMeshDensity> ? 0.25 : 1.0;
    metropolis::SamplerSettings pilot = this->Settings;
    pilot.NumberOfPoints = std::min<std::uint64_t>(pilot.NumberOfPoints, metropolis::PilotPoints);
    pilot.Seed = metropolis::PilotSeed;
    std::vector<glm::dvec3> points(static_cast<std::size_t>(pilot.NumberOfPoints));
    metropolis::SamplerState<Density> chains;
    const metropolis::SamplerResult walked = metropolis::RunSamplerPass(
      density,
      tables,
      pilot,
      chains,
      0,
      1,
      [&points](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation&)
      { points[i] = x; },
      nullptr);
    metropolis::SamplerState<Density> draws;
    const metropolis::SamplerResult drawn = metropolis::RunIndependentSamplerPass(
      density,
      tables,
      pilot,
      draws,
      0,
      1,
      [](std::uint64_t, const glm::dvec3&, const metropolis::Evaluation&) {},
      nullptr);
    if (!walked.Completed || !drawn.Completed)
    {
      return choice; // the chains, which report what failed
    }
    choice.ChainTau =
      metropolis::ImageTau(walked.ChainOffsets, [&points](std::uint64_t i) { return points[i]; });
    choice.IndependentAcceptance = drawn.Statistics.AcceptanceRate();
    choice.Decide();
    return choice;
  }

  /// One pass of `passes` on the chains' density (after Prepare); discard replays a pass
  /// without output.
  template<class Density>
  bool Run(const Density& density, PassState<Density>& state, int pass, int passes, bool discard)
  {
    const metropolis::SamplingTables& tables = state.Tables;
    const double h = tables.CharacteristicCellSize();
    this->Settings.Chain.StepLength = this->RelativeStep * h;
    // Automatic under the paper's rules: the paper's chains (the independent draws have no
    // such rules), without pilots.
    const bool pilots =
      this->Automatic && this->Settings.Chain.Rules != metropolis::ProposalRules::Paper;
    if (this->Automatic && !pilots)
    {
      this->Independent = false;
    }
    if (pilots)
    {
      const metropolis::ChainSettings& c = this->Settings.Chain;
      const std::vector<double> key = { static_cast<double>(std::min<std::uint64_t>(
                                          this->Settings.NumberOfPoints, metropolis::PilotPoints)),
        static_cast<double>(this->Settings.NumberOfChains),
        c.StepLength,
        static_cast<double>(c.JumpInterval),
        static_cast<double>(c.BurnIn),
        static_cast<double>(c.Rules),
        c.RepeatRejected ? 1.0 : 0.0 };
      if (state.ChoiceKey != key)
      {
        state.Choice = this->Pilots(density, tables);
        state.ChoiceKey = key;
      }
      this->Independent = state.Choice.Independent;
    }
    if (!this->Progress(0.05))
    {
      return false;
    }

    if (discard)
    {
      // Replaying a pass nobody asked for (passes requested out of order): the chains
      // must advance through it, its points go nowhere.
      auto nowhere = [](std::uint64_t, const glm::dvec3&, const metropolis::Evaluation&) {};
      const metropolis::SamplerResult skipped =
        this->Independent
          ? metropolis::RunIndependentSamplerPass(
              density, tables, this->Settings, state.Chains, pass, passes, nowhere, nullptr)
          : metropolis::RunSamplerPass(
              density, tables, this->Settings, state.Chains, pass, passes, nowhere, nullptr);
      return skipped.Completed;
    }
    const std::uint64_t chainCount = std::max<std::uint64_t>(1, this->Settings.NumberOfChains);
    const vtkIdType n = static_cast<vtkIdType>(metropolis::PassOffsets(
      metropolis::ChainOffsets(this->Settings.NumberOfPoints, chainCount), pass, passes)
                                                 .back());
    const bool useDouble = UseDoublePoints(this->Precision, this->Bounds, h);
    if (!this->Shared && !FitsInMemory(this->Self,
                           n,
                           useDouble,
                           this->Vertices,
                           this->Self->GetColorTransferFunction() != nullptr,
                           passes))
    {
      return false;
    }
    std::unique_ptr<PointArrays> own;
    PointArrays* arrays = this->Shared;
    const std::uint64_t at = arrays ? static_cast<std::uint64_t>(this->Offset) : 0;
    if (!arrays)
    {
      own = std::make_unique<PointArrays>(n, useDouble, this->ScalarName, this->Bounds);
      arrays = own.get();
    }
    auto progress = [this](double f) { return this->Progress(0.05 + 0.9 * f); };
    auto write = [arrays, at](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& e)
    { arrays->Write(at + i, x, e); };
    const metropolis::SamplerResult result =
      this->Independent
        ? metropolis::RunIndependentSamplerPass(
            density, tables, this->Settings, state.Chains, pass, passes, write, progress)
        : metropolis::RunSamplerPass(
            density, tables, this->Settings, state.Chains, pass, passes, write, progress);
    if (result.StartFailed)
    {
      vtkErrorWithObjectMacro(this->Self,
        "Could not draw starting points: the density is numerically zero on its support.");
      return false;
    }
    if (!result.Completed)
    {
      return false;
    }
    if (own)
    {
      own->Attach(this->Output,
        this->Self->GetColorTransferFunction(),
        this->Vertices,
        this->Settings.NumberOfThreads);
    }
    const double* xd = arrays->Doubles ? arrays->Doubles + 3 * at : nullptr;
    const float* xf = arrays->Floats ? arrays->Floats + 3 * at : nullptr;
    const double* rho = arrays->Rho + at;
    const double ess = metropolis::EffectiveSampleSize(
      result.ChainOffsets,
      [&](std::uint64_t i)
      {
        return xd ? glm::dvec3(xd[3 * i], xd[3 * i + 1], xd[3 * i + 2])
                  : glm::dvec3(xf[3 * i], xf[3 * i + 1], xf[3 * i + 2]);
      },
      [&](std::uint64_t i) { return rho[i]; },
      this->Settings.NumberOfThreads);

    this->AddFieldData(tables.TotalMass,
      result.Statistics.AcceptanceRate(),
      ess,
      this->Settings.Chain.StepLength,
      h);
    this->AddMethodData(pilots ? &state.Choice : nullptr);
    this->Progress(1.0);
    return true;
  }
};

/// The set-up of one density type (TableDensity gives the cell summaries, Density runs
/// the chains; they may be the same object).
template<class TableDensity, class Density>
struct SessionOf : Session
{
  std::unique_ptr<TableDensity> SummaryOwner;
  std::unique_ptr<Density> DensityOwner;
  const TableDensity* Summaries = nullptr;
  PassState<Density> State;

  const metropolis::SamplingTables& Tables(Job& job, int threads) override
  {
    return job.Tables(*this->Summaries, this->State, threads, !this->FieldDensity);
  }

  void ResetChains() override
  {
    this->State.Chains.Restart(); // keeps the independent sweeps' buffers
  }
  vtkDataArray* PortDensity() override
  {
    return this->FieldDensity ? this->FieldDensity.GetPointer()
                              : static_cast<vtkDataArray*>(this->State.CellMeans.GetPointer());
  }

  bool Pass(Job& job, int pass, int passes) override
  {
    if (this->State.Chains.Started &&
        this->State.Chains.NextPass > static_cast<std::uint64_t>(pass))
    {
      this->State.Chains.Restart(); // keeps the independent sweeps' buffers
    }
    for (int p = static_cast<int>(this->State.Chains.NextPass); p < pass; ++p)
    {
      if (!job.Run(*this->DensityOwner, this->State, p, passes, true))
      {
        return false;
      }
    }
    if (!job.Run(*this->DensityOwner, this->State, pass, passes, false))
    {
      return false;
    }
    job.AddPortDensity(this->PortDensity(), this->PortDensityOnPoints);
    return true;
  }
};

} // namespace detail
} // namespace metropolis

namespace
{

using metropolis::detail::Job;
using metropolis::detail::Session;
using metropolis::detail::SessionOf;

// Choose the density evaluation for the input (image, tetrahedra, any data set). The
// session owns the field and everything the density refers to.
std::unique_ptr<Session> BuildSession(vtkMetropolisPointSampler* self,
  vtkDataSet* input,
  metropolis::DensityField&& field)
{
  vtkImageData* image = metropolis::AxisAlignedImage(input);
  if (image && self->GetUseImageFastPath())
  {
    const double* spacing = image->GetSpacing();
    using Grid = metropolis::RegularGridDensity;
    auto session = std::make_unique<SessionOf<Grid, Grid>>();
    session->Field = std::move(field);
    double origin[3];
    // The first point of the extent, which need not start at 0.
    image->GetPoint(0, origin);
    session->DensityOwner = std::make_unique<Grid>(image->GetDimensions(),
      glm::dvec3(origin[0], origin[1], origin[2]),
      glm::dvec3(spacing[0], spacing[1], spacing[2]),
      session->Field);
    session->Summaries = session->DensityOwner.get();
    return session;
  }
  if (vtkUnstructuredGrid* tetrahedra = TetrahedraOnly(input, self->GetUseTetrahedralFastPath()))
  {
    // Tetrahedra located by their own barycentric maps and a bin grid; the tables come
    // from the general path's cell summaries (no locator needed for those).
    auto session =
      std::make_unique<SessionOf<metropolis::DataSetDensity, metropolis::TetrahedralMeshDensity>>();
    session->Field = std::move(field);
    const vtkIdType nPoints = tetrahedra->GetNumberOfPoints();
    const vtkIdType nCells = tetrahedra->GetNumberOfCells();
    session->Points.resize(static_cast<std::size_t>(3 * nPoints));
    for (vtkIdType i = 0; i < nPoints; ++i)
    {
      tetrahedra->GetPoint(i, session->Points.data() + 3 * i);
    }
    session->Ids.resize(static_cast<std::size_t>(4 * nCells));
    vtkCellArray* cells = tetrahedra->GetCells();
    for (vtkIdType c = 0; c < nCells; ++c)
    {
      vtkIdType count;
      const vtkIdType* cellIds;
      cells->GetCellAtId(c, count, cellIds);
      std::copy(cellIds, cellIds + 4, session->Ids.data() + 4 * c);
    }
    session->Data = vtk::TakeSmartPointer(input->NewInstance());
    session->Data->ShallowCopy(input);
    session->SummaryOwner =
      std::make_unique<metropolis::DataSetDensity>(session->Data, nullptr, session->Field);
    session->Summaries = session->SummaryOwner.get();
    session->DensityOwner =
      std::make_unique<metropolis::TetrahedralMeshDensity>(session->Points.data(),
        nPoints,
        session->Ids.data(),
        nCells,
        session->Field,
        metropolis::ResolveThreads(self->GetNumberOfThreads()));
    return session;
  }
  using General = metropolis::DataSetDensity;
  auto session = std::make_unique<SessionOf<General, General>>();
  session->Field = std::move(field);
  // A fresh locator of the chosen kind, so that executing never modifies this filter's members.
  if (self->GetCellLocator())
  {
    session->Locator = vtk::TakeSmartPointer(self->GetCellLocator()->NewInstance());
    session->Locator->SetNumberOfCellsPerNode(self->GetCellLocator()->GetNumberOfCellsPerNode());
  }
  else
  {
    session->Locator = vtkSmartPointer<vtkStaticCellLocator>::New();
  }
  // Locate in a shallow copy so that the user's data set is never touched.
  session->Data = vtk::TakeSmartPointer(input->NewInstance());
  session->Data->ShallowCopy(input);
  session->Locator->SetDataSet(session->Data);
  session->Locator->BuildLocator();
  session->DensityOwner =
    std::make_unique<General>(session->Data, session->Locator, session->Field);
  session->Summaries = session->DensityOwner.get();
  return session;
}

} // namespace

class vtkMetropolisPointSampler::vtkInternals
{
public:
  std::vector<std::unique_ptr<Session>> Kept; // per leaf, between executions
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
    // Distributed: each rank takes its piece (an extent split for structured data).
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(),
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()));
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), pieces);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      vtkNew<vtkExtentTranslator> translator;
      translator->SetWholeExtent(inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()));
      translator->SetPiece(outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()));
      translator->SetNumberOfPieces(pieces);
      translator->SetGhostLevel(0);
      translator->PieceToExtent();
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), translator->GetExtent(), 6);
      // The extent is the piece: upstream must not split it again.
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    }
    else
    {
      // No whole extent (a composite, unstructured data): the pieces alone say what to
      // read; a downstream image's extent must not reach structured leaves upstream.
      inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT());
    }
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

// The sampled scalar's name on the points: its own, except that "Density" is rho's.
std::string OutputScalarName(const char* name)
{
  const std::string n = name ? name : "Scalars";
  return n == "Density" ? std::string("InputDensity") : n;
}

/// One data set to sample: the input itself, or one leaf of a composite input.
struct Leaf
{
  vtkDataSet* Data = nullptr;
  unsigned int FlatIndex = 0; ///< the leaf's flat index in the composite (0: no composite)
  vtkDataArray* Array = nullptr;
  int Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  std::vector<std::uint64_t> Fingerprint;
  std::unique_ptr<Session> Fresh; ///< built by this execution
  Session* Set = nullptr;         ///< Fresh, or the one kept from the passes before
  double Mass = 0.0;
  bool Sampled = false; ///< tables with cells of positive mass
  std::uint64_t Points = 0;
  vtkSmartPointer<vtkPolyData> Output;
  vtkSmartPointer<vtkDataSet> FieldOutput;
};

/// The settings that do not depend on the data.
bool CheckSettings(vtkMetropolisPointSampler* self, int pass, int passes)
{
  const double step = self->GetStepLength();
  if (!(step > 0.0) || !std::isfinite(step))
  {
    vtkErrorWithObjectMacro(self, "StepLength must be positive and finite; it is " << step << ".");
    return false;
  }
  if (passes < 1 || pass < 0 || pass >= passes)
  {
    vtkErrorWithObjectMacro(self,
      "Pass " << pass << " of " << passes << " was requested: passes are 0 to "
              << "NumberOfPasses - 1, and NumberOfPasses is at least 1.");
    return false;
  }
  if (self->GetTransferFunction() &&
      ConvertTransferFunction(self->GetTransferFunction()).HasNegativeValues())
  {
    vtkErrorWithObjectMacro(
      self, "The transfer function has negative values; densities must be >= 0.");
    return false;
  }
  return true;
}

/// Why a data set cannot be sampled, or nullptr: it has cells, 3-D ones, and the array.
/// The chosen scalar array of a data set and its association (GetInputArrayToProcess).
using ArrayOf = std::function<vtkDataArray*(vtkDataSet*, int&)>;

const char* Unusable(const ArrayOf& arrayOf, vtkDataSet* data, Leaf& leaf)
{
  if (data->GetNumberOfCells() == 0)
  {
    return "no cells";
  }
  if (!HasThreeDimensionalCells(data))
  {
    return "no 3-D cells";
  }
  leaf.Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  leaf.Array = arrayOf(data, leaf.Association);
  if (!leaf.Array)
  {
    return "no scalar array";
  }
  return nullptr;
}

/// The array is usable: point or cell data of the right length, the component exists.
bool CheckArray(vtkMetropolisPointSampler* self, const Leaf& leaf)
{
  vtkDataArray* array = leaf.Array;
  if (leaf.Association != vtkDataObject::FIELD_ASSOCIATION_POINTS &&
      leaf.Association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    vtkErrorWithObjectMacro(self, "The scalar array must be point data or cell data.");
    return false;
  }
  const vtkIdType expected = leaf.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS
                               ? leaf.Data->GetNumberOfCells()
                               : leaf.Data->GetNumberOfPoints();
  if (array->GetNumberOfTuples() != expected)
  {
    vtkErrorWithObjectMacro(self,
      "Array " << (array->GetName() ? array->GetName() : "(unnamed)") << " has "
               << array->GetNumberOfTuples() << " tuples; expected " << expected << ".");
    return false;
  }
  if (self->GetScalarComponent() >= array->GetNumberOfComponents())
  {
    vtkErrorWithObjectMacro(self,
      "ScalarComponent " << self->GetScalarComponent() << " does not exist: the array has "
                         << array->GetNumberOfComponents() << " components.");
    return false;
  }
  return true;
}

/// The leaves of a composite input that are volumes with the array (the others skipped
/// with one warning); an error if none is (serially).
bool CollectCompositeLeaves(vtkMetropolisPointSampler* self,
  const ArrayOf& arrayOf,
  vtkCompositeDataSet* composite,
  bool distributed,
  std::vector<Leaf>& leaves)
{
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(composite->NewIterator());
  it->SkipEmptyNodesOn();
  std::size_t total = 0;
  std::vector<std::string> skipped;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    ++total;
    vtkDataSet* data = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    Leaf leaf;
    leaf.Data = data;
    leaf.FlatIndex = it->GetCurrentFlatIndex();
    const char* why = data ? Unusable(arrayOf, data, leaf) : "not a data set";
    if (why)
    {
      // Empty pieces (no cells at all) are routine in partitioned data: not worth a word.
      if (std::strcmp(why, "no cells") != 0)
      {
        skipped.push_back(std::to_string(leaf.FlatIndex) + " (" + why + ")");
      }
      continue;
    }
    if (!CheckArray(self, leaf))
    {
      return false;
    }
    leaves.push_back(std::move(leaf));
  }
  if (!skipped.empty())
  {
    std::string list;
    for (std::size_t i = 0; i < skipped.size() && i < 8; ++i)
    {
      list += (i ? ", " : "") + skipped[i];
    }
    vtkWarningWithObjectMacro(self,
      << skipped.size() << " of " << total << " leaves of the " << composite->GetClassName()
      << " were skipped (flat index and why: " << list << (skipped.size() > 8 ? ", ..." : "")
      << ").");
  }
  if (leaves.empty() && !distributed)
  {
    vtkErrorWithObjectMacro(self,
      "The " << composite->GetClassName() << " holds no volume: none of its " << total
             << " leaves is a data set with 3-D cells and the chosen scalar array.");
    return false;
  }
  return true;
}

/// The data sets to sample. A data set is one leaf (an error if it is no volume, except an
/// empty MPI piece); a composite gives its leaves that are volumes with the array, the
/// others skipped with one warning, and is an error if none is (serially).
bool CollectLeaves(vtkMetropolisPointSampler* self,
  const ArrayOf& arrayOf,
  vtkDataObject* input,
  bool distributed,
  std::vector<Leaf>& leaves)
{
  if (auto* data = vtkDataSet::SafeDownCast(input))
  {
    if (distributed && data->GetNumberOfCells() == 0)
    {
      return true; // an empty piece
    }
    Leaf leaf;
    leaf.Data = data;
    const char* why = Unusable(arrayOf, data, leaf);
    if (why && std::strcmp(why, "no scalar array") == 0)
    {
      vtkErrorWithObjectMacro(
        self, "No input scalar array: choose one with SetInputArrayToProcess (Scalars).");
      return false;
    }
    if (why)
    {
      vtkErrorWithObjectMacro(self,
        "The input has no 3-D cells: the sampler needs a volume (image data with at least two "
        "points along every axis, or a grid of 3-D cells).");
      return false;
    }
    if (!CheckArray(self, leaf))
    {
      return false;
    }
    leaves.push_back(std::move(leaf));
    return true;
  }
  auto* composite = vtkCompositeDataSet::SafeDownCast(input);
  if (!composite)
  {
    vtkErrorWithObjectMacro(self,
      "The input is a " << (input ? input->GetClassName() : "null object")
                        << ": the sampler needs a volume (a vtkDataSet with 3-D cells, or a "
                           "composite data set of them).");
    return false;
  }
  return CollectCompositeLeaves(self, arrayOf, composite, distributed, leaves);
}

/// Whether a field is pre-classified: the transfer function at the vertices (the paper's
/// order), or cell data (one value a cell either way). FinishDensityField sets the mode.
bool PreClassified(vtkMetropolisPointSampler* self, const metropolis::DensityField& field)
{
  return !(self->GetClassification() == vtkMetropolisPointSampler::POST_CLASSIFICATION &&
           !field.CellCentred);
}

/// Whether an array's scalars are all exactly floats: one component of a float or a
/// 8- or 16-bit integer array (a magnitude is computed in double, and is not).
bool CompactScalars(vtkDataArray* array, int component)
{
  if (component < 0 && array->GetNumberOfComponents() > 1)
  {
    return false;
  }
  switch (array->GetDataType())
  {
    case VTK_FLOAT:
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
      return true;
    default:
      return false;
  }
}

/// The in-place type of an array CompactScalars accepts.
metropolis::DensityField::InPlaceType InPlaceTypeOf(int vtkType)
{
  using T = metropolis::DensityField::InPlaceType;
  switch (vtkType)
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return T::Int8;
    case VTK_UNSIGNED_CHAR:
      return T::UInt8;
    case VTK_SHORT:
      return T::Int16;
    case VTK_UNSIGNED_SHORT:
      return T::UInt16;
    default:
      return T::Float;
  }
}

/// A leaf's scalars (the chosen component or the magnitude, as doubles); counts the
/// non-finite ones and widens [lo, hi] by the finite ones. A field that will be
/// pre-classified gets them straight in the odd slots of its (rho, scalar) pairs.
void ExtractLeafScalars(vtkMetropolisPointSampler* self,
  const Leaf& leaf,
  metropolis::DensityField& field,
  std::int64_t& nonFinite,
  double& lo,
  double& hi)
{
  field.CellCentred = leaf.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  vtkDataArray* array = leaf.Array;
  const int component = array->GetNumberOfComponents() == 1 ? 0 : self->GetScalarComponent();
  const int threads = metropolis::ResolveThreads(self->GetNumberOfThreads());
  const bool pairs = PreClassified(self, field);
  const std::size_t n = static_cast<std::size_t>(array->GetNumberOfTuples());
  ExtractScalars::Range range;
  range.Low = lo;
  range.High = hi;
  auto extract = [&](auto* out, int stride)
  {
    if (!vtkArrayDispatch::Dispatch::Execute(
          array, ExtractScalars{}, component, threads, out, stride, range))
    {
      ExtractScalars{}(array, component, threads, out, stride, range);
    }
  };
  if (pairs && array->GetNumberOfComponents() == 1 && array->HasStandardMemoryLayout() &&
      CompactScalars(array, component))
  {
    // A float or 8/16-bit array read in place (FinishDensityField): only its range here.
    extract(static_cast<float*>(nullptr), 1);
    if (range.NonFinite == 0)
    {
      field.ScalarInPlace = array->GetVoidPointer(0);
      field.InPlaceKind = InPlaceTypeOf(array->GetDataType());
      lo = range.Low;
      hi = range.High;
      return;
    }
  }
  range.NonFinite = 0; // counted again by the copy below (the range pass may have counted)
  if (pairs && CompactScalars(array, component))
  {
    field.Compact.resize(2 * n); // (rho, scalar) as floats: PreClassifyCompact
    extract(field.Compact.data() + 1, 2);
  }
  else
  {
    metropolis::LargeVector<double>& out = pairs ? field.Interleaved : field.Scalar;
    out.resize(pairs ? 2 * n : n);
    extract(out.data() + (pairs ? 1 : 0), pairs ? 2 : 1);
  }
  lo = range.Low;
  hi = range.High;
  nonFinite += range.NonFinite;
}

/// rho of a pre-classified field not read in place, as port 1's Density: floats for the
/// compact layout (its own rho), doubles for the double pairs (rho may be 1e-300).
vtkSmartPointer<vtkDataArray> CopyDensity(const metropolis::DensityField& field,
  vtkIdType n,
  int threads)
{
  auto fill = [&](auto array) -> vtkSmartPointer<vtkDataArray>
  {
    metropolis::AllocateLargeTuples(array.GetPointer(), n);
    auto* values = array->GetPointer(0);
    using Value = std::remove_pointer_t<decltype(values)>;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (vtkIdType i = 0; i < n; ++i)
    {
      values[i] = static_cast<Value>(field.DensityAt(i));
    }
    return array;
  };
  vtkSmartPointer<vtkDataArray> out = !field.Compact.empty()
                                        ? fill(vtkSmartPointer<vtkFloatArray>::New())
                                        : fill(vtkSmartPointer<vtkDoubleArray>::New());
  out->SetName("Density");
  return out;
}

/// The density of a leaf from its scalars: the transfer function (or the ramp over
/// [lo, hi], the whole input's range), the classification, the cells that carry no
/// density (ghosts owned by another piece, cells hidden by a finer AMR level). Returns
/// rho as port 1 shows it when pre-classified (Session::FieldDensity), else null.
vtkSmartPointer<vtkDataArray> FinishDensityField(vtkMetropolisPointSampler* self,
  const Leaf& leaf,
  metropolis::DensityField& field,
  double lo,
  double hi)
{
  field.Function = self->GetTransferFunction()
                     ? ConvertTransferFunction(self->GetTransferFunction())
                     : metropolis::TransferFunction::Ramp(lo, hi);
  field.Mode =
    PreClassified(self, field) ? metropolis::Classification::Pre : metropolis::Classification::Post;
  if (vtkUnsignedCharArray* ghosts = leaf.Data->GetCellGhostArray())
  {
    const vtkIdType cells = leaf.Data->GetNumberOfCells();
    // REFINEDCELL: covered by a finer AMR level (vtkAMRUtilities::BlankCells), which
    // carries that region's density; HIDDENCELL: blanked.
    const unsigned char excluded = vtkDataSetAttributes::DUPLICATECELL |
                                   vtkDataSetAttributes::HIDDENCELL |
                                   vtkDataSetAttributes::REFINEDCELL;
    field.Excluded.assign(static_cast<std::size_t>(cells), 0);
    for (vtkIdType c = 0; c < cells && c < ghosts->GetNumberOfTuples(); ++c)
    {
      field.Excluded[static_cast<std::size_t>(c)] = (ghosts->GetValue(c) & excluded) ? 1 : 0;
    }
  }
  if (field.Mode == metropolis::Classification::Pre)
  {
    // (rho, scalar) side by side: a chain step reads half the cache lines. The scalars
    // are already in place (ExtractLeafScalars).
    const int threads = metropolis::ResolveThreads(self->GetNumberOfThreads());
    const vtkIdType n = leaf.Array->GetNumberOfTuples();
    if (field.ScalarInPlace && field.RhoFloat.empty())
    {
      // The array in place (ExtractLeafScalars found it finite): rho as floats only, or
      // exact double pairs when rho leaves a float's range. The floats are port 1's
      // Density array itself: stored once.
      vtkNew<vtkFloatArray> rho;
      metropolis::AllocateLargeTuples(rho.GetPointer(), n);
      field.PreClassifyScalarsInPlace(n, threads, rho->GetPointer(0));
      if (field.RhoExternal)
      {
        rho->SetName("Density");
        return rho;
      }
    }
    else if (!field.Compact.empty())
    {
      field.PreClassifyCompact(threads); // else it falls back to double pairs by itself
    }
    else
    {
      field.PreClassifyInterleaved(threads);
    }
    return CopyDensity(field, n, threads);
  }
  for (double& v : field.Scalar)
  {
    // Non-finite scalars must not poison interpolation.
    v = std::isfinite(v) ? v : 0.0;
  }
  return nullptr;
}

/// This rank's share of the points (distributed runs): the one collective of an
/// execution. Every rank calls it exactly once, failed or not.
struct RankShare
{
  bool Ok = false;
  std::uint64_t Points = 0;
  std::uint64_t Seed = 0;
  double GlobalMass = 0.0;
  double Bounds[6];
};

RankShare ShareOverRanks(vtkMetropolisPointSampler* self,
  vtkMultiProcessController* controller,
  double mass,
  bool failed,
  const double pieceBounds[6])
{
  RankShare share;
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();
  double local[8] = { mass,
    failed ? 1.0 : 0.0,
    pieceBounds[0],
    pieceBounds[1],
    pieceBounds[2],
    pieceBounds[3],
    pieceBounds[4],
    pieceBounds[5] };
  std::vector<double> all(8 * static_cast<std::size_t>(ranks));
  controller->AllGather(local, all.data(), 8);
  bool anyFailed = false;
  std::vector<double> masses(static_cast<std::size_t>(ranks));
  double bounds[6] = {
    VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN
  };
  for (int r = 0; r < ranks; ++r)
  {
    const double* v = all.data() + 8 * r;
    masses[static_cast<std::size_t>(r)] = v[0];
    share.GlobalMass += v[0];
    anyFailed = anyFailed || v[1] != 0.0;
    for (int a = 0; a < 3; ++a)
    {
      bounds[2 * a] = std::min(bounds[2 * a], v[2 + 2 * a]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], v[3 + 2 * a]);
    }
  }
  if (anyFailed)
  {
    if (!failed)
    {
      vtkErrorWithObjectMacro(self, "Another rank failed: nothing sampled (see its message).");
    }
    return share;
  }
  if (!(share.GlobalMass > 0.0))
  {
    vtkErrorWithObjectMacro(self,
      "The transfer function maps the whole data set (all pieces) to zero density: nothing "
      "to sample.");
    return share;
  }
  share.Points = metropolis::ShareByMass(
    masses, static_cast<std::uint64_t>(self->GetNumberOfPoints()))[static_cast<std::size_t>(rank)];
  // Distinct, deterministic streams per rank.
  share.Seed = static_cast<std::uint64_t>(self->GetSeed()) ^
               (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(rank + 1));
  std::copy(bounds, bounds + 6, share.Bounds);
  share.Ok = true;
  return share;
}

/// The serial run's "share": all the points, the filter's seed; an error if nothing has
/// density.
RankShare SerialShare(vtkMetropolisPointSampler* self, double mass, const double bounds[6])
{
  RankShare share;
  if (!(mass > 0.0))
  {
    vtkErrorWithObjectMacro(self,
      "The transfer function maps the whole data set to zero density: nothing to sample. "
      "Raise the function where the data's values lie.");
    return share;
  }
  share.Points = static_cast<std::uint64_t>(self->GetNumberOfPoints());
  share.Seed = self->GetSeed();
  share.GlobalMass = mass;
  std::copy(bounds, bounds + 6, share.Bounds);
  share.Ok = true;
  return share;
}

double FieldValue(vtkPolyData* data, const char* name)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : 0.0;
}

/// What a leaf's run reported (its field data), kept once its points are copied.
struct LeafReport
{
  unsigned int FlatIndex;
  double Mass;
  vtkIdType Points;
  double AcceptanceRate, EffectiveSampleSize, StepLength, CellSize;
  std::string Method; ///< the method the leaf was drawn with ("" when it got no points)
};

/// A composite input's points, one set of arrays for all leaves, each leaf writing its
/// slice: allocated for this pass's share of every leaf, in double precision if any leaf
/// needs it. Null (with an error) if it cannot fit in memory.
std::unique_ptr<PointArrays> AllocateLeafPoints(vtkMetropolisPointSampler* self,
  std::vector<Leaf>& leaves,
  std::vector<Job>& jobs,
  const std::vector<std::uint64_t>& counts,
  const std::string& scalarName,
  const double bounds[6],
  int pass,
  int passes,
  int threads)
{
  vtkIdType total = 0;
  bool useDouble = false;
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    const std::uint64_t chains = std::max<std::uint64_t>(1, jobs[i].Settings.NumberOfChains);
    const vtkIdType n = static_cast<vtkIdType>(
      metropolis::PassOffsets(metropolis::ChainOffsets(counts[i], chains), pass, passes).back());
    jobs[i].Offset = total;
    total += n;
    if (n > 0)
    {
      const double h = leaves[i].Set->Tables(jobs[i], threads).CharacteristicCellSize();
      useDouble = useDouble || UseDoublePoints(self->GetOutputPointsPrecision(), bounds, h);
    }
  }
  if (!FitsInMemory(self,
        total,
        useDouble,
        self->GetGenerateVertices(),
        self->GetColorTransferFunction() != nullptr,
        passes))
  {
    return nullptr;
  }
  auto arrays = std::make_unique<PointArrays>(total, useDouble, scalarName, bounds);
  for (Job& job : jobs)
  {
    job.Shared = arrays.get();
  }
  return arrays;
}

/// A composite input's points become the output: the leaves' slices with a point array
/// CompositeIndex naming the leaf (colours mapped once for all points, one vertex each).
std::vector<LeafReport> FinishLeafPoints(vtkMetropolisPointSampler* self,
  std::vector<Leaf>& leaves,
  const std::vector<Job>& jobs,
  PointArrays& arrays,
  vtkPolyData* output)
{
  vtkNew<vtkUnsignedIntArray> index;
  index->SetName("CompositeIndex");
  metropolis::AllocateLargeTuples(index.GetPointer(), arrays.Size);
  std::vector<LeafReport> reports;
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    const Leaf& leaf = leaves[i];
    const vtkIdType begin = jobs[i].Offset;
    const vtkIdType end = i + 1 < leaves.size() ? jobs[i + 1].Offset : arrays.Size;
    std::fill(index->GetPointer(begin), index->GetPointer(end), leaf.FlatIndex);
    vtkPolyData* out = leaf.Output;
    reports.push_back({ leaf.FlatIndex,
      leaf.Mass,
      end - begin,
      out ? FieldValue(out, "AcceptanceRate") : 0.0,
      out ? FieldValue(out, "EffectiveSampleSize") : 0.0,
      out ? FieldValue(out, "StepLength") : 0.0,
      out ? FieldValue(out, "CharacteristicCellSize") : 0.0,
      out && out->GetFieldData()->GetAbstractArray("SamplingMethod")
        ? out->GetFieldData()->GetAbstractArray("SamplingMethod")->GetVariantValue(0).ToString()
        : std::string() });
  }
  arrays.Attach(output,
    self->GetColorTransferFunction(),
    self->GetGenerateVertices(),
    metropolis::ResolveThreads(self->GetNumberOfThreads()));
  output->GetPointData()->AddArray(index);
  return reports;
}

/// One tuple per leaf: LeafCompositeIndex, LeafMass, LeafNumberOfPoints, LeafStepLength,
/// LeafCharacteristicCellSize, LeafAcceptanceRate.
void AddLeafArrays(const std::vector<LeafReport>& reports, vtkFieldData* fd)
{
  auto addPerLeaf = [fd, &reports](vtkDataArray* a, const char* name, auto value)
  {
    a->SetName(name);
    for (const LeafReport& r : reports)
    {
      a->InsertNextTuple1(static_cast<double>(value(r)));
    }
    fd->AddArray(a);
  };
  addPerLeaf(vtkSmartPointer<vtkUnsignedIntArray>::New(),
    "LeafCompositeIndex",
    [](const LeafReport& r) { return r.FlatIndex; });
  addPerLeaf(
    vtkSmartPointer<vtkDoubleArray>::New(), "LeafMass", [](const LeafReport& r) { return r.Mass; });
  addPerLeaf(vtkSmartPointer<vtkTypeUInt64Array>::New(),
    "LeafNumberOfPoints",
    [](const LeafReport& r) { return r.Points; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafStepLength",
    [](const LeafReport& r) { return r.StepLength; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafCharacteristicCellSize",
    [](const LeafReport& r) { return r.CellSize; });
  addPerLeaf(vtkSmartPointer<vtkDoubleArray>::New(),
    "LeafAcceptanceRate",
    [](const LeafReport& r) { return r.AcceptanceRate; });
  // The method each leaf was drawn with (Automatic chooses per leaf), and the whole's:
  // that method, or "Mixed".
  vtkNew<vtkStringArray> methods;
  methods->SetName("LeafSamplingMethod");
  std::string whole;
  for (const LeafReport& r : reports)
  {
    methods->InsertNextValue(r.Method);
    if (!r.Method.empty())
    {
      whole = whole.empty() || whole == r.Method ? r.Method : std::string("Mixed");
    }
  }
  fd->AddArray(methods);
  if (!whole.empty())
  {
    vtkNew<vtkStringArray> method;
    method->SetName("SamplingMethod");
    method->InsertNextValue(whole);
    fd->AddArray(method);
  }
}

/// The field data of a composite input's points: the whole's (acceptance weighted by
/// points, step and cell size by mass, ESS summed) and one tuple per leaf (Leaf* arrays).
void AddCompositeFieldData(vtkMetropolisPointSampler* self,
  const std::vector<LeafReport>& reports,
  vtkPolyData* output,
  double totalMass,
  double pieceMass,
  bool distributed,
  const double bounds[6],
  std::uint64_t seed,
  int pass,
  int passes)
{
  vtkFieldData* fd = output->GetFieldData();
  auto addScalar = [fd](const char* name, double value)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fd->AddArray(a);
  };
  double points = 0.0, accepted = 0.0, ess = 0.0, step = 0.0, size = 0.0, mass = 0.0;
  for (const LeafReport& r : reports)
  {
    points += static_cast<double>(r.Points);
    accepted += r.AcceptanceRate * static_cast<double>(r.Points);
    ess += r.EffectiveSampleSize;
    if (r.Points > 0)
    {
      step += r.StepLength * r.Mass;
      size += r.CellSize * r.Mass;
      mass += r.Mass;
    }
  }
  addScalar("TotalMass", totalMass);
  if (distributed)
  {
    addScalar("PieceMass", pieceMass);
  }
  vtkNew<vtkDoubleArray> sourceBounds;
  sourceBounds->SetName("SourceBounds");
  sourceBounds->SetNumberOfValues(6);
  for (int i = 0; i < 6; ++i)
  {
    sourceBounds->SetValue(i, bounds[i]);
  }
  fd->AddArray(sourceBounds);
  addScalar("AcceptanceRate", points > 0.0 ? accepted / points : 0.0);
  addScalar("EffectiveSampleSize", ess);
  addScalar("StepLength", mass > 0.0 ? step / mass : 0.0);
  addScalar("CharacteristicCellSize", mass > 0.0 ? size / mass : 0.0);
  vtkNew<vtkIdTypeArray> chains;
  chains->SetName("NumberOfChains");
  chains->InsertNextValue(static_cast<vtkIdType>(self->GetNumberOfChains()));
  fd->AddArray(chains);
  vtkNew<vtkTypeUInt64Array> seedArray;
  seedArray->SetName("Seed");
  seedArray->InsertNextValue(seed);
  fd->AddArray(seedArray);
  if (passes > 1)
  {
    vtkNew<vtkIntArray> passArray;
    passArray->SetName("Pass");
    passArray->SetNumberOfComponents(2);
    passArray->InsertNextTuple2(pass, passes);
    fd->AddArray(passArray);
  }
  AddLeafArrays(reports, fd);
}

/// Port 1 of a composite input: its structure, each sampled leaf with its Density, the
/// others shallow copies with Density 0 (they carry no density).
void AssembleCompositeField(vtkMetropolisPointSampler* self,
  vtkCompositeDataSet* input,
  vtkCompositeDataSet* fieldOutput,
  std::vector<Leaf>& leaves,
  double totalMass)
{
  fieldOutput->CopyStructure(input);
  std::size_t next = 0;
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(input->NewIterator());
  it->SkipEmptyNodesOn();
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    if (next < leaves.size() && leaves[next].FlatIndex == it->GetCurrentFlatIndex())
    {
      fieldOutput->SetDataSet(it, leaves[next].FieldOutput);
      ++next;
      continue;
    }
    vtkDataSet* data = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    if (!data)
    {
      continue;
    }
    vtkSmartPointer<vtkDataSet> copy = vtk::TakeSmartPointer(data->NewInstance());
    copy->ShallowCopy(data);
    // No density here: a zero rho where the sampled leaves carry theirs (points when
    // pre-classified, cells when post-classified).
    const bool onPoints =
      self->GetClassification() != vtkMetropolisPointSampler::POST_CLASSIFICATION;
    vtkNew<vtkFloatArray> zero;
    zero->SetName("Density");
    zero->SetNumberOfTuples(onPoints ? copy->GetNumberOfPoints() : copy->GetNumberOfCells());
    zero->Fill(0.0);
    metropolis::detail::SetPortDensity(copy, zero, onPoints);
    fieldOutput->SetDataSet(it, copy);
  }
  vtkNew<vtkDoubleArray> mass;
  mass->SetName("TotalMass");
  mass->InsertNextValue(totalMass);
  fieldOutput->GetFieldData()->AddArray(mass);
}

enum class SetUp
{
  Failed, ///< another rank failed (the range collective said so)
  Reused,
  Built
};

/// The default ramp's range over all ranks (distributed, no transfer function): a
/// collective every rank makes once per execution, failed or not, before the share.
bool RangeOverRanks(vtkMetropolisPointSampler* self,
  vtkMultiProcessController* controller,
  double& lo,
  double& hi,
  bool failed)
{
  const double local[3] = { -lo, hi, failed ? 1.0 : 0.0 };
  double global[3] = { 0, 0, 0 };
  controller->AllReduce(local, global, 3, vtkCommunicator::MAX_OP);
  lo = -global[0];
  hi = global[1];
  if (global[2] != 0.0 && !failed)
  {
    vtkErrorWithObjectMacro(self, "Another rank failed: nothing sampled (see its message).");
  }
  return global[2] == 0.0;
}

/// Every leaf's scalars, each leaf's finite range and the whole range [lo, hi]; one warning
/// for all non-finite values.
void ExtractAllScalars(vtkMetropolisPointSampler* self,
  const std::vector<Leaf>& leaves,
  std::vector<metropolis::DensityField>& fields,
  std::vector<std::pair<double, double>>& ranges,
  double& lo,
  double& hi)
{
  fields.assign(leaves.size(), metropolis::DensityField());
  std::int64_t nonFinite = 0;
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    double leafLo = std::numeric_limits<double>::infinity(), leafHi = -leafLo;
    ExtractLeafScalars(self, leaves[i], fields[i], nonFinite, leafLo, leafHi);
    ranges[i] = { leafLo, leafHi };
    lo = std::min(lo, leafLo);
    hi = std::max(hi, leafHi);
  }
  if (nonFinite > 0)
  {
    vtkWarningWithObjectMacro(
      self, << nonFinite << " non-finite scalar values: the density is 0 there.");
  }
}

/// The filter settings a set-up (the density field, the tables, the locator) depends on:
/// the transfer function's content, the classification, the component, the fast paths and
/// the cell locator. Not the chains' knobs (points, seed, chains, burn-in, step, jumps,
/// method, rules, threads: the set-up is bit-identical for any number of threads) nor the
/// output's (precision, vertices, colours).
std::vector<double> SetUpDigest(vtkMetropolisPointSampler* self)
{
  std::vector<double> d;
  if (vtkPiecewiseFunction* tf = self->GetTransferFunction())
  {
    d.push_back(static_cast<double>(tf->GetSize()));
    d.push_back(tf->GetClamping());
    for (int i = 0; i < tf->GetSize(); ++i)
    {
      double node[4];
      tf->GetNodeValue(i, node);
      d.insert(d.end(), node, node + 4);
    }
  }
  else
  {
    d.push_back(-1.0); // the default ramp (its range is compared separately)
  }
  d.push_back(self->GetClassification());
  d.push_back(self->GetScalarComponent());
  d.push_back(self->GetUseImageFastPath());
  d.push_back(self->GetUseTetrahedralFastPath());
  vtkAbstractCellLocator* locator = self->GetCellLocator();
  d.push_back(static_cast<double>(reinterpret_cast<std::uintptr_t>(locator)));
  d.push_back(locator ? static_cast<double>(locator->GetMTime()) : 0.0);
  d.push_back(locator ? locator->GetNumberOfCellsPerNode() : 0.0);
  return d;
}

/// The set-up of every leaf: the ones kept from the executions before when the data, the
/// set-up's settings (SetUpDigest) and the default ramp's range are the same (the chains
/// restart when another knob or the number of passes changed), else built now. rampOverRanks widens
/// a local range to the global one (distributed runs without a transfer function; else it is null).
SetUp SetUpLeaves(vtkMetropolisPointSampler* self,
  std::vector<Leaf>& leaves,
  std::vector<std::unique_ptr<Session>>& kept,
  int passes,
  vtkIdType& setUps,
  const std::function<bool(double&, double&)>& rampOverRanks)
{
  bool reuse = kept.size() == leaves.size() && !leaves.empty();
  const std::vector<double> digest = SetUpDigest(self);
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    Leaf& leaf = leaves[i];
    leaf.Fingerprint = Fingerprint(leaf.Data, leaf.Array);
    leaf.Fingerprint.push_back(leaf.FlatIndex);
    reuse = reuse && kept[i] && kept[i]->Fingerprint == leaf.Fingerprint &&
            kept[i]->SetUpDigest == digest;
  }
  // The scalars of every leaf first: without a transfer function the ramp spans the
  // whole input's range (all leaves, all ranks), not each leaf's.
  std::vector<metropolis::DensityField> fields;
  std::vector<std::pair<double, double>> ranges(leaves.size());
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  auto extract = [&]() { ExtractAllScalars(self, leaves, fields, ranges, lo, hi); };
  if (reuse)
  {
    for (const auto& session : kept)
    {
      lo = std::min(lo, session->ScalarLow);
      hi = std::max(hi, session->ScalarHigh);
    }
  }
  else
  {
    kept.clear(); // free the old set-up before building the new one (peak memory)
    extract();
  }
  double rampLo = lo, rampHi = hi;
  if (rampOverRanks && !rampOverRanks(rampLo, rampHi))
  {
    return SetUp::Failed;
  }
  if (reuse && (kept.front()->RampLow != rampLo || kept.front()->RampHigh != rampHi))
  {
    reuse = false; // another rank's data changed the default ramp
    kept.clear();
    extract();
  }
  if (reuse)
  {
    for (std::size_t i = 0; i < leaves.size(); ++i)
    {
      Session& session = *kept[i];
      if (session.FilterTime != self->GetMTime() || session.Passes != passes)
      {
        session.ResetChains(); // a chain's knob changed (Seed, NumberOfPoints, ...)
        session.FilterTime = self->GetMTime();
        session.Passes = passes;
      }
      leaves[i].Set = &session;
    }
    return SetUp::Reused;
  }
  kept.clear();
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    Leaf& leaf = leaves[i];
    vtkSmartPointer<vtkDataArray> density =
      FinishDensityField(self, leaf, fields[i], rampLo, rampHi);
    leaf.Fresh = BuildSession(self, leaf.Data, std::move(fields[i]));
    leaf.Fresh->FieldDensity = density;
    leaf.Fresh->PortDensityOnPoints = density && !leaf.Fresh->Field.CellCentred;
    leaf.Fresh->Scalars = leaf.Array;
    leaf.Fresh->Fingerprint = leaf.Fingerprint;
    leaf.Fresh->SetUpDigest = digest;
    leaf.Fresh->FilterTime = self->GetMTime();
    leaf.Fresh->Passes = passes;
    leaf.Fresh->ScalarLow = ranges[i].first;
    leaf.Fresh->ScalarHigh = ranges[i].second;
    leaf.Fresh->RampLow = rampLo;
    leaf.Fresh->RampHigh = rampHi;
    leaf.Set = leaf.Fresh.get();
  }
  if (!leaves.empty())
  {
    ++setUps;
  }
  return SetUp::Built;
}

/// Each leaf's job (its outputs: the filter's own for a data set input; the settings) and
/// its tables; returns the mass of this piece's leaves and widens pieceBounds by theirs.
double PrepareJobs(vtkMetropolisPointSampler* self,
  std::vector<Leaf>& leaves,
  std::vector<Job>& jobs,
  bool composite,
  vtkPolyData* output,
  vtkDataObject* fieldOutput,
  const std::string& scalarName,
  int pass,
  int passes,
  int threads,
  double pieceBounds[6])
{
  double mass = 0.0;
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    Leaf& leaf = leaves[i];
    Job& job = jobs[i];
    job.Self = self;
    if (composite)
    {
      leaf.Output = vtkSmartPointer<vtkPolyData>::New();
      leaf.FieldOutput = vtk::TakeSmartPointer(leaf.Data->NewInstance());
    }
    else
    {
      leaf.Output = output;
      leaf.FieldOutput = vtkDataSet::SafeDownCast(fieldOutput);
    }
    job.Output = leaf.Output;
    // Port 1 shares the input's structure and arrays; it only adds rho (Density).
    leaf.FieldOutput->CopyStructure(leaf.Data);
    leaf.FieldOutput->GetPointData()->PassData(leaf.Data->GetPointData());
    leaf.FieldOutput->GetCellData()->PassData(leaf.Data->GetCellData());
    job.FieldOutput = leaf.FieldOutput;
    job.ScalarName = scalarName;
    leaf.Data->GetBounds(job.Bounds);
    for (int a = 0; a < 3; ++a)
    {
      pieceBounds[2 * a] = std::min(pieceBounds[2 * a], job.Bounds[2 * a]);
      pieceBounds[2 * a + 1] = std::max(pieceBounds[2 * a + 1], job.Bounds[2 * a + 1]);
    }
    job.Precision = self->GetOutputPointsPrecision();
    job.Vertices = self->GetGenerateVertices() && !composite;
    job.RelativeStep = self->GetStepLength();
    job.Independent = self->GetSamplingMethod() == vtkMetropolisPointSampler::INDEPENDENT;
    job.Automatic = self->GetSamplingMethod() == vtkMetropolisPointSampler::AUTOMATIC;
    job.Pass = pass;
    job.Passes = passes;
    job.Settings.NumberOfChains = static_cast<std::uint64_t>(self->GetNumberOfChains());
    job.Settings.NumberOfThreads = threads;
    job.Settings.Chain.JumpInterval = self->GetJumpInterval();
    job.Settings.Chain.BurnIn = static_cast<std::uint64_t>(self->GetBurnIn());
    job.Settings.Chain.Rules = self->GetProposalRules() == vtkMetropolisPointSampler::PAPER
                                 ? metropolis::ProposalRules::Paper
                                 : metropolis::ProposalRules::Exact;
    const std::size_t count = leaves.size();
    job.Progress = [self, i, count](double f)
    {
      self->UpdateProgress((static_cast<double>(i) + f) / static_cast<double>(count));
      return !self->CheckAbort();
    };
    const metropolis::SamplingTables& tables = leaf.Set->Tables(job, threads);
    leaf.Sampled = !tables.Cells.empty() && tables.TotalMass > 0.0;
    leaf.Mass = leaf.Sampled ? tables.TotalMass : 0.0;
    mass += leaf.Mass;
  }
  return mass;
}

/// Every leaf's chains with its share of the points and its own streams (a leaf without
/// points writes its empty arrays and field data).
bool RunLeaves(std::vector<Leaf>& leaves,
  std::vector<Job>& jobs,
  const std::vector<std::uint64_t>& counts,
  bool composite,
  bool distributed,
  std::uint64_t seed,
  double totalMass,
  const double bounds[6],
  int pass,
  int passes,
  int threads)
{
  for (std::size_t i = 0; i < leaves.size(); ++i)
  {
    Leaf& leaf = leaves[i];
    Job& job = jobs[i];
    leaf.Points = counts[i];
    job.Settings.NumberOfPoints = counts[i];
    job.Settings.Seed = composite ? metropolis::PartSeed(seed, leaf.FlatIndex) : seed;
    job.GlobalMass = distributed ? totalMass : -1.0;
    if (composite || distributed)
    {
      std::copy(bounds, bounds + 6, job.Bounds);
    }
    if (counts[i] == 0)
    {
      job.EmptyPiece(
        &leaf.Set->Tables(job, threads), leaf.Set->PortDensity(), leaf.Set->PortDensityOnPoints);
      continue;
    }
    if (!leaf.Set->Pass(job, pass, passes))
    {
      return false;
    }
  }
  return true;
}

/// The share of this piece's points over its leaves, then every leaf's chains: for a
/// composite into one set of arrays (leafPoints). False on an error, abort or lack of memory.
bool SampleLeaves(vtkMetropolisPointSampler* self,
  std::vector<Leaf>& leaves,
  std::vector<Job>& jobs,
  const RankShare& share,
  bool composite,
  bool distributed,
  const std::string& scalarName,
  int pass,
  int passes,
  int threads,
  std::unique_ptr<PointArrays>& leafPoints)
{
  std::vector<double> masses(leaves.size());
  std::transform(
    leaves.begin(), leaves.end(), masses.begin(), [](const Leaf& l) { return l.Mass; });
  const std::vector<std::uint64_t> counts = metropolis::ShareByMass(masses, share.Points);
  try
  {
    if (composite)
    {
      leafPoints = AllocateLeafPoints(
        self, leaves, jobs, counts, scalarName, share.Bounds, pass, passes, threads);
      if (!leafPoints)
      {
        return false;
      }
    }
    return RunLeaves(leaves,
      jobs,
      counts,
      composite,
      distributed,
      share.Seed,
      share.GlobalMass,
      share.Bounds,
      pass,
      passes,
      threads);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorWithObjectMacro(self,
      "Out of memory: lower NumberOfPoints, stream them in more passes (the accumulator's "
      "NumberOfPasses), or sample a smaller data set.");
    return false;
  }
}

/// After the run: a built set-up is kept for the next execution; a failed run keeps none.
void KeepSetUps(std::vector<Leaf>& leaves,
  std::vector<std::unique_ptr<Session>>& kept,
  bool ok,
  bool reused)
{
  if (!ok)
  {
    kept.clear();
    return;
  }
  if (!reused)
  {
    for (Leaf& leaf : leaves)
    {
      kept.push_back(std::move(leaf.Fresh));
    }
  }
}

/// An empty MPI piece: no mass, no points, but the same arrays and the global field data.
void WriteEmptyPiece(vtkMetropolisPointSampler* self,
  vtkDataObject* input,
  vtkPolyData* output,
  vtkDataObject* fieldOutput,
  const std::string& scalarName,
  double totalMass,
  const double bounds[6],
  std::uint64_t seed,
  int pass,
  int passes)
{
  Job empty;
  empty.Self = self;
  empty.Output = output;
  empty.ScalarName = scalarName;
  std::copy(bounds, bounds + 6, empty.Bounds);
  empty.Settings.NumberOfChains = static_cast<std::uint64_t>(self->GetNumberOfChains());
  empty.Settings.Seed = seed;
  empty.GlobalMass = totalMass;
  empty.Pass = pass;
  empty.Passes = passes;
  vtkSmartPointer<vtkDataSet> scratch;
  if (auto* data = vtkDataSet::SafeDownCast(input))
  {
    vtkDataSet::SafeDownCast(fieldOutput)->CopyStructure(data);
    empty.FieldOutput = vtkDataSet::SafeDownCast(fieldOutput);
  }
  else
  {
    scratch = vtkSmartPointer<vtkPolyData>::New();
    empty.FieldOutput = scratch;
    vtkCompositeDataSet::SafeDownCast(fieldOutput)
      ->CopyStructure(vtkCompositeDataSet::SafeDownCast(input));
  }
  empty.EmptyPiece(
    nullptr, nullptr, self->GetClassification() != vtkMetropolisPointSampler::POST_CLASSIFICATION);
  if (scratch)
  {
    std::vector<Leaf> none;
    PointArrays nothing(0, false, scalarName, bounds);
    AddCompositeFieldData(self,
      FinishLeafPoints(self, none, {}, nothing, output),
      output,
      totalMass,
      0.0,
      true,
      bounds,
      seed,
      pass,
      passes);
  }
}

} // namespace

int vtkMetropolisPointSampler::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkDataObject* fieldOutput = vtkDataObject::GetData(outputVector, 1);
  if (!input || !output || !fieldOutput)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  output->Initialize();
  fieldOutput->Initialize();
  int passRequest[2];
  static_cast<vtkInformationMetropolisPassKey*>(PASS())->GetPass(
    outputVector->GetInformationObject(0), passRequest);
  const int pass = passRequest[0];
  const int passes = passRequest[1];

  // Distributed (MPI pieces, pvbatch/pvserver): every rank samples the piece it holds and
  // the points are shared by mass. Every rank takes part in exactly one collective: at the
  // share below, or on its way out if it failed before (so no rank waits forever).
  vtkMultiProcessController* controller =
    metropolis::DistributedController(outputVector->GetInformationObject(0));
  const bool distributed = controller != nullptr;
  bool shared = false;
  // Without a transfer function the default ramp's range is a collective too (first).
  const bool needRange = distributed && !this->TransferFunction;
  bool ranged = false;
  double pieceBounds[6] = {
    VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN
  };
  metropolis::OnExit exitShare(
    [&]()
    {
      if (needRange && !ranged)
      {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        RangeOverRanks(this, controller, lo, hi, true);
      }
      if (distributed && !shared)
      {
        ShareOverRanks(this, controller, 0.0, true, pieceBounds);
      }
    });

  if (!CheckSettings(this, pass, passes))
  {
    return 0;
  }
  std::vector<Leaf> leaves;
  auto arrayOf = [this](vtkDataSet* data, int& association)
  { return this->GetInputArrayToProcess(0, data, association); };
  if (!CollectLeaves(this, arrayOf, input, distributed, leaves))
  {
    return 0;
  }
  const bool composite = input->IsA("vtkCompositeDataSet") != 0;

  std::vector<std::unique_ptr<Session>>& kept = this->Internals->Kept;
  std::function<bool(double&, double&)> rampOverRanks;
  if (needRange)
  {
    rampOverRanks = [&](double& lo, double& hi)
    {
      ranged = true;
      return RangeOverRanks(this, controller, lo, hi, false);
    };
  }
  const SetUp setUp = SetUpLeaves(this, leaves, kept, passes, this->NumberOfSetUps, rampOverRanks);
  if (setUp == SetUp::Failed)
  {
    return 0;
  }
  const bool reuse = setUp == SetUp::Reused;
  const int threads = metropolis::ResolveThreads(this->NumberOfThreads);
  std::vector<Job> jobs(leaves.size());
  const std::string scalarName = OutputScalarName(
    leaves.empty() ? this->GetInputArrayInformation(0)->Get(vtkDataObject::FIELD_NAME())
                   : leaves.front().Array->GetName());
  double mass = 0.0;
  try
  {
    mass = PrepareJobs(this,
      leaves,
      jobs,
      composite,
      output,
      fieldOutput,
      scalarName,
      pass,
      passes,
      threads,
      pieceBounds);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Out of memory while setting up: sample a smaller data set.");
    return 0;
  }

  // The share of the points: over the ranks (the one collective), then over the leaves.
  shared = distributed;
  const RankShare share = distributed ? ShareOverRanks(this, controller, mass, false, pieceBounds)
                                      : SerialShare(this, mass, pieceBounds);
  if (!share.Ok)
  {
    return 0;
  }
  const double totalMass = share.GlobalMass;
  const std::uint64_t seed = share.Seed;
  const double* bounds = share.Bounds;
  std::unique_ptr<PointArrays> leafPoints;
  const bool ok = SampleLeaves(this,
    leaves,
    jobs,
    share,
    composite,
    distributed,
    scalarName,
    pass,
    passes,
    threads,
    leafPoints);
  KeepSetUps(leaves, kept, ok, reuse);
  if (!ok)
  {
    output->Initialize();
    fieldOutput->Initialize();
    return this->CheckAbort() ? 1 : 0;
  }

  if (leaves.empty())
  {
    WriteEmptyPiece(
      this, input, output, fieldOutput, scalarName, totalMass, bounds, seed, pass, passes);
  }
  else if (composite)
  {
    AddCompositeFieldData(this,
      FinishLeafPoints(this, leaves, jobs, *leafPoints, output),
      output,
      totalMass,
      mass,
      distributed,
      bounds,
      seed,
      pass,
      passes);
    AssembleCompositeField(this,
      vtkCompositeDataSet::SafeDownCast(input),
      vtkCompositeDataSet::SafeDownCast(fieldOutput),
      leaves,
      totalMass);
  }
  this->UpdateProgress(1.0);
  return 1;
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
  os << indent
     << "SamplingMethod: " << (this->SamplingMethod == INDEPENDENT ? "Independent" : "Metropolis")
     << "\n";
  os << indent << "ProposalRules: " << (this->ProposalRules == PAPER ? "Paper" : "Exact") << "\n";
  os << indent << "Classification: "
     << (this->Classification == PRE_CLASSIFICATION ? "PreClassification" : "PostClassification")
     << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "OutputPointsPrecision: " << this->OutputPointsPrecision << "\n";
  os << indent << "GenerateVertices: " << this->GenerateVertices << "\n";
  os << indent << "UseImageFastPath: " << this->UseImageFastPath << "\n";
  os << indent << "UseTetrahedralFastPath: " << this->UseTetrahedralFastPath << "\n";
  os << indent << "CellLocator: " << this->CellLocator << "\n";
}
