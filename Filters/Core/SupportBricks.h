// The cells of an image where rho > 0 somewhere (a cell with a positive corner), block by
// block: the blocks of the draws by blocks (8^3 cells). A block without such a cell (its
// bound is 0) or with only such cells takes four bytes, any other its 64 (bit i of byte
// jj + 8 kk: its cell (i, jj, kk)). The support of z_max (port 1's Density,
// MetropolisSupportMask) is found this way in the blocks' own pass: on the 512^3 tornado
// 85% of the blocks have none and 11% all, so the cells' support takes 1.7 MB, where one
// bit a cell took 16.7 MB of fresh memory in the set-up (up to 17 ms of page faults on the
// development VM, issue 28); one bit a cell is made from it when z_max asks
// (CellBitsOf, MetropolisSupportMask.h).
#ifndef MetropolisSupportBricks_h
#define MetropolisSupportBricks_h

#include "LargeAllocation.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace metropolis
{

class SupportBricks
{
public:
  static constexpr std::int64_t Edge = 8; ///< cells along a block's edge (BlockCells)
  static constexpr std::uint32_t None = 0, All = 1;

  /// cells[a] cells along axis a in blocks of Edge (count[a] of them, the last ones
  /// partial); every block row is then written once (AddRow), from any thread.
  void Start(const std::int64_t cells[3], const std::int64_t count[3])
  {
    for (int a = 0; a < 3; ++a)
    {
      this->Cells[a] = cells[a];
      this->Count[a] = count[a];
    }
    this->State =
      LargeVector<std::uint32_t>(static_cast<std::size_t>(count[0] * count[1] * count[2]));
    this->RowBytes.clear();
    this->RowBytes.resize(static_cast<std::size_t>(count[1] * count[2]));
  }

  /// Block row r (= by + Count[1] bz) from the pair bits of its vertex rows (RowPairBits:
  /// bit i of vertex row (j, k) set where vertex i or i + 1 has rho > 0), `words` a row,
  /// row (j - 8 by, k - 8 bz) at pairs + words (j - 8 by + 9 (k - 8 bz)), and its blocks'
  /// bounds (bound[bx]: 0 where no vertex has rho > 0). A cell is set where one of its four
  /// rows of two corners has its bit.
  void AddRow(std::int64_t r, const std::uint64_t* pairs, std::int64_t words, const double* bound)
  {
    const std::int64_t by = r % this->Count[1], bz = r / this->Count[1];
    const std::int64_t rows = std::min(Edge, this->Cells[1] - Edge * by);
    const std::int64_t planes = std::min(Edge, this->Cells[2] - Edge * bz);
    std::uint32_t* state = this->State.data() + r * this->Count[0];
    std::vector<std::uint8_t> bytes;
    std::uint8_t brick[Edge * Edge];
    for (std::int64_t bx = 0; bx < this->Count[0]; ++bx)
    {
      if (!(bound[bx] > 0.0))
      {
        state[bx] = None; // no vertex of the block has rho > 0
        continue;
      }
      const std::int64_t i0 = Edge * bx;
      const unsigned across = static_cast<unsigned>(std::min(Edge, this->Cells[0] - i0));
      const std::uint64_t lanes = (std::uint64_t(1) << across) - 1;
      const std::int64_t w = i0 / 64; // a block's cells never straddle two words (64 = 8 x 8)
      const unsigned shift = static_cast<unsigned>(i0 % 64);
      bool all = true; // every cell of the block inside the grid set
      for (std::int64_t kk = 0; kk < Edge; ++kk)
      {
        for (std::int64_t jj = 0; jj < Edge; ++jj)
        {
          std::uint8_t cells = 0;
          if (kk < planes && jj < rows)
          {
            const std::uint64_t* a = pairs + words * (jj + (Edge + 1) * kk);
            const std::uint64_t* b = a + words;              // (j + 1, k)
            const std::uint64_t* c = a + words * (Edge + 1); // (j, k + 1)
            const std::uint64_t* d = c + words;              // (j + 1, k + 1)
            cells = static_cast<std::uint8_t>(((a[w] | b[w] | c[w] | d[w]) >> shift) & lanes);
            all = all && cells == lanes;
          }
          brick[jj + Edge * kk] = cells;
        }
      }
      if (all)
      {
        state[bx] = All;
        continue;
      }
      state[bx] = 2 + static_cast<std::uint32_t>(bytes.size() / (Edge * Edge));
      bytes.insert(bytes.end(), brick, brick + Edge * Edge);
    }
    if (!bytes.empty())
    {
      this->RowBytes[static_cast<std::size_t>(r)].reset(new std::uint8_t[bytes.size()]);
      std::copy(bytes.begin(), bytes.end(), this->RowBytes[static_cast<std::size_t>(r)].get());
    }
  }

  /// The cells i0 .. i0 + 7 (bit i - i0; cells past the grid unset) of cell row (j, k),
  /// i0 a multiple of 8.
  std::uint8_t Byte(std::int64_t i0, std::int64_t j, std::int64_t k) const
  {
    const std::int64_t bx = i0 / Edge, by = j / Edge, bz = k / Edge;
    const std::int64_t r = by + this->Count[1] * bz;
    const std::uint32_t s = this->State[static_cast<std::size_t>(bx + this->Count[0] * r)];
    if (s == None)
    {
      return 0;
    }
    if (s == All)
    {
      const std::int64_t across = std::min(Edge, this->Cells[0] - i0);
      return static_cast<std::uint8_t>((1u << across) - 1);
    }
    return this->RowBytes[static_cast<std::size_t>(r)]
      .get()[Edge * Edge * (s - 2) + (j % Edge) + Edge * (k % Edge)];
  }
  /// Whether block row r has a block with a cell set (a row of cells in it may, then).
  bool RowAny(std::int64_t r) const
  {
    const std::uint32_t* state = this->State.data() + r * this->Count[0];
    return std::any_of(state, state + this->Count[0], [](std::uint32_t s) { return s != None; });
  }
  bool Cell(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return ((this->Byte(i - i % Edge, j, k) >> (i % Edge)) & 1u) != 0;
  }
  /// The block's state: None, All, or 2 + the index of its 64 bytes in its row's.
  std::uint32_t StateOf(std::int64_t bx, std::int64_t by, std::int64_t bz) const
  {
    return this->State[static_cast<std::size_t>(bx + this->Count[0] * (by + this->Count[1] * bz))];
  }
  /// Bytes held (the states and the partial blocks' bits).
  std::size_t MemoryBytes() const
  {
    std::size_t bytes = this->State.size() * sizeof(std::uint32_t) +
                        this->RowBytes.size() * sizeof(std::unique_ptr<std::uint8_t[]>);
    for (std::int64_t r = 0; r < static_cast<std::int64_t>(this->RowBytes.size()); ++r)
    {
      const std::uint32_t* state = this->State.data() + r * this->Count[0];
      bytes += static_cast<std::size_t>(
        Edge * Edge *
        std::count_if(state, state + this->Count[0], [](std::uint32_t s) { return s > All; }));
    }
    return bytes;
  }

  std::int64_t Cells[3] = { 0, 0, 0 }; ///< cells along each axis
  std::int64_t Count[3] = { 0, 0, 0 }; ///< blocks along each axis

private:
  LargeVector<std::uint32_t> State;                      ///< per block (x fastest)
  std::vector<std::unique_ptr<std::uint8_t[]>> RowBytes; ///< per block row, its partial blocks'
};

} // namespace metropolis

#endif
