// The engine at scale (issue 14): for each tornado size, the sampler's peak resident
// memory beyond the input, its set-up against one read pass of the input array, the
// re-execution after a chain knob changes, and the chains' throughput as a ratio to a plain
// reference Metropolis loop run in the same process (so a noisy machine moves both).
//
//   MetropolisScale [--dimensions 64,256,512] [--points 4000000] [--threads 1,2]
//                   [--no-reference] [--stream POINTS:PASSES] [--csv FILE]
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

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// /proc/self/status fields in bytes.
double Status(const char* key)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
  {
    if (line.compare(0, n, key) == 0 && line[n] == ':')
    {
      return std::stod(line.substr(n + 1)) * 1024.0;
    }
  }
  return 0.0;
}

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
struct Xoshiro
{
  std::uint64_t s[4];
  explicit Xoshiro(std::uint64_t seed)
  {
    for (auto& w : s)
    {
      seed += 0x9e3779b97f4a7c15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      w = z ^ (z >> 31);
    }
  }
  double Uniform()
  {
    const std::uint64_t r = s[0] + s[3], t = s[1] << 17;
    s[2] ^= s[0], s[3] ^= s[1], s[1] ^= s[2], s[0] ^= s[3], s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return static_cast<double>(r >> 11) * 0x1.0p-53;
  }
};

double Trilinear(const float* rho, long d, double x, double y, double z)
{
  const long i = std::min(static_cast<long>(x), d - 2), j = std::min(static_cast<long>(y), d - 2),
             k = std::min(static_cast<long>(z), d - 2);
  const double fx = x - i, fy = y - j, fz = z - k;
  const float* c = rho + i + d * (j + d * k);
  const long sy = d, sz = d * d;
  const double r00 = c[0] + fx * (c[1] - c[0]), r10 = c[sy] + fx * (c[sy + 1] - c[sy]);
  const double r01 = c[sz] + fx * (c[sz + 1] - c[sz]);
  const double r11 = c[sy + sz] + fx * (c[sy + sz + 1] - c[sy + sz]);
  return (r00 + fy * (r10 - r00)) + fz * ((r01 + fy * (r11 - r01)) - (r00 + fy * (r10 - r00)));
}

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

} // namespace

int main(int argc, char* argv[])
{
  std::vector<long> dims = { 64, 256, 512 };
  std::vector<long> threadCounts = { 1, 2 };
  long points = 4000000;
  bool reference = true;
  long streamPoints = 0, streamPasses = 0;
  std::string csv;
  for (int i = 1; i < argc; ++i)
  {
    if (std::string(argv[i]) == "--no-reference")
    {
      reference = false;
      for (int j = i; j + 1 < argc; ++j)
      {
        argv[j] = argv[j + 1];
      }
      --argc;
      break;
    }
  }
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string key = argv[i];
    if (key == "--dimensions")
      dims = ParseList(argv[i + 1]);
    else if (key == "--points")
      points = std::stol(argv[i + 1]);
    else if (key == "--threads")
      threadCounts = ParseList(argv[i + 1]);
    else if (key == "--stream")
    {
      const std::string v = argv[i + 1];
      streamPoints = std::stol(v.substr(0, v.find(':')));
      streamPasses = std::stol(v.substr(v.find(':') + 1));
    }
    else if (key == "--csv")
      csv = argv[i + 1];
    else
    {
      std::cerr << "unknown option " << key << "\n";
      return 2;
    }
  }
  std::ostringstream table;
  table << "dimension,vertices,input_MB,read_pass_s,setup_s,setup_over_read,first_peak_beyond_"
           "input_MB,bytes_per_vertex,bytes_per_point,reexec_seed_s,reexec_points_s,setups,threads,sampler_Mpts_s,"
           "reference_Mpts_s,ratio\n";
  bool ok = true;
  for (long d : dims)
  {
    vtkNew<vtkTornadoSource> tornado;
    tornado->SetDimensions(static_cast<int>(d), static_cast<int>(d), static_cast<int>(d));
    tornado->GenerateVelocityOff();
    tornado->Update();
    vtkImageData* image = tornado->GetOutput();
    auto* magnitude = vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("VelocityMagnitude"));
    const long vertices = d * d * d;
    const float* m = magnitude->GetPointer(0);
    // One parallel read pass of the input array (all cores): the set-up's lower bound.
    double readPass = 1e30;
    double sum = 0.0;
    for (int repeat = 0; repeat < 3; ++repeat)
    {
      const double t0 = Now();
      double s = 0.0;
#pragma omp parallel for reduction(+ : s) schedule(static)
      for (long i = 0; i < vertices; ++i)
      {
        s += m[i];
      }
      readPass = std::min(readPass, Now() - t0);
      sum = s;
    }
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
    // First execution with few points: the set-up (and its peak memory).
    sampler->SetNumberOfPoints(1000);
    const Run first = Execute(sampler);
    sampler->SetNumberOfPoints(points);
    const Run withPoints = Execute(sampler); // only the chains (the set-up is kept)
    sampler->SetSeed(7);
    const Run seed = Execute(sampler);
    sampler->SetNumberOfPoints(points + 1);
    const Run more = Execute(sampler);
    ok = ok && first.Points == 1000 && withPoints.Points == points && seed.Points == points &&
         more.Points == points + 1;
    sampler->SetNumberOfPoints(points);
    // The set-up's peak (1000 points: nothing else), and the points' own (the set-up kept).
    const double peakBeyond = first.Peak - first.Before;
    const double perPoint = (withPoints.Peak - withPoints.Before) / static_cast<double>(points);
    if (streamPoints > 0)
    {
      vtkNew<vtkParticleImageAccumulator> accumulator;
      accumulator->SetInputConnection(sampler->GetOutputPort(0));
      accumulator->SetRenderingModel(vtkParticleImageAccumulator::XRAY);
      accumulator->SetResolution(512, 512);
      accumulator->SetNumberOfPasses(static_cast<int>(streamPasses));
      sampler->SetNumberOfPoints(streamPoints);
      const double before = Status("VmRSS");
      ResetPeak();
      const double t0 = Now();
      accumulator->Update();
      const double seconds = Now() - t0;
      const double peak = Status("VmHWM");
      vtkDataArray* total = accumulator->GetOutput()->GetFieldData()->GetArray("NumberOfPoints");
      const bool whole = total && total->GetComponent(0, 0) == static_cast<double>(streamPoints);
      ok = ok && whole && sampler->GetNumberOfSetUps() == 1;
      std::printf("%4ld^3: %ld points in %ld passes (X-ray 512^2): %.1f s = %.2f M points/s, "
                  "peak %.0f MB above the resident %.0f MB (input %.0f MB)%s\n",
        d, streamPoints, streamPasses, seconds, streamPoints / seconds / 1e6, (peak - before) / 1e6,
        before / 1e6, 4.0 * vertices / 1e6, whole ? "" : " WRONG POINT COUNT");
      sampler->SetNumberOfPoints(points);
    }
    if (!reference)
    {
      std::printf("%4ld^3: input %.0f MB, read pass %.3f s, set-up %.2f s = %.0fx, peak beyond "
                  "input %.0f MB = %.1f B/vertex, %.1f B/point; re-execution after Seed %.2f s, "
                  "after NumberOfPoints %.2f s\n",
        d, 4.0 * vertices / 1e6, readPass, first.Seconds, first.Seconds / readPass,
        peakBeyond / 1e6, peakBeyond / vertices, perPoint, seed.Seconds, more.Seconds);
      table << d << "," << vertices << "," << 4.0 * vertices / 1e6 << "," << readPass << ","
            << first.Seconds << "," << first.Seconds / readPass << "," << peakBeyond / 1e6 << ","
            << peakBeyond / vertices << "," << perPoint << "," << seed.Seconds << ","
            << more.Seconds << "," << more.SetUps << ",,,,\n";
      ok = ok && more.SetUps == 1;
      continue;
    }
    // The reference's grid: rho as floats, built outside its timing.
    std::vector<float> rho(static_cast<std::size_t>(vertices));
#pragma omp parallel for schedule(static)
    for (long i = 0; i < vertices; ++i)
    {
      rho[static_cast<std::size_t>(i)] = static_cast<float>(Funnel(m[i]));
    }
    for (long threads : threadCounts)
    {
      sampler->SetNumberOfThreads(static_cast<int>(threads));
      sampler->SetSeed(static_cast<vtkTypeUInt32>(100 + threads));
      // Alternate, best of two each, so that both see the same machine.
      double best = 0.0, reference = 0.0;
      for (int repeat = 0; repeat < 2; ++repeat)
      {
        sampler->Modified();
        const Run r = Execute(sampler);
        ok = ok && r.Points == points;
        best = std::max(best, static_cast<double>(points) / r.Seconds);
        reference = std::max(reference,
          ReferenceLoop(rho.data(), d, points, static_cast<int>(threads), sampler->GetStepLength()));
      }
      std::printf("%4ld^3 %ld thread(s): sampler %.2f M points/s, reference %.2f, ratio %.2f\n", d,
        threads, best / 1e6, reference / 1e6, best / reference);
      table << d << "," << vertices << "," << 4.0 * vertices / 1e6 << "," << readPass << ","
            << first.Seconds << "," << first.Seconds / readPass << "," << peakBeyond / 1e6 << ","
            << peakBeyond / vertices << "," << perPoint << "," << seed.Seconds << "," << more.Seconds << ","
            << more.SetUps << "," << threads << "," << best / 1e6 << "," << reference / 1e6
            << "," << best / reference << "\n";
    }
    std::printf("%4ld^3: input %.0f MB (sum %.3g), read pass %.3f s, set-up %.2f s = %.0fx, peak "
                "beyond input %.0f MB = %.1f B/vertex, %.1f B/point; re-execution after Seed %.2f s, after "
                "NumberOfPoints %.2f s (%lld set-up(s) in all)\n",
      d, 4.0 * vertices / 1e6, sum, readPass, first.Seconds, first.Seconds / readPass,
      peakBeyond / 1e6, peakBeyond / vertices, perPoint, seed.Seconds, more.Seconds,
      static_cast<long long>(more.SetUps));
    ok = ok && more.SetUps == 1;
    std::fflush(stdout);
  }
  std::cout << table.str();
  if (!csv.empty())
  {
    std::ofstream(csv) << table.str();
  }
  if (!ok)
  {
    std::cerr << "FAILED: a run returned the wrong number of points or rebuilt its set-up\n";
  }
  return ok ? 0 : 1;
}
