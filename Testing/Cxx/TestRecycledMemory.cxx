// Unit tests of RecycledMemory (Filters/Core/RecycledMemory.h), without a pipeline: a
// released block is handed to the next round that asks for its size, and only then; at
// most the last round's sizes wait; a round frees what it did not take; a block released
// after its pool is gone, or too small to pool, is freed. TestRecycledMemorySanitized runs
// the same under AddressSanitizer (a block handed out twice, or used after it was freed,
// stops it).
#include "Core/RecycledMemory.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

using metropolis::RecycledMemory;

namespace
{
constexpr std::size_t MiB = std::size_t(1) << 20;

/// Fills `bytes` bytes with a pattern of `seed` and checks it reads back.
bool WriteAndCheck(void* block, std::size_t bytes, std::uint32_t seed)
{
  auto* words = static_cast<std::uint32_t*>(block);
  const std::size_t n = bytes / sizeof(std::uint32_t);
  for (std::size_t i = 0; i < n; ++i)
  {
    words[i] = seed ^ static_cast<std::uint32_t>(i * 2654435761u);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (words[i] != (seed ^ static_cast<std::uint32_t>(i * 2654435761u)))
    {
      return false;
    }
  }
  return true;
}
} // namespace

// The blocks an output let go are the next round's, size for size; each is handed out once
// (two of the same size go to two callers).
TEST(RecycledMemory, ReleasedBlocksAreTakenByTheNextRoundOfTheirSizes)
{
  const std::size_t out = RecycledMemory::BlocksOut();
  auto pool = RecycledMemory::Create();
  pool->BeginRound();
  void* a = pool->Allocate(8 * MiB);
  void* b = pool->Allocate(8 * MiB);
  void* c = pool->Allocate(12 * MiB + 3);
  pool->EndRound();
  EXPECT_EQ(RecycledMemory::BlocksOut(), out + 3);
  EXPECT_EQ(pool->GetFigures().Allocated, 3u);
  ASSERT_TRUE(WriteAndCheck(a, 8 * MiB, 1) && WriteAndCheck(b, 8 * MiB, 2) &&
              WriteAndCheck(c, 12 * MiB + 3, 3));
  RecycledMemory::Release(a);
  RecycledMemory::Release(b);
  RecycledMemory::Release(c);
  EXPECT_EQ(RecycledMemory::BlocksOut(), out);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 3u);
  EXPECT_EQ(pool->GetFigures().KeptBytes, 8 * MiB + 8 * MiB + 14 * MiB); // 2 MiB granules

  pool->BeginRound();
  void* c2 = pool->Allocate(12 * MiB + 3);
  void* a2 = pool->Allocate(8 * MiB);
  void* b2 = pool->Allocate(8 * MiB);
  pool->EndRound();
  EXPECT_EQ(c2, c);
  EXPECT_TRUE((a2 == a && b2 == b) || (a2 == b && b2 == a));
  EXPECT_NE(a2, b2);
  const RecycledMemory::Figures f = pool->GetFigures();
  EXPECT_EQ(f.Taken, 3u);
  EXPECT_EQ(f.Allocated, 3u);
  EXPECT_EQ(f.KeptBlocks, 0u);
  // Whatever MADV_FREE did to the pages, they are the caller's now.
  EXPECT_TRUE(WriteAndCheck(a2, 8 * MiB, 4) && WriteAndCheck(b2, 8 * MiB, 5) &&
              WriteAndCheck(c2, 12 * MiB + 3, 6));
  RecycledMemory::Release(a2);
  RecycledMemory::Release(b2);
  RecycledMemory::Release(c2);
}

// A block of another size is not taken (a larger request gets new memory; a smaller one
// too: the pool does not hand out blocks it would have to split).
TEST(RecycledMemory, AnotherSizeGetsNewMemory)
{
  auto pool = RecycledMemory::Create();
  pool->BeginRound();
  void* a = pool->Allocate(8 * MiB);
  pool->EndRound();
  RecycledMemory::Release(a);
  ASSERT_EQ(pool->GetFigures().KeptBlocks, 1u);
  pool->BeginRound();
  void* larger = pool->Allocate(10 * MiB);
  void* smaller = pool->Allocate(6 * MiB);
  EXPECT_NE(larger, a);
  EXPECT_NE(smaller, a);
  EXPECT_EQ(pool->GetFigures().Taken, 0u);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 1u); // until the round ends
  EXPECT_TRUE(WriteAndCheck(larger, 10 * MiB, 7) && WriteAndCheck(smaller, 6 * MiB, 8));
  pool->EndRound();
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 0u); // not taken in the round: freed
  RecycledMemory::Release(larger);
  RecycledMemory::Release(smaller);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 2u); // the last round's sizes
}

// At most one output's worth waits: released blocks beyond the last round's sizes are
// freed. A round that asks for nothing (its arrays written again in place) frees what
// waits too, but keeps the sizes: a later release of them is kept again.
TEST(RecycledMemory, AtMostTheLastRoundsSizesWait)
{
  auto pool = RecycledMemory::Create();
  pool->BeginRound();
  void* first = pool->Allocate(8 * MiB);
  pool->EndRound();
  pool->BeginRound();
  void* second = pool->Allocate(8 * MiB); // the first is still held somewhere
  pool->EndRound();
  RecycledMemory::Release(first);
  RecycledMemory::Release(second);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 1u); // one 8 MiB block asked for in the last round
  pool->BeginRound();
  void* third = pool->Allocate(8 * MiB);
  pool->EndRound();
  EXPECT_TRUE(third == first || third == second);
  EXPECT_EQ(pool->GetFigures().Taken, 1u);
  RecycledMemory::Release(third);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 1u);
  pool->BeginRound();
  pool->EndRound(); // asked for nothing: what waits is freed
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 0u);
  pool->BeginRound();
  void* fourth = pool->Allocate(8 * MiB); // new memory
  pool->EndRound();
  EXPECT_EQ(pool->GetFigures().Allocated, 3u);
  pool->BeginRound();
  pool->EndRound(); // the sizes stay
  RecycledMemory::Release(fourth);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 1u);
}

// Released after its pool is gone, a block is freed (and its record with it); so is one
// too small to pool, and a null pointer is ignored.
TEST(RecycledMemory, BlocksOutliveTheirPoolAndSmallOnesAreNotPooled)
{
  const std::size_t out = RecycledMemory::BlocksOut();
  void* orphan = nullptr;
  {
    auto pool = RecycledMemory::Create();
    pool->BeginRound();
    orphan = pool->Allocate(8 * MiB);
    void* kept = pool->Allocate(16 * MiB);
    pool->EndRound();
    RecycledMemory::Release(kept); // waits in the pool; freed with it
    EXPECT_EQ(pool->GetFigures().KeptBlocks, 1u);
  }
  EXPECT_EQ(RecycledMemory::BlocksOut(), out + 1);
  EXPECT_TRUE(WriteAndCheck(orphan, 8 * MiB, 9));
  RecycledMemory::Release(orphan);
  EXPECT_EQ(RecycledMemory::BlocksOut(), out);
  RecycledMemory::Release(nullptr);

  auto pool = RecycledMemory::Create();
  pool->BeginRound();
  void* small = pool->Allocate(RecycledMemory::PooledMinimum - 1);
  EXPECT_TRUE(WriteAndCheck(small, RecycledMemory::PooledMinimum - 1, 10));
  pool->EndRound();
  EXPECT_EQ(RecycledMemory::BlocksOut(), out);
  RecycledMemory::Release(small);
  EXPECT_EQ(pool->GetFigures().KeptBlocks, 0u);
}

// Blocks released from several threads at once all come back once.
TEST(RecycledMemory, ConcurrentReleases)
{
  constexpr int blocks = 32;
  auto pool = RecycledMemory::Create();
  std::vector<void*> memory(blocks);
  pool->BeginRound();
  for (int i = 0; i < blocks; ++i)
  {
    memory[static_cast<std::size_t>(i)] = pool->Allocate(4 * MiB);
  }
  pool->EndRound();
#pragma omp parallel for num_threads(4) schedule(static, 1)
  for (int i = 0; i < blocks; ++i)
  {
    RecycledMemory::Release(memory[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(pool->GetFigures().KeptBlocks, static_cast<std::size_t>(blocks));
  pool->BeginRound();
  std::vector<void*> again(blocks);
  for (int i = 0; i < blocks; ++i)
  {
    again[static_cast<std::size_t>(i)] = pool->Allocate(4 * MiB);
  }
  pool->EndRound();
  std::sort(memory.begin(), memory.end());
  std::sort(again.begin(), again.end());
  EXPECT_EQ(again, memory); // each block once
  for (void* p : again)
  {
    RecycledMemory::Release(p);
  }
}
