// A run of vtkParticleImageAccumulator (one execution, or the passes and sweeps of a
// streamed run, NumberOfPasses > 1) as begin / accumulate a pass / finish, with what it
// adds up between executions: the pixels' sums, z_max from the grid and from the points,
// the points' tally. The attenuated model may need a second sweep over the passes: for the
// pixels whose line misses the grid's support, whose z_max only all the points give.
#ifndef ParticleImageRun_h
#define ParticleImageRun_h

#include "Core/EmissionAbsorption.h"
#include "Core/ParticleAccumulator.h"
#include "MetropolisSupportDepth.h"
#include "ParticleImageInputs.h"
#include "ParticleImageReduction.h"
#include "ParticleImageWriter.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkInformation;

namespace metropolis
{

class ParticleImageRun
{
public:
  bool Active = false; ///< a run is in progress: the next execution continues it
  int Sweep = 0;       ///< 0: all pixels; 1: the pixels that needed z_max from the points
  int Pass = 0;        ///< the pass the next execution asks the sampler for
  PixelSums Sums;
  /// EmissionAbsorption: the passes' pictures summed (their mean once all are in), the
  /// passes composited, and the largest optical depth a point stood for.
  EmissionAbsorptionImage Emission;
  int EmissionPasses = 0;
  double LargestShare = 0.0;
  bool Colored = false;
  std::vector<double> FromGrid;   ///< z_max from the grid, -inf where the line misses it
  std::vector<double> FromPoints; ///< the points' largest depth per pixel so far
  PointTally Tally;               ///< this rank's points, all passes, and those left out
  std::int64_t SupportCells = -1;
  const char* ZMaxFrom = nullptr;
  int ObliqueSources = 0; ///< Source leaves left out of z_max from the grid (oblique images)

  /// Per-pixel working space of one execution, kept with its memory between runs.
  struct ScratchBuffers
  {
    std::vector<double> Depth;                  ///< a leaf's largest point depth per pixel
    std::vector<std::vector<double>> Densities; ///< a float Density as doubles, per leaf
    CompositeScratch Composite;                 ///< EmissionAbsorption's sorted points
  };
  ScratchBuffers Scratch;
  ImageBuffers Image;
  /// The Source leaves' support cells, kept while a leaf does not change (a new camera
  /// only rasterises them again).
  std::vector<SupportMaskCache> Masks;

  /// A fresh run; the per-pixel buffers keep their memory (a run of the same image size
  /// then touches no new pages: what a render view's picture needs frame after frame).
  void Reset();

  /// After every execution: continue with the next pass, or end the run (an error, an
  /// abort, the last pass). Other consumers of the sampler must not get the last pass as
  /// if it were the whole output: the whole is asked for again (the sampler re-executes
  /// if they update).
  void EndExecution(vtkInformation* request, vtkInformation* inputInfo, bool continuing);

  bool FirstExecution() const { return this->Sweep == 0 && this->Pass == 0; }

  /// First execution, local part: the model, and z_max from the grid (the largest over the
  /// Source's leaves, as over ranks). False with `error` if the Source has no density.
  bool BeginLocal(const ParticleImageExecution& e,
    RenderingModel model,
    bool fastPaths,
    std::string& error);

  /// First execution, after the checkpoint: z_max and the colour decision reduced over
  /// the ranks, fresh sums (counting the attenuated model's points with countAttenuated);
  /// the first sweep weights the pixels whose line meets the support, the others (NaN)
  /// wait for the points' z_max.
  void BeginShared(ParticleImageExecution& e, bool countAttenuated);

  /// Add this execution's points: in the first sweep all of them (and their depths); in
  /// the second only the pixels waiting for z_max gain weight, and the points are not
  /// counted again.
  void AccumulatePass(const ParticleImageExecution& e, double attenuation);

  enum class Next
  {
    Pass,  ///< the pipeline executes again with the next pass of this sweep
    Sweep, ///< again from pass 0, for the pixels that need the points' z_max
    Image  ///< all points are in: write the image
  };

  /// After a pass: the next pass, the second sweep (streamed; unstreamed it runs now, all
  /// points being here) or the image, with each pixel's final z_max.
  Next FinishPass(const ParticleImageExecution& e, int passes, double attenuation);

  /// The per-pixel sums and the tally added over the ranks (every rank then holds the
  /// whole image); returns the tally of all ranks.
  PointTally ReduceOverRanks(const ParticleImageExecution& e);

  /// What the image is formed from, with the tally of all ranks.
  ImageSums Finished(const PointTally& total) const
  {
    ImageSums image{ &this->Sums, total, this->ZMaxFrom, this->SupportCells };
    if (this->Emitting())
    {
      image.Emission = &this->Emission;
      image.OpticalDepthPerPoint = this->LargestShare;
    }
    return image;
  }

private:
  bool Attenuated() const { return this->Sums.Model == RenderingModel::AttenuatedIlluminant; }
  bool Emitting() const { return this->Sums.Model == RenderingModel::EmissionAbsorption; }
  /// Adds the points of e to the sums; returns the points it left out.
  PointTally AccumulatePoints(const ParticleImageExecution& e, double attenuation);
};

} // namespace metropolis

#endif
