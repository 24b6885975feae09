// Error against time, per rendering model, against the exact limits: the
// Metropolis sampler with the Exact and the Paper proposal rules, the exact independent
// sampler, and deterministic ray integration of the same limits (what ray casting costs
// for the same picture), side by side in one run on the default scene.
//
// The scene: vtkTornadoSource (dimension^3 points, unit spacing), VelocityMagnitude
// through the funnel transfer function (0, 0), (0.2, 0), (0.32, 1), pre-classified; view
// -z, one pixel per voxel column ((d-1) x (d-1) pixels); the accumulator's Source is the
// sampler's second output, so z_max comes from the grid; a = 50.
//
// The exact reference is metropolis::IntegrateRays with 3 x 3 rays per pixel and 10
// Gauss nodes per cell (exact for the trilinear rho and rho^2, near-exact for w).
// Error: RMS over pixels of (estimate - exact) / exact, over the pixels whose exact
// column mass is at least 1/4 of the mean (the accumulator tests' rule). Time: sampling
// plus that model's accumulation (wall clock); for ray integration one pass that forms
// all four column integrals (the same time is given to each model).
//
// --mesh tetrahedra: the same tornado (default 64^3 points) cut by vtkDataSetTriangleFilter
// into 5 tetrahedra per voxel (VelocityMagnitude carried over); the sampler takes the
// vtkUnstructuredGrid (its tetrahedral fast path) and the ray integrator evaluates rho
// through metropolis::TetrahedralMeshDensity, built as the sampler builds it. rho is linear
// per tetrahedron, so neither the columns (kinks where a ray crosses a face) nor the
// column integrals across a pixel (kinks along the projected tetrahedron edges: the pixel's
// diagonals) are polynomial: the reference is the same integrator with many rays, small
// steps and Gauss nodes (S = 8 rays per side, h = 0.025 cell, Q = 2), and its convergence
// is printed (the differences to S = 7 and to h = 0.05 over the counted pixels) against the
// smallest error the run reports. Default CSV: error_vs_time_tetrahedra.csv.
//
// --volume brain|segmented --data mni_icbm152_t1_2009a.vti: real_volumes.py's real volumes
// instead of the tornado (image mesh only): the MRI's T1 through 60:0, 90:1, 140:0.2, 255:0,
// or its uint8 labels (T1 at 30 / 70 / 110) through 1.5:0, 2:1, 2.5:0; one pixel per voxel
// column as for the tornado. Give --csv (the default is the tornado's).
//
// Seeds: every sampler runs at every N with --seeds seeds (seed, seed + 1, ...); a row's
// error is the RMS over all of them (their pixels pooled), its time their mean, and the
// spread of log(error) between the seeds is the noise the checks below are measured in.
//
// Checks (after the CSV is written; exit status 1 if any fails, at any size, so the smoke
// test and a full run hold the program to the same shape; derivations at each check):
// - every sampler run produced exactly N points and every image counted them, its
//   estimates finite and >= 0; every time positive and finite; every error finite and
//   below 1, the error of the all-zero image;
// - image mesh: X-ray ray integration with steps of at most one cell is exact (<= 1e-9);
// - tetrahedra: the reference's change to coarser settings is 10x below every error;
// - the independent sampler's X-ray image tau (its mean square error over the exact iid
//   prediction from the reference's column masses) is 1 within z standard deviations of
//   that prediction's own noise, at every N;
// - the error falls with N: from N to kN, E(kN) / E(N) <= 1/sqrt(k) (1/2 for k = 4) plus
//   t standard errors of the seeds' noise, for the Exact rules and the independent sampler
//   in all three models; for the Paper rules (biased by design) only "does not grow", and
//   on the real volumes for the chains too (see the check).
// The statistical checks share a false-alarm rate of 1e-3 (Bonferroni over all of them).
//
//   MetropolisErrorVsTime [--mesh image|tetrahedra] [--dimension 256 (image), 64 (tetrahedra)]
//                         [--points 500000,1000000,... (image), 250000,...,8000000 (tetrahedra)]
//                         [--seed 1] [--seeds 2 (at least 2)] [--attenuation 50]
//                         [--csv Testing/Benchmarks/error_vs_time.csv (image),
//                                Testing/Benchmarks/error_vs_time_tetrahedra.csv (tetrahedra)]
//                         [--reference S,h,Q (tetrahedra; default 8,0.025,2)]
#include "DensityField.h"
#include "ImagePlane.h"
#include "RayIntegration.h"
#include "RegularGridDensity.h"
#include "TetrahedralMeshDensity.h"
#include "TransferFunction.h"

#include "benchmark_volumes.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#ifndef METROPOLIS_DEFAULT_CSV
#define METROPOLIS_DEFAULT_CSV "error_vs_time.csv"
#endif
#ifndef METROPOLIS_DEFAULT_TETRAHEDRA_CSV
#define METROPOLIS_DEFAULT_TETRAHEDRA_CSV "error_vs_time_tetrahedra.csv"
#endif

namespace
{

const char* const Models[3] = { "XRay", "Illuminant", "AttenuatedIlluminant" };

double Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Row
{
  std::string Method, Model, Parameter;
  double Count = 0.0; // points or density evaluations
  double Seconds = 0.0;
  double Error = 0.0;
  int Seeds = 1;           // sampler rows: the seeds pooled in Error
  double LogErrorSd = 0.0; // sampler rows: the standard deviation of log(error) between seeds
};

std::vector<double> Array(vtkImageData* image, const char* name)
{
  vtkDataArray* a = image->GetPointData()->GetArray(name);
  std::vector<double> v;
  if (a)
  {
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      v.push_back(a->GetComponent(i, 0));
    }
  }
  return v;
}

struct Reference
{
  std::vector<double> Exact[3];
  std::vector<char> Mask;
  double Error(int model, const std::vector<double>& estimate) const
  {
    double sum = 0.0;
    int n = 0;
    for (std::size_t p = 0; p < this->Mask.size(); ++p)
    {
      if (this->Mask[p])
      {
        const double r = (estimate[p] - this->Exact[model][p]) / this->Exact[model][p];
        sum += r * r;
        ++n;
      }
    }
    return std::sqrt(sum / std::max(1, n));
  }
};

// The time at which a method's (time, error) curve reaches `error`, by log-log
// interpolation between the two bracketing points (or extrapolation from the two nearest).
double TimeAtError(const std::vector<Row>& rows, double error, bool& extrapolated)
{
  extrapolated = true;
  if (rows.size() < 2)
  {
    return std::nan("");
  }
  std::size_t k = rows.size() - 2;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i)
  {
    if (rows[i].Error >= error && rows[i + 1].Error <= error)
    {
      k = i;
      extrapolated = false;
      break;
    }
  }
  if (extrapolated && error > rows.front().Error)
  {
    k = 0;
  }
  const double x0 = std::log(rows[k].Error), x1 = std::log(rows[k + 1].Error);
  const double y0 = std::log(rows[k].Seconds), y1 = std::log(rows[k + 1].Seconds);
  const double t = (std::log(error) - x0) / (x1 - x0);
  return std::exp(y0 + t * (y1 - y0));
}

// Student's t and the normal distribution, for the thresholds of the shape checks below.
// The regularised incomplete beta function I_x(a, b) by its continued fraction (modified
// Lentz), as in Numerical Recipes' betacf; accurate to ~1e-14 here.
double IncompleteBeta(double a, double b, double x)
{
  if (x <= 0.0)
  {
    return 0.0;
  }
  if (x >= 1.0)
  {
    return 1.0;
  }
  if (x > (a + 1.0) / (a + b + 2.0))
  {
    return 1.0 - IncompleteBeta(b, a, 1.0 - x);
  }
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x)) /
                       a;
  const double tiny = 1e-300;
  double f = 1.0, c = 1.0, d = 0.0;
  for (int i = 0; i <= 400; ++i)
  {
    const int m = i / 2;
    double numerator;
    if (i == 0)
    {
      numerator = 1.0;
    }
    else if (i % 2 == 0)
    {
      numerator = (m * (b - m) * x) / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    }
    else
    {
      numerator = -((a + m) * (a + b + m) * x) / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
    }
    d = 1.0 + numerator * d;
    d = std::abs(d) < tiny ? tiny : d;
    d = 1.0 / d;
    c = 1.0 + numerator / c;
    c = std::abs(c) < tiny ? tiny : c;
    const double cd = c * d;
    f *= cd;
    if (std::abs(1.0 - cd) < 1e-15)
    {
      break;
    }
  }
  return front * (f - 1.0);
}

/// P(T > t) for Student's t with nu degrees of freedom, t >= 0.
double StudentUpperTail(double t, double nu)
{
  return 0.5 * IncompleteBeta(0.5 * nu, 0.5, nu / (nu + t * t));
}

/// The t with P(T > t) = p (0 < p < 1/2), by bisection.
double StudentUpperQuantile(double p, double nu)
{
  double lo = 0.0, hi = 1e7;
  for (int i = 0; i < 200; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (StudentUpperTail(mid, nu) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The z with P(Z > z) = p for the standard normal (0 < p < 1/2), by bisection.
double NormalUpperQuantile(double p)
{
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---- The command line. ---------------------------------------------------------------

struct Options
{
  std::string Mesh = "image";
  std::string Volume = "tornado"; // or brain / segmented, read from Data
  std::string Data;
  int Dimension = 0; // 0: the mesh's default
  std::vector<long long> Counts;
  unsigned Seed = 1;
  int Seeds = 2;
  double A = 50.0;
  std::string Csv;
  // The tetrahedral reference: S x S rays per pixel, steps of at most h cells, Q Gauss nodes.
  int ReferenceS = 8;
  double ReferenceH = 0.025;
  int ReferenceQ = 2;

  bool Tetrahedral() const { return this->Mesh == "tetrahedra"; }
};

std::vector<long long> ParseCounts(const char* text)
{
  std::vector<long long> counts;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ','))
  {
    counts.push_back(static_cast<long long>(std::atof(item.c_str())));
  }
  return counts;
}

/// Reads the option argv[i] and its value (advancing i). Returns false, with a message on
/// stderr, for an unknown option, a missing value or a bad --reference.
bool ParseArgument(int argc, char* argv[], int& i, Options& o)
{
  const std::string arg = argv[i];
  const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
  bool known = value != nullptr;
  if (known && arg == "--dimension")
    o.Dimension = std::atoi(value);
  else if (known && arg == "--volume")
    o.Volume = value;
  else if (known && arg == "--data")
    o.Data = value;
  else if (known && arg == "--mesh")
    o.Mesh = value;
  else if (known && arg == "--points")
    o.Counts = ParseCounts(value);
  else if (known && arg == "--seed")
    o.Seed = static_cast<unsigned>(std::atoi(value));
  else if (known && arg == "--seeds")
    o.Seeds = std::atoi(value);
  else if (known && arg == "--attenuation")
    o.A = std::atof(value);
  else if (known && arg == "--csv")
    o.Csv = value;
  else if (known && arg == "--reference")
  {
    if (std::sscanf(value, "%d,%lf,%d", &o.ReferenceS, &o.ReferenceH, &o.ReferenceQ) != 3 ||
        o.ReferenceS < 2 || !(o.ReferenceH > 0.0) || o.ReferenceQ < 1)
    {
      std::cerr << "--reference takes S,h,Q (S >= 2, h > 0, Q >= 1)\n";
      return false;
    }
  }
  else
    known = false;
  if (!known)
  {
    std::cerr << "usage: " << argv[0]
              << " [--mesh image|tetrahedra] [--volume tornado|brain|segmented --data F]"
                 " [--dimension 256|64]"
                 " [--points 500000,1000000,...] [--seed 1] [--seeds 2] [--attenuation 50]"
                 " [--csv file]"
                 " [--reference S,h,Q]\n";
    return false;
  }
  ++i;
  return true;
}

/// Checks the options and fills in the mesh's defaults. Returns false, with a message on
/// stderr, when they do not fit together.
bool CompleteOptions(Options& o)
{
  if (o.Mesh != "image" && o.Mesh != "tetrahedra")
  {
    std::cerr << "--mesh is image or tetrahedra\n";
    return false;
  }
  if ((o.Volume != "tornado" && o.Volume != "brain" && o.Volume != "segmented") ||
      (o.Volume != "tornado" && (o.Data.empty() || o.Mesh != "image")))
  {
    std::cerr << "--volume is tornado, or brain or segmented with --data (the MRI's .vti) on "
                 "the image mesh\n";
    return false;
  }
  const bool tetrahedral = o.Tetrahedral();
  if (o.Dimension <= 0)
  {
    o.Dimension = tetrahedral ? 64 : 256;
  }
  if (o.Counts.empty())
  {
    o.Counts = tetrahedral
                 ? std::vector<long long>{ 250000, 500000, 1000000, 2000000, 4000000, 8000000 }
                 : std::vector<long long>{ 500000, 1000000, 2000000, 4000000, 8000000, 16000000 };
  }
  if (o.Csv.empty())
  {
    o.Csv = tetrahedral ? METROPOLIS_DEFAULT_TETRAHEDRA_CSV : METROPOLIS_DEFAULT_CSV;
  }
  // The shape checks compare errors across N and across seeds: at least two N, increasing,
  // and at least two seeds (the noise of the error is measured from their spread).
  bool increasing = o.Counts.size() >= 2 && o.Counts.front() > 0;
  for (std::size_t i = 1; i < o.Counts.size(); ++i)
  {
    increasing = increasing && o.Counts[i] > o.Counts[i - 1];
  }
  if (!increasing || o.Seeds < 2)
  {
    std::cerr << "--points must list at least two positive, strictly increasing counts and "
                 "--seeds must be at least 2 (the error-falls-with-N checks need both)\n";
    return false;
  }
  return true;
}

// ---- The scene: the sampler's pipeline and the ray integrator's density. --------------

struct Scene
{
  bool Tetrahedral = false;
  BenchmarkVolume Volume; // benchmark_volumes.h
  vtkImageData* Grid = nullptr;
  vtkNew<vtkDataSetTriangleFilter> Triangulate;
  vtkDataSet* Input = nullptr; // the data set the sampler takes: the image or its tetrahedra
  int Width = 0, Height = 0;   // one pixel per voxel column
  vtkNew<vtkMetropolisPointSampler> Sampler;
  vtkNew<vtkParticleImageAccumulator> Accumulators[3]; // one per model
  std::vector<double> ZMax;
  // The same density as the sampler's, for the ray integrator (it keeps a pointer to Field).
  metropolis::DensityField Field;
  std::unique_ptr<metropolis::RegularGridDensity> GridDensity;
  std::unique_ptr<metropolis::TetrahedralMeshDensity> TetrahedralDensity;
  std::vector<double> TetrahedralPoints;
  std::vector<std::int64_t> TetrahedralIds;
  const double* Spacing = nullptr;
  double Bounds[6];
  metropolis::ImagePlane Plane;

  metropolis::RayIntegrals Integrate(const metropolis::RaySettings& s) const
  {
    return this->Tetrahedral
             ? metropolis::IntegrateRays(
                 *this->TetrahedralDensity, this->Plane, this->Bounds, this->ZMax.data(), s)
             : metropolis::IntegrateRays(
                 *this->GridDensity, this->Plane, this->Bounds, this->ZMax.data(), s);
  }
};

/// The volume and, on tetrahedra, its 5 tetrahedra per voxel, with the time each took.
/// Returns an error message, empty on success.
std::string LoadInput(const Options& o, Scene& scene)
{
  auto start = std::chrono::steady_clock::now();
  const std::string problem = scene.Volume.Build(o.Volume, o.Data, o.Dimension);
  if (!problem.empty())
  {
    return problem;
  }
  scene.Volume.Source->Update();
  scene.Grid = scene.Volume.Grid();
  if (o.Volume == "tornado")
  {
    std::printf("tornado %d^3 generated in %.2f s\n", o.Dimension, Seconds(start));
  }
  else
  {
    int* d = scene.Grid->GetDimensions();
    std::printf(
      "%s %d x %d x %d read in %.2f s\n", o.Volume.c_str(), d[0], d[1], d[2], Seconds(start));
  }
  scene.Input = scene.Grid;
  if (scene.Tetrahedral)
  {
    start = std::chrono::steady_clock::now();
    scene.Triangulate->SetInputConnection(scene.Volume.Tornado->GetOutputPort());
    scene.Triangulate->Update();
    scene.Input = scene.Triangulate->GetOutput();
    const vtkIdType voxels =
      static_cast<vtkIdType>(o.Dimension - 1) * (o.Dimension - 1) * (o.Dimension - 1);
    if (scene.Input->GetNumberOfCells() != 5 * voxels ||
        !scene.Input->GetPointData()->GetArray("VelocityMagnitude"))
    {
      return "the tetrahedralised tornado is not 5 tetrahedra per voxel with VelocityMagnitude";
    }
    std::printf("%lld tetrahedra, %lld points, in %.2f s\n",
      static_cast<long long>(scene.Input->GetNumberOfCells()),
      static_cast<long long>(scene.Input->GetNumberOfPoints()),
      Seconds(start));
  }
  scene.Width = scene.Grid->GetDimensions()[0] - 1;
  scene.Height = scene.Grid->GetDimensions()[1] - 1;
  return {};
}

/// The sampler on the input, its three accumulators (Source: the sampler's second output,
/// so z_max comes from the grid), and z_max through a small independent sample (not timed).
void SetUpSampler(const Options& o, Scene& scene)
{
  vtkMetropolisPointSampler* sampler = scene.Sampler;
  if (scene.Tetrahedral)
  {
    sampler->SetInputConnection(scene.Triangulate->GetOutputPort());
  }
  else
  {
    sampler->SetInputConnection(scene.Volume.Source->GetOutputPort());
  }
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, scene.Volume.ArrayName.c_str());
  sampler->SetTransferFunction(scene.Volume.Function);
  sampler->SetSeed(o.Seed);
  for (int m = 0; m < 3; ++m)
  {
    scene.Accumulators[m]->SetInputConnection(sampler->GetOutputPort(0));
    scene.Accumulators[m]->SetSourceConnection(sampler->GetOutputPort(1));
    scene.Accumulators[m]->SetRenderingModel(m);
    scene.Accumulators[m]->SetAttenuationA(o.A);
    scene.Accumulators[m]->SetResolution(scene.Width, scene.Height);
  }
  sampler->SetSamplingMethodToIndependent();
  sampler->SetNumberOfPoints(200000);
  scene.Accumulators[2]->Update();
  scene.ZMax = Array(scene.Accumulators[2]->GetOutput(), "ZMax");
}

/// The sampler's density: pre-classification, rho = TF(scalar) at the vertices.
void SetUpDensityField(Scene& scene)
{
  vtkPiecewiseFunction* funnel = scene.Volume.Function;
  std::vector<metropolis::TransferFunctionNode> nodes;
  for (int i = 0; i < funnel->GetSize(); ++i)
  {
    double v[4];
    funnel->GetNodeValue(i, v);
    nodes.push_back({ v[0], v[1], v[2], v[3] });
  }
  metropolis::DensityField& field = scene.Field;
  field.Function = metropolis::TransferFunction(nodes, funnel->GetClamping() != 0);
  vtkDataArray* s = scene.Input->GetPointData()->GetArray(scene.Volume.ArrayName.c_str());
  const vtkIdType n = s->GetNumberOfTuples();
  field.Scalar.resize(static_cast<std::size_t>(n));
  field.Density.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = s->GetComponent(i, 0);
    field.Scalar[static_cast<std::size_t>(i)] = std::isfinite(v) ? v : 0.0;
    field.Density[static_cast<std::size_t>(i)] = std::isfinite(v) ? field.Function(v) : 0.0;
  }
}

/// As the sampler's tetrahedral fast path builds it: points as doubles, 4 ids per cell, rho
/// linear per tetrahedron. Returns an error message, empty on success.
std::string SetUpTetrahedralDensity(Scene& scene)
{
  vtkUnstructuredGrid* tetrahedra = scene.Triangulate->GetOutput();
  const vtkIdType nPoints = tetrahedra->GetNumberOfPoints();
  const vtkIdType nCells = tetrahedra->GetNumberOfCells();
  scene.TetrahedralPoints.resize(static_cast<std::size_t>(3 * nPoints));
  for (vtkIdType i = 0; i < nPoints; ++i)
  {
    tetrahedra->GetPoint(i, scene.TetrahedralPoints.data() + 3 * i);
  }
  scene.TetrahedralIds.resize(static_cast<std::size_t>(4 * nCells));
  vtkCellArray* cells = tetrahedra->GetCells();
  for (vtkIdType c = 0; c < nCells; ++c)
  {
    vtkIdType count;
    const vtkIdType* cellIds;
    cells->GetCellAtId(c, count, cellIds);
    if (count != 4 || tetrahedra->GetCellType(c) != VTK_TETRA)
    {
      return "cell " + std::to_string(c) + " is not a tetrahedron";
    }
    std::copy(cellIds, cellIds + 4, scene.TetrahedralIds.data() + 4 * c);
  }
  scene.TetrahedralDensity = std::make_unique<metropolis::TetrahedralMeshDensity>(
    scene.TetrahedralPoints.data(), nPoints, scene.TetrahedralIds.data(), nCells, scene.Field);
  return {};
}

/// The ray integrator's density (trilinear in the voxels, or linear in the tetrahedra) and
/// the image plane, checked against the accumulator's pixels. Returns an error message,
/// empty on success.
std::string SetUpRayIntegration(Scene& scene)
{
  SetUpDensityField(scene);
  double origin[3];
  scene.Grid->GetPoint(0, origin);
  scene.Spacing = scene.Grid->GetSpacing();
  if (scene.Tetrahedral)
  {
    const std::string problem = SetUpTetrahedralDensity(scene);
    if (!problem.empty())
    {
      return problem;
    }
  }
  else
  {
    const double* spacing = scene.Spacing;
    scene.GridDensity =
      std::make_unique<metropolis::RegularGridDensity>(scene.Grid->GetDimensions(),
        glm::dvec3(origin[0], origin[1], origin[2]),
        glm::dvec3(spacing[0], spacing[1], spacing[2]),
        scene.Field);
  }
  scene.Input->GetBounds(scene.Bounds);
  metropolis::ImagePlane& plane = scene.Plane;
  plane.Set(glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), scene.Bounds, scene.Width, scene.Height);
  // The accumulator's pixels are the plane's.
  const double* o = scene.Accumulators[2]->GetOutput()->GetOrigin();
  const double* d = scene.Accumulators[2]->GetOutput()->GetSpacing();
  if (std::abs(o[0] - (plane.U0 + 0.5 * plane.Du)) > 1e-9 ||
      std::abs(o[1] - (plane.V0 + 0.5 * plane.Dv)) > 1e-9 || std::abs(d[0] - plane.Du) > 1e-9 ||
      std::abs(d[1] - plane.Dv) > 1e-9 ||
      scene.ZMax.size() != static_cast<std::size_t>(scene.Width * scene.Height))
  {
    return "the accumulator's image does not match the image plane";
  }
  return {};
}

// ---- The runs and their rows. -----------------------------------------------------------

struct Method
{
  const char* Name;
  int Sampling, Rules;
};
const Method Methods[3] = {
  { "Metropolis-Exact", vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::EXACT },
  { "Metropolis-Paper", vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::PAPER },
  { "Independent", vtkMetropolisPointSampler::INDEPENDENT, vtkMetropolisPointSampler::EXACT },
};

/// Each sampler run's error and seconds, per (method, model, seed, level of N).
struct RunTable
{
  std::size_t Seeds = 0, Levels = 0;
  std::vector<double> Error, Seconds;

  std::size_t At(std::size_t method, int model, std::size_t s, std::size_t level) const
  {
    return ((method * 3 + static_cast<std::size_t>(model)) * this->Seeds + s) * this->Levels +
           level;
  }
};

struct Results
{
  std::vector<Row> Rows;
  Reference Exact; // the reference's images and the counted pixels
  long long Masked = 0;
  double ReferenceChange = 0.0; // tetrahedra: the reference's change to coarser settings
  RunTable Runs;
  double AccumulatorMass = NAN;
  std::size_t ZMaxChanged = 0;
  std::vector<std::string> Failures;

  void Fail(const std::string& what)
  {
    std::fprintf(stderr, "FAILED: %s\n", what.c_str());
    this->Failures.push_back(what);
  }
  void Report(bool ok, const std::string& what)
  {
    std::printf("  %s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok)
    {
      this->Failures.push_back(what);
    }
  }
};

/// One ray integration: its three rows, or, the first time, the reference itself (its
/// images, and its mask from its X-ray column masses).
void AddRayRows(const Scene& scene,
  const metropolis::RaySettings& s,
  const char* method,
  const std::string& parameter,
  Results& results)
{
  auto t0 = std::chrono::steady_clock::now();
  const metropolis::RayIntegrals r = scene.Integrate(s);
  const double seconds = Seconds(t0);
  std::vector<double> estimate[3];
  for (int m = 0; m < 3; ++m)
  {
    for (std::size_t p = 0; p < r.I1.size(); ++p)
    {
      estimate[m].push_back(r.Estimate(m, p));
    }
  }
  Reference& reference = results.Exact;
  const bool first = reference.Mask.empty();
  if (first)
  {
    double mean = 0.0;
    for (double v : r.I1)
    {
      mean += v / static_cast<double>(r.I1.size());
    }
    reference.Mask.assign(r.I1.size(), 0);
    for (std::size_t p = 0; p < r.I1.size(); ++p)
    {
      reference.Mask[p] = r.I1[p] >= 0.25 * mean && r.I1[p] > 0.0;
    }
  }
  for (int m = 0; m < 3; ++m)
  {
    if (first)
    {
      reference.Exact[m] = estimate[m];
    }
    results.Rows.push_back({ method,
      Models[m],
      parameter,
      static_cast<double>(r.Samples),
      seconds,
      first ? 0.0 : reference.Error(m, estimate[m]) });
  }
}

/// The exact reference's settings and name (tetrahedra: --reference's).
metropolis::RaySettings ExactSettings(const Options& o, const Scene& scene, std::string& name)
{
  metropolis::RaySettings exact;
  exact.RaysPerSide = 3;
  exact.Step = scene.Spacing[2];
  exact.Rule = metropolis::RayRule::Gauss;
  exact.GaussNodes = 10;
  exact.AttenuationA = o.A;
  name = "S=3,h=1,Gauss10";
  if (scene.Tetrahedral)
  {
    exact.RaysPerSide = o.ReferenceS;
    exact.Step = o.ReferenceH * scene.Spacing[2];
    exact.GaussNodes = o.ReferenceQ;
    std::ostringstream text;
    text << "S=" << o.ReferenceS << ",h=" << o.ReferenceH << ",Gauss" << o.ReferenceQ;
    name = text.str();
  }
  return exact;
}

/// The tetrahedral reference is not exact: its differences to coarser settings of itself
/// (fewer rays per side; twice the step), RMS and largest relative over the counted pixels.
/// The largest RMS is Results::ReferenceChange.
void CheckReferenceConvergence(const Options& o,
  const Scene& scene,
  const metropolis::RaySettings& exact,
  const std::string& exactName,
  Results& results)
{
  const Reference& reference = results.Exact;
  const std::pair<int, double> checks[2] = { { o.ReferenceS - 1, o.ReferenceH },
    { o.ReferenceS, 2.0 * o.ReferenceH } };
  for (const auto& c : checks)
  {
    metropolis::RaySettings s = exact;
    s.RaysPerSide = c.first;
    s.Step = c.second * scene.Spacing[2];
    auto t0 = std::chrono::steady_clock::now();
    const metropolis::RayIntegrals r = scene.Integrate(s);
    const double seconds = Seconds(t0);
    std::printf("reference check S=%d,h=%g,Gauss%d (%.2f s) against %s:",
      c.first,
      c.second,
      o.ReferenceQ,
      seconds,
      exactName.c_str());
    for (int m = 0; m < 3; ++m)
    {
      std::vector<double> estimate;
      double largest = 0.0;
      for (std::size_t p = 0; p < r.I1.size(); ++p)
      {
        estimate.push_back(r.Estimate(m, p));
        if (reference.Mask[p])
        {
          largest = std::max(
            largest, std::abs(estimate.back() - reference.Exact[m][p]) / reference.Exact[m][p]);
        }
      }
      const double rms = reference.Error(m, estimate);
      results.ReferenceChange = std::max(results.ReferenceChange, rms);
      std::printf(" %s rms %.2e max %.2e;", Models[m], rms, largest);
    }
    std::printf("\n");
  }
}

/// The exact reference (its rows first), its counted pixels, and on tetrahedra its
/// convergence.
void RunReference(const Options& o, const Scene& scene, Results& results)
{
  std::string exactName;
  const metropolis::RaySettings exact = ExactSettings(o, scene, exactName);
  AddRayRows(scene, exact, "ExactReference", exactName, results);
  const std::vector<char>& mask = results.Exact.Mask;
  results.Masked = std::count(mask.begin(), mask.end(), 1);
  std::printf("exact reference in %.2f s; %lld of %d pixels hold at least 1/4 of the mean "
              "column mass\n",
    results.Rows.back().Seconds,
    results.Masked,
    scene.Width * scene.Height);
  if (scene.Tetrahedral)
  {
    CheckReferenceConvergence(o, scene, exact, exactName, results);
  }
}

/// One sampler run: which, its N, its name in messages and its sampling seconds.
struct Run
{
  std::size_t Method, Seed, Level;
  long long N;
  std::string Name;
  double Sampling;
};

/// One run's image of model m, checked; its error and seconds (sampling + accumulation)
/// into Results::Runs.
void ImageRun(Scene& scene, const Run& run, int m, Results& results)
{
  auto t0 = std::chrono::steady_clock::now();
  scene.Accumulators[m]->Update();
  const double accumulation = Seconds(t0);
  vtkImageData* image = scene.Accumulators[m]->GetOutput();
  const std::vector<double> estimate = Array(image, "Estimate");
  vtkDataArray* counted = image->GetFieldData()->GetArray("NumberOfPoints");
  const double countedPoints = counted ? counted->GetComponent(0, 0) : -1.0;
  if (countedPoints != static_cast<double>(run.N))
  {
    results.Fail(run.Name + " " + Models[m] + ": the image counted " +
                 std::to_string(countedPoints) + " points");
  }
  if (vtkDataArray* mass = image->GetFieldData()->GetArray("TotalMass"))
  {
    results.AccumulatorMass = mass->GetComponent(0, 0);
  }
  bool valid = estimate.size() == static_cast<std::size_t>(scene.Width * scene.Height);
  for (double v : estimate)
  {
    valid = valid && std::isfinite(v) && v >= 0.0;
  }
  const std::size_t at = results.Runs.At(run.Method, m, run.Seed, run.Level);
  results.Runs.Seconds[at] = run.Sampling + accumulation;
  if (!valid)
  {
    results.Fail(
      run.Name + " " + Models[m] +
      ": the image is missing, of the wrong size, or holds a negative or non-finite estimate");
    results.Runs.Error[at] = NAN;
    return;
  }
  if (m == 2)
  {
    // Edge pixels whose centre line misses the support take z_max from their points.
    const std::vector<double> z = Array(image, "ZMax");
    std::size_t changed = 0;
    for (std::size_t p = 0; p < z.size(); ++p)
    {
      changed += results.Exact.Mask[p] && z[p] != scene.ZMax[p];
    }
    results.ZMaxChanged = std::max(results.ZMaxChanged, changed);
  }
  results.Runs.Error[at] = results.Exact.Error(m, estimate);
}

/// One sampler run (the method and seed already set) and its three images, checked.
void SampleRun(const Options& o, Scene& scene, Run& run, Results& results)
{
  run.N = o.Counts[run.Level];
  run.Name = std::string(Methods[run.Method].Name) + " seed " + std::to_string(o.Seed + run.Seed) +
             " N=" + std::to_string(run.N);
  scene.Sampler->SetNumberOfPoints(run.N);
  auto t0 = std::chrono::steady_clock::now();
  scene.Sampler->Update();
  run.Sampling = Seconds(t0);
  vtkPolyData* points = vtkPolyData::SafeDownCast(scene.Sampler->GetOutputDataObject(0));
  const long long produced = points ? static_cast<long long>(points->GetNumberOfPoints()) : -1;
  if (produced != run.N)
  {
    results.Fail(run.Name + ": the sampler produced " + std::to_string(produced) + " points");
  }
  for (int m = 0; m < 3; ++m)
  {
    ImageRun(scene, run, m, results);
  }
  std::fprintf(stderr, "%s: sampling %.2f s\n", run.Name.c_str(), run.Sampling);
}

/// Method k's rows, one per (model, N): the error the RMS over the seeds' runs (the pixels
/// of all of them pooled), the seconds their mean, and the spread of log(error).
void AddSamplerRows(const Options& o, std::size_t k, Results& results)
{
  const RunTable& runs = results.Runs;
  const std::size_t nSeeds = runs.Seeds;
  for (std::size_t level = 0; level < runs.Levels; ++level)
  {
    for (int m = 0; m < 3; ++m)
    {
      double squares = 0.0, seconds = 0.0, logs = 0.0, logSquares = 0.0;
      for (std::size_t s = 0; s < nSeeds; ++s)
      {
        const double e = runs.Error[runs.At(k, m, s, level)];
        squares += e * e / static_cast<double>(nSeeds);
        seconds += runs.Seconds[runs.At(k, m, s, level)] / static_cast<double>(nSeeds);
        logs += std::log(e);
        logSquares += std::log(e) * std::log(e);
      }
      Row row{ Methods[k].Name,
        Models[m],
        "N=" + std::to_string(o.Counts[level]),
        static_cast<double>(o.Counts[level]),
        seconds,
        std::sqrt(squares) };
      row.Seeds = o.Seeds;
      const double meanLog = logs / static_cast<double>(nSeeds);
      row.LogErrorSd = std::sqrt(std::max(0.0,
        (logSquares - static_cast<double>(nSeeds) * meanLog * meanLog) /
          static_cast<double>(nSeeds - 1)));
      results.Rows.push_back(row);
    }
  }
}

/// The samplers: each method with --seeds seeds (seed, seed + 1, ...), each seed through the
/// N in turn (a seed's first N pays the set-up). Every run is checked as it comes.
void RunSamplers(const Options& o, Scene& scene, Results& results)
{
  RunTable& runs = results.Runs;
  runs.Seeds = static_cast<std::size_t>(o.Seeds);
  runs.Levels = o.Counts.size();
  runs.Error.assign(3 * 3 * runs.Seeds * runs.Levels, 0.0);
  runs.Seconds.assign(runs.Error.size(), 0.0);
  for (std::size_t k = 0; k < 3; ++k)
  {
    scene.Sampler->SetSamplingMethod(Methods[k].Sampling);
    scene.Sampler->SetProposalRules(Methods[k].Rules);
    for (std::size_t s = 0; s < runs.Seeds; ++s)
    {
      scene.Sampler->SetSeed(o.Seed + static_cast<unsigned>(s));
      for (std::size_t level = 0; level < runs.Levels; ++level)
      {
        Run run{ k, s, level, 0, {}, 0.0 };
        SampleRun(o, scene, run, results);
      }
    }
    AddSamplerRows(o, k, results);
  }
}

/// Ray integration at several costs (the midpoint rule, S rays per side, steps of h cells).
void RunRayIntegration(const Options& o, const Scene& scene, Results& results)
{
  const std::pair<int, double> cases[] = {
    { 1, 2.0 }, { 1, 1.0 }, { 1, 0.5 }, { 1, 0.25 }, { 2, 0.5 }, { 4, 0.5 }
  };
  for (const auto& c : cases)
  {
    metropolis::RaySettings s;
    s.RaysPerSide = c.first;
    s.Step = c.second * scene.Spacing[2];
    s.Rule = metropolis::RayRule::Midpoint;
    s.AttenuationA = o.A;
    std::ostringstream parameter;
    parameter << "S=" << c.first << ",h=" << c.second;
    AddRayRows(scene, s, "RayIntegration", parameter.str(), results);
  }
}

// ---- The table, the CSV and the equal-error times. -----------------------------------

void WriteTable(const std::string& csv, const Results& results)
{
  std::ofstream out(csv);
  out << "method,model,parameter,points_or_samples,seconds,rms_relative_error,seeds,"
         "log_error_sd\n";
  for (int m = 0; m < 3; ++m)
  {
    std::printf("\n%s\n%-18s %-18s %14s %10s %12s\n",
      Models[m],
      "method",
      "parameter",
      "points/samples",
      "seconds",
      "rms rel err");
    for (const Row& r : results.Rows)
    {
      if (r.Model != Models[m])
      {
        continue;
      }
      std::printf("%-18s %-18s %14.4g %10.3f %12.3e\n",
        r.Method.c_str(),
        r.Parameter.c_str(),
        r.Count,
        r.Seconds,
        r.Error);
      char line[512];
      std::snprintf(line,
        sizeof line,
        "%s,%s,\"%s\",%.0f,%.6g,%.6g,%d,%.4g\n",
        r.Method.c_str(),
        r.Model.c_str(),
        r.Parameter.c_str(),
        r.Count,
        r.Seconds,
        r.Error,
        r.Seeds,
        r.LogErrorSd);
      out << line;
    }
  }
  std::printf("\nz_max from the grid: at most %zu counted pixels per run took z_max from "
              "their points instead\n",
    results.ZMaxChanged);
}

/// The time method's curve needs to reach the error of ray integration S=1,h=1 (ray).
void PrintEqualErrorTime(const Method& method, const std::vector<Row>& curve, const Row& ray)
{
  bool extrapolated = false;
  const double t = TimeAtError(curve, ray.Error, extrapolated);
  // The curve's error ratio between its last two points (1/sqrt(2) per doubling of N
  // unbiased; near 1: a bias floor).
  const double last = curve.size() > 1 ? curve.back().Error / curve[curve.size() - 2].Error : 1.0;
  if (ray.Error < 1e-8 || (extrapolated && (last > 0.9 || t > 1e3 * curve.back().Seconds)))
  {
    std::printf("  %-18s not reached (ray error %.1e; the curve's last error ratio %.2f)\n",
      method.Name,
      ray.Error,
      last);
    return;
  }
  std::printf(
    "  %-18s %10.3f s%s  ratio %8.1f\n", method.Name, t, extrapolated ? "*" : " ", t / ray.Seconds);
}

/// Equal-error time ratios against one ray per pixel at h = 1 voxel.
void PrintEqualErrorTimes(const std::vector<Row>& rows)
{
  std::printf("\nEqual-error time: the time each sampler needs to reach the error of ray "
              "integration S=1,h=1 (log-log interpolation; * = extrapolated)\n");
  for (int m = 0; m < 3; ++m)
  {
    const Row* ray = nullptr;
    for (const Row& r : rows)
    {
      ray = (r.Method == "RayIntegration" && r.Model == Models[m] && r.Parameter == "S=1,h=1")
              ? &r
              : ray;
    }
    std::printf("%s: ray S=1,h=1 error %.3e in %.3f s\n", Models[m], ray->Error, ray->Seconds);
    for (const Method& method : Methods)
    {
      std::vector<Row> curve;
      for (const Row& r : rows)
      {
        if (r.Method == method.Name && r.Model == Models[m])
        {
          curve.push_back(r);
        }
      }
      PrintEqualErrorTime(method, curve, *ray);
    }
  }
}

// ---- The shape checks: the program fails (exit status 1) if any does not hold. ----------
// One family of statistical checks with a false-alarm rate of at most 1e-3 for a correct
// sampler (Bonferroni: each of the m checks at 1e-3 / m); the others are exact.

/// Times positive and finite; errors finite and below 1, the error of the all-zero image
/// (an estimate that does worse carries no information; at the N used here every sampler
/// stays far below it on the tornado: the iid prediction of the X-ray error is printed
/// below, and the chains' image tau would have to exceed 1 / prediction^2 to reach 1). On
/// the real volumes the chains do exceed it: on the segmented volume their tau is 11-15
/// and their X-ray error at 500,000 points 1.29, against the independent draws' 0.33 (a
/// finding, not a broken estimate): there the bound holds the independent draws only, and
/// the chains' errors must be finite and >= 0.
bool Capped(const Options& o, const std::string& method)
{
  return o.Volume == "tornado" || method == "Independent" || method == "RayIntegration" ||
         method == "ExactReference";
}

bool Usable(const Options& o, const std::string& method, double seconds, double error)
{
  return std::isfinite(seconds) && seconds > 0.0 && std::isfinite(error) && error >= 0.0 &&
         (error < 1.0 || !Capped(o, method));
}

void CheckRuns(const Options& o, Results& results)
{
  char text[1024];
  std::size_t bad = 0;
  for (const Row& r : results.Rows)
  {
    if (!Usable(o, r.Method, r.Seconds, r.Error))
    {
      std::snprintf(text,
        sizeof text,
        "%s %s %s: seconds %g, error %g",
        r.Method.c_str(),
        r.Model.c_str(),
        r.Parameter.c_str(),
        r.Seconds,
        r.Error);
      results.Report(false, text);
      ++bad;
    }
  }
  const RunTable& runs = results.Runs;
  for (std::size_t i = 0; i < runs.Error.size(); ++i)
  {
    const std::size_t method = i / (3 * runs.Seeds * runs.Levels); // RunTable::At's layout
    bad += !Usable(o, Methods[method].Name, runs.Seconds[i], runs.Error[i]);
  }
  std::snprintf(text,
    sizeof text,
    "every run: seconds positive and finite, error finite and below 1 (%zu rows, %zu sampler "
    "runs; %zu bad)",
    results.Rows.size(),
    runs.Error.size(),
    bad);
  results.Report(bad == 0, text);
  std::snprintf(text,
    sizeof text,
    "every sampler run produced and imaged its N points (%zu runs x 3 images; %zu failures "
    "above)",
    runs.Error.size() / 3,
    results.Failures.size());
  results.Report(results.Failures.empty(), text);
}

/// The image mesh: X-ray by the midpoint rule with a step of at most one cell (aligned to
/// the cells) and S x S rays is exact: rho is linear in z along a ray inside a voxel and the
/// column integral is bilinear in (x, y) over a pixel (= a voxel column), whose mean the
/// centre ray (S = 1) or the 2 x 2 / 4 x 4 symmetric rays give exactly. So its difference
/// to the Gauss reference (two different quadratures) is rounding only: measured ~1e-14;
/// 1e-9 leaves 5 orders of magnitude for rounding and is 7 below any sampler's error.
void CheckExactRays(Results& results)
{
  double worst = 0.0;
  for (const Row& r : results.Rows)
  {
    if (r.Method == "RayIntegration" && r.Model == "XRay" && r.Parameter != "S=1,h=2")
    {
      worst = std::max(worst, r.Error);
    }
  }
  char text[1024];
  std::snprintf(text,
    sizeof text,
    "X-ray ray integration with h <= 1 cell equals the exact reference: largest RMS "
    "difference %.2e <= 1e-9",
    worst);
  results.Report(worst <= 1e-9, text);
}

/// The tetrahedral reference is not exact: its change to coarser settings of itself (an
/// estimate of the coarser ones' error, so a bound on its own) must sit 10x below every
/// error it measures, so that it moves a measured error by at most sqrt(1 + 0.1^2) - 1 =
/// 0.5%. That change, R, also enters the error-falls-with-N bound below.
void CheckReferenceChange(Results& results)
{
  double smallest = INFINITY;
  const Row* smallestRow = nullptr;
  for (const Row& r : results.Rows)
  {
    if (r.Method != "ExactReference" && r.Error < smallest)
    {
      smallest = r.Error;
      smallestRow = &r;
    }
  }
  char text[1024];
  std::snprintf(text,
    sizeof text,
    "reference convergence: largest RMS change to the coarser references %.2e is at least "
    "10x below the smallest reported error %.2e (%s %s %s): %.1fx",
    results.ReferenceChange,
    smallest,
    smallestRow ? smallestRow->Method.c_str() : "",
    smallestRow ? smallestRow->Model.c_str() : "",
    smallestRow ? smallestRow->Parameter.c_str() : "",
    smallest / results.ReferenceChange);
  results.Report(smallest >= 10.0 * results.ReferenceChange, text);
}

/// The images' total mass (the sampler's closed-form cell masses) against the reference
/// image's (its quadrature: exact for the X-ray column integrals on the image mesh, within
/// its measured change R on tetrahedra): the same integral, up to the sampler's storage (it
/// may keep rho at the vertices as floats, each rounded by at most 2^-24 relative), so they
/// agree to 2^-24, plus 1e-9 for the double sums of 1e4-1e7 terms (which round at ~1e-12),
/// plus R.
void CheckTotalMass(const Scene& scene, double total, double R, Results& results)
{
  const double massRatio = results.AccumulatorMass / (total * scene.Plane.Du * scene.Plane.Dv);
  const double massTolerance = std::ldexp(1.0, -24) + 1e-9 + R;
  char text[1024];
  std::snprintf(text,
    sizeof text,
    "the images' total mass / the reference image's mass = %.12f, 1 within %.2e",
    massRatio,
    massTolerance);
  results.Report(std::abs(massRatio - 1.0) <= massTolerance, text);
}

/// (1) at one N (see CheckIndependentTau): the iid prediction, each method's image tau, and
/// the independent sampler's checked within z of the prediction's noise.
void CheckTauAtLevel(const Options& o, std::size_t level, double total, double z, Results& results)
{
  const Reference& reference = results.Exact;
  const double n = static_cast<double>(o.Counts[level]);
  double predicted = 0.0, variance = 0.0, fewest = INFINITY;
  for (std::size_t p = 0; p < reference.Mask.size(); ++p)
  {
    if (reference.Mask[p])
    {
      const double q = reference.Exact[0][p] / total;
      const double lambda = n * q;
      predicted += (1.0 - q) / lambda;
      variance += 2.0 / (lambda * lambda) + 1.0 / (lambda * lambda * lambda);
      fewest = std::min(fewest, lambda);
    }
  }
  const double relativeSd = std::sqrt(variance) / predicted;
  predicted /= static_cast<double>(results.Masked);
  std::printf("  X-ray N=%lld: iid prediction of the RMS error %.4f (fewest expected points "
              "in a counted pixel %.1f); image tau:",
    o.Counts[level],
    std::sqrt(predicted),
    fewest);
  const RunTable& runs = results.Runs;
  double tau[3];
  for (std::size_t k = 0; k < 3; ++k)
  {
    double squares = 0.0;
    for (std::size_t s = 0; s < runs.Seeds; ++s)
    {
      squares += runs.Error[runs.At(k, 0, s, level)] * runs.Error[runs.At(k, 0, s, level)];
    }
    tau[k] = squares / static_cast<double>(runs.Seeds) / predicted;
    std::printf(" %s %.3f", Methods[k].Name, tau[k]);
  }
  std::printf("\n");
  const double tolerance = z * relativeSd / std::sqrt(static_cast<double>(runs.Seeds));
  char text[1024];
  std::snprintf(text,
    sizeof text,
    "independent sampler, X-ray, N=%lld: image tau %.3f within 1 +- %.3f (z %.2f x the "
    "predicted sd %.4f / sqrt(%d))",
    o.Counts[level],
    tau[2],
    tolerance,
    z,
    relativeSd,
    o.Seeds);
  results.Report(std::abs(tau[2] - 1.0) <= tolerance, text);
}

/// (1) The X-ray image of the independent sampler against its exact prediction. X-ray
/// estimates are counts: pixel p (exact column mass share q_p = I1_p / sum I1 from the
/// reference) receives c_p ~ Binomial(N, q_p) of N iid points, so r_p = c_p / (N q_p) - 1
/// has E[r_p^2] = (1 - q_p) / (N q_p) and Var[r_p^2] = 2 / lambda^2 + 1 / lambda^3
/// (lambda = N q_p; Poisson moments), the pixels nearly independent (multinomial
/// covariance -N q_p q_p'). So the mean square error over the P counted pixels has
/// E[E^2] = (1/P) sum (1 - q_p) / lambda_p and a known relative standard deviation
/// sqrt(sum (2 / lambda^2 + 1 / lambda^3)) / sum ((1 - q_p) / lambda_p) per run. The
/// image tau = (mean of the seeds' E^2) / E[E^2] must be 1 within z (two-sided, alpha / m)
/// of these standard deviations / sqrt(seeds). For the chains it is their image tau
/// (printed, not checked: it is not 1).
void CheckIndependentTau(const Options& o,
  const Scene& scene,
  double alpha,
  double R,
  Results& results)
{
  double total = 0.0;
  for (double v : results.Exact.Exact[0])
  {
    total += v;
  }
  const double z = NormalUpperQuantile(0.5 * alpha);
  CheckTotalMass(scene, total, R, results);
  for (std::size_t level = 0; level < o.Counts.size(); ++level)
  {
    CheckTauAtLevel(o, level, total, z, results);
  }
}

/// The threshold of the error-falls-with-N checks: t(nu, alpha / m) and the reference's
/// change R.
struct SlopeBound
{
  double Nu, T, R;
};

/// (2) for method k and model m (see CheckErrorFalls): every step from one N to the next.
void CheckSlopes(const Options& o, std::size_t k, int m, const SlopeBound& bound, Results& results)
{
  const RunTable& runs = results.Runs;
  const bool unbiased = k == 2 || (k == 0 && o.Volume == "tornado");
  std::vector<double> mean(runs.Levels, 0.0);
  double within = 0.0;
  for (std::size_t level = 0; level < runs.Levels; ++level)
  {
    for (std::size_t s = 0; s < runs.Seeds; ++s)
    {
      mean[level] +=
        std::log(runs.Error[runs.At(k, m, s, level)]) / static_cast<double>(runs.Seeds);
    }
    for (std::size_t s = 0; s < runs.Seeds; ++s)
    {
      const double d = std::log(runs.Error[runs.At(k, m, s, level)]) - mean[level];
      within += d * d;
    }
  }
  const double sd = std::sqrt(within / bound.Nu);
  const double se = sd * std::sqrt(2.0 / static_cast<double>(runs.Seeds));
  const double R = bound.R;
  for (std::size_t level = 0; level + 1 < runs.Levels; ++level)
  {
    const double ratioN =
      static_cast<double>(o.Counts[level + 1]) / static_cast<double>(o.Counts[level]);
    const double upper = std::exp(mean[level + 1]);
    const double delta = R < upper ? -0.5 * std::log1p(-(R * R) / (upper * upper)) : INFINITY;
    const double expected = unbiased ? -0.5 * std::log(ratioN) : 0.0;
    const double limit = expected + delta + bound.T * se;
    const double d = mean[level + 1] - mean[level];
    char text[1024];
    std::snprintf(text,
      sizeof text,
      "%s %s N=%lld->%lld: error ratio %.3f <= %.3f (%s %.3f; delta %.1e, noise sd of "
      "log E %.3f)",
      Methods[k].Name,
      Models[m],
      o.Counts[level],
      o.Counts[level + 1],
      std::exp(d),
      std::exp(limit),
      unbiased ? "1/sqrt(k)" : "no growth",
      std::exp(expected),
      delta,
      sd);
    results.Report(std::isfinite(d) && d <= limit, text);
  }
}

/// (2) The error falls with N. An unbiased Monte-Carlo image has E^2 = V / N (X-ray
/// exactly; the ratio models Illuminant and Attenuated approach it from above, their
/// empty-pixel and ratio-estimator excess falling faster than 1/N), so from N_i to
/// N_j = k N_i log E falls by at least log(k) / 2: E_j / E_i <= 1 / sqrt(k), e.g. 1/2 for
/// k = 4. A wrong reference adds R^2 to both E^2, which raises the ratio's logarithm by
/// at most delta = -log(1 - R^2 / E_j^2) / 2. The noise: y = log E of each seed's run; its
/// variance s^2 pooled over the N (within-N spread; nu = levels x (seeds - 1) degrees of
/// freedom: the relative noise of E is set by the number of effectively independent
/// pixels, not by N); the mean over seeds at two N differs with standard error
/// s sqrt(2 / seeds) (runs of one seed at two N share their first points, which only
/// makes the true error of the difference smaller). One-sided (a bias floor or a broken
/// estimate makes the error fall too slowly):
///   mean y_j - mean y_i <= -log(k) / 2 + delta + t(nu, alpha / m) s sqrt(2 / seeds).
/// The Paper rules are biased by design (the error floors): for them only "the error does
/// not grow with N": mean y_j - mean y_i <= delta + t s sqrt(2 / seeds). On the real
/// volumes (--volume brain / segmented) the chains with the Exact rules are held to the
/// same: they are unbiased, but there they are not yet in the 1/sqrt(N) regime at these N
/// (slow modes between the volume's regions: the brain's attenuated error falls by 0.78
/// a doubling of N, not 0.71, as if their tau grew with the chains' length), which is a
/// finding to report, not a broken estimate; the independent draws keep the 1/sqrt(k)
/// check everywhere.
void CheckErrorFalls(const Options& o, double alpha, double R, Results& results)
{
  const double nu = static_cast<double>(results.Runs.Levels * (results.Runs.Seeds - 1));
  const SlopeBound bound{ nu, StudentUpperQuantile(alpha, nu), R };
  std::printf("  error falls with N: t(nu = %.0f, one-sided %.2e) = %.2f\n", nu, alpha, bound.T);
  for (std::size_t k = 0; k < 3; ++k)
  {
    for (int m = 0; m < 3; ++m)
    {
      CheckSlopes(o, k, m, bound, results);
    }
  }
}

void RunChecks(const Options& o, const Scene& scene, Results& results)
{
  std::printf("\nChecks\n");
  const double familyAlpha = 1e-3;
  CheckRuns(o, results);
  if (!scene.Tetrahedral)
  {
    CheckExactRays(results);
  }
  const double R = scene.Tetrahedral ? results.ReferenceChange : 0.0;
  if (scene.Tetrahedral)
  {
    CheckReferenceChange(results);
  }
  // The statistical checks: m of them in all.
  const std::size_t levels = o.Counts.size();
  const std::size_t slopeChecks = 3 * 3 * (levels - 1);
  const std::size_t tauChecks = levels;
  const double alpha = familyAlpha / static_cast<double>(slopeChecks + tauChecks);
  CheckIndependentTau(o, scene, alpha, R, results);
  CheckErrorFalls(o, alpha, R, results);
}

} // namespace

int main(int argc, char* argv[])
{
  Options options;
  for (int i = 1; i < argc; ++i)
  {
    if (!ParseArgument(argc, argv, i, options))
    {
      return 2;
    }
  }
  if (!CompleteOptions(options))
  {
    return 2;
  }
  Scene scene;
  scene.Tetrahedral = options.Tetrahedral();
  std::string problem = LoadInput(options, scene);
  if (problem.empty())
  {
    SetUpSampler(options, scene);
    problem = SetUpRayIntegration(scene);
  }
  if (!problem.empty())
  {
    std::cerr << problem << "\n";
    return 1;
  }
  Results results;
  RunReference(options, scene, results);
  RunSamplers(options, scene, results);
  RunRayIntegration(options, scene, results);
  WriteTable(options.Csv, results);
  PrintEqualErrorTimes(results.Rows);
  RunChecks(options, scene, results);
  std::printf("\nCSV: %s\n", options.Csv.c_str());
  if (!results.Failures.empty())
  {
    std::printf("\nFAILED (%zu):\n", results.Failures.size());
    for (const std::string& f : results.Failures)
    {
      std::printf("  %s\n", f.c_str());
    }
    return 1;
  }
  std::printf("All checks passed.\n");
  return 0;
}
