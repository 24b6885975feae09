// The preview (issue 28: a coarse picture of a large volume within a second, then refined):
// on the tornado of the given size (float VelocityMagnitude in memory, the funnel 0.2 -> 0.32),
// in one process and alternating, each round
//   - one read pass over the array (the memory floor),
//   - the preview's block pass (BuildPreviewBlocks: the least and largest scalar of each
//     block of cells, PreviewBlockEdge^3 of them, the transfer function's supremum there)
//     and its draws (DrawFromBlocks),
//   - the sampler's first execution with PreviewPoints (the preview, as the GUI gets it;
//     PreviewMinimumVertices 0, so any size previews), then the refining execution, and a
//     fresh sampler's first execution without a preview;
//   - an X-ray image (512^2) of each output.
//
//   MetropolisPreview [--dimension 512] [--preview 1000000] [--points 10000000]
//                     [--threads 2] [--rounds 3] [--core-only] [--edges 8,0]
// --edges: the block pass and draws with each block edge in turn, each round (0: the
// preview's own, PreviewBlockEdge; the medians are the last one's).
// Exit status 1 when a preview is not drawn or not refined into the full run.
#include "PreviewBlocks.h"
#include "benchmark_process.h"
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
#include <vtkTrivialProducer.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace
{
using benchmark_process::Median;
using benchmark_process::Now;

double FieldScalar(vtkDataObject* data, const char* name)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : -1.0;
}
} // namespace

int main(int argc, char** argv)
{
  int dimension = 512, threads = 2, rounds = 3;
  long long preview = 1000000, points = 10000000;
  bool coreOnly = false;
  std::vector<long long> edges{ 0 }; // 0: the preview's own (PreviewBlockEdge)
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::atoll(argv[++i]) : 0LL; };
    if (a == "--dimension")
      dimension = static_cast<int>(next());
    else if (a == "--preview")
      preview = next();
    else if (a == "--points")
      points = next();
    else if (a == "--threads")
      threads = static_cast<int>(next());
    else if (a == "--rounds")
      rounds = static_cast<int>(next());
    else if (a == "--core-only")
      coreOnly = true;
    else if (a == "--edges" && i + 1 < argc)
    {
      edges.clear();
      for (const char* e = argv[++i]; *e;
           e += std::strcspn(e, ",") + (e[std::strcspn(e, ",")] ? 1 : 0))
      {
        edges.push_back(std::atoll(e));
      }
    }
    else
    {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);
  tornado->SetGenerateVelocity(false);
  const double t0 = Now();
  tornado->Update();
  vtkImageData* image = tornado->GetOutput();
  auto* magnitude =
    vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("VelocityMagnitude"));
  if (!magnitude)
  {
    std::fprintf(stderr, "no float VelocityMagnitude\n");
    return 1;
  }
  std::printf("%d^3 tornado in %.2f s\n", dimension, Now() - t0);
  const float* s = magnitude->GetPointer(0);
  const std::int64_t n = image->GetNumberOfPoints();
  double origin[3];
  image->GetPoint(0, origin); // the first point of the extent, which need not start at 0
  const metropolis::BlockGrid grid =
    metropolis::BlockGrid::Of(image->GetDimensions(), origin, image->GetSpacing());
  const metropolis::TransferFunction f(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.2, 0.0, 0.5, 0.0 }, { 0.32, 1.0, 0.5, 0.0 } }, true);
  vtkNew<vtkPiecewiseFunction> function;
  function->AddPoint(0.0, 0.0);
  function->AddPoint(0.2, 0.0);
  function->AddPoint(0.32, 1.0);

  std::vector<double> read, blocksTime, drawTime, acceptance;
  std::vector<double> previewRun, previewImage, refineRun, fullRun, fullImage;
  bool failed = false;
  for (int r = 0; r < rounds; ++r)
  {
    double sum = 0.0;
    read.push_back(benchmark_process::ReadPass(s, n, threads, sum));
    double t = Now();
    for (std::size_t k = 0; k < edges.size(); ++k)
    {
      const std::int64_t edge = edges[k] > 0 ? edges[k] : metropolis::PreviewBlockEdge(grid);
      t = Now();
      const metropolis::SamplingBlocks blocks =
        metropolis::BuildPreviewBlocks(s, grid, f, threads, edge);
      const double built = Now() - t;
      std::vector<float> xyz(static_cast<std::size_t>(3 * preview));
      t = Now();
      const metropolis::BlockDrawResult result = metropolis::DrawFromBlocks(grid,
        blocks,
        metropolis::PreviewCorners<float>{ s, grid, f },
        static_cast<std::uint64_t>(preview),
        7 + r,
        threads,
        [&](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation&)
        {
          xyz[3 * i] = static_cast<float>(x.x);
          xyz[3 * i + 1] = static_cast<float>(x.y);
          xyz[3 * i + 2] = static_cast<float>(x.z);
        });
      const double drawn = Now() - t;
      const double accepted = static_cast<double>(result.Accepted) / result.Candidates;
      failed = failed || !result.Ok;
      std::printf("round %d, edge %lld (%zu blocks): read %.3f s, blocks %.3f s, %lld preview "
                  "points %.3f s, both %.3f s (acceptance %.3f, mass %.6g +- %.2g)\n",
        r,
        static_cast<long long>(edge),
        blocks.Bound.size(),
        read.back(),
        built,
        preview,
        drawn,
        built + drawn,
        accepted,
        result.Mass,
        result.MassError);
      if (k + 1 == edges.size()) // the medians below: the last edge listed
      {
        blocksTime.push_back(built);
        drawTime.push_back(drawn);
        acceptance.push_back(accepted);
      }
    }
    if (coreOnly)
    {
      continue;
    }
    auto run = [&](bool withPreview,
                 std::vector<double>& sampled,
                 std::vector<double>& imaged,
                 std::vector<double>* refined)
    {
      vtkNew<vtkMetropolisPointSampler> sampler;
      sampler->SetInputConnection(tornado->GetOutputPort());
      sampler->SetInputArrayToProcess(
        0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
      sampler->SetTransferFunction(function);
      sampler->SetNumberOfPoints(points);
      sampler->SetNumberOfThreads(threads);
      sampler->SetPreviewPoints(withPreview ? preview : 0);
      sampler->SetPreviewMinimumVertices(0); // whatever the size (the GUI's minimum is 2^25)
      vtkNew<vtkParticleImageAccumulator> accumulator;
      accumulator->SetInputConnection(sampler->GetOutputPort());
      accumulator->SetResolution(512, 512);
      accumulator->SetNumberOfThreads(threads);
      double u = Now();
      sampler->Update();
      sampled.push_back(Now() - u);
      u = Now();
      accumulator->Update();
      imaged.push_back(Now() - u);
      const bool shown = sampler->GetPreviewShown();
      failed = failed || shown != withPreview ||
               sampler->GetOutput()->GetNumberOfPoints() != (withPreview ? preview : points);
      std::printf("  %s: sampler %.3f s (%s, TotalMass %.6g), image %.3f s\n",
        withPreview ? "preview" : "full first execution",
        sampled.back(),
        shown ? "a preview" : "the full run",
        FieldScalar(sampler->GetOutput(), "TotalMass"),
        imaged.back());
      if (refined)
      {
        u = Now();
        sampler->RefinePreview();
        sampler->Update();
        accumulator->Update();
        refined->push_back(Now() - u);
        failed = failed || sampler->GetPreviewShown() ||
                 sampler->GetOutput()->GetNumberOfPoints() != points;
        std::printf("  refined: %.3f s (%s, TotalMass %.6g)\n",
          refined->back(),
          sampler->GetPreviewShown() ? "still a preview" : "the full run",
          FieldScalar(sampler->GetOutput(), "TotalMass"));
      }
    };
    run(true, previewRun, previewImage, &refineRun);
    run(false, fullRun, fullImage, nullptr);
  }
  std::printf("medians over %d rounds, %d threads, %d^3: read pass %.3f s; blocks %.3f s (%.1fx "
              "the read pass); %lld preview points %.3f s (acceptance %.3f)\n",
    rounds,
    threads,
    dimension,
    Median(read),
    Median(blocksTime),
    Median(blocksTime) / Median(read),
    preview,
    Median(drawTime),
    Median(acceptance));
  if (!coreOnly)
  {
    std::printf("preview execution %.3f s + image %.3f s = %.3f s to the preview; refined "
                "(set-up and %lld points) %.3f s; a fresh sampler without preview %.3f s + "
                "image %.3f s\n",
      Median(previewRun),
      Median(previewImage),
      Median(previewRun) + Median(previewImage),
      points,
      Median(refineRun),
      Median(fullRun),
      Median(fullImage));
  }
  if (failed)
  {
    std::fprintf(stderr, "FAILED: a preview was not drawn, or not refined into the full run\n");
    return 1;
  }
  return 0;
}
