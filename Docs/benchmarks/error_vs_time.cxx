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
// steps and Gauss nodes (S = 6 rays per side, h = 0.05 cell, Q = 2), and its convergence
// is printed (the differences to S = 5 and to h = 0.1 over the counted pixels) against the
// smallest error the run reports. Default CSV: error_vs_time_tetrahedra.csv.
//
//   MetropolisErrorVsTime [--mesh image|tetrahedra] [--dimension 256 (image), 64 (tetrahedra)]
//                         [--points 500000,1000000,... (image), 250000,...,8000000 (tetrahedra)]
//                         [--seed 1] [--attenuation 50]
//                         [--csv Docs/benchmarks/error_vs_time.csv (image),
//                                Docs/benchmarks/error_vs_time_tetrahedra.csv (tetrahedra)]
//                         [--reference S,h,Q (tetrahedra; default 6,0.05,2)]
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
  int dimension = 256;
  std::vector<long long> counts = { 500000, 1000000, 2000000, 4000000, 8000000, 16000000 };
  unsigned seed = 1;
  double a = 50.0;
  std::string csv = METROPOLIS_DEFAULT_CSV;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    const bool more = i + 1 < argc;
    if (arg == "--dimension" && more)
    {
      dimension = std::atoi(argv[++i]);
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
                << " [--dimension 256] [--points 500000,1000000,...] [--seed 1]"
                   " [--attenuation 50] [--csv file]\n";
      return 2;
    }
  }

  // The scene.
  auto start = std::chrono::steady_clock::now();
  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);
  tornado->Update();
  vtkImageData* grid = tornado->GetOutput();
  std::printf("tornado %d^3 generated in %.2f s\n", dimension, Seconds(start));
  vtkNew<vtkPiecewiseFunction> funnel;
  funnel->AddPoint(0.0, 0.0);
  funnel->AddPoint(0.2, 0.0);
  funnel->AddPoint(0.32, 1.0);
  const int width = dimension - 1, height = dimension - 1;

  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(tornado->GetOutputPort());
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
  // vertices, trilinear in the voxels.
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
    vtkDataArray* s = grid->GetPointData()->GetArray("VelocityMagnitude");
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
  const metropolis::RegularGridDensity density(grid->GetDimensions(),
    glm::dvec3(origin[0], origin[1], origin[2]),
    glm::dvec3(spacing[0], spacing[1], spacing[2]),
    field);
  double bounds[6];
  grid->GetBounds(bounds);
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

  std::vector<Row> rows;
  auto rayRow = [&](const metropolis::RaySettings& s,
                  const char* method,
                  Reference* reference,
                  const std::string& parameter)
  {
    auto t0 = std::chrono::steady_clock::now();
    const metropolis::RayIntegrals r =
      metropolis::IntegrateRays(density, plane, bounds, zmax.data(), s);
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
  rayRow(exact, "ExactReference", &reference, "S=3,h=1,Gauss10");
  const long long masked = std::count(reference.Mask.begin(), reference.Mask.end(), 1);
  std::printf("exact reference in %.2f s; %lld of %d pixels hold at least 1/4 of the mean "
              "column mass\n",
    rows.back().Seconds,
    masked,
    width * height);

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
  std::printf("\nCSV: %s\n", csv.c_str());
  return 0;
}
