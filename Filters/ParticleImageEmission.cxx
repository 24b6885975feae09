#include "ParticleImageEmission.h"

#include <vtkCommunicator.h>
#include <vtkFieldData.h>
#include <vtkMultiProcessController.h>
#include <vtkPointSet.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace metropolis
{

double EmissionShare(const ParticleImageExecution& e)
{
  double mass = FieldScalar(e.Meta, "TotalMass", 0.0);
  const double piece = FieldScalar(e.Meta, "PieceMass", -1.0);
  double points = static_cast<double>(e.Points);
  if (e.Controller)
  {
    // Both collectives on every rank, whatever it holds, so that all take the same branch.
    int local = piece >= 0.0 ? 1 : 0;
    int everywhere = 0;
    e.Controller->AllReduce(&local, &everywhere, 1, vtkCommunicator::MIN_OP);
    double all = 0.0;
    e.Controller->AllReduce(&points, &all, 1, vtkCommunicator::SUM_OP);
    if (everywhere)
    {
      mass = piece;
    }
    else
    {
      points = all;
    }
  }
  return points > 0.0 ? mass / (points * e.Plane.Du * e.Plane.Dv) : 0.0;
}

EmissionAbsorptionImage CompositeExecution(const ParticleImageExecution& e,
  bool colored,
  double delta,
  const std::vector<double>& occluder,
  CompositeScratch& scratch)
{
  constexpr std::uint32_t white = 0xFFFFFFu;
  // The leaves' points as one range: leaf l holds the global indices offset[l]..offset[l+1].
  std::vector<std::uint64_t> offset(1, 0);
  for (const PointLeaf& part : e.Parts)
  {
    offset.push_back(offset.back() + static_cast<std::uint64_t>(std::max<vtkIdType>(part.Size, 0)));
  }
  auto forRange = [&](std::uint64_t begin, std::uint64_t end, auto&& visit)
  {
    for (std::size_t l = 0; l < e.Parts.size(); ++l)
    {
      const std::uint64_t lo = std::max(begin, offset[l]);
      const std::uint64_t hi = std::min(end, offset[l + 1]);
      if (lo >= hi)
      {
        continue;
      }
      const PointLeaf& part = e.Parts[l];
      PointColors colors = colored ? part.Colors : PointColors();
      const bool shaded = e.Shading.On && e.Normals && part.Normals;
      if (shaded)
      {
        colors.Normals = part.Normals;
        colors.Shading = &e.Shading;
      }
      WithPointAccess(part.Data->GetPoints(),
        [&](auto&& point)
        {
          for (std::uint64_t g = lo; g < hi; ++g)
          {
            const std::uint64_t i = g - offset[l];
            std::uint32_t key = white;
            if (shaded)
            {
              // The shaded colour (white points shaded too), as bytes like the colours.
              key = PackColor(
                colors ? colors.At(i) : e.Shading.Shade(glm::dvec3(1.0), part.Normals + 3 * i));
            }
            else if (colors)
            {
              key = PackColor(colors.Data + static_cast<std::size_t>(colors.Stride) * i);
            }
            visit(point(i), key);
          }
        });
    }
  };
  return CompositePoints(e.Plane,
    offset.back(),
    forRange,
    UnpackColor,
    PointAbsorption(delta),
    occluder.empty() ? nullptr : occluder.data(),
    e.Threads,
    &scratch);
}

void CompositeOverRanks(vtkMultiProcessController* controller, EmissionAbsorptionImage& image)
{
  const int ranks = controller->GetNumberOfProcesses();
  const std::size_t pixels = image.Alpha.size();
  // Five values a pixel (colour, alpha, front) and the tally, from every rank.
  const std::size_t stride = 5 * pixels + 3;
  std::vector<double> local(stride);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    for (int a = 0; a < 3; ++a)
    {
      local[5 * p + static_cast<std::size_t>(a)] = image.Color[3 * p + static_cast<std::size_t>(a)];
    }
    local[5 * p + 3] = image.Alpha[p];
    local[5 * p + 4] = image.Front[p];
  }
  local[5 * pixels] = static_cast<double>(image.Points);
  local[5 * pixels + 1] = static_cast<double>(image.Outside);
  local[5 * pixels + 2] = static_cast<double>(image.Occluded);
  std::vector<double> all(stride * static_cast<std::size_t>(ranks));
  controller->AllGather(local.data(), all.data(), static_cast<vtkIdType>(stride));
  std::vector<EmissionAbsorptionImage> layers(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
  {
    const double* from = all.data() + stride * static_cast<std::size_t>(r);
    EmissionAbsorptionImage& layer = layers[static_cast<std::size_t>(r)];
    ClearImage(layer, pixels);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      for (int a = 0; a < 3; ++a)
      {
        layer.Color[3 * p + static_cast<std::size_t>(a)] =
          from[5 * p + static_cast<std::size_t>(a)];
      }
      layer.Alpha[p] = from[5 * p + 3];
      layer.Front[p] = from[5 * p + 4];
    }
    layer.Points = static_cast<std::uint64_t>(from[5 * pixels]);
    layer.Outside = static_cast<std::uint64_t>(from[5 * pixels + 1]);
    layer.Occluded = static_cast<std::uint64_t>(from[5 * pixels + 2]);
  }
  CompositeLayers(
    layers.size(),
    [&layers](std::size_t l) -> const EmissionAbsorptionImage& { return layers[l]; },
    pixels,
    image);
}

} // namespace metropolis
