// The accumulator's collectives over the ranks of a distributed execution: the checkpoint
// every rank passes, z_max and the colour decision at the start of a run, the per-pixel
// sums and the point counts at its end. Every rank calls them in the same order.
#ifndef ParticleImageReduction_h
#define ParticleImageReduction_h

#include "Core/ParticleAccumulator.h"

#include <vtkMultiProcessController.h>

#include <cstddef>
#include <cstdint>
#include <vector>

class vtkObject;

namespace metropolis
{

/// Element-wise reduction of a vector over the ranks, in place.
template<class T>
void ReduceVector(vtkMultiProcessController* controller, std::vector<T>& v, int operation)
{
  if (v.empty())
  {
    return;
  }
  std::vector<T> r(v.size());
  controller->AllReduce(v.data(), r.data(), static_cast<vtkIdType>(v.size()), operation);
  v.swap(r);
}

/// Every rank of a distributed execution passes this once, with whether it failed: all
/// fail if one does. A rank that leaves before it (an error) passes it on its way out.
class RankCheckpoint
{
public:
  RankCheckpoint(vtkObject* self, vtkMultiProcessController* controller)
    : Self(self)
    , Controller(controller)
  {
  }
  ~RankCheckpoint();
  RankCheckpoint(const RankCheckpoint&) = delete;
  RankCheckpoint& operator=(const RankCheckpoint&) = delete;
  /// True when no rank failed.
  bool Pass(bool failed);

private:
  vtkObject* Self;
  vtkMultiProcessController* Controller;
  bool Checked = false;
};

/// The support's cells of all ranks (-1 stays -1: no Source).
std::int64_t SupportCellsOverRanks(vtkMultiProcessController* controller, std::int64_t cells);

/// A colour image only if every rank that has points has colours.
bool ColoredOnAllRanks(vtkMultiProcessController* controller, bool colored, bool hasPoints);

/// The points of a run and those it left out (outside the plane, behind the occluder).
struct PointTally
{
  std::uint64_t Points = 0;
  std::uint64_t Outside = 0;
  std::uint64_t Occluded = 0;
};

/// The per-pixel sums and the tally added over the ranks (every rank then holds the whole
/// image); returns the tally of all ranks. With colours, a rank whose points all missed
/// takes part with zero colour sums.
PointTally ReduceImage(vtkMultiProcessController* controller,
  PixelSums& sums,
  bool colored,
  std::size_t pixels,
  const PointTally& local);

} // namespace metropolis

#endif
