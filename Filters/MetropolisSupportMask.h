// The support of a source's density for z_max (MetropolisSupportDepth): the cells where
// rho > 0 somewhere, from its cell array "Density", or from its point array "Density" (a
// cell with a positive corner), without the cells that carry no density (ghosts owned by
// another piece, blanked cells, cells a finer AMR level covers).
#ifndef MetropolisSupportMask_h
#define MetropolisSupportMask_h

#include "Core/LargeAllocation.h"
#include "Core/SupportBricks.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <string>
#include <vector>

class vtkDataSet;

namespace metropolis
{

/// One flag a point (a byte): huge pages, and not zeroed when allocated by size (every
/// flag is then written).
using CellFlags = std::vector<unsigned char, LargeAllocator<unsigned char>>;

/// One bit a cell, in words of 64 (cell c is bit c % 64 of word c / 64): a 1024^3 volume's
/// mask is 128 MB, where a byte a cell was 1 GB whose fresh pages the kernel's zeroing made
/// most of a first still render.
class CellBits
{
public:
  CellBits() = default;
  /// n cells, none set (the words zeroed on `threads` threads).
  CellBits(std::size_t n, int threads);
  std::size_t size() const { return this->Size; }
  bool empty() const { return this->Size == 0; }
  bool operator[](std::size_t c) const { return ((this->Words[c >> 6] >> (c & 63)) & 1u) != 0; }
  /// Clears cell c (no other thread writing its word).
  void Clear(std::size_t c) { this->Words[c >> 6] &= ~(std::uint64_t(1) << (c & 63)); }
  /// How many cells are set, on `threads` threads.
  std::int64_t CountSet(int threads) const;
  /// Word w (cells 64 w .. 64 w + 63), for writers.
  std::uint64_t* Word(std::size_t w) { return this->Words.data() + w; }
  /// The number of words, and word w's cells (bit b: cell 64 w + b), for readers.
  std::size_t WordCount() const { return this->Words.size(); }
  std::uint64_t WordAt(std::size_t w) const { return this->Words[w]; }
  /// Cells first .. first + 63 as bits 0 .. 63 (cells past the end read as unset).
  std::uint64_t Bits64(std::size_t first) const
  {
    const std::size_t w = first >> 6;
    const unsigned o = static_cast<unsigned>(first & 63);
    if (w >= this->Words.size())
    {
      return 0;
    }
    std::uint64_t bits = this->Words[w] >> o;
    if (o != 0 && w + 1 < this->Words.size())
    {
      bits |= this->Words[w + 1] << (64 - o);
    }
    return bits;
  }

private:
  std::vector<std::uint64_t, LargeAllocator<std::uint64_t>> Words;
  std::size_t Size = 0;
};

/// The flags of the consecutive cells first, first + 1, ... written into a CellBits a word
/// at a time: a word the run covers whole is stored, a word it shares with another run (at
/// its ends) ORed atomically, so that runs on different threads may meet inside a word.
class CellBitRun
{
public:
  CellBitRun(CellBits& bits, std::size_t first)
    : Bits(bits)
    , Cell(first)
    , Whole((first & 63) == 0)
  {
  }
  CellBitRun(const CellBitRun&) = delete;
  CellBitRun& operator=(const CellBitRun&) = delete;
  /// The last word, shared with whatever run follows.
  ~CellBitRun()
  {
    if ((this->Cell & 63) != 0 && this->Pending != 0)
    {
      __atomic_fetch_or(this->Bits.Word(this->Cell >> 6), this->Pending, __ATOMIC_RELAXED);
    }
  }
  /// The next cell's flag.
  void Push(bool flag)
  {
    this->Pending |= static_cast<std::uint64_t>(flag) << (this->Cell & 63);
    if ((++this->Cell & 63) == 0) // its word is complete
    {
      std::uint64_t* word = this->Bits.Word((this->Cell - 1) >> 6);
      if (this->Whole)
      {
        if (this->Pending != 0)
        {
          *word = this->Pending; // this run's alone
        }
      }
      else if (this->Pending != 0)
      {
        __atomic_fetch_or(word, this->Pending, __ATOMIC_RELAXED);
      }
      this->Pending = 0;
      this->Whole = true;
    }
  }

  /// The next `count` cells' flags (1 to 64 of them), bit b of `bits` for the b-th; the bits
  /// at and above `count` must be 0.
  void PushBits(std::uint64_t bits, unsigned count)
  {
    const unsigned offset = static_cast<unsigned>(this->Cell & 63);
    this->Pending |= bits << offset;
    if (offset + count >= 64) // the current word is complete
    {
      std::uint64_t* word = this->Bits.Word(this->Cell >> 6);
      if (this->Pending != 0)
      {
        if (this->Whole)
        {
          *word = this->Pending; // this run's alone
        }
        else
        {
          __atomic_fetch_or(word, this->Pending, __ATOMIC_RELAXED);
        }
      }
      this->Pending = offset != 0 ? bits >> (64 - offset) : 0;
      this->Whole = true;
    }
    this->Cell += count;
  }

  /// The next n cells' flags (bytes, 0 or not), 64 at a time where the words allow.
  void PushFlags(const unsigned char* flags, std::size_t n)
  {
    std::size_t i = 0;
    for (; i < n && (this->Cell & 63) != 0; ++i)
    {
      this->Push(flags[i] != 0);
    }
    for (; i + 64 <= n; i += 64)
    {
      // A whole word of this run's: the flags packed and stored.
      *this->Bits.Word(this->Cell >> 6) = PackFlags(flags + i);
      this->Cell += 64;
    }
    for (; i < n; ++i)
    {
      this->Push(flags[i] != 0);
    }
  }
  /// Bit b = flags[b] != 0, b in [0, 64).
  static std::uint64_t PackFlags(const unsigned char* flags)
  {
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    std::uint64_t word = 0;
    for (int q = 0; q < 4; ++q)
    {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(flags + 16 * q));
      const int zeros = _mm_movemask_epi8(_mm_cmpeq_epi8(v, zero));
      word |= static_cast<std::uint64_t>(~zeros & 0xffff) << (16 * q);
    }
    return word;
#else
    std::uint64_t word = 0;
    for (int b = 0; b < 64; ++b)
    {
      word |= static_cast<std::uint64_t>(flags[b] != 0) << b;
    }
    return word;
#endif
  }

private:
  CellBits& Bits;
  std::size_t Cell;
  bool Whole; ///< the run covers the current word from its first cell
  std::uint64_t Pending = 0;
};

/// The cells of one row of an image's cells, cellsX of them from cell `first`, from the
/// pair bits (a cell's two vertices along x, 64 cells a word) of its four vertex rows
/// (j, k), (j + 1, k), (j, k + 1), (j + 1, k + 1): a cell is set where one of its eight
/// corners is.
inline void PushCellRow(CellBits& mask,
  std::size_t first,
  std::int64_t cellsX,
  const std::uint64_t* a,
  const std::uint64_t* b,
  const std::uint64_t* c,
  const std::uint64_t* d)
{
  CellBitRun row(mask, first);
  for (std::int64_t w = 0; 64 * w < cellsX; ++w)
  {
    const unsigned count = static_cast<unsigned>(std::min<std::int64_t>(64, cellsX - 64 * w));
    const std::uint64_t lanes = count == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << count) - 1;
    row.PushBits((a[w] | b[w] | c[w] | d[w]) & lanes, count);
  }
}

/// One bit a cell from the cells' support block by block (the draws by blocks' set-up),
/// on `threads` threads: cell (i, j, k) of the image is bit i + cells[0] (j + cells[1] k).
CellBits CellBitsOf(const SupportBricks& bricks, int threads);

/// Per-cell flags, or why there are none.
struct SupportFlags
{
  CellBits Values;
  std::string Error;
  bool Ok = true;
};

/// mask[c] set where rho > 0 somewhere in cell c: its cell Density, or one of its corners'
/// point Density (rho >= 0 interpolates to 0 only if every corner is 0), ghosts left out.
SupportFlags SupportMask(vtkDataSet* source, int threads);

} // namespace metropolis

#endif
