// The support mask of z_max (MetropolisSupportMask): one bit a cell.
//  - CellBits and CellBitRun: runs of random lengths, written on several threads cell by
//    cell and 64 at a time, meet inside words and give exactly the flags written; the count
//    is theirs.
//  - SupportMask on image data of odd sizes (rows that share words) from float, double and
//    integer point Density and from cell Density, with ghost cells: every cell's bit is
//    "rho > 0 at a corner (or in the cell), not a ghost", computed here cell by cell, on 1
//    and 3 threads.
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
  // Runs of 1 to 200 cells, every other one pushed 64 at a time.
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
      if (r % 2)
      {
        run.PushFlags(flags.data() + first, end - first);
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
    bits.Clear(5);
    EXPECT_FALSE(bits[5]);
  }
}

namespace
{
// A 67 x 9 x 5-point image: rows of 66 cells, so that rows share words.
vtkNew<vtkImageData> OddImage()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(67, 9, 5);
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
  for (int kind = 0; kind < 4; ++kind) // float, double, int point Density; cell Density
  {
    vtkNew<vtkImageData> image = OddImage();
    const bool cells = kind == 3;
    const vtkIdType n = cells ? image->GetNumberOfCells() : image->GetNumberOfPoints();
    std::vector<double> v(static_cast<std::size_t>(n));
    for (auto& x : v)
    {
      x = (rng() % 5 == 0) ? 1.0 + static_cast<double>(rng() % 7) : 0.0;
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
    image->GetCellGhostArray()->SetValue(130, vtkDataSetAttributes::DUPLICATECELL);
    image->GetCellGhostArray()->SetValue(131, vtkDataSetAttributes::DUPLICATECELL);
    const std::vector<bool> expected = Expected(image, v, cells);
    for (int threads : { 1, 3 })
    {
      const metropolis::SupportFlags mask = metropolis::SupportMask(image, threads);
      ASSERT_TRUE(mask.Ok) << mask.Error;
      ASSERT_EQ(mask.Values.size(), expected.size());
      std::int64_t set = 0;
      for (std::size_t c = 0; c < expected.size(); ++c)
      {
        ASSERT_EQ(mask.Values[c], expected[c]) << "kind " << kind << ", cell " << c;
        set += expected[c] ? 1 : 0;
      }
      EXPECT_EQ(mask.Values.CountSet(threads), set);
      EXPECT_GT(set, 0);
      EXPECT_LT(set, static_cast<std::int64_t>(expected.size()));
    }
  }
}
