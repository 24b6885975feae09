// vtkMetropolisPointSampler's properties as values, read once at the start of an
// execution: the set-up's options (what the density field, the cell tables and the locator
// depend on; equal options reuse a kept set-up) and the run's (what the chains and the
// output depend on). Nothing past RequestData's first lines reads the filter's properties.
#ifndef MetropolisSamplerOptions_h
#define MetropolisSamplerOptions_h

#include "Core/SamplerPasses.h"
#include "Core/TransferFunction.h"

#include <vtkType.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

class vtkAbstractCellLocator;
class vtkScalarsToColors;

namespace metropolis
{
namespace sampler
{

/// What a set-up depends on: the transfer function's content, the classification, the
/// component, the fast paths and the cell locator. Not the chains' knobs (the set-up is
/// bit-identical for any number of threads) nor the output's (precision, vertices, colours).
struct SetUpOptions
{
  bool HasTransferFunction = false;         ///< false: the default ramp
  std::vector<std::array<double, 4>> Nodes; ///< (x, y, midpoint, sharpness)
  int Clamping = 1;                         ///< vtkPiecewiseFunction::GetClamping
  bool PostClassified = false;              ///< Classification POST_CLASSIFICATION
  bool Opacity = false;          ///< TransferFunctionMode OPACITY or UNSTRUCTURED_OPACITY
  bool LinearOpacity = false;    ///< TransferFunctionMode UNSTRUCTURED_OPACITY
  double UnitDistance = 1.0;     ///< ScalarOpacityUnitDistance (Opacity)
  double MaximumOpacity = 0.999; ///< MaximumOpacity (Opacity)
  int ScalarComponent = -1;      ///< -1: the magnitude
  bool UseImageFastPath = true;
  bool UseTetrahedralFastPath = true;
  vtkAbstractCellLocator* Locator = nullptr; ///< the kind to build; null: static
  vtkMTimeType LocatorTime = 0;
  int LocatorCellsPerNode = 0;

  /// The transfer function, or the default ramp over [lo, hi]; in Opacity mode read as
  /// an opacity and turned into extinction.
  metropolis::TransferFunction Function(double lo, double hi) const
  {
    metropolis::TransferFunction f = metropolis::TransferFunction::Ramp(lo, hi);
    if (this->HasTransferFunction)
    {
      std::vector<metropolis::TransferFunctionNode> nodes;
      for (const auto& n : this->Nodes)
      {
        nodes.push_back({ n[0], n[1], n[2], n[3] });
      }
      f = metropolis::TransferFunction(std::move(nodes), this->Clamping != 0);
    }
    if (this->Opacity && this->LinearOpacity)
    {
      return metropolis::TransferFunction::LinearExtinction(std::move(f), this->UnitDistance);
    }
    return this->Opacity ? metropolis::TransferFunction::Extinction(
                             std::move(f), this->UnitDistance, this->MaximumOpacity)
                         : f;
  }

  bool operator==(const SetUpOptions& o) const
  {
    const bool sameFunction =
      this->HasTransferFunction == o.HasTransferFunction &&
      (!this->HasTransferFunction || (this->Nodes == o.Nodes && this->Clamping == o.Clamping));
    const bool sameMode = this->Opacity == o.Opacity && this->LinearOpacity == o.LinearOpacity &&
                          (!this->Opacity || (this->UnitDistance == o.UnitDistance &&
                                               this->MaximumOpacity == o.MaximumOpacity));
    return sameFunction && sameMode && this->PostClassified == o.PostClassified &&
           this->ScalarComponent == o.ScalarComponent &&
           this->UseImageFastPath == o.UseImageFastPath &&
           this->UseTetrahedralFastPath == o.UseTetrahedralFastPath && this->Locator == o.Locator &&
           this->LocatorTime == o.LocatorTime && this->LocatorCellsPerNode == o.LocatorCellsPerNode;
  }
  bool operator!=(const SetUpOptions& o) const { return !(*this == o); }
};

/// What a run depends on beyond the set-up.
struct RunOptions
{
  std::uint64_t NumberOfPoints = 0;
  std::uint64_t Seed = 0;
  std::uint64_t NumberOfChains = 1;
  int Threads = 1;         ///< resolved (never 0)
  double StepLength = 5.0; ///< in units of the characteristic cell size
  int JumpInterval = 30;
  std::uint64_t BurnIn = 0;
  bool PaperRules = false;
  bool Independent = false; ///< SamplingMethod Independent
  bool Automatic = false;   ///< SamplingMethod Automatic: chosen by pilots (MethodChoice.h)
  /// BlockDrawMinimumVertices: the independent draws (and Automatic, without pilots) go by
  /// blocks on an image of at least this many vertices (MetropolisSamplerBlocks.h).
  std::int64_t BlockMinimumVertices = std::int64_t(1) << 25;
  int OutputPointsPrecision = 0;
  bool GenerateVertices = true;
  bool GenerateNormals = false; ///< Normals and GradientMagnitude (MetropolisSamplerNormals)
  vtkScalarsToColors* Colors = nullptr; ///< the colour transfer function, or null
  vtkMTimeType FilterTime = 0;          ///< the filter's MTime: kept chains restart when it changed
  /// The chosen input array's name (the points' scalar is named after the array a leaf
  /// has; this names it for a piece with no leaves).
  std::string ArrayName;
  bool HasArrayName = false;

  /// The core's settings for these options (points, seed and step are each leaf's).
  metropolis::SamplerSettings Settings() const
  {
    metropolis::SamplerSettings s;
    s.NumberOfChains = this->NumberOfChains;
    s.NumberOfThreads = this->Threads;
    s.Chain.JumpInterval = this->JumpInterval;
    s.Chain.BurnIn = this->BurnIn;
    s.Chain.Rules =
      this->PaperRules ? metropolis::ProposalRules::Paper : metropolis::ProposalRules::Exact;
    return s;
  }
};

struct SamplerOptions
{
  SetUpOptions SetUp;
  RunOptions Run;
};

} // namespace sampler
} // namespace metropolis

#endif
