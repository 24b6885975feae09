#include "vtkMetropolisPointSampler.h"

#include "Core/MetropolisChain.h"
#include "Core/RegularGridDensity.h"
#include "Core/TetrahedralMeshDensity.h"
#include "MetropolisDataSetDensity.h"
#include "MetropolisImageGeometry.h"
#include "MetropolisLargeArrays.h"
#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkArrayDispatch.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataArrayRange.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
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
#include <vtkTypeInt32Array.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <cstring>
#include <new>

#include <limits>
#include <memory>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkMetropolisPointSampler);
vtkInformationKeySubclassMacro(vtkMetropolisPointSampler,
  SOURCE_BOUNDS,
  MetropolisMetaData,
  DoubleVector);
vtkInformationKeySubclassMacro(vtkMetropolisPointSampler,
  SOURCE_DIMENSIONS,
  MetropolisMetaData,
  DoubleVector);
vtkInformationKeySubclassMacro(vtkMetropolisPointSampler,
  SOURCE_AXES,
  MetropolisMetaData,
  DoubleVector);
vtkInformationKeyRestrictedMacro(vtkMetropolisPointSampler, DATA_PASS, IntegerVector, 2);

vtkInformationIntegerVectorKey* vtkMetropolisPointSampler::PASS()
{
  // Never deleted: the key manager would delete it after this library (a plugin) is gone.
  static vtkInformationMetropolisPassKey* key = new vtkInformationMetropolisPassKey(
    "PASS", "vtkMetropolisPointSampler", vtkMetropolisPointSampler::DATA_PASS());
  return key;
}

vtkCxxSetObjectMacro(vtkMetropolisPointSampler, TransferFunction, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkMetropolisPointSampler, CellLocator, vtkAbstractCellLocator);
vtkCxxSetObjectMacro(vtkMetropolisPointSampler, ColorTransferFunction, vtkScalarsToColors);

namespace
{

// The chosen component of any array (or its magnitude) as doubles.
struct ExtractScalars
{
  template<typename ArrayT>
  void operator()(ArrayT* array, int component, metropolis::LargeVector<double>& out) const
  {
    const auto tuples = vtk::DataArrayTupleRange(array);
    const vtkIdType n = tuples.size();
    const int width = tuples.GetTupleSize();
    out.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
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
      out[static_cast<std::size_t>(i)] = value;
    }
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
void SetIdentityVertices(vtkCellArray* verts, vtkIdType n)
{
  vtkNew<IdArray> offsets;
  vtkNew<IdArray> connectivity;
  metropolis::AllocateLargeTuples(offsets.GetPointer(), n + 1);
  metropolis::AllocateLargeTuples(connectivity.GetPointer(), n);
  auto* o = offsets->GetPointer(0);
  auto* c = connectivity->GetPointer(0);
#pragma omp parallel for schedule(static)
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
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(input);
  if (!allowed || !grid || grid->GetNumberOfCells() == 0 ||
      grid->GetNumberOfCells() >= std::numeric_limits<std::int32_t>::max())
  {
    return nullptr;
  }
  const vtkIdType n = grid->GetNumberOfCells();
  for (vtkIdType c = 0; c < n; ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      return nullptr;
    }
  }
  return grid;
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

} // namespace

namespace metropolis
{
namespace detail
{

struct Job;

/// What one pass leaves for the next (streamed sampling): the tables from the cell
/// summaries, the chains' state, and the cell-mean density of port 1.
template<class Density>
struct PassState
{
  bool HaveTables = false;
  metropolis::SamplingTables Tables;
  metropolis::SamplerState<Density> Chains;
  vtkSmartPointer<vtkFloatArray> CellMeans;
};

/// A density set-up with everything it refers to, kept alive between the passes.
struct Session
{
  virtual ~Session() = default;
  /// Run pass `pass` of `passes`, replaying earlier passes (without output) if needed.
  virtual bool Pass(Job& job, int pass, int passes, int threads) = 0;

  // What the set-up was built from: reused only for the same input, filter settings and
  // number of passes.
  std::vector<std::uint64_t> Fingerprint;
  vtkMTimeType FilterTime = 0;
  int Passes = 0;
  metropolis::DensityField Field;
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
  vtkDataSet* FieldOutput; // port 1: the input with the cell-mean density
  const metropolis::DensityField* Field;
  std::string ScalarName;
  double Bounds[6];
  int Precision;
  bool Vertices;
  metropolis::SamplerSettings Settings;
  double RelativeStep;
  bool Independent = false;
  std::function<bool(double)> Progress;
  /// Distributed runs (MPI pieces): called once with the piece's mass and bounds; sets
  /// this rank's share of the points, its seed, and the global mass and bounds. False:
  /// some rank failed, or the global mass is zero.
  std::function<bool(double, bool)> Distribute;
  double GlobalMass = -1.0; ///< set by Distribute; -1: not distributed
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

  void AddCellMeans(const metropolis::SamplingTables& tables,
    vtkSmartPointer<vtkFloatArray>& cached)
  {
    if (cached)
    {
      this->FieldOutput->GetCellData()->AddArray(cached);
      this->FieldOutput->GetFieldData()->AddArray(
        this->Output->GetFieldData()->GetAbstractArray("TotalMass"));
      return;
    }
    // Port 1: the cell averages of rho (mass / volume; 0 off the support), so that
    // downstream filters (the accumulator's z_max) see exactly where rho is not zero.
    vtkNew<vtkFloatArray> mean;
    mean->SetName("Density");
    metropolis::AllocateLargeTuples(mean.GetPointer(), this->FieldOutput->GetNumberOfCells());
    mean->Fill(0.0);
    float* m = mean->GetPointer(0);
    for (std::size_t c = 0; c < tables.Cells.size(); ++c)
    {
      const double value = tables.CellMass[c] / tables.CellVolume[c];
      // A positive mean stays positive in single precision.
      m[tables.Cells[c]] =
        value > 0.0 ? std::max(static_cast<float>(value), std::numeric_limits<float>::denorm_min())
                    : 0.0f;
    }
    this->FieldOutput->GetCellData()->AddArray(mean);
    this->FieldOutput->GetFieldData()->AddArray(
      this->Output->GetFieldData()->GetAbstractArray("TotalMass"));
    cached = mean.GetPointer();
  }

  /// A piece that gets no points: empty arrays of the right names, the field data.
  void EmptyPiece(const metropolis::SamplingTables* tables)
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
    if (tables)
    {
      vtkSmartPointer<vtkFloatArray> means;
      this->AddCellMeans(*tables, means);
    }
    else
    {
      vtkNew<vtkFloatArray> mean;
      mean->SetName("Density");
      mean->SetNumberOfTuples(this->FieldOutput->GetNumberOfCells());
      mean->Fill(0.0);
      this->FieldOutput->GetCellData()->AddArray(mean);
    }
  }

  enum class Prepared
  {
    Failed,
    EmptyPiece, ///< distributed: this rank gets no points (its empty output is written)
    Ready
  };

  /// The tables from the cell summaries (once per set-up) and, distributed, this rank's
  /// share of the points and its seed (the one collective of each execution).
  template<class TableDensity, class Density>
  Prepared Prepare(const TableDensity& summaries, PassState<Density>& state, int threads)
  {
    this->Progress(0.0);
    if (!state.HaveTables)
    {
      state.Tables = metropolis::BuildSamplingTables(summaries, threads);
      state.HaveTables = true;
      if (state.Tables.DegenerateCells > 0)
      {
        vtkWarningWithObjectMacro(this->Self,
          << state.Tables.DegenerateCells << " cells with zero or non-finite volume were skipped.");
      }
    }
    const metropolis::SamplingTables& tables = state.Tables;
    if (this->Distribute)
    {
      if (!this->Distribute(tables.TotalMass > 0.0 ? tables.TotalMass : 0.0, false))
      {
        return Prepared::Failed;
      }
      if (this->Settings.NumberOfPoints == 0 || tables.Cells.empty())
      {
        this->EmptyPiece(&tables);
        return Prepared::EmptyPiece;
      }
    }
    else if (tables.Cells.empty() || !(tables.TotalMass > 0.0))
    {
      vtkErrorWithObjectMacro(this->Self,
        "The transfer function maps the whole data set to zero density: nothing to sample. "
        "Raise the function where the data's values lie.");
      return Prepared::Failed;
    }
    return Prepared::Ready;
  }

  /// One pass of `passes` on the chains' density (after Prepare); discard replays a pass
  /// without output.
  template<class Density>
  bool Run(const Density& density, PassState<Density>& state, int pass, int passes, bool discard)
  {
    const metropolis::SamplingTables& tables = state.Tables;
    const double h = tables.CharacteristicCellSize();
    this->Settings.Chain.StepLength = this->RelativeStep * h;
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
    double maxAbs = 0.0;
    for (double b : this->Bounds)
    {
      maxAbs = std::max(maxAbs, std::abs(b));
    }
    bool useDouble = this->Precision == vtkAlgorithm::DOUBLE_PRECISION;
    if (this->Precision == vtkAlgorithm::DEFAULT_PRECISION)
    {
      // float resolves maxAbs * 2^-23; ask for a thousandth of a cell.
      useDouble = maxAbs * std::ldexp(1.0, -23) > 1e-3 * h;
    }
    // Refuse what cannot fit before allocating it (the outputs are the bulk).
    const double bytesPerPoint =
      (useDouble ? 24.0 : 12.0) + 16.0 +
      (this->Vertices ? (n < std::numeric_limits<vtkTypeInt32>::max() ? 8.0 : 16.0) : 0.0) +
      (this->Self->GetColorTransferFunction() ? 3.0 : 0.0);
    const double required = bytesPerPoint * static_cast<double>(n);
    const double physical =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
    if (physical > 0.0 && required > physical)
    {
      vtkErrorWithObjectMacro(this->Self,
        << (passes > 1 ? "One pass of " : "NumberOfPoints ") << n << (passes > 1 ? " points" : "")
        << " needs " << required / 1e9 << " GB for the output; this "
        << "machine has " << physical / 1e9
        << " GB of memory. Lower NumberOfPoints, or stream them in more passes (the "
           "accumulator's NumberOfPasses).");
      return false;
    }
    vtkSmartPointer<vtkDataArray> coordinates;
    if (useDouble)
    {
      auto doubles = vtkSmartPointer<vtkDoubleArray>::New();
      doubles->SetNumberOfComponents(3);
      metropolis::AllocateLargeTuples(doubles.GetPointer(), n);
      coordinates = doubles;
    }
    else
    {
      auto floats = vtkSmartPointer<vtkFloatArray>::New();
      floats->SetNumberOfComponents(3);
      metropolis::AllocateLargeTuples(floats.GetPointer(), n);
      coordinates = floats;
    }
    vtkNew<vtkDoubleArray> densities;
    densities->SetName("Density");
    metropolis::AllocateLargeTuples(densities.GetPointer(), n);
    vtkNew<vtkDoubleArray> scalars;
    scalars->SetName(this->ScalarName.c_str());
    metropolis::AllocateLargeTuples(scalars.GetPointer(), n);
    double* rho = densities->GetPointer(0);
    double* s = scalars->GetPointer(0);
    float* xf = useDouble ? nullptr : vtkFloatArray::SafeDownCast(coordinates)->GetPointer(0);
    double* xd = useDouble ? vtkDoubleArray::SafeDownCast(coordinates)->GetPointer(0) : nullptr;

    auto progress = [this](double f) { return this->Progress(0.05 + 0.9 * f); };
    // The largest float box inside the bounds.
    float lower[3], upper[3];
    for (int a = 0; a < 3; ++a)
    {
      lower[a] = static_cast<float>(this->Bounds[2 * a]);
      if (static_cast<double>(lower[a]) < this->Bounds[2 * a])
      {
        lower[a] = std::nextafter(lower[a], std::numeric_limits<float>::infinity());
      }
      upper[a] = static_cast<float>(this->Bounds[2 * a + 1]);
      if (static_cast<double>(upper[a]) > this->Bounds[2 * a + 1])
      {
        upper[a] = std::nextafter(upper[a], -std::numeric_limits<float>::infinity());
      }
      upper[a] = std::max(upper[a], lower[a]);
    }
    auto write = [&](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& e)
    {
      if (xd)
      {
        xd[3 * i] = x.x;
        xd[3 * i + 1] = x.y;
        xd[3 * i + 2] = x.z;
      }
      else
      {
        // Rounded to float, a point on the data's boundary (the Paper rules jump to
        // vertices) could land an ulp outside: keep it within the float-rounded bounds.
        xf[3 * i] = std::min(std::max(static_cast<float>(x.x), lower[0]), upper[0]);
        xf[3 * i + 1] = std::min(std::max(static_cast<float>(x.y), lower[1]), upper[1]);
        xf[3 * i + 2] = std::min(std::max(static_cast<float>(x.z), lower[2]), upper[2]);
      }
      rho[i] = e.Density;
      s[i] = e.Scalar;
    };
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

    vtkNew<vtkPoints> points;
    points->SetData(coordinates);
    this->Output->SetPoints(points);
    this->Output->GetPointData()->AddArray(densities);
    this->Output->GetPointData()->SetScalars(densities);
    this->Output->GetPointData()->AddArray(scalars);
    if (vtkScalarsToColors* lut = this->Self->GetColorTransferFunction())
    {
      // The lookup table's own mapping (range, log scale, NaN colour), once for all points.
      vtkSmartPointer<vtkUnsignedCharArray> colors =
        vtk::TakeSmartPointer(lut->MapScalars(scalars, VTK_COLOR_MODE_MAP_SCALARS, -1, VTK_RGB));
      colors->SetName("Colors");
      this->Output->GetPointData()->AddArray(colors);
    }
    if (this->Vertices)
    {
      vtkNew<vtkCellArray> verts;
      if (n < std::numeric_limits<vtkTypeInt32>::max())
      {
        SetIdentityVertices<vtkTypeInt32Array>(verts, n);
      }
      else
      {
        SetIdentityVertices<vtkTypeInt64Array>(verts, n);
      }
      this->Output->SetVerts(verts);
    }

    const double ess = metropolis::EffectiveSampleSize(
      result.ChainOffsets,
      [&](std::uint64_t i)
      {
        return xd ? glm::dvec3(xd[3 * i], xd[3 * i + 1], xd[3 * i + 2])
                  : glm::dvec3(xf[3 * i], xf[3 * i + 1], xf[3 * i + 2]);
      },
      [&](std::uint64_t i) { return rho[i]; });

    this->AddFieldData(tables.TotalMass,
      result.Statistics.AcceptanceRate(),
      ess,
      this->Settings.Chain.StepLength,
      h);
    this->AddCellMeans(tables, state.CellMeans);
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

  bool Pass(Job& job, int pass, int passes, int threads) override
  {
    switch (job.Prepare(*this->Summaries, this->State, threads))
    {
      case Job::Prepared::Failed:
        return false;
      case Job::Prepared::EmptyPiece:
        return true;
      case Job::Prepared::Ready:
        break;
    }
    if (this->State.Chains.Started &&
        this->State.Chains.NextPass > static_cast<std::uint64_t>(pass))
    {
      this->State.Chains = metropolis::SamplerState<Density>();
    }
    for (int p = static_cast<int>(this->State.Chains.NextPass); p < pass; ++p)
    {
      if (!job.Run(*this->DensityOwner, this->State, p, passes, true))
      {
        return false;
      }
    }
    return job.Run(*this->DensityOwner, this->State, pass, passes, false);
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
  vtkImageData* image = vtkImageData::SafeDownCast(input);
  const double* spacing = image ? image->GetSpacing() : nullptr;
  if (image && self->GetUseImageFastPath() && image->GetDirectionMatrix()->IsIdentity() &&
      spacing[0] > 0 && spacing[1] > 0 && spacing[2] > 0)
  {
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
    session->DensityOwner = std::make_unique<metropolis::TetrahedralMeshDensity>(
      session->Points.data(), nPoints, session->Ids.data(), nCells, session->Field);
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
  std::unique_ptr<Session> Kept; // between the passes of a streamed run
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

vtkMTimeType vtkMetropolisPointSampler::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->TransferFunction)
  {
    t = std::max(t, this->TransferFunction->GetMTime());
  }
  if (this->ColorTransferFunction)
  {
    t = std::max(t, this->ColorTransferFunction->GetMTime());
  }
  return t;
}

int vtkMetropolisPointSampler::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkMetropolisPointSampler::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    return this->Superclass::FillOutputPortInformation(port, info);
  }
  // The type of the input, created in RequestDataObject.
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataSet");
  return 1;
}

vtkTypeBool vtkMetropolisPointSampler::ProcessRequest(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA_OBJECT()))
  {
    vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
    if (!input)
    {
      return 0;
    }
    vtkInformation* info = outputVector->GetInformationObject(1);
    vtkDataObject* current = info->Get(vtkDataObject::DATA_OBJECT());
    if (!current || !current->IsA(input->GetClassName()))
    {
      vtkSmartPointer<vtkDataSet> field = vtk::TakeSmartPointer(input->NewInstance());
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

int vtkMetropolisPointSampler::RequestUpdateExtent(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  // The density is defined by the whole grid: never let a downstream image extent (the
  // accumulator's) shrink the request for a structured input.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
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
    return 1;
  }
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()),
      6);
  }
  return 1;
}

int vtkMetropolisPointSampler::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkDataSet* fieldOutput = vtkDataSet::GetData(outputVector, 1);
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
  double pieceBounds[6] = {
    VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN
  };
  if (input->GetNumberOfCells() > 0)
  {
    input->GetBounds(pieceBounds);
  }
  auto share = [&](double mass, bool failed, Job& job) -> bool
  {
    shared = true;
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
    double total = 0.0;
    bool anyFailed = false;
    double bounds[6] = {
      VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN, VTK_DOUBLE_MAX, VTK_DOUBLE_MIN
    };
    for (int r = 0; r < ranks; ++r)
    {
      const double* v = all.data() + 8 * r;
      total += v[0];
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
        vtkErrorMacro("Another rank failed: nothing sampled (see its message).");
      }
      return false;
    }
    if (!(total > 0.0))
    {
      vtkErrorMacro("The transfer function maps the whole data set (all pieces) to zero "
                    "density: nothing to sample.");
      return false;
    }
    // Rank r draws N M_r / M points, the remainder going to the largest fractional parts.
    const std::uint64_t n = static_cast<std::uint64_t>(this->NumberOfPoints);
    std::vector<std::uint64_t> counts(static_cast<std::size_t>(ranks));
    std::vector<std::pair<double, int>> fractions;
    std::uint64_t given = 0;
    for (int r = 0; r < ranks; ++r)
    {
      const double exact = static_cast<double>(n) * all[8 * r] / total;
      counts[r] = static_cast<std::uint64_t>(std::floor(exact));
      given += counts[r];
      fractions.emplace_back(-(exact - std::floor(exact)), r);
    }
    std::sort(fractions.begin(), fractions.end());
    for (std::size_t k = 0; given < n && k < fractions.size(); ++k, ++given)
    {
      ++counts[fractions[k].second];
    }
    job.Settings.NumberOfPoints = counts[rank];
    // Distinct, deterministic streams per rank.
    job.Settings.Seed = static_cast<std::uint64_t>(this->Seed) ^
                        (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(rank + 1));
    job.GlobalMass = total;
    std::copy(bounds, bounds + 6, job.Bounds);
    return true;
  };
  Job exitJob;
  struct ExitShare
  {
    std::function<void()> Run;
    ~ExitShare() { this->Run(); }
  } exitShare{ [&]()
    {
      if (distributed && !shared)
      {
        share(0.0, true, exitJob);
      }
    } };

  if (!(this->StepLength > 0.0) || !std::isfinite(this->StepLength))
  {
    vtkErrorMacro("StepLength must be positive and finite; it is " << this->StepLength << ".");
    return 0;
  }
  if (passes < 1 || pass < 0 || pass >= passes)
  {
    vtkErrorMacro("Pass " << pass << " of " << passes << " was requested: passes are 0 to "
                          << "NumberOfPasses - 1, and NumberOfPasses is at least 1.");
    return 0;
  }
  // A streamed run reuses the set-up of its earlier passes when nothing changed since:
  // the same settings and the same data (compared by content, because ParaView hands each
  // execution a fresh shallow copy of the input).
  std::unique_ptr<Session>& kept = this->Internals->Kept;
  int scalarAssociation = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  const std::vector<std::uint64_t> fingerprint =
    Fingerprint(input, this->GetInputArrayToProcess(0, inputVector, scalarAssociation));
  if (passes == 1 || pass == 0 ||
      (kept && (kept->Fingerprint != fingerprint || kept->FilterTime != this->GetMTime() ||
                 kept->Passes != passes)))
  {
    kept.reset();
  }
  if (distributed && input->GetNumberOfCells() == 0)
  {
    // An empty piece: no mass, no points, but the same arrays and the global field data.
    Job empty;
    empty.Self = this;
    empty.Output = output;
    fieldOutput->CopyStructure(input);
    empty.FieldOutput = fieldOutput;
    int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector, association);
    empty.ScalarName = array && array->GetName() ? array->GetName() : "Scalars";
    empty.Settings.NumberOfChains = static_cast<std::uint64_t>(this->NumberOfChains);
    empty.Pass = pass;
    empty.Passes = passes;
    if (!share(0.0, false, empty))
    {
      return 0;
    }
    empty.EmptyPiece(nullptr);
    return 1;
  }
  if (input->GetNumberOfCells() == 0 || !HasThreeDimensionalCells(input))
  {
    vtkErrorMacro("The input has no 3-D cells: the sampler needs a volume (image data with "
                  "at least two points along every axis, or a grid of 3-D cells).");
    return 0;
  }
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector, association);
  if (!array)
  {
    vtkErrorMacro("No input scalar array: choose one with SetInputArrayToProcess (Scalars).");
    return 0;
  }
  std::unique_ptr<Session> fresh;
  if (!kept)
  {
    metropolis::DensityField field;
    if (association == vtkDataObject::FIELD_ASSOCIATION_CELLS)
    {
      field.CellCentred = true;
    }
    else if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS)
    {
      vtkErrorMacro("The scalar array must be point data or cell data.");
      return 0;
    }
    const vtkIdType expected =
      field.CellCentred ? input->GetNumberOfCells() : input->GetNumberOfPoints();
    if (array->GetNumberOfTuples() != expected)
    {
      vtkErrorMacro("Array " << (array->GetName() ? array->GetName() : "(unnamed)") << " has "
                             << array->GetNumberOfTuples() << " tuples; expected " << expected
                             << ".");
      return 0;
    }
    if (this->ScalarComponent >= array->GetNumberOfComponents())
    {
      vtkErrorMacro("ScalarComponent " << this->ScalarComponent << " does not exist: the array has "
                                       << array->GetNumberOfComponents() << " components.");
      return 0;
    }
    const int component = array->GetNumberOfComponents() == 1 ? 0 : this->ScalarComponent;
    if (!vtkArrayDispatch::Dispatch::Execute(array, ExtractScalars{}, component, field.Scalar))
    {
      ExtractScalars{}(array, component, field.Scalar);
    }
    std::int64_t nonFinite = 0;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (double& v : field.Scalar)
    {
      if (!std::isfinite(v))
      {
        ++nonFinite;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (this->TransferFunction)
    {
      field.Function = ConvertTransferFunction(this->TransferFunction);
      if (field.Function.HasNegativeValues())
      {
        vtkErrorMacro("The transfer function has negative values; densities must be >= 0.");
        return 0;
      }
    }
    else
    {
      field.Function = metropolis::TransferFunction::Ramp(lo, hi);
    }
    field.Mode = (this->Classification == POST_CLASSIFICATION && !field.CellCentred)
                   ? metropolis::Classification::Post
                   : metropolis::Classification::Pre;
    // Ghost cells belong to another rank's piece: they must not be sampled twice.
    if (vtkUnsignedCharArray* ghosts = input->GetCellGhostArray())
    {
      const vtkIdType cells = input->GetNumberOfCells();
      field.Excluded.assign(static_cast<std::size_t>(cells), 0);
      for (vtkIdType c = 0; c < cells && c < ghosts->GetNumberOfTuples(); ++c)
      {
        field.Excluded[static_cast<std::size_t>(c)] =
          (ghosts->GetValue(c) & vtkDataSetAttributes::DUPLICATECELL) ? 1 : 0;
      }
    }
    if (nonFinite > 0)
    {
      vtkWarningMacro(<< nonFinite << " non-finite scalar values: the density is 0 there.");
    }
    if (field.Mode == metropolis::Classification::Pre)
    {
      // (rho, scalar) side by side: a chain step reads half the cache lines.
      field.PreClassify();
    }
    else
    {
      for (double& v : field.Scalar)
      {
        // Non-finite scalars must not poison interpolation.
        v = std::isfinite(v) ? v : 0.0;
      }
    }
    fresh = BuildSession(this, input, std::move(field));
    ++this->NumberOfSetUps;
    fresh->Fingerprint = fingerprint;
    fresh->FilterTime = this->GetMTime();
    fresh->Passes = passes;
  }
  Session* session = kept ? kept.get() : fresh.get();
  const int threads = metropolis::ResolveThreads(this->NumberOfThreads);
  Job job;
  job.Self = this;
  job.Output = output;
  // Port 1 shares the input's structure and arrays; it only adds the cell-mean density.
  fieldOutput->CopyStructure(input);
  fieldOutput->GetPointData()->PassData(input->GetPointData());
  fieldOutput->GetCellData()->PassData(input->GetCellData());
  job.FieldOutput = fieldOutput;
  job.Field = &session->Field;
  const std::string name = array->GetName() ? array->GetName() : "Scalars";
  job.ScalarName = name == "Density" ? std::string("InputDensity") : name;
  input->GetBounds(job.Bounds);
  job.Precision = this->OutputPointsPrecision;
  job.Vertices = this->GenerateVertices;
  job.RelativeStep = this->StepLength;
  job.Independent = this->SamplingMethod == INDEPENDENT;
  job.Pass = pass;
  job.Passes = passes;
  job.Settings.NumberOfPoints = static_cast<std::uint64_t>(this->NumberOfPoints);
  job.Settings.NumberOfChains = static_cast<std::uint64_t>(this->NumberOfChains);
  job.Settings.Seed = this->Seed;
  job.Settings.NumberOfThreads = threads;
  job.Settings.Chain.JumpInterval = this->JumpInterval;
  job.Settings.Chain.BurnIn = static_cast<std::uint64_t>(this->BurnIn);
  job.Settings.Chain.Rules = this->ProposalRules == PAPER ? metropolis::ProposalRules::Paper
                                                          : metropolis::ProposalRules::Exact;
  job.Progress = [this](double f)
  {
    this->UpdateProgress(f);
    return !this->CheckAbort();
  };
  if (distributed)
  {
    job.Distribute = [&](double mass, bool failed) { return share(mass, failed, job); };
  }

  bool ok = false;
  try
  {
    ok = session->Pass(job, pass, passes, threads);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Out of memory: lower NumberOfPoints, stream them in more passes (the "
                  "accumulator's NumberOfPasses), or sample a smaller data set.");
    ok = false;
  }
  if (ok && passes > 1 && pass + 1 < passes)
  {
    if (fresh)
    {
      kept = std::move(fresh);
    }
  }
  else
  {
    kept.reset();
  }
  if (!ok)
  {
    output->Initialize();
    fieldOutput->Initialize();
    return this->CheckAbort() ? 1 : 0;
  }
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
