// The outputs of vtkMetropolisPointSampler from a run's reports: port 0's points and field
// data (a data set's, a composite's with one tuple per leaf, an empty MPI piece's) and
// port 1's density field. Every field-data array the sampler writes is written here.
#ifndef MetropolisSamplerOutput_h
#define MetropolisSamplerOutput_h

#include <cstdint>

namespace metropolis
{
namespace sampler
{

struct PointArrays;
struct RankShare;
struct RunResult;
struct SamplerExecution;

/// What a preview reports (MetropolisSamplerPreview).
struct PreviewFigures
{
  double TotalMass = 0.0;  ///< estimated from the candidates' acceptance
  double MassError = 0.0;  ///< its standard error
  double Acceptance = 0.0; ///< accepted / candidates
  double CellSize = 0.0;   ///< the cube root of a voxel's volume
  const double* Bounds = nullptr;
  std::uint64_t Seed = 0;
};

/// A preview's outputs: its points (Attach'ed) with the cloud's figures (EffectiveSampleSize
/// the number of points: they are independent), SamplingMethod "Preview", Preview = 1 and
/// TotalMassStandardError; port 1 the input's structure and arrays without Density, with
/// TotalMass and Preview.
void WritePreviewOutput(const SamplerExecution& e, PointArrays& points, const PreviewFigures& f);

/// A data-set input's outputs: its points (or an empty piece) and port 1.
void WriteDataSetOutput(const SamplerExecution& e, RunResult& run, const RankShare& share);

/// A composite input's outputs: the leaves' points as one cloud with CompositeIndex, the
/// whole's field data and the Leaf* arrays; port 1 with the input's structure.
/// pieceMass: this piece's leaves' mass.
void WriteCompositeOutput(const SamplerExecution& e,
  RunResult& run,
  const RankShare& share,
  double pieceMass);

/// An MPI piece with no leaves: no mass, no points, but the same arrays and the global
/// field data.
void WriteEmptyPiece(const SamplerExecution& e, const RankShare& share);

} // namespace sampler
} // namespace metropolis

#endif
