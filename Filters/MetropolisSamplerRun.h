// The run of vtkMetropolisPointSampler: each leaf's tables and mass, the share of this
// piece's points over its leaves (by mass), and each leaf's chains or independent draws
// for this pass. A run writes points into arrays and returns what it measured; the output
// writers (MetropolisSamplerOutput) make the outputs of both.
#ifndef MetropolisSamplerRun_h
#define MetropolisSamplerRun_h

#include "Core/MethodChoice.h"
#include "MetropolisSamplerPoints.h"

#include <memory>
#include <optional>
#include <vector>

namespace metropolis
{
namespace sampler
{

struct RankShare;
struct SamplerExecution;

/// What one leaf's pass measured.
struct PassReport
{
  bool Ran = false;  ///< false: the leaf's share was no points
  double Mass = 0.0; ///< the leaf's tables' mass
  double AcceptanceRate = 0.0;
  double EffectiveSampleSize = 0.0;
  double StepLength = 0.0; ///< world units
  double CellSize = 0.0;   ///< the characteristic cell size h
  std::uint64_t Seed = 0;  ///< the leaf's streams' seed
  bool Independent = false;
  bool ByBlocks = false; ///< drawn by blocks (MetropolisSamplerBlocks.h): no pilots, no tables
  bool Chosen = false;   ///< SamplingMethod Automatic chose by the pilots (Choice)
  metropolis::MethodChoice Choice;
  std::unique_ptr<PointArrays> Points; ///< a data-set input's points (composites: shared)
};

/// Every leaf's report, and for a composite input the one set of arrays all leaves wrote.
struct RunResult
{
  bool Ok = false; ///< false on an error, an abort or lack of memory
  std::vector<PassReport> Reports;
  std::unique_ptr<PointArrays> Shared;
};

/// The arrays of one data set's n points (bounds the points', h its characteristic cell
/// size: single or double precision by OutputPointsPrecision), the filter's last output's
/// arrays where nobody else holds them; null, with an error, when they cannot fit in
/// memory (FitsInMemory).
std::unique_ptr<PointArrays> NewLeafArrays(const SamplerExecution& e,
  vtkIdType n,
  const double bounds[6],
  double h);

/// Each leaf's port-1 output (the input's structure and arrays), bounds (widening the
/// piece's) and tables; returns the mass of this piece's leaves, or nothing (with an
/// error) when out of memory.
std::optional<double> PrepareLeaves(SamplerExecution& e);

/// The share of this piece's points (share) over its leaves by mass, then every leaf's
/// pass, each with its own streams.
RunResult RunLeaves(SamplerExecution& e, const RankShare& share);

} // namespace sampler
} // namespace metropolis

#endif
