// Memory for outputs that are written in full once per execution, taken back when whoever
// held the last output lets it go, and handed to the next execution instead of fresh pages.
//
// A filter's output of millions of points cannot be written again in place while a
// downstream filter, a representation or a script still holds it. Its next output then
// needs new memory, and the kernel zeroes every fresh page of it first (about 3% of the
// default draws at 256^3). When the held output is let go, its blocks come back here
// (Release is the arrays' free function) and the next execution of the same sizes writes
// into them: the same peak memory, without the zeroing.
//
// What is kept is bounded. A pool keeps a released block only while the pool lives and
// only up to the sizes its last round (execution) asked for: at most one output's worth.
// A round frees, when it ends, the kept blocks it did not take. Kept blocks are advised
// MADV_FREE: the kernel may take their pages back under memory pressure without writing
// them anywhere (the next writer then gets zeroed pages), so what waits here between two
// executions costs nothing the system needs.
//
// Blocks below AllocateLarge's huge-page size (1 MiB since issue 28, stop 43; 4 MiB
// before) are not pooled: malloc already reuses them.
#ifndef RecycledMemory_h
#define RecycledMemory_h

#include "LargeAllocation.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace metropolis
{

class RecycledMemory : public std::enable_shared_from_this<RecycledMemory>
{
public:
  /// Pools live in shared pointers: a block's record refers to its pool weakly, so a block
  /// released after its pool is gone is simply freed.
  static std::shared_ptr<RecycledMemory> Create();
  ~RecycledMemory();
  RecycledMemory(const RecycledMemory&) = delete;
  RecycledMemory& operator=(const RecycledMemory&) = delete;

  /// At least `bytes` bytes (AllocateLarge's alignment and huge-page advice): a kept block
  /// of that size where there is one (its contents are whatever it held: the caller writes
  /// all of it), else a new one. Release it with Release only. Throws std::bad_alloc.
  void* Allocate(std::size_t bytes);

  /// A VTK array's free function (vtkAbstractArray::SetArrayFreeFunction, for memory from
  /// Allocate): the block goes back to its pool when the pool lives and keeps fewer blocks
  /// of its size than its last round asked for; else it is freed. Any thread may call it.
  static void Release(void* block);

  /// A round is one execution: Allocate between BeginRound and EndRound counts as asked
  /// for in it. EndRound frees the kept blocks the round did not take (also when it asked
  /// for nothing: its arrays were written again in place, and nothing held needs them),
  /// and, when it asked for anything, makes its sizes the ones kept from now on.
  void BeginRound();
  void EndRound();
  /// BeginRound on construction, EndRound on destruction (every way out of an execution).
  class Round
  {
  public:
    explicit Round(RecycledMemory& memory)
      : Memory(memory)
    {
      this->Memory.BeginRound();
    }
    ~Round() { this->Memory.EndRound(); }
    Round(const Round&) = delete;
    Round& operator=(const Round&) = delete;

  private:
    RecycledMemory& Memory;
  };

  struct Figures
  {
    std::uint64_t Taken = 0;     ///< Allocate calls answered with a kept block
    std::uint64_t Allocated = 0; ///< Allocate calls answered with new memory
    std::size_t KeptBlocks = 0;  ///< blocks waiting now
    std::size_t KeptBytes = 0;
  };
  Figures GetFigures() const;

  /// Pooled blocks of every pool handed out and not yet released (a diagnostic, for tests).
  static std::size_t BlocksOut();

  /// The smallest block that is pooled (AllocateLarge's huge-page path).
  static constexpr std::size_t PooledMinimum = LargeAllocationMinimum;

private:
  RecycledMemory() = default;
  struct Block
  {
    void* Memory;
    std::size_t Bytes;
  };
  std::vector<Block> Kept;         ///< released, waiting to be taken (guarded by the registry)
  std::vector<std::size_t> Budget; ///< sizes asked for by the last round that asked
  std::vector<std::size_t> Asked;  ///< sizes asked for in this round
  Figures Counts;
};

} // namespace metropolis

#endif
