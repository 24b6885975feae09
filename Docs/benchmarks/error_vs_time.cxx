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
//   MetropolisErrorVsTime [--mesh image|tetrahedra] [--dimension 256 (image), 64 (tetrahedra)]
//                         [--points 500000,1000000,... (image), 250000,...,8000000 (tetrahedra)]
//                         [--seed 1] [--attenuation 50]
//                         [--csv Docs/benchmarks/error_vs_time.csv (image),
//                                Docs/benchmarks/error_vs_time_tetrahedra.csv (tetrahedra)]
//                         [--reference S,h,Q (tetrahedra; default 8,0.025,2)]
#include "DensityField.h"
#include "ImagePlane.h"
#include "RayIntegration.h"
#include "RegularGridDensity.h"
#include "TetrahedralMeshDensity.h"
#include "TransferFunction.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"
#include "vtkTornadoSource.h"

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

} // namespace

int main(int argc, char* argv[])
{
  int dimension = 0;
  std::vector<long long> counts;
  unsigned seed = 1;
  double a = 50.0;
  std::string csv;
  std::string mesh = "image";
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
                << " [--mesh image|tetrahedra] [--dimension 256|64]"
                   " [--points 500000,1000000,...] [--seed 1] [--attenuation 50] [--csv file]"
                   " [--reference S,h,Q]\n";
      return 2;
    }
  }
  if (mesh != "image" && mesh != "tetrahedra")
  {
    std::cerr << "--mesh is image or tetrahedra\n";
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

  // The scene.
  auto start = std::chrono::steady_clock::now();
  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);
  tornado->Update();
  vtkImageData* grid = tornado->GetOutput();
  std::printf("tornado %d^3 generated in %.2f s\n", dimension, Seconds(start));
  // The data set the sampler takes: the image, or its tetrahedra (5 per voxel).
  vtkNew<vtkDataSetTriangleFilter> triangulate;
  vtkDataSet* input = grid;
  if (tetrahedral)
  {
    start = std::chrono::steady_clock::now();
    triangulate->SetInputConnection(tornado->GetOutputPort());
    triangulate->Update();
    input = triangulate->GetOutput();
    if (input->GetNumberOfCells() != 5 * static_cast<vtkIdType>(dimension - 1) * (dimension - 1) *
          (dimension - 1) ||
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
  vtkNew<vtkPiecewiseFunction> funnel;
  funnel->AddPoint(0.0, 0.0);
  funnel->AddPoint(0.2, 0.0);
  funnel->AddPoint(0.32, 1.0);
  const int width = dimension - 1, height = dimension - 1;

  vtkNew<vtkMetropolisPointSampler> sampler;
  if (tetrahedral)
  {
    sampler->SetInputConnection(triangulate->GetOutputPort());
  }
  else
  {
    sampler->SetInputConnection(tornado->GetOutputPort());
  }
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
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
    vtkDataArray* s = input->GetPointData()->GetArray("VelocityMagnitude");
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
            largest = std::max(largest,
              std::abs(estimate.back() - reference.Exact[m][p]) / reference.Exact[m][p]);
          }
        }
        const double rms = reference.Error(m, estimate);
        referenceChange = std::max(referenceChange, rms);
        std::printf(" %s rms %.2e max %.2e;", Models[m], rms, largest);
      }
      std::printf("\n");
    }
  }

  // The samplers.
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
  std::size_t zmaxChanged = 0;
  for (const Method& method : methods)
  {
    sampler->SetSamplingMethod(method.Sampling);
    sampler->SetProposalRules(method.Rules);
    for (long long n : counts)
    {
      sampler->SetNumberOfPoints(n);
      auto t0 = std::chrono::steady_clock::now();
      sampler->Update();
      const double sampling = Seconds(t0);
      for (int m = 0; m < 3; ++m)
      {
        t0 = std::chrono::steady_clock::now();
        accumulators[m]->Update();
        const double accumulation = Seconds(t0);
        vtkImageData* image = accumulators[m]->GetOutput();
        const std::vector<double> estimate = Array(image, "Estimate");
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
        rows.push_back({ method.Name,
          Models[m],
          "N=" + std::to_string(n),
          static_cast<double>(n),
          sampling + accumulation,
          reference.Error(m, estimate) });
      }
      std::fprintf(stderr, "%s N=%lld: sampling %.2f s\n", method.Name, n, sampling);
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
  out << "method,model,parameter,points_or_samples,seconds,rms_relative_error\n";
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
        "%s,%s,\"%s\",%.0f,%.6g,%.6g\n",
        r.Method.c_str(),
        r.Model.c_str(),
        r.Parameter.c_str(),
        r.Count,
        r.Seconds,
        r.Error);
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
  if (tetrahedral)
  {
    // The reference's own change must sit well below every error it measures.
    double smallest = INFINITY;
    const Row* at = nullptr;
    for (const Row& r : rows)
    {
      if (r.Method != "ExactReference" && r.Error < smallest)
      {
        smallest = r.Error;
        at = &r;
      }
    }
    std::printf("\nReference convergence: largest RMS change to the coarser references %.2e; "
                "smallest reported error %.2e (%s %s %s): %.1fx below%s\n",
      referenceChange,
      smallest,
      at ? at->Method.c_str() : "",
      at ? at->Model.c_str() : "",
      at ? at->Parameter.c_str() : "",
      smallest / referenceChange,
      smallest >= 10.0 * referenceChange ? "" : "  (WARNING: less than 10x)");
  }
  std::printf("\nCSV: %s\n", csv.c_str());
  return 0;
}
