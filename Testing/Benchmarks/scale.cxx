// The engine at scale: for each tornado size, the sampler's peak resident
// memory beyond the input, its set-up against one read pass of the input array, the
// re-execution after a chain knob changes, and the chains' throughput as a ratio to a plain
// reference Metropolis loop run in the same process (so a noisy machine moves both).
//
//   MetropolisScale [--dimensions 64,256,512] [--points 4000000] [--threads 1,2]
//                   [--no-reference] [--stream POINTS:PASSES] [--pairs] [--automatic]
//                   [--block-minimum VERTICES] [--csv FILE]
//
// The sampler runs its chains (SamplingMethod Metropolis: the reference is a chain);
// --automatic leaves the default, Automatic: below BlockDrawMinimumVertices its pilots and
// independent alias table (1.5 bytes a non-zero cell) then count in the memory; at or above
// it the independent draws by blocks (no cell tables). --block-minimum sets
// BlockDrawMinimumVertices (9000000000000000000: never by blocks).
//
// --pairs makes vertex 0's magnitude NaN (rho 0 there either way), which sends the sampler to
// its compact layout, (rho, scalar) float pairs, 8 bytes a vertex beside the input, instead
// of reading the array in place with rho's floats apart (4 bytes): the two layouts' chains
// side by side with the same reference.
//
// Floors of the set-up, measured in the same run: the first touch of as many fresh bytes as
// the set-up's peak (allocated as the sampler does and written once: the kernel zeroes
// each page on its first write), and one pass that evaluates the transfer function at every
// vertex into fresh floats (the least a pre-classification can do). A set-up cannot be
// faster than the first, nor store rho for less than the second.
//
// --no-reference skips the reference loop and its float grid (4 bytes a vertex more: at
// 1024^3 it would not fit beside the sampler on a 23 GB machine); --stream then runs an
// X-ray accumulator (512 x 512) over POINTS points in PASSES passes on the kept set-up and
// reports its time and peak memory beyond the input.
//
// The volume is vtkTornadoSource's VelocityMagnitude only (a float per vertex), with the
// transfer function of performance.py (0 below 0.2, a ramp to 1 at 0.32, 1 above). The
// reference loop (ReferenceLoop below, no VTK) samples rho = that function of the same
// floats, stored as a float grid (4 bytes a vertex, built outside its timing): one chain per
// thread, uniform steps of 5 cells (the sampler's default lambda), a jump to a uniform
// position of the grid with probability 1/30, trilinear rho, every state recorded as three
// float coordinates and a double rho into freshly allocated arrays (as the sampler's output).
// It does less than the sampler (no scalar, no exact jump over the support, no tables, no
// statistics, no ESS), so a ratio above 1 is the sampler winning on equal work or better.
//
// Memory: VmHWM is reset (/proc/self/clear_refs) just before an execution; "beyond input"
// is the execution's peak minus the resident memory before it (the input is resident).
// Exit status 1 when a run fails or returns the wrong number of points.
#include "LargeAllocation.h"
#include "benchmark_process.h"
#include "plain_loop.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"
#include "vtkTornadoSource.h"

#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{

using benchmark_process::Now;
using benchmark_process::Status;

void ResetPeak()
{
  std::ofstream("/proc/self/clear_refs") << "5";
}

std::vector<long> ParseList(const std::string& s)
{
  std::vector<long> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
  {
    v.push_back(std::stol(item));
  }
  return v;
}

// The transfer function of performance.py (FUNNEL).
double Funnel(double s)
{
  return s <= 0.2 ? 0.0 : (s >= 0.32 ? 1.0 : (s - 0.2) / 0.12);
}

// ---- The plain reference loop: one chain per thread, no VTK. -------------------------
using plain_loop::Trilinear;
using plain_loop::Xoshiro;

// Returns points per second (all threads together).
double ReferenceLoop(const float* rho, long d, long n, int threads, double lambda)
{
  const double start = Now();
  std::vector<float> xyz;
  std::vector<double> density;
  xyz.reserve(3 * static_cast<std::size_t>(n)); // fresh pages, first touched by the chains
  density.reserve(static_cast<std::size_t>(n));
  float* out = xyz.data();
  double* outRho = density.data();
  const double last = static_cast<double>(d - 1);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const long begin = n * t / threads, end = n * (t + 1) / threads;
    Xoshiro rng(1234 + t);
    double x = 0, y = 0, z = 0, r = 0;
    while (!(r > 0)) // a start where rho > 0
    {
      x = rng.Uniform() * last, y = rng.Uniform() * last, z = rng.Uniform() * last;
      r = Trilinear(rho, d, x, y, z);
    }
    for (long p = begin; p < end; ++p)
    {
      double px, py, pz;
      if (rng.Uniform() < 1.0 / 30.0)
      {
        px = rng.Uniform() * last, py = rng.Uniform() * last, pz = rng.Uniform() * last;
      }
      else
      {
        px = x + lambda * (2 * rng.Uniform() - 1), py = y + lambda * (2 * rng.Uniform() - 1),
        pz = z + lambda * (2 * rng.Uniform() - 1);
      }
      if (px >= 0 && py >= 0 && pz >= 0 && px <= last && py <= last && pz <= last)
      {
        const double q = Trilinear(rho, d, px, py, pz);
        if (q > 0 && (q >= r || rng.Uniform() * r < q))
        {
          x = px, y = py, z = pz, r = q;
        }
      }
      out[3 * p] = static_cast<float>(x), out[3 * p + 1] = static_cast<float>(y),
              out[3 * p + 2] = static_cast<float>(z);
      outRho[p] = r;
    }
  }
  return static_cast<double>(n) / (Now() - start);
}
// ---------------------------------------------------------------------------------------

struct Run
{
  double Seconds = 0, Peak = 0, Before = 0;
  vtkIdType Points = -1, SetUps = 0;
};

Run Execute(vtkMetropolisPointSampler* sampler)
{
  Run run;
  run.Before = Status("VmRSS");
  ResetPeak();
  const double start = Now();
  sampler->Update();
  run.Seconds = Now() - start;
  run.Peak = Status("VmHWM");
  run.Points = sampler->GetOutput()->GetNumberOfPoints();
  run.SetUps = sampler->GetNumberOfSetUps();
  return run;
}

struct Options
{
  std::vector<long> Dimensions = { 64, 256, 512 };
  std::vector<long> Threads = { 1, 2 };
  long Points = 4000000;
  bool Reference = true;
  long StreamPoints = 0, StreamPasses = 0;
  bool Pairs = false;
  bool Automatic = false;
  long BlockMinimum = -1; ///< BlockDrawMinimumVertices (-1: the sampler's default)
  std::string Csv;
};

// Returns false on an unknown option.
bool ParseOptions(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string key = argv[i];
    const bool hasValue = i + 1 < argc;
    if (key == "--no-reference")
      o.Reference = false;
    else if (key == "--dimensions" && hasValue)
      o.Dimensions = ParseList(argv[++i]);
    else if (key == "--points" && hasValue)
      o.Points = std::stol(argv[++i]);
    else if (key == "--threads" && hasValue)
      o.Threads = ParseList(argv[++i]);
    else if (key == "--stream" && hasValue)
    {
      const std::string v = argv[++i];
      o.StreamPoints = std::stol(v.substr(0, v.find(':')));
      o.StreamPasses = std::stol(v.substr(v.find(':') + 1));
    }
    else if (key == "--pairs")
      o.Pairs = true;
    else if (key == "--automatic")
      o.Automatic = true;
    else if (key == "--block-minimum" && hasValue)
      o.BlockMinimum = std::stol(argv[++i]);
    else if (key == "--csv" && hasValue)
      o.Csv = argv[++i];
    else
    {
      std::cerr << "unknown option " << key << "\n";
      return false;
    }
  }
  return true;
}

// The best of three parallel read passes of the array (the set-up's lower bound:
// benchmark_process::ReadPass, vectorised since stop 42), and the best of three of the
// scalar-sum pass the ratios of stops up to 41 were taken against.
double ReadPass(const float* m, long vertices, double& sum, double& scalar)
{
  double best = 1e30;
  scalar = 1e30;
  for (int repeat = 0; repeat < 3; ++repeat)
  {
    best = std::min(best, benchmark_process::ReadPass(m, vertices, 0, sum));
    scalar = std::min(scalar, benchmark_process::ScalarSumPass(m, vertices, 0));
  }
  return best;
}

// Seconds to allocate `bytes` as the sampler does (LargeAllocation.h) and write them once.
double FirstTouch(double bytes)
{
  const std::size_t n = static_cast<std::size_t>(bytes);
  const double t0 = Now();
  char* p = static_cast<char*>(metropolis::AllocateLarge(n));
#pragma omp parallel for schedule(static)
  for (long i = 0; i < static_cast<long>(n); i += 4096)
  {
    std::memset(p + i, 1, std::min<std::size_t>(4096, n - static_cast<std::size_t>(i)));
  }
  const double seconds = Now() - t0;
  std::free(p);
  return seconds;
}

// Seconds of one parallel pass rho = Funnel(m) into fresh floats (pre-classification's least).
double ClassifyPass(const float* m, long vertices)
{
  const double t0 = Now();
  float* rho = static_cast<float*>(metropolis::AllocateLarge(sizeof(float) * vertices));
#pragma omp parallel for schedule(static)
  for (long i = 0; i < vertices; ++i)
  {
    rho[i] = static_cast<float>(Funnel(m[i]));
  }
  const double seconds = Now() - t0;
  std::free(rho);
  return seconds;
}

// The set-up and the re-executions of one sampler: its first execution (1,000 points: the
// set-up's peak), N points on the kept set-up (the points' own peak), a new Seed, a new
// NumberOfPoints.
struct SetUpRuns
{
  Run First, WithPoints, Seed, More;
  bool Ok = false;
  double PeakBeyond() const { return this->First.Peak - this->First.Before; }
  double PerPoint() const
  {
    return (this->WithPoints.Peak - this->WithPoints.Before) /
           static_cast<double>(this->WithPoints.Points);
  }
};

SetUpRuns MeasureSetUp(vtkMetropolisPointSampler* sampler, long points)
{
  SetUpRuns r;
  sampler->SetNumberOfPoints(1000);
  r.First = Execute(sampler);
  sampler->SetNumberOfPoints(points);
  r.WithPoints = Execute(sampler);
  sampler->SetSeed(7);
  r.Seed = Execute(sampler);
  sampler->SetNumberOfPoints(points + 1);
  r.More = Execute(sampler);
  sampler->SetNumberOfPoints(points);
  r.Ok = r.First.Points == 1000 && r.WithPoints.Points == points && r.Seed.Points == points &&
         r.More.Points == points + 1 && r.More.SetUps == 1;
  return r;
}

// An X-ray image of `total` points in `passes` passes on the kept set-up.
bool MeasureStream(vtkMetropolisPointSampler* sampler, long d, long total, long passes, long points)
{
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort(0));
  accumulator->SetRenderingModel(vtkParticleImageAccumulator::XRAY);
  accumulator->SetResolution(512, 512);
  accumulator->SetNumberOfPasses(static_cast<int>(passes));
  sampler->SetNumberOfPoints(total);
  const double before = Status("VmRSS");
  ResetPeak();
  const double t0 = Now();
  accumulator->Update();
  const double seconds = Now() - t0;
  const double peak = Status("VmHWM");
  vtkDataArray* count = accumulator->GetOutput()->GetFieldData()->GetArray("NumberOfPoints");
  const bool whole = count && count->GetComponent(0, 0) == static_cast<double>(total);
  std::printf("%4ld^3: %ld points in %ld passes (X-ray 512^2): %.1f s = %.2f M points/s, "
              "peak %.0f MB above the resident %.0f MB (input %.0f MB)%s\n",
    d,
    total,
    passes,
    seconds,
    total / seconds / 1e6,
    (peak - before) / 1e6,
    before / 1e6,
    4.0 * d * d * d / 1e6,
    whole ? "" : " WRONG POINT COUNT");
  sampler->SetNumberOfPoints(points);
  return whole && sampler->GetNumberOfSetUps() == 1;
}

// The sampler's chains against the reference loop, alternated, best of two each, so that
// both see the same machine. Returns false when a run has the wrong number of points.
bool MeasureThroughput(vtkMetropolisPointSampler* sampler,
  const std::vector<float>& rho,
  long d,
  long points,
  long threads,
  double& best,
  double& reference)
{
  sampler->SetNumberOfThreads(static_cast<int>(threads));
  sampler->SetSeed(static_cast<vtkTypeUInt32>(100 + threads));
  bool ok = true;
  best = 0.0;
  reference = 0.0;
  for (int repeat = 0; repeat < 2; ++repeat)
  {
    sampler->Modified();
    const Run r = Execute(sampler);
    ok = ok && r.Points == points;
    best = std::max(best, static_cast<double>(points) / r.Seconds);
    reference = std::max(reference,
      ReferenceLoop(rho.data(), d, points, static_cast<int>(threads), sampler->GetStepLength()));
  }
  std::printf("%4ld^3 %ld thread(s): sampler %.2f M points/s, reference %.2f, ratio %.2f\n",
    d,
    threads,
    best / 1e6,
    reference / 1e6,
    best / reference);
  return ok;
}

// One CSV row (the throughput columns empty without the reference).
void Row(std::ostream& table,
  long d,
  double readPass,
  const SetUpRuns& r,
  long threads,
  double best,
  double reference)
{
  const long vertices = d * d * d;
  table << d << "," << vertices << "," << 4.0 * vertices / 1e6 << "," << readPass << ","
        << r.First.Seconds << "," << r.First.Seconds / readPass << "," << r.PeakBeyond() / 1e6
        << "," << r.PeakBeyond() / vertices << "," << r.PerPoint() << "," << r.Seed.Seconds << ","
        << r.More.Seconds << "," << r.More.SetUps << ",";
  if (threads > 0)
  {
    table << threads << "," << best / 1e6 << "," << reference / 1e6 << "," << best / reference;
  }
  else
  {
    table << ",,,";
  }
  table << "\n";
}

// Every measurement at one size; returns false when a check failed.
bool MeasureSize(long d, const Options& o, std::ostream& table)
{
  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(static_cast<int>(d), static_cast<int>(d), static_cast<int>(d));
  tornado->GenerateVelocityOff();
  tornado->Update();
  auto* magnitude = vtkFloatArray::SafeDownCast(
    tornado->GetOutput()->GetPointData()->GetArray("VelocityMagnitude"));
  const long vertices = d * d * d;
  if (o.Pairs)
  {
    magnitude->SetValue(0, std::nanf("")); // the compact (pairs) layout; rho(0) is 0 anyway
  }
  const float* m = magnitude->GetPointer(0);
  double sum = 0.0, scalarPass = 0.0;
  const double readPass =
    ReadPass(o.Pairs ? m + 1 : m, o.Pairs ? vertices - 1 : vertices, sum, scalarPass);
  vtkNew<vtkPiecewiseFunction> tf;
  tf->AddPoint(0.0, 0.0);
  tf->AddPoint(0.2, 0.0);
  tf->AddPoint(0.32, 1.0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(tornado->GetOutputPort());
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
  sampler->SetTransferFunction(tf);
  sampler->SetNumberOfThreads(0);
  if (!o.Automatic)
  {
    sampler->SetSamplingMethodToMetropolis();
  }
  if (o.BlockMinimum >= 0)
  {
    sampler->SetBlockDrawMinimumVertices(o.BlockMinimum);
  }
  const SetUpRuns r = MeasureSetUp(sampler, o.Points);
  const double touch = FirstTouch(r.PeakBeyond());
  const double classify = ClassifyPass(m, vertices);
  std::printf("%4ld^3 set-up floors: first touch of its %.0f MB %.3f s = %.1fx the read pass; "
              "transfer function into fresh floats %.3f s = %.1fx\n",
    d,
    r.PeakBeyond() / 1e6,
    touch,
    touch / readPass,
    classify,
    classify / readPass);
  bool ok = r.Ok;
  if (o.StreamPoints > 0)
  {
    ok = MeasureStream(sampler, d, o.StreamPoints, o.StreamPasses, o.Points) && ok;
  }
  if (!o.Reference)
  {
    Row(table, d, readPass, r, 0, 0.0, 0.0);
  }
  // The reference's grid: rho as floats, built once, outside the timings.
  std::vector<float> rho(o.Reference ? static_cast<std::size_t>(vertices) : 0);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < static_cast<long>(rho.size()); ++i)
  {
    rho[static_cast<std::size_t>(i)] = static_cast<float>(Funnel(m[i]));
  }
  for (long threads : o.Reference ? o.Threads : std::vector<long>())
  {
    double best = 0.0, reference = 0.0;
    ok = MeasureThroughput(sampler, rho, d, o.Points, threads, best, reference) && ok;
    Row(table, d, readPass, r, threads, best, reference);
  }
  std::printf("%4ld^3: input %.0f MB (sum %.3g), read pass %.4f s, set-up %.4f s = %.1fx (%.1fx "
              "the scalar-sum pass of %.3f s that stops up to 41 used), peak "
              "beyond input %.1f MB = %.2f B/vertex, %.1f B/point; re-execution after Seed "
              "%.4f s, after NumberOfPoints %.4f s (%lld set-up(s) in all)\n",
    d,
    4.0 * vertices / 1e6,
    sum,
    readPass,
    r.First.Seconds,
    r.First.Seconds / readPass,
    r.First.Seconds / scalarPass,
    scalarPass,
    r.PeakBeyond() / 1e6,
    r.PeakBeyond() / vertices,
    r.PerPoint(),
    r.Seed.Seconds,
    r.More.Seconds,
    static_cast<long long>(r.More.SetUps));
  std::fflush(stdout);
  return ok;
}

} // namespace

int main(int argc, char* argv[])
{
  Options options;
  if (!ParseOptions(argc, argv, options))
  {
    return 2;
  }
  std::ostringstream table;
  table << "dimension,vertices,input_MB,read_pass_s,setup_s,setup_over_read,first_peak_beyond_"
           "input_MB,bytes_per_vertex,bytes_per_point,reexec_seed_s,reexec_points_s,setups,"
           "threads,sampler_Mpts_s,reference_Mpts_s,ratio\n";
  bool ok = true;
  for (long d : options.Dimensions)
  {
    ok = MeasureSize(d, options, table) && ok;
  }
  std::cout << table.str();
  if (!options.Csv.empty())
  {
    std::ofstream(options.Csv) << table.str();
  }
  if (!ok)
  {
    std::cerr << "FAILED: a run returned the wrong number of points or rebuilt its set-up\n";
  }
  return ok ? 0 : 1;
}
