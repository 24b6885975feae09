// The support mask of z_max (MetropolisSupportMask): one bit a cell.
//  - CellBits and CellBitRun: runs of random lengths, written on several threads cell by
//    cell, 64 flags at a time and in words of 1 to 64 bits, meet inside words and give
//    exactly the flags written; the count is theirs; Bits64 reads them back at any offset.
//  - FrontShell, a row 64 cells at a time: the cell-by-cell shell on odd sizes (rows that
//    share words, rows of exactly 64, rows of 1), every one of the 26 view directions.
//  - SupportMask on image data of odd sizes (rows that share words) from float, double and
//    integer point Density and from cell Density, with ghost cells: every cell's bit is
//    "rho > 0 at a corner (or in the cell), not a ghost", computed here cell by cell, on 1
//    and 3 threads.
#include "MetropolisSupportDepth.h"
#include "MetropolisSupportMask.h"

#include <vtkCellData.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

TEST(SupportMask, RunsOfBitsMeetInsideWords)
{
  std::mt19937_64 rng(3);
  const std::size_t n = 100003;
  std::vector<unsigned char> flags(n);
  for (auto& f : flags)
  {
    f = (rng() % 3 == 0) ? 1 : 0;
  }
  // Runs of 1 to 200 cells, a third pushed cell by cell, a third 64 flags at a time, a third
  // as words of bits.
  std::vector<std::size_t> starts{ 0 };
  while (starts.back() < n)
  {
    starts.push_back(std::min(n, starts.back() + 1 + rng() % 200));
  }
  for (int threads : { 1, 3 })
  {
    metropolis::CellBits bits(n, threads);
    const std::int64_t runs = static_cast<std::int64_t>(starts.size()) - 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::int64_t r = 0; r < runs; ++r)
    {
      const std::size_t first = starts[static_cast<std::size_t>(r)];
      const std::size_t end = starts[static_cast<std::size_t>(r) + 1];
      metropolis::CellBitRun run(bits, first);
      if (r % 3 == 1)
      {
        run.PushFlags(flags.data() + first, end - first);
      }
      else if (r % 3 == 2)
      {
        // Words of 1 to 64 bits, their lengths from the run's start.
        for (std::size_t c = first; c < end;)
        {
          const std::size_t count = std::min<std::size_t>(end - c, 1 + (c * 7 + r) % 64);
          std::uint64_t word = 0;
          for (std::size_t b = 0; b < count; ++b)
          {
            word |= static_cast<std::uint64_t>(flags[c + b] != 0) << b;
          }
          run.PushBits(word, static_cast<unsigned>(count));
          c += count;
        }
      }
      else
      {
        for (std::size_t c = first; c < end; ++c)
        {
          run.Push(flags[c] != 0);
        }
      }
    }
    std::int64_t expected = 0;
    for (std::size_t c = 0; c < n; ++c)
    {
      ASSERT_EQ(bits[c], flags[c] != 0) << "cell " << c << ", " << threads << " threads";
      expected += flags[c];
    }
    EXPECT_EQ(bits.CountSet(threads), expected);
    for (std::size_t first : { std::size_t(0),
           std::size_t(1),
           std::size_t(63),
           std::size_t(64),
           std::size_t(12345),
           n - 70,
           n - 64,
           n - 1 })
    {
      const std::uint64_t word = bits.Bits64(first);
      for (std::size_t b = 0; b < 64; ++b)
      {
        ASSERT_EQ((word >> b) & 1u, first + b < n ? flags[first + b] : 0u) << first << " + " << b;
      }
    }
    bits.Clear(5);
    EXPECT_FALSE(bits[5]);
  }
}

namespace
{
// Images whose rows of cells share words (66 and 128 cells a row), fill them (64), or are
// one cell long.
const int OddSizes[][3] = { { 67, 9, 5 }, { 65, 4, 3 }, { 129, 3, 4 }, { 2, 5, 3 } };

vtkNew<vtkImageData> OddImage(const int* size)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(size[0], size[1], size[2]);
  return image;
}

// The exact mask: a corner's value > 0 (NaN is not), not a ghost.
std::vector<bool> Expected(vtkImageData* image, const std::vector<double>& v, bool cells)
{
  int d[3];
  image->GetDimensions(d);
  std::vector<bool> mask;
  vtkUnsignedCharArray* ghosts = image->GetCellGhostArray();
  for (int k = 0; k + 1 < d[2]; ++k)
    for (int j = 0; j + 1 < d[1]; ++j)
      for (int i = 0; i + 1 < d[0]; ++i)
      {
        const vtkIdType c = i + (d[0] - 1) * (j + (d[1] - 1) * static_cast<vtkIdType>(k));
        bool any = false;
        if (cells)
        {
          any = v[static_cast<std::size_t>(c)] > 0;
        }
        for (int m = 0; m < 8 && !cells; ++m)
        {
          const int p = (i + (m & 1)) + d[0] * ((j + ((m >> 1) & 1)) + d[1] * (k + (m >> 2)));
          any = any || v[static_cast<std::size_t>(p)] > 0;
        }
        if (ghosts && (ghosts->GetValue(c) & vtkDataSetAttributes::DUPLICATECELL))
        {
          any = false;
        }
        mask.push_back(any);
      }
  return mask;
}
} // namespace

TEST(SupportMask, EveryCellOfAnOddImage)
{
  std::mt19937_64 rng(9);
  for (int test = 0; test < 16; ++test)
  {
    const int kind = test % 4; // float, double, int point Density; cell Density
    vtkNew<vtkImageData> image = OddImage(OddSizes[test / 4]);
    const bool cells = kind == 3;
    const vtkIdType n = cells ? image->GetNumberOfCells() : image->GetNumberOfPoints();
    std::vector<double> v(static_cast<std::size_t>(n));
    for (auto& x : v)
    {
      const auto r = rng() % 10;
      x = r < 2 ? 1.0 + static_cast<double>(rng() % 7) : (r == 2 ? -2.0 : 0.0); // -2: not > 0
    }
    vtkSmartPointer<vtkDataArray> density;
    if (kind == 1)
    {
      density = vtkSmartPointer<vtkDoubleArray>::New();
    }
    else if (kind == 2)
    {
      density = vtkSmartPointer<vtkIntArray>::New();
    }
    else
    {
      density = vtkSmartPointer<vtkFloatArray>::New();
    }
    density->SetName("Density");
    density->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      density->SetTuple1(i, v[static_cast<std::size_t>(i)]);
    }
    if (kind == 0)
    {
      density->SetTuple1(7, std::nan("")); // NaN is not positive
      v[7] = 0.0;
    }
    (cells ? static_cast<vtkDataSetAttributes*>(image->GetCellData()) : image->GetPointData())
      ->AddArray(density);
    image->AllocateCellGhostArray();
    const vtkIdType cellCount = image->GetNumberOfCells();
    image->GetCellGhostArray()->SetValue(130 % cellCount, vtkDataSetAttributes::DUPLICATECELL);
    image->GetCellGhostArray()->SetValue(131 % cellCount, vtkDataSetAttributes::DUPLICATECELL);
    const std::vector<bool> expected = Expected(image, v, cells);
    for (int threads : { 1, 3 })
    {
      const metropolis::SupportFlags mask = metropolis::SupportMask(image, threads);
      ASSERT_TRUE(mask.Ok) << mask.Error;
      ASSERT_EQ(mask.Values.size(), expected.size());
      std::int64_t set = 0;
      for (std::size_t c = 0; c < expected.size(); ++c)
      {
        ASSERT_EQ(mask.Values[c], expected[c])
          << "kind " << kind << ", size " << test / 4 << ", cell " << c;
        set += expected[c] ? 1 : 0;
      }
      EXPECT_EQ(mask.Values.CountSet(threads), set);
      EXPECT_GT(set, 0);
      EXPECT_LT(set, static_cast<std::int64_t>(expected.size()));
    }
  }
}

// FrontShell against its definition cell by cell: a set cell is on the shell when, along
// some axis the view has a component on, its neighbour towards the viewer is outside the
// grid or unset. Random masks (a third set, and a solid block, whose shell is its faces).
TEST(SupportMask, FrontShellIsTheCellByCellShell)
{
  std::mt19937_64 rng(17);
  const int sizes[][3] = { { 151, 6, 5 }, { 65, 4, 4 }, { 64, 3, 5 }, { 2, 7, 4 }, { 130, 1, 3 } };
  for (const auto& cells : sizes)
  {
    const int dims[3] = { cells[0] + 1, cells[1] + 1, cells[2] + 1 };
    const std::int64_t n[3] = { cells[0], cells[1], cells[2] };
    const std::size_t total = static_cast<std::size_t>(n[0] * n[1] * n[2]);
    for (int pattern = 0; pattern < 2; ++pattern)
    {
      metropolis::CellBits mask(total, 1);
      for (std::size_t c = 0; c < total; ++c)
      {
        const std::int64_t i = static_cast<std::int64_t>(c) % n[0];
        const bool set = pattern == 0 ? rng() % 3 != 0 : (i > 0 && i + 1 < n[0]);
        if (set)
        {
          *mask.Word(c >> 6) |= std::uint64_t(1) << (c & 63);
        }
      }
      for (int d = 0; d < 27; ++d)
      {
        const glm::dvec3 direction(d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1);
        if (direction == glm::dvec3(0.0))
        {
          continue;
        }
        metropolis::ImagePlane plane;
        plane.Direction = direction;
        for (int threads : { 1, 3 })
        {
          const metropolis::CellBits shell = metropolis::FrontShell(mask, dims, plane, threads);
          ASSERT_EQ(shell.size(), total);
          for (std::size_t c = 0; c < total; ++c)
          {
            const std::int64_t ijk[3] = { static_cast<std::int64_t>(c) % n[0],
              (static_cast<std::int64_t>(c) / n[0]) % n[1],
              static_cast<std::int64_t>(c) / (n[0] * n[1]) };
            bool front = false;
            for (int a = 0; a < 3; ++a)
            {
              const int step = direction[a] < 0.0 ? 1 : (direction[a] > 0.0 ? -1 : 0);
              if (step == 0)
              {
                continue;
              }
              std::int64_t next[3] = { ijk[0], ijk[1], ijk[2] };
              next[a] += step;
              front = front || next[a] < 0 || next[a] >= n[a] ||
                      !mask[static_cast<std::size_t>(next[0] + n[0] * (next[1] + n[1] * next[2]))];
            }
            ASSERT_EQ(shell[c], mask[c] && front)
              << "cell " << c << " of " << n[0] << "x" << n[1] << "x" << n[2] << ", direction "
              << direction.x << " " << direction.y << " " << direction.z << ", pattern " << pattern
              << ", " << threads << " threads";
          }
        }
      }
    }
  }
}
