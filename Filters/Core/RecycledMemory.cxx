#include "RecycledMemory.h"

#include "LargeAllocation.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <unordered_map>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace metropolis
{
namespace
{
/// Every pooled block handed out and not yet released, with its pool. One mutex guards it
/// and every pool's Kept, Budget and counts. Never destroyed: arrays may be freed during
/// the process's exit, after static objects are gone.
struct Registry
{
  struct Record
  {
    std::weak_ptr<RecycledMemory> Pool;
    std::size_t Bytes;
  };
  std::mutex Lock;
  std::unordered_map<void*, Record> Out;
};

Registry& TheRegistry()
{
  static Registry* registry = new Registry;
  return *registry;
}
} // namespace

std::shared_ptr<RecycledMemory> RecycledMemory::Create()
{
  return std::shared_ptr<RecycledMemory>(new RecycledMemory);
}

RecycledMemory::~RecycledMemory()
{
  std::vector<Block> kept;
  {
    std::lock_guard<std::mutex> hold(TheRegistry().Lock);
    kept.swap(this->Kept);
  }
  for (const Block& b : kept)
  {
    std::free(b.Memory);
  }
}

void* RecycledMemory::Allocate(std::size_t bytes)
{
  if (bytes < PooledMinimum)
  {
    return AllocateLarge(bytes);
  }
  const std::size_t size = LargeAllocationSize(bytes);
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> hold(registry.Lock);
  this->Asked.push_back(size);
  void* memory = nullptr;
  const auto found = std::find_if(
    this->Kept.begin(), this->Kept.end(), [size](const Block& b) { return b.Bytes == size; });
  if (found != this->Kept.end())
  {
    memory = found->Memory;
    this->Kept.erase(found);
    this->Counts.Taken += 1;
  }
  else
  {
    memory = AllocateLarge(size);
    this->Counts.Allocated += 1;
  }
  registry.Out[memory] = Registry::Record{ this->weak_from_this(), size };
  return memory;
}

void RecycledMemory::Release(void* block)
{
  if (!block)
  {
    return;
  }
  Registry& registry = TheRegistry();
  std::shared_ptr<RecycledMemory> pool; // released after the lock: it may be the last owner
  {
    std::lock_guard<std::mutex> hold(registry.Lock);
    const auto record = registry.Out.find(block);
    if (record != registry.Out.end())
    {
      pool = record->second.Pool.lock();
      const std::size_t size = record->second.Bytes;
      registry.Out.erase(record);
      if (pool)
      {
        auto same = [size](const Block& b) { return b.Bytes == size; };
        const auto wanted = std::count(pool->Budget.begin(), pool->Budget.end(), size);
        const auto waiting = std::count_if(pool->Kept.begin(), pool->Kept.end(), same);
        if (waiting < wanted)
        {
#if defined(__linux__) && defined(MADV_FREE)
          madvise(block, size, MADV_FREE);
#endif
          pool->Kept.push_back(Block{ block, size });
          return;
        }
      }
    }
  }
  std::free(block);
}

void RecycledMemory::BeginRound()
{
  std::lock_guard<std::mutex> hold(TheRegistry().Lock);
  this->Asked.clear();
}

void RecycledMemory::EndRound()
{
  std::vector<Block> stale;
  {
    std::lock_guard<std::mutex> hold(TheRegistry().Lock);
    stale.swap(this->Kept);
    if (!this->Asked.empty())
    {
      this->Budget.swap(this->Asked);
      this->Asked.clear();
    }
  }
  for (const Block& b : stale)
  {
    std::free(b.Memory);
  }
}

RecycledMemory::Figures RecycledMemory::GetFigures() const
{
  std::lock_guard<std::mutex> hold(TheRegistry().Lock);
  Figures f = this->Counts;
  f.KeptBlocks = this->Kept.size();
  f.KeptBytes = 0;
  for (const Block& b : this->Kept)
  {
    f.KeptBytes += b.Bytes;
  }
  return f;
}

std::size_t RecycledMemory::BlocksOut()
{
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> hold(registry.Lock);
  return registry.Out.size();
}

} // namespace metropolis
