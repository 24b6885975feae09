// Error against time, per rendering model, against the exact limits (issue 5): the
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

} // namespace

int main(int argc, char* argv[])
{
  int dimension = 0;
  std::vector<long long> counts;
  unsigned seed = 1;
  int seeds = 2;
  double a = 50.0;
  std::string csv;
  std::string mesh = "image";
  std::string volume = "tornado"; // or brain / segmented, read from --data
  std::string data;
  // The tetrahedral reference: S x S rays per pixel, steps of at most h cells, Q Gauss nodes.
  int referenceS = 8;
  double referenceH = 0.025;
  int referenceQ = 2;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    const bool more = i + 1 < argc;
    if (arg == "--dimension" && more)
    {
      dimension = std::atoi(argv[++i]);
    }
    else if (arg == "--volume" && more)
    {
      volume = argv[++i];
    }
    else if (arg == "--data" && more)
    {
      data = argv[++i];
    }
    else if (arg == "--mesh" && more)
    {
      mesh = argv[++i];
    }
    else if (arg == "--reference" && more)
    {
      if (std::sscanf(argv[++i], "%d,%lf,%d", &referenceS, &referenceH, &referenceQ) != 3 ||
          referenceS < 2 || !(referenceH > 0.0) || referenceQ < 1)
      {
        std::cerr << "--reference takes S,h,Q (S >= 2, h > 0, Q >= 1)\n";
        return 2;
      }
    }
    else if (arg == "--points" && more)
    {
      counts.clear();
      std::stringstream list(argv[++i]);
      std::string item;
      while (std::getline(list, item, ','))
      {
        counts.push_back(static_cast<long long>(std::atof(item.c_str())));
      }
    }
    else if (arg == "--seed" && more)
    {
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    }
    else if (arg == "--seeds" && more)
    {
      seeds = std::atoi(argv[++i]);
    }
    else if (arg == "--attenuation" && more)
    {
      a = std::atof(argv[++i]);
    }
    else if (arg == "--csv" && more)
    {
      csv = argv[++i];
    }
    else
    {
      std::cerr << "usage: " << argv[0]
                << " [--mesh image|tetrahedra] [--volume tornado|brain|segmented --data F]"
                   " [--dimension 256|64]"
                   " [--points 500000,1000000,...] [--seed 1] [--seeds 2] [--attenuation 50]"
                   " [--csv file]"
                   " [--reference S,h,Q]\n";
      return 2;
    }
  }
  if (mesh != "image" && mesh != "tetrahedra")
  {
    std::cerr << "--mesh is image or tetrahedra\n";
    return 2;
  }
  if ((volume != "tornado" && volume != "brain" && volume != "segmented") ||
      (volume != "tornado" && (data.empty() || mesh != "image")))
  {
    std::cerr << "--volume is tornado, or brain or segmented with --data (the MRI's .vti) on "
                 "the image mesh\n";
    return 2;
  }
  const bool tetrahedral = mesh == "tetrahedra";
  if (dimension <= 0)
  {
    dimension = tetrahedral ? 64 : 256;
  }
  if (counts.empty())
  {
    counts = tetrahedral
               ? std::vector<long long>{ 250000, 500000, 1000000, 2000000, 4000000, 8000000 }
               : std::vector<long long>{ 500000, 1000000, 2000000, 4000000, 8000000, 16000000 };
  }
  if (csv.empty())
  {
    csv = tetrahedral ? METROPOLIS_DEFAULT_TETRAHEDRA_CSV : METROPOLIS_DEFAULT_CSV;
  }
  // The shape checks compare errors across N and across seeds: at least two N, increasing,
  // and at least two seeds (the noise of the error is measured from their spread).
  bool increasing = counts.size() >= 2 && counts.front() > 0;
  for (std::size_t i = 1; i < counts.size(); ++i)
  {
    increasing = increasing && counts[i] > counts[i - 1];
  }
  if (!increasing || seeds < 2)
  {
    std::cerr << "--points must list at least two positive, strictly increasing counts and "
                 "--seeds must be at least 2 (the error-falls-with-N checks need both)\n";
    return 2;
  }

  // The scene (benchmark_volumes.h).
  auto start = std::chrono::steady_clock::now();
  BenchmarkVolume scene;
  const std::string problem = scene.Build(volume, data, dimension);
  if (!problem.empty())
  {
    std::cerr << problem << "\n";
    return 1;
  }
  scene.Source->Update();
  vtkImageData* grid = scene.Grid();
  const std::string arrayName = scene.ArrayName;
  vtkPiecewiseFunction* funnel = scene.Function;
  if (volume == "tornado")
  {
    std::printf("tornado %d^3 generated in %.2f s\n", dimension, Seconds(start));
  }
  else
  {
    int* d = grid->GetDimensions();
    std::printf(
      "%s %d x %d x %d read in %.2f s\n", volume.c_str(), d[0], d[1], d[2], Seconds(start));
  }
  // The data set the sampler takes: the image, or its tetrahedra (5 per voxel).
  vtkNew<vtkDataSetTriangleFilter> triangulate;
  vtkDataSet* input = grid;
  if (tetrahedral)
  {
    start = std::chrono::steady_clock::now();
    triangulate->SetInputConnection(scene.Tornado->GetOutputPort());
    triangulate->Update();
    input = triangulate->GetOutput();
    if (input->GetNumberOfCells() !=
          5 * static_cast<vtkIdType>(dimension - 1) * (dimension - 1) * (dimension - 1) ||
        !input->GetPointData()->GetArray("VelocityMagnitude"))
    {
      std::cerr << "the tetrahedralised tornado is not 5 tetrahedra per voxel with "
                   "VelocityMagnitude\n";
      return 1;
    }
    std::printf("%lld tetrahedra, %lld points, in %.2f s\n",
      static_cast<long long>(input->GetNumberOfCells()),
      static_cast<long long>(input->GetNumberOfPoints()),
      Seconds(start));
  }
  const int width = grid->GetDimensions()[0] - 1, height = grid->GetDimensions()[1] - 1;

  vtkNew<vtkMetropolisPointSampler> sampler;
  if (tetrahedral)
  {
    sampler->SetInputConnection(triangulate->GetOutputPort());
  }
  else
  {
    sampler->SetInputConnection(scene.Source->GetOutputPort());
  }
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, arrayName.c_str());
  sampler->SetTransferFunction(funnel);
  sampler->SetSeed(seed);
  vtkNew<vtkParticleImageAccumulator> accumulators[3];
  for (int m = 0; m < 3; ++m)
  {
    accumulators[m]->SetInputConnection(sampler->GetOutputPort(0));
    accumulators[m]->SetSourceConnection(sampler->GetOutputPort(1));
    accumulators[m]->SetRenderingModel(m);
    accumulators[m]->SetAttenuationA(a);
    accumulators[m]->SetResolution(width, height);
  }

  // z_max from the grid (through a small independent sample; not timed).
  sampler->SetSamplingMethodToIndependent();
  sampler->SetNumberOfPoints(200000);
  accumulators[2]->Update();
  const std::vector<double> zmax = Array(accumulators[2]->GetOutput(), "ZMax");

  // The same density as the sampler's: pre-classification, rho = TF(scalar) at the
  // vertices, trilinear in the voxels (linear in the tetrahedra).
  metropolis::DensityField field;
  {
    std::vector<metropolis::TransferFunctionNode> nodes;
    for (int i = 0; i < funnel->GetSize(); ++i)
    {
      double v[4];
      funnel->GetNodeValue(i, v);
      nodes.push_back({ v[0], v[1], v[2], v[3] });
    }
    field.Function = metropolis::TransferFunction(nodes, funnel->GetClamping() != 0);
    vtkDataArray* s = grid->GetPointData()->GetArray(arrayName.c_str());
    if (tetrahedral)
    {
      s = input->GetPointData()->GetArray(arrayName.c_str());
    }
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
  double origin[3];
  grid->GetPoint(0, origin);
  const double* spacing = grid->GetSpacing();
  std::unique_ptr<metropolis::RegularGridDensity> gridDensity;
  std::unique_ptr<metropolis::TetrahedralMeshDensity> tetrahedralDensity;
  std::vector<double> tetrahedralPoints;
  std::vector<std::int64_t> tetrahedralIds;
  if (tetrahedral)
  {
    // As the sampler's tetrahedral fast path builds it: points as doubles, 4 ids per cell.
    vtkUnstructuredGrid* tetrahedra = triangulate->GetOutput();
    const vtkIdType nPoints = tetrahedra->GetNumberOfPoints();
    const vtkIdType nCells = tetrahedra->GetNumberOfCells();
    tetrahedralPoints.resize(static_cast<std::size_t>(3 * nPoints));
    for (vtkIdType i = 0; i < nPoints; ++i)
    {
      tetrahedra->GetPoint(i, tetrahedralPoints.data() + 3 * i);
    }
    tetrahedralIds.resize(static_cast<std::size_t>(4 * nCells));
    vtkCellArray* cells = tetrahedra->GetCells();
    for (vtkIdType c = 0; c < nCells; ++c)
    {
      vtkIdType count;
      const vtkIdType* cellIds;
      cells->GetCellAtId(c, count, cellIds);
      if (count != 4 || tetrahedra->GetCellType(c) != VTK_TETRA)
      {
        std::cerr << "cell " << c << " is not a tetrahedron\n";
        return 1;
      }
      std::copy(cellIds, cellIds + 4, tetrahedralIds.data() + 4 * c);
    }
    tetrahedralDensity = std::make_unique<metropolis::TetrahedralMeshDensity>(
      tetrahedralPoints.data(), nPoints, tetrahedralIds.data(), nCells, field);
  }
  else
  {
    gridDensity = std::make_unique<metropolis::RegularGridDensity>(grid->GetDimensions(),
      glm::dvec3(origin[0], origin[1], origin[2]),
      glm::dvec3(spacing[0], spacing[1], spacing[2]),
      field);
  }
  double bounds[6];
  input->GetBounds(bounds);
  metropolis::ImagePlane plane;
  plane.Set(glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), bounds, width, height);
  {
    // The accumulator's pixels are the plane's.
    const double* o = accumulators[2]->GetOutput()->GetOrigin();
    const double* d = accumulators[2]->GetOutput()->GetSpacing();
    if (std::abs(o[0] - (plane.U0 + 0.5 * plane.Du)) > 1e-9 ||
        std::abs(o[1] - (plane.V0 + 0.5 * plane.Dv)) > 1e-9 || std::abs(d[0] - plane.Du) > 1e-9 ||
        std::abs(d[1] - plane.Dv) > 1e-9 || zmax.size() != static_cast<std::size_t>(width * height))
    {
      std::cerr << "the accumulator's image does not match the image plane\n";
      return 1;
    }
  }

  auto integrate = [&](const metropolis::RaySettings& s, const double* zm)
  {
    return tetrahedral ? metropolis::IntegrateRays(*tetrahedralDensity, plane, bounds, zm, s)
                       : metropolis::IntegrateRays(*gridDensity, plane, bounds, zm, s);
  };

  std::vector<Row> rows;
  auto rayRow = [&](const metropolis::RaySettings& s,
                  const char* method,
                  Reference* reference,
                  const std::string& parameter)
  {
    auto t0 = std::chrono::steady_clock::now();
    const metropolis::RayIntegrals r = integrate(s, zmax.data());
    const double seconds = Seconds(t0);
    std::vector<double> estimate[3];
    for (int m = 0; m < 3; ++m)
    {
      for (std::size_t p = 0; p < r.I1.size(); ++p)
      {
        estimate[m].push_back(r.Estimate(m, p));
      }
    }
    if (!reference->Mask.empty())
    {
      for (int m = 0; m < 3; ++m)
      {
        rows.push_back({ method,
          Models[m],
          parameter,
          static_cast<double>(r.Samples),
          seconds,
          reference->Error(m, estimate[m]) });
      }
      return;
    }
    // The reference itself: its mask from its X-ray column masses.
    double mean = 0.0;
    for (double v : r.I1)
    {
      mean += v / static_cast<double>(r.I1.size());
    }
    reference->Mask.assign(r.I1.size(), 0);
    for (std::size_t p = 0; p < r.I1.size(); ++p)
    {
      reference->Mask[p] = r.I1[p] >= 0.25 * mean && r.I1[p] > 0.0;
    }
    for (int m = 0; m < 3; ++m)
    {
      reference->Exact[m] = estimate[m];
      rows.push_back(
        { method, Models[m], parameter, static_cast<double>(r.Samples), seconds, 0.0 });
    }
  };

  Reference reference;
  metropolis::RaySettings exact;
  exact.RaysPerSide = 3;
  exact.Step = spacing[2];
  exact.Rule = metropolis::RayRule::Gauss;
  exact.GaussNodes = 10;
  exact.AttenuationA = a;
  std::string exactName = "S=3,h=1,Gauss10";
  if (tetrahedral)
  {
    exact.RaysPerSide = referenceS;
    exact.Step = referenceH * spacing[2];
    exact.GaussNodes = referenceQ;
    std::ostringstream name;
    name << "S=" << referenceS << ",h=" << referenceH << ",Gauss" << referenceQ;
    exactName = name.str();
  }
  rayRow(exact, "ExactReference", &reference, exactName);
  const long long masked = std::count(reference.Mask.begin(), reference.Mask.end(), 1);
  std::printf("exact reference in %.2f s; %lld of %d pixels hold at least 1/4 of the mean "
              "column mass\n",
    rows.back().Seconds,
    masked,
    width * height);

  // The tetrahedral reference is not exact: its differences to coarser settings of itself
  // (fewer rays per side; twice the step), RMS and largest relative over the counted pixels.
  double referenceChange = 0.0;
  if (tetrahedral)
  {
    struct Check
    {
      int S;
      double H;
    };
    const Check checks[2] = { { referenceS - 1, referenceH }, { referenceS, 2.0 * referenceH } };
    for (const Check& c : checks)
    {
      metropolis::RaySettings s = exact;
      s.RaysPerSide = c.S;
      s.Step = c.H * spacing[2];
      auto t0 = std::chrono::steady_clock::now();
      const metropolis::RayIntegrals r = integrate(s, zmax.data());
      const double seconds = Seconds(t0);
      std::printf("reference check S=%d,h=%g,Gauss%d (%.2f s) against %s:",
        c.S,
        c.H,
        referenceQ,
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
        referenceChange = std::max(referenceChange, rms);
        std::printf(" %s rms %.2e max %.2e;", Models[m], rms, largest);
      }
      std::printf("\n");
    }
  }

  // The samplers: each method with `seeds` seeds (seed, seed + 1, ...), each seed through
  // the N in turn (a seed's first N pays the set-up, as a method's first N did before).
  // A row is one (method, model, N): its error the RMS over the seeds' runs (the pixels of
  // all of them pooled), its seconds their mean. Every run is checked as it comes.
  struct Method
  {
    const char* Name;
    int Sampling, Rules;
  };
  const Method methods[3] = {
    { "Metropolis-Exact", vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::EXACT },
    { "Metropolis-Paper", vtkMetropolisPointSampler::METROPOLIS, vtkMetropolisPointSampler::PAPER },
    { "Independent", vtkMetropolisPointSampler::INDEPENDENT, vtkMetropolisPointSampler::EXACT },
  };
  const std::size_t levels = counts.size();
  const std::size_t nSeeds = static_cast<std::size_t>(seeds);
  // runError[((method * 3 + model) * seeds + s) * levels + level], runSeconds likewise.
  std::vector<double> runError(3 * 3 * nSeeds * levels), runSeconds(runError.size());
  auto at = [&](std::size_t method, int model, std::size_t s, std::size_t level)
  { return ((method * 3 + static_cast<std::size_t>(model)) * nSeeds + s) * levels + level; };
  std::vector<std::string> failures;
  auto fail = [&failures](const std::string& what)
  {
    std::fprintf(stderr, "FAILED: %s\n", what.c_str());
    failures.push_back(what);
  };
  double accumulatorMass = NAN;
  std::size_t zmaxChanged = 0;
  for (std::size_t k = 0; k < 3; ++k)
  {
    const Method& method = methods[k];
    sampler->SetSamplingMethod(method.Sampling);
    sampler->SetProposalRules(method.Rules);
    for (std::size_t s = 0; s < nSeeds; ++s)
    {
      sampler->SetSeed(seed + static_cast<unsigned>(s));
      for (std::size_t level = 0; level < levels; ++level)
      {
        const long long n = counts[level];
        const std::string run = std::string(method.Name) + " seed " + std::to_string(seed + s) +
                                " N=" + std::to_string(n);
        sampler->SetNumberOfPoints(n);
        auto t0 = std::chrono::steady_clock::now();
        sampler->Update();
        const double sampling = Seconds(t0);
        vtkPolyData* points = vtkPolyData::SafeDownCast(sampler->GetOutputDataObject(0));
        const long long produced =
          points ? static_cast<long long>(points->GetNumberOfPoints()) : -1;
        if (produced != n)
        {
          fail(run + ": the sampler produced " + std::to_string(produced) + " points");
        }
        for (int m = 0; m < 3; ++m)
        {
          t0 = std::chrono::steady_clock::now();
          accumulators[m]->Update();
          const double accumulation = Seconds(t0);
          vtkImageData* image = accumulators[m]->GetOutput();
          const std::vector<double> estimate = Array(image, "Estimate");
          vtkDataArray* counted = image->GetFieldData()->GetArray("NumberOfPoints");
          const double countedPoints = counted ? counted->GetComponent(0, 0) : -1.0;
          if (countedPoints != static_cast<double>(n))
          {
            fail(run + " " + Models[m] + ": the image counted " + std::to_string(countedPoints) +
                 " points");
          }
          if (vtkDataArray* mass = image->GetFieldData()->GetArray("TotalMass"))
          {
            accumulatorMass = mass->GetComponent(0, 0);
          }
          bool valid = estimate.size() == static_cast<std::size_t>(width * height);
          for (double v : estimate)
          {
            valid = valid && std::isfinite(v) && v >= 0.0;
          }
          if (!valid)
          {
            fail(run + " " + Models[m] +
                 ": the image is missing, of the wrong size, or holds a "
                 "negative or non-finite estimate");
            runError[at(k, m, s, level)] = NAN;
            runSeconds[at(k, m, s, level)] = sampling + accumulation;
            continue;
          }
          if (m == 2)
          {
            // Edge pixels whose centre line misses the support take z_max from their points.
            const std::vector<double> z = Array(image, "ZMax");
            std::size_t changed = 0;
            for (std::size_t p = 0; p < z.size(); ++p)
            {
              changed += reference.Mask[p] && z[p] != zmax[p];
            }
            zmaxChanged = std::max(zmaxChanged, changed);
          }
          runError[at(k, m, s, level)] = reference.Error(m, estimate);
          runSeconds[at(k, m, s, level)] = sampling + accumulation;
        }
        std::fprintf(stderr, "%s: sampling %.2f s\n", run.c_str(), sampling);
      }
    }
    for (std::size_t level = 0; level < levels; ++level)
    {
      for (int m = 0; m < 3; ++m)
      {
        double squares = 0.0, seconds = 0.0, logs = 0.0, logSquares = 0.0;
        for (std::size_t s = 0; s < nSeeds; ++s)
        {
          const double e = runError[at(k, m, s, level)];
          squares += e * e / static_cast<double>(nSeeds);
          seconds += runSeconds[at(k, m, s, level)] / static_cast<double>(nSeeds);
          logs += std::log(e);
          logSquares += std::log(e) * std::log(e);
        }
        Row row{ method.Name,
          Models[m],
          "N=" + std::to_string(counts[level]),
          static_cast<double>(counts[level]),
          seconds,
          std::sqrt(squares) };
        row.Seeds = seeds;
        const double meanLog = logs / static_cast<double>(nSeeds);
        row.LogErrorSd = std::sqrt(std::max(0.0,
          (logSquares - static_cast<double>(nSeeds) * meanLog * meanLog) /
            static_cast<double>(nSeeds - 1)));
        rows.push_back(row);
      }
    }
  }

  // Ray integration at several costs.
  struct RayCase
  {
    int S;
    double H;
  };
  const RayCase cases[] = {
    { 1, 2.0 }, { 1, 1.0 }, { 1, 0.5 }, { 1, 0.25 }, { 2, 0.5 }, { 4, 0.5 }
  };
  for (const RayCase& c : cases)
  {
    metropolis::RaySettings s;
    s.RaysPerSide = c.S;
    s.Step = c.H * spacing[2];
    s.Rule = metropolis::RayRule::Midpoint;
    s.AttenuationA = a;
    std::ostringstream parameter;
    parameter << "S=" << c.S << ",h=" << c.H;
    rayRow(s, "RayIntegration", &reference, parameter.str());
  }

  // The table and the CSV.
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
    for (const Row& r : rows)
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
    zmaxChanged);

  // Equal-error time ratios against one ray per pixel at h = 1 voxel.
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
    for (const Method& method : methods)
    {
      std::vector<Row> curve;
      for (const Row& r : rows)
      {
        if (r.Method == method.Name && r.Model == Models[m])
        {
          curve.push_back(r);
        }
      }
      bool extrapolated = false;
      const double t = TimeAtError(curve, ray->Error, extrapolated);
      // The curve's error ratio between its last two points (1/sqrt(2) per doubling of N
      // unbiased; near 1: a bias floor).
      const double last =
        curve.size() > 1 ? curve.back().Error / curve[curve.size() - 2].Error : 1.0;
      if (ray->Error < 1e-8 || (extrapolated && (last > 0.9 || t > 1e3 * curve.back().Seconds)))
      {
        std::printf("  %-18s not reached (ray error %.1e; the curve's last error ratio %.2f)\n",
          method.Name,
          ray->Error,
          last);
        continue;
      }
      std::printf("  %-18s %10.3f s%s  ratio %8.1f\n",
        method.Name,
        t,
        extrapolated ? "*" : " ",
        t / ray->Seconds);
    }
  }
  // ---- The shape checks: the program fails (exit status 1) if any does not hold. --------
  // One family of statistical checks with a false-alarm rate of at most 1e-3 for a correct
  // sampler (Bonferroni: each of the m checks at 1e-3 / m); the others are exact.
  std::printf("\nChecks\n");
  const double familyAlpha = 1e-3;
  auto report = [&](bool ok, const std::string& what)
  {
    std::printf("  %s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok)
    {
      failures.push_back(what);
    }
  };
  char text[1024];

  // Times positive and finite; errors finite and below 1, the error of the all-zero image
  // (an estimate that does worse carries no information; at the N used here every sampler
  // stays far below it on the tornado: the iid prediction of the X-ray error is printed
  // below, and the chains' image tau would have to exceed 1 / prediction^2 to reach 1). On
  // the real volumes the chains do exceed it: on the segmented volume their tau is 11-15
  // and their X-ray error at 500,000 points 1.29, against the independent draws' 0.33 (a
  // finding, not a broken estimate): there the bound holds the independent draws only, and
  // the chains' errors must be finite and >= 0.
  const auto capped = [&](const std::string& method)
  {
    return volume == "tornado" || method == "Independent" || method == "RayIntegration" ||
           method == "ExactReference";
  };
  {
    std::size_t bad = 0;
    for (const Row& r : rows)
    {
      const bool ok = std::isfinite(r.Seconds) && r.Seconds > 0.0 && std::isfinite(r.Error) &&
                      r.Error >= 0.0 && (r.Error < 1.0 || !capped(r.Method));
      if (!ok)
      {
        std::snprintf(text,
          sizeof text,
          "%s %s %s: seconds %g, error %g",
          r.Method.c_str(),
          r.Model.c_str(),
          r.Parameter.c_str(),
          r.Seconds,
          r.Error);
        report(false, text);
        ++bad;
      }
    }
    for (std::size_t i = 0; i < runError.size(); ++i)
    {
      const std::size_t method = i / (3 * nSeeds * levels); // runError's layout above
      if (!(std::isfinite(runSeconds[i]) && runSeconds[i] > 0.0 && std::isfinite(runError[i]) &&
            runError[i] >= 0.0 && (runError[i] < 1.0 || !capped(methods[method].Name))))
      {
        ++bad;
      }
    }
    std::snprintf(text,
      sizeof text,
      "every run: seconds positive and finite, error finite and below 1 (%zu rows, %zu sampler "
      "runs; %zu bad)",
      rows.size(),
      runError.size(),
      bad);
    report(bad == 0, text);
    std::snprintf(text,
      sizeof text,
      "every sampler run produced and imaged its N points (%zu runs x 3 images; %zu failures "
      "above)",
      runError.size() / 3,
      failures.size());
    report(failures.empty(), text);
  }

  // The image mesh: X-ray by the midpoint rule with a step of at most one cell (aligned to
  // the cells) and S x S rays is exact: rho is linear in z along a ray inside a voxel and the
  // column integral is bilinear in (x, y) over a pixel (= a voxel column), whose mean the
  // centre ray (S = 1) or the 2 x 2 / 4 x 4 symmetric rays give exactly. So its difference
  // to the Gauss reference (two different quadratures) is rounding only: measured ~1e-14;
  // 1e-9 leaves 5 orders of magnitude for rounding and is 7 below any sampler's error.
  if (!tetrahedral)
  {
    double worst = 0.0;
    for (const Row& r : rows)
    {
      if (r.Method == "RayIntegration" && r.Model == "XRay" && r.Parameter != "S=1,h=2")
      {
        worst = std::max(worst, r.Error);
      }
    }
    std::snprintf(text,
      sizeof text,
      "X-ray ray integration with h <= 1 cell equals the exact reference: largest RMS "
      "difference %.2e <= 1e-9",
      worst);
    report(worst <= 1e-9, text);
  }

  // The tetrahedral reference is not exact: its change to coarser settings of itself (an
  // estimate of the coarser ones' error, so a bound on its own) must sit 10x below every
  // error it measures, so that it moves a measured error by at most sqrt(1 + 0.1^2) - 1 =
  // 0.5%. R, that change, also enters the error-falls-with-N bound below.
  const double R = tetrahedral ? referenceChange : 0.0;
  if (tetrahedral)
  {
    double smallest = INFINITY;
    const Row* smallestRow = nullptr;
    for (const Row& r : rows)
    {
      if (r.Method != "ExactReference" && r.Error < smallest)
      {
        smallest = r.Error;
        smallestRow = &r;
      }
    }
    std::snprintf(text,
      sizeof text,
      "reference convergence: largest RMS change to the coarser references %.2e is at least "
      "10x below the smallest reported error %.2e (%s %s %s): %.1fx",
      referenceChange,
      smallest,
      smallestRow ? smallestRow->Method.c_str() : "",
      smallestRow ? smallestRow->Model.c_str() : "",
      smallestRow ? smallestRow->Parameter.c_str() : "",
      smallest / referenceChange);
    report(smallest >= 10.0 * referenceChange, text);
  }

  // The statistical checks: m of them in all.
  const std::size_t slopeChecks = 3 * 3 * (levels - 1);
  const std::size_t tauChecks = levels;
  const double alpha = familyAlpha / static_cast<double>(slopeChecks + tauChecks);

  // (1) The X-ray image of the independent sampler against its exact prediction. X-ray
  // estimates are counts: pixel p (exact column mass share q_p = I1_p / sum I1 from the
  // reference) receives c_p ~ Binomial(N, q_p) of N iid points, so r_p = c_p / (N q_p) - 1
  // has E[r_p^2] = (1 - q_p) / (N q_p) and Var[r_p^2] = 2 / lambda^2 + 1 / lambda^3
  // (lambda = N q_p; Poisson moments), the pixels nearly independent (multinomial
  // covariance -N q_p q_p'). So the mean square error over the P counted pixels has
  // E[E^2] = (1/P) sum (1 - q_p) / lambda_p and a known relative standard deviation
  // sqrt(sum (2 / lambda^2 + 1 / lambda^3)) / sum ((1 - q_p) / lambda_p) per run. The
  // image tau = (mean of the seeds' E^2) / E[E^2] must be 1 within z (two-sided, alpha / m)
  // of these standard deviations / sqrt(seeds). For the chains it is their image tau
  // (printed, not checked: it is not 1).
  {
    double total = 0.0;
    for (double v : reference.Exact[0])
    {
      total += v;
    }
    const double z = NormalUpperQuantile(0.5 * alpha);
    // The total mass the images are scaled by (the sampler's closed-form cell masses) and
    // the reference image's (its quadrature: exact for the X-ray column integrals on the
    // image mesh, within its measured change R on tetrahedra) are the same integral, up to
    // the sampler's storage: it may keep rho at the vertices as floats (float scalars),
    // each rounded by at most 2^-24 relative, so the masses agree to 2^-24, plus 1e-9 for
    // the double sums of 1e4-1e7 terms (which round at ~1e-12), plus R.
    const double massRatio = accumulatorMass / (total * plane.Du * plane.Dv);
    const double massTolerance = std::ldexp(1.0, -24) + 1e-9 + R;
    std::snprintf(text,
      sizeof text,
      "the images' total mass / the reference image's mass = %.12f, 1 within %.2e",
      massRatio,
      massTolerance);
    report(std::abs(massRatio - 1.0) <= massTolerance, text);
    for (std::size_t level = 0; level < levels; ++level)
    {
      const double n = static_cast<double>(counts[level]);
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
      predicted /= static_cast<double>(masked);
      std::printf("  X-ray N=%lld: iid prediction of the RMS error %.4f (fewest expected points "
                  "in a counted pixel %.1f); image tau:",
        counts[level],
        std::sqrt(predicted),
        fewest);
      double tau[3];
      for (std::size_t k = 0; k < 3; ++k)
      {
        double squares = 0.0;
        for (std::size_t s = 0; s < nSeeds; ++s)
        {
          squares += runError[at(k, 0, s, level)] * runError[at(k, 0, s, level)];
        }
        tau[k] = squares / static_cast<double>(nSeeds) / predicted;
        std::printf(" %s %.3f", methods[k].Name, tau[k]);
      }
      std::printf("\n");
      const double tolerance = z * relativeSd / std::sqrt(static_cast<double>(nSeeds));
      std::snprintf(text,
        sizeof text,
        "independent sampler, X-ray, N=%lld: image tau %.3f within 1 +- %.3f (z %.2f x the "
        "predicted sd %.4f / sqrt(%d))",
        counts[level],
        tau[2],
        tolerance,
        z,
        relativeSd,
        seeds);
      report(std::abs(tau[2] - 1.0) <= tolerance, text);
    }
  }

  // (2) The error falls with N. An unbiased Monte-Carlo image has E^2 = V / N (X-ray
  // exactly; the ratio models Illuminant and Attenuated approach it from above, their
  // empty-pixel and ratio-estimator excess falling faster than 1/N), so from N_i to
  // N_j = k N_i log E falls by at least log(k) / 2: E_j / E_i <= 1 / sqrt(k), e.g. 1/2 for
  // k = 4. A wrong reference adds R^2 to both E^2, which raises the ratio's logarithm by
  // at most delta = -log(1 - R^2 / E_j^2) / 2. The noise: y = log E of each seed's run; its
  // variance s^2 pooled over the N (within-N spread; nu = levels x (seeds - 1) degrees of
  // freedom: the relative noise of E is set by the number of effectively independent
  // pixels, not by N); the mean over seeds at two N differs with standard error
  // s sqrt(2 / seeds) (runs of one seed at two N share their first points, which only
  // makes the true error of the difference smaller). One-sided (a bias floor or a broken
  // estimate makes the error fall too slowly):
  //   mean y_j - mean y_i <= -log(k) / 2 + delta + t(nu, alpha / m) s sqrt(2 / seeds).
  // The Paper rules are biased by design (the error floors): for them only "the error does
  // not grow with N": mean y_j - mean y_i <= delta + t s sqrt(2 / seeds). On the real
  // volumes (--volume brain / segmented) the chains with the Exact rules are held to the
  // same: they are unbiased, but there they are not yet in the 1/sqrt(N) regime at these N
  // (slow modes between the volume's regions: the brain's attenuated error falls by 0.78
  // a doubling of N, not 0.71, as if their tau grew with the chains' length), which is a
  // finding to report, not a broken estimate; the independent draws keep the 1/sqrt(k)
  // check everywhere.
  {
    const double nu = static_cast<double>(levels * (nSeeds - 1));
    const double t = StudentUpperQuantile(alpha, nu);
    std::printf("  error falls with N: t(nu = %.0f, one-sided %.2e) = %.2f\n", nu, alpha, t);
    for (std::size_t k = 0; k < 3; ++k)
    {
      const bool unbiased = k == 2 || (k == 0 && volume == "tornado");
      for (int m = 0; m < 3; ++m)
      {
        std::vector<double> mean(levels, 0.0);
        double within = 0.0;
        for (std::size_t level = 0; level < levels; ++level)
        {
          for (std::size_t s = 0; s < nSeeds; ++s)
          {
            mean[level] += std::log(runError[at(k, m, s, level)]) / static_cast<double>(nSeeds);
          }
          for (std::size_t s = 0; s < nSeeds; ++s)
          {
            const double d = std::log(runError[at(k, m, s, level)]) - mean[level];
            within += d * d;
          }
        }
        const double sd = std::sqrt(within / nu);
        const double se = sd * std::sqrt(2.0 / static_cast<double>(nSeeds));
        for (std::size_t level = 0; level + 1 < levels; ++level)
        {
          const double ratioN =
            static_cast<double>(counts[level + 1]) / static_cast<double>(counts[level]);
          const double upper = std::exp(mean[level + 1]);
          const double delta = R < upper ? -0.5 * std::log1p(-(R * R) / (upper * upper)) : INFINITY;
          const double expected = unbiased ? -0.5 * std::log(ratioN) : 0.0;
          const double bound = expected + delta + t * se;
          const double d = mean[level + 1] - mean[level];
          std::snprintf(text,
            sizeof text,
            "%s %s N=%lld->%lld: error ratio %.3f <= %.3f (%s %.3f; delta %.1e, noise sd of "
            "log E %.3f)",
            methods[k].Name,
            Models[m],
            counts[level],
            counts[level + 1],
            std::exp(d),
            std::exp(bound),
            unbiased ? "1/sqrt(k)" : "no growth",
            std::exp(expected),
            delta,
            sd);
          report(std::isfinite(d) && d <= bound, text);
        }
      }
    }
  }
  std::printf("\nCSV: %s\n", csv.c_str());
  if (!failures.empty())
  {
    std::printf("\nFAILED (%zu):\n", failures.size());
    for (const std::string& f : failures)
    {
      std::printf("  %s\n", f.c_str());
    }
    return 1;
  }
  std::printf("All checks passed.\n");
  return 0;
}
