// Seconds of each SamplingMethod at equal N on the real volumes, side by side in one process
// (the time target: Automatic at most 1.25x the chains' time).
//
// Volumes: as real_volumes.py and MetropolisErrorVsTime --volume: the brain MRI (T1 through
// 60:0, 90:1, 140:0.2, 255:0), its uint8 labels (T1 at 30 / 70 / 110) through 1.5:0, 2:1,
// 2.5:0 (label 2 only), and the tornado 256^3 (VelocityMagnitude through the funnel).
// One vtkMetropolisPointSampler per method on the same input, every property at its
// default but the scalars, the transfer function and NumberOfPoints; each is updated once
// with 1,000 points and once with N (the set-up, the pilots, the output's first pages), then
// the methods are timed in R rounds, each round every method once (a new Seed a round, the
// order of the methods turning round by round), so that a drift of the machine falls on all
// of them alike. Printed per method: the median of its seconds, and the median over rounds
// of its time over the first method's in the same round. Exit status 1 when a run returns
// the wrong number of points, draws with another method than asked (Automatic: with neither
// of the two) or reports an acceptance rate outside (0, 1].
//
//   MetropolisMethodTime --data ../shared/data/mni_icbm152_t1_2009a.vti
//                        [--volumes brain,segmented,tornado] [--points 4000000] [--rounds 9]
//                        [--methods Metropolis,Automatic,Independent] [--threads 2] [--post]
//                        [--tornado-dimension 256]
//
// --post: post-classified (the scalar interpolated, then the transfer function), where the
// independent draws cannot take rho as trilinear and draw cells by volume x bound with a
// rejection step. Printed with each method: its acceptance rate (AcceptanceRate), so that a
// candidate's cost in chain steps is its time ratio to the chains x the acceptance.
#include "benchmark_volumes.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
std::vector<std::string> Split(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
  {
    out.push_back(item);
  }
  return out;
}
double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
int MethodOf(const std::string& name)
{
  if (name == "Metropolis")
    return vtkMetropolisPointSampler::METROPOLIS;
  if (name == "Independent")
    return vtkMetropolisPointSampler::INDEPENDENT;
  if (name == "Automatic")
    return vtkMetropolisPointSampler::AUTOMATIC;
  return -1;
}

struct Options
{
  std::string Data;
  std::vector<std::string> Volumes{ "brain", "segmented", "tornado" };
  std::vector<std::string> Methods{ "Metropolis", "Automatic" };
  long long Points = 4000000;
  int Rounds = 9;
  int Threads = 2;
  int TornadoDimension = 256;
  bool Post = false;
};

/// The options into o; false, with a message, when they do not parse.
bool Parse(int argc, char** argv, Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "--data" && value)
      o.Data = argv[++i];
    else if (a == "--volumes" && value)
      o.Volumes = Split(argv[++i]);
    else if (a == "--methods" && value)
      o.Methods = Split(argv[++i]);
    else if (a == "--points" && value)
      o.Points = std::atoll(argv[++i]);
    else if (a == "--rounds" && value)
      o.Rounds = std::atoi(argv[++i]);
    else if (a == "--threads" && value)
      o.Threads = std::atoi(argv[++i]);
    else if (a == "--tornado-dimension" && value)
      o.TornadoDimension = std::atoi(argv[++i]);
    else if (a == "--post")
      o.Post = true;
    else
    {
      std::cerr << "usage: " << argv[0]
                << " --data mni_icbm152_t1_2009a.vti [--volumes brain,segmented,tornado]"
                   " [--points N] [--rounds R] [--methods Metropolis,Automatic,Independent]"
                   " [--threads T] [--post] [--tornado-dimension D]\n";
      return false;
    }
  }
  for (const std::string& m : o.Methods)
  {
    if (MethodOf(m) < 0)
    {
      std::cerr << "unknown method " << m << "\n";
      return false;
    }
  }
  if (o.Points < 1000 || o.Rounds < 1 || o.Threads < 1 || o.TornadoDimension < 8 ||
      o.Methods.empty())
  {
    std::cerr << "--points >= 1000, --rounds >= 1, --threads >= 1, --tornado-dimension >= 8, "
                 "one method at least\n";
    return false;
  }
  return true;
}

/// One sampler per method on the volume, each updated with 1,000 points and then with N
/// (the set-up, the pilots, the output's first pages).
std::vector<vtkSmartPointer<vtkMetropolisPointSampler>> MakeSamplers(BenchmarkVolume& volume,
  const Options& o)
{
  std::vector<vtkSmartPointer<vtkMetropolisPointSampler>> samplers;
  for (const std::string& m : o.Methods)
  {
    auto s = vtkSmartPointer<vtkMetropolisPointSampler>::New();
    s->SetInputConnection(volume.Source->GetOutputPort());
    s->SetInputArrayToProcess(
      0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, volume.ArrayName.c_str());
    s->SetTransferFunction(volume.Function);
    s->SetSamplingMethod(MethodOf(m));
    s->SetNumberOfThreads(o.Threads);
    s->SetClassification(o.Post ? vtkMetropolisPointSampler::POST_CLASSIFICATION
                                : vtkMetropolisPointSampler::PRE_CLASSIFICATION);
    s->SetNumberOfPoints(1000);
    s->Update();
    s->SetNumberOfPoints(o.Points);
    s->Update();
    samplers.push_back(s);
  }
  return samplers;
}

/// The rounds: per method its seconds and its ratio to method 0 in the same round. False
/// when a run returned the wrong number of points.
bool TimeRounds(const std::vector<vtkSmartPointer<vtkMetropolisPointSampler>>& samplers,
  const Options& o,
  const std::string& volume,
  std::vector<std::vector<double>>& seconds,
  std::vector<std::vector<double>>& ratios)
{
  bool ok = true;
  const std::size_t k = samplers.size();
  seconds.assign(k, {});
  ratios.assign(k, {});
  for (int r = 0; r < o.Rounds; ++r)
  {
    std::vector<double> t(k);
    for (std::size_t q = 0; q < k; ++q)
    {
      const std::size_t m = (q + static_cast<std::size_t>(r)) % k;
      samplers[m]->SetSeed(static_cast<unsigned>(11 + r));
      const auto start = std::chrono::steady_clock::now();
      samplers[m]->Update();
      t[m] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (samplers[m]->GetOutput()->GetNumberOfPoints() != o.Points)
      {
        std::cerr << volume << " " << o.Methods[m] << ": wrong number of points\n";
        ok = false;
      }
    }
    for (std::size_t m = 0; m < k; ++m)
    {
      seconds[m].push_back(t[m]);
      ratios[m].push_back(t[m] / t[0]);
    }
  }
  return ok;
}

/// Prints method m's line; false when it drew with another method than asked (Automatic:
/// with neither of the two) or its acceptance rate is outside (0, 1].
bool Report(vtkMetropolisPointSampler* sampler,
  const Options& o,
  std::size_t m,
  const std::string& volume,
  const std::vector<double>& seconds,
  const std::vector<double>& ratios)
{
  vtkFieldData* fd = sampler->GetOutput()->GetFieldData();
  vtkStringArray* drew = vtkStringArray::SafeDownCast(fd->GetAbstractArray("SamplingMethod"));
  vtkDataArray* acceptance = fd->GetArray("AcceptanceRate");
  const std::string used = drew ? drew->GetValue(0) : "";
  const double a = acceptance ? acceptance->GetTuple1(0) : -1.0;
  const std::string& asked = o.Methods[m];
  std::printf("%-9s %-11s drew %-11s acceptance %.3f median %.3f s  / %s: %.2f  (rounds",
    volume.c_str(),
    asked.c_str(),
    used.empty() ? "?" : used.c_str(),
    a,
    Median(seconds),
    o.Methods[0].c_str(),
    Median(ratios));
  for (double x : seconds)
  {
    std::printf(" %.3f", x);
  }
  std::printf(")\n");
  if (!(used == asked ||
        (asked == "Automatic" && (used == "Metropolis" || used == "Independent"))) ||
      !(a > 0.0 && a <= 1.0))
  {
    std::cerr << volume << " " << asked << ": drew with '" << used << "', acceptance " << a << "\n";
    return false;
  }
  return true;
}
} // namespace

int main(int argc, char** argv)
{
  Options o;
  if (!Parse(argc, argv, o))
  {
    return 2;
  }
  int status = 0;
  for (const std::string& name : o.Volumes)
  {
    BenchmarkVolume volume;
    const std::string problem = volume.Build(name, o.Data, o.TornadoDimension);
    if (!problem.empty())
    {
      std::cerr << problem << "\n";
      return name == "tornado" || name == "brain" || name == "segmented" ? 1 : 2;
    }
    volume.Tornado->SetGenerateVelocity(false);
    const auto samplers = MakeSamplers(volume, o);
    std::vector<std::vector<double>> seconds, ratios;
    status |= TimeRounds(samplers, o, name, seconds, ratios) ? 0 : 1;
    for (std::size_t m = 0; m < samplers.size(); ++m)
    {
      status |= Report(samplers[m], o, m, name, seconds[m], ratios[m]) ? 0 : 1;
    }
    std::fflush(stdout);
  }
  return status;
}
