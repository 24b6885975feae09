// Seconds of each SamplingMethod at equal N on the real volumes, side by side in one process
// (issue 15's time target: Automatic at most 1.25x the chains' time).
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
#include "vtkMetropolisPointSampler.h"
#include "vtkTornadoSource.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTrivialProducer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>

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
} // namespace

int main(int argc, char** argv)
{
  std::string data, volumes = "brain,segmented,tornado", methods = "Metropolis,Automatic";
  long long points = 4000000;
  int rounds = 9, threads = 2, tornadoDimension = 256;
  bool post = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--data" && v)
      data = argv[++i];
    else if (a == "--volumes" && v)
      volumes = argv[++i];
    else if (a == "--methods" && v)
      methods = argv[++i];
    else if (a == "--points" && v)
      points = std::atoll(argv[++i]);
    else if (a == "--rounds" && v)
      rounds = std::atoi(argv[++i]);
    else if (a == "--threads" && v)
      threads = std::atoi(argv[++i]);
    else if (a == "--tornado-dimension" && v)
      tornadoDimension = std::atoi(argv[++i]);
    else if (a == "--post")
      post = true;
    else
    {
      std::cerr << "usage: " << argv[0]
                << " --data mni_icbm152_t1_2009a.vti [--volumes brain,segmented,tornado]"
                   " [--points N] [--rounds R] [--methods Metropolis,Automatic,Independent]"
                   " [--threads T] [--post] [--tornado-dimension D]\n";
      return 2;
    }
  }
  const std::vector<std::string> methodNames = Split(methods);
  for (const std::string& m : methodNames)
  {
    if (MethodOf(m) < 0)
    {
      std::cerr << "unknown method " << m << "\n";
      return 2;
    }
  }
  if (points < 1000 || rounds < 1 || threads < 1 || tornadoDimension < 8 || methodNames.empty())
  {
    std::cerr << "--points >= 1000, --rounds >= 1, --threads >= 1, --tornado-dimension >= 8, "
                 "one method at least\n";
    return 2;
  }
  int status = 0;
  for (const std::string& volume : Split(volumes))
  {
    vtkNew<vtkTornadoSource> tornado;
    vtkNew<vtkXMLImageDataReader> reader;
    vtkNew<vtkTrivialProducer> labelled;
    vtkNew<vtkImageData> labels;
    vtkAlgorithm* scene = nullptr;
    std::string arrayName;
    vtkNew<vtkPiecewiseFunction> tf;
    if (volume == "tornado")
    {
      tornado->SetDimensions(tornadoDimension, tornadoDimension, tornadoDimension);
      tornado->SetGenerateVelocity(false);
      scene = tornado;
      arrayName = "VelocityMagnitude";
      tf->AddPoint(0.0, 0.0);
      tf->AddPoint(0.2, 0.0);
      tf->AddPoint(0.32, 1.0);
    }
    else if (volume == "brain" || volume == "segmented")
    {
      reader->SetFileName(data.c_str());
      reader->Update();
      vtkImageData* grid = reader->GetOutput();
      vtkDataArray* t1 = grid ? grid->GetPointData()->GetArray("T1") : nullptr;
      if (!t1)
      {
        std::cerr << "--data " << data << ": no image with a point array T1\n";
        return 1;
      }
      scene = reader;
      arrayName = "T1";
      if (volume == "brain")
      {
        tf->AddPoint(60, 0);
        tf->AddPoint(90, 1);
        tf->AddPoint(140, 0.2);
        tf->AddPoint(255, 0);
      }
      else
      {
        vtkNew<vtkUnsignedCharArray> label;
        label->SetName("Label");
        label->SetNumberOfTuples(t1->GetNumberOfTuples());
        for (vtkIdType i = 0; i < t1->GetNumberOfTuples(); ++i)
        {
          const double x = t1->GetComponent(i, 0);
          label->SetValue(i, static_cast<unsigned char>((x >= 30) + (x >= 70) + (x >= 110)));
        }
        labels->CopyStructure(grid);
        labels->GetPointData()->SetScalars(label);
        labelled->SetOutput(labels);
        scene = labelled;
        arrayName = "Label";
        tf->AddPoint(1.5, 0);
        tf->AddPoint(2, 1);
        tf->AddPoint(2.5, 0);
      }
    }
    else
    {
      std::cerr << "unknown volume " << volume << "\n";
      return 2;
    }
    std::vector<vtkSmartPointer<vtkMetropolisPointSampler>> samplers;
    for (const std::string& m : methodNames)
    {
      auto s = vtkSmartPointer<vtkMetropolisPointSampler>::New();
      s->SetInputConnection(scene->GetOutputPort());
      s->SetInputArrayToProcess(
        0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, arrayName.c_str());
      s->SetTransferFunction(tf);
      s->SetSamplingMethod(MethodOf(m));
      s->SetNumberOfThreads(threads);
      s->SetClassification(post ? vtkMetropolisPointSampler::POST_CLASSIFICATION
                                : vtkMetropolisPointSampler::PRE_CLASSIFICATION);
      s->SetNumberOfPoints(1000);
      s->Update();
      s->SetNumberOfPoints(points);
      s->Update();
      samplers.push_back(s);
    }
    const std::size_t k = samplers.size();
    std::vector<std::vector<double>> seconds(k), ratios(k);
    for (int r = 0; r < rounds; ++r)
    {
      std::vector<double> t(k);
      for (std::size_t q = 0; q < k; ++q)
      {
        const std::size_t m = (q + static_cast<std::size_t>(r)) % k;
        samplers[m]->SetSeed(static_cast<unsigned>(11 + r));
        const auto start = std::chrono::steady_clock::now();
        samplers[m]->Update();
        t[m] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (samplers[m]->GetOutput()->GetNumberOfPoints() != points)
        {
          std::cerr << volume << " " << methodNames[m] << ": wrong number of points\n";
          status = 1;
        }
      }
      for (std::size_t m = 0; m < k; ++m)
      {
        seconds[m].push_back(t[m]);
        ratios[m].push_back(t[m] / t[0]);
      }
    }
    for (std::size_t m = 0; m < k; ++m)
    {
      vtkStringArray* drew = vtkStringArray::SafeDownCast(
        samplers[m]->GetOutput()->GetFieldData()->GetAbstractArray("SamplingMethod"));
      vtkDataArray* acceptance =
        samplers[m]->GetOutput()->GetFieldData()->GetArray("AcceptanceRate");
      std::printf("%-9s %-11s drew %-11s acceptance %.3f median %.3f s  / %s: %.2f  (rounds",
        volume.c_str(),
        methodNames[m].c_str(),
        drew ? drew->GetValue(0).c_str() : "?",
        acceptance ? acceptance->GetTuple1(0) : -1.0,
        Median(seconds[m]),
        methodNames[0].c_str(),
        Median(ratios[m]));
      const std::string used = drew ? drew->GetValue(0) : "";
      const double a = acceptance ? acceptance->GetTuple1(0) : -1.0;
      if (!(used == methodNames[m] ||
            (methodNames[m] == "Automatic" && (used == "Metropolis" || used == "Independent"))) ||
          !(a > 0.0 && a <= 1.0))
      {
        std::cerr << volume << " " << methodNames[m] << ": drew with '" << used << "', acceptance "
                  << a << "\n";
        status = 1;
      }
      for (double x : seconds[m])
      {
        std::printf(" %.3f", x);
      }
      std::printf(")\n");
    }
    std::fflush(stdout);
  }
  return status;
}
