// The independent draws by blocks (BlockDrawMinimumVertices): exact independent points from
// rho on a large image without cell tables.
//  - Core (BlockSampler.h, BuildRhoBlocks): every block's bound is its largest vertex rho
//    (a bound of the trilinear rho, and the tightest), the blocks' mass is the exact sum of
//    the cells' masses, the weights are bound x volume; the same blocks on any thread
//    count; nothing to draw where rho vanishes.
//  - The sampler: Independent by blocks puts its points in the cells by their exact masses
//    (chi-square at 1e-5 over the cells), with the exact mean position, rho and the scalar
//    at every point the trilinear ones; its TotalMass and port 1 are the draws by mass';
//    Automatic takes it without pilots; the points depend on the seed only (not on the
//    threads or NumberOfChains); a new Seed keeps the set-up, and the chains on the same
//    set-up build their tables then; inputs it cannot take draw by mass; a preview refines
//    into it bit for bit; every storage layout of the scalars (in place, float pairs; the
//    double pairs by mass) gives the exact mass.
#include "BlockTestData.h"
#include "CoreTestFields.h"
#include "MetropolisSupportMask.h"
#include "SamplerTestData.h"

#include <vtkCellData.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

#include <functional>

using namespace blocktest;

namespace
{
/// rho at every vertex of the field, as floats (what pre-classification writes).
std::vector<float> RhoFloats(const BlockField& field)
{
  std::vector<float> rho(field.S.size());
  for (std::size_t v = 0; v < rho.size(); ++v)
  {
    rho[v] = static_cast<float>(field.Rho(static_cast<std::int64_t>(v)));
  }
  return rho;
}

/// The field's blocks from its scalars (the Computed layout's), on 2 threads.
metropolis::SamplingBlocks ComputedBlocksOf(const BlockField& field)
{
  return metropolis::BuildComputedRhoBlocks(field.S.data(), field.F, field.Grid, 2);
}
} // namespace

TEST(BlockDrawsCore, EveryBlockHasItsLargestVertexRhoAndTheExactMass)
{
  BlockField field;
  const std::vector<float> rho = RhoFloats(field);
  const metropolis::SamplingBlocks blocks = metropolis::BuildRhoBlocks(rho.data(), field.Grid, 3);
  ASSERT_TRUE(blocks.Ok());
  EXPECT_EQ(blocks.Count[0], 3);
  EXPECT_EQ(blocks.Count[1], 2);
  EXPECT_EQ(blocks.Count[2], 2);
  const double volume = field.Grid.Spacing.x * field.Grid.Spacing.y * field.Grid.Spacing.z;
  double weight = 0.0;
  for (std::size_t b = 0; b < blocks.Bound.size(); ++b)
  {
    std::int64_t first[3], cells[3];
    blocks.Cells(field.Grid, b, first, cells);
    float largest = 0.0f;
    for (std::int64_t k = first[2]; k <= first[2] + cells[2]; ++k)
      for (std::int64_t j = first[1]; j <= first[1] + cells[1]; ++j)
        for (std::int64_t i = first[0]; i <= first[0] + cells[0]; ++i)
        {
          largest = std::max(largest, rho[static_cast<std::size_t>(field.Vertex(i, j, k))]);
        }
    EXPECT_EQ(blocks.Bound[b], static_cast<double>(largest)) << "block " << b;
    weight += blocks.Bound[b] * static_cast<double>(cells[0] * cells[1] * cells[2]) * volume;
  }
  EXPECT_NEAR(blocks.Weight, weight, 1e-12 * weight);
  // The mass: every cell's volume times the mean of its corners' floats.
  double mass = 0.0;
  for (std::int64_t k = 0; k < field.Cells(2); ++k)
    for (std::int64_t j = 0; j < field.Cells(1); ++j)
      for (std::int64_t i = 0; i < field.Cells(0); ++i)
      {
        double sum = 0.0;
        for (int n = 0; n < 8; ++n)
        {
          sum += rho[static_cast<std::size_t>(
            field.Vertex(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1)))];
        }
        mass += volume * sum / 8.0;
      }
  EXPECT_NEAR(blocks.Mass, mass, 1e-12 * mass);
  EXPECT_LT(blocks.Mass, blocks.Weight); // rho is not constant on every block
  // The same blocks, bit for bit, on one thread.
  const metropolis::SamplingBlocks one = metropolis::BuildRhoBlocks(rho.data(), field.Grid, 1);
  EXPECT_EQ(one.Bound, blocks.Bound);
  EXPECT_EQ(one.Mass, blocks.Mass);
  EXPECT_EQ(one.Weight, blocks.Weight);
  // And from the scalars with rho computed row by row (the Computed layout), on 1 and 3
  // threads: the same floats, so the same blocks bit for bit.
  for (int threads : { 1, 3 })
  {
    const metropolis::SamplingBlocks computed =
      metropolis::BuildComputedRhoBlocks(field.S.data(), field.F, field.Grid, threads);
    EXPECT_EQ(computed.Bound, blocks.Bound) << threads;
    EXPECT_EQ(computed.Mass, blocks.Mass) << threads;
    EXPECT_EQ(computed.Weight, blocks.Weight) << threads;
  }
}

// The waves of chunks (DrawFromBlocks): as many chunks as the blocks' acceptance (Mass /
// Weight) says the points take, a quarter more, from 1 to the largest wave (detail::WaveOf);
// and the points do not depend on the waves' sizes: with the acceptance overestimated
// (Mass = Weight), every wave is too small and more waves follow, and the chunks drawn are
// still 0, 1, 2, ... in order, so the points are the same bit for bit.
TEST(BlockDrawsCore, WavesSizedByTheAcceptanceDrawTheSameChunks)
{
  BlockField field;
  const metropolis::SamplingBlocks blocks = ComputedBlocksOf(field);
  ASSERT_TRUE(blocks.Ok());
  const double p = blocks.Mass / blocks.Weight;
  ASSERT_LT(p, 0.75); // so that waves sized for an acceptance of 1 fall short
  const std::uint64_t chunk = metropolis::BlockChunk;
  EXPECT_EQ(metropolis::detail::WaveOf(blocks, 1, 8), 1u);
  EXPECT_EQ(metropolis::detail::WaveOf(blocks, std::uint64_t(1) << 40, 8), 8u);
  const auto expected = static_cast<std::size_t>(std::ceil(1.25 * 20000.0 / (p * chunk)));
  EXPECT_EQ(metropolis::detail::WaveOf(blocks, 20000, 8), std::min<std::size_t>(expected, 8));
  metropolis::SamplingBlocks unknown = blocks;
  unknown.Mass = -1.0; // the preview's blocks: no mass known
  EXPECT_EQ(metropolis::detail::WaveOf(unknown, 1, 8), 8u);
  metropolis::SamplingBlocks optimistic = blocks;
  optimistic.Mass = optimistic.Weight;
  // About 2.6 chunks' points: the true waves take them in one wave (of 4 chunks, fewer than
  // the largest wave on 2 or 3 threads), the optimistic ones in two or more smaller waves.
  const auto n = static_cast<std::uint64_t>(2.6 * p * static_cast<double>(chunk));
  const metropolis::PreviewCorners<float> corners{ field.S.data(), field.Grid, field.F };
  for (int threads : { 1, 2, 3 })
  {
    std::vector<double> a(3 * n), b(3 * n);
    const auto into = [](std::vector<double>& x)
    {
      return [&x](std::uint64_t i, const glm::dvec3& at, const metropolis::Evaluation&)
      {
        x[3 * i] = at.x;
        x[3 * i + 1] = at.y;
        x[3 * i + 2] = at.z;
      };
    };
    const metropolis::BlockDrawResult ra =
      metropolis::DrawFromBlocks(field.Grid, blocks, corners, n, 41, threads, into(a));
    const metropolis::BlockDrawResult rb =
      metropolis::DrawFromBlocks(field.Grid, optimistic, corners, n, 41, threads, into(b));
    ASSERT_TRUE(ra.Ok && rb.Ok);
    EXPECT_EQ(a, b) << threads << " threads";
    EXPECT_EQ(ra.Candidates, rb.Candidates);
    EXPECT_EQ(ra.Accepted, rb.Accepted);
    // The points took chunks 0, 1 and part of 2 (AFullRunStopsItsLastChunkAtItsLastPoint).
    EXPECT_GT(ra.Candidates, 2 * chunk);
    EXPECT_LT(ra.Candidates, 3 * chunk);
  }
}

// The full run's chunks stop at the points they must give (DrawBlockChunk's need): the
// points are those of whole chunks (the preview's blocks, whose mass is not known, draw
// whole chunks), and the candidates counted are those of chunks 0 and 1 and of chunk 2 up
// to the batch of 32 that held its last point written, whatever the waves: found here from
// the three chunks drawn whole, one at a time.
TEST(BlockDrawsCore, AFullRunStopsItsLastChunkAtItsLastPoint)
{
  BlockField field;
  const metropolis::SamplingBlocks blocks = ComputedBlocksOf(field);
  ASSERT_TRUE(blocks.Ok());
  const double p = blocks.Mass / blocks.Weight;
  const std::uint64_t chunk = metropolis::BlockChunk, batch = metropolis::detail::BlockBatch;
  const auto n = static_cast<std::uint64_t>(2.6 * p * static_cast<double>(chunk));
  const std::uint64_t seed = 41;
  const metropolis::PreviewCorners<float> corners{ field.S.data(), field.Grid, field.F };
  metropolis::BlockChunkDraws whole[3];
  for (std::uint64_t c = 0; c < 3; ++c)
  {
    metropolis::DrawBlockChunk(
      field.Grid, blocks, corners, metropolis::SplitMixAt(seed, c), whole[c]);
    ASSERT_EQ(whole[c].Candidates, chunk);
    ASSERT_EQ(whole[c].AcceptedBy.size(), chunk / batch);
    ASSERT_EQ(whole[c].AcceptedBy.back(), whole[c].X.size());
  }
  const std::uint64_t before = whole[0].X.size() + whole[1].X.size();
  ASSERT_LT(before, n);
  ASSERT_GT(before + whole[2].X.size(), n);
  std::uint64_t batches = 0;
  while (whole[2].AcceptedBy[batches] < n - before)
  {
    ++batches;
  }
  const std::uint64_t expected = 2 * chunk + batch * (batches + 1);
  const std::uint64_t accepted = before + whole[2].AcceptedBy[batches];
  ASSERT_LT(expected, 3 * chunk);

  // A chunk asked for fewer points stops after the batch that completes them.
  metropolis::BlockChunkDraws part;
  metropolis::DrawBlockChunk(
    field.Grid, blocks, corners, metropolis::SplitMixAt(seed, 2), part, n - before);
  EXPECT_EQ(part.Candidates, batch * (batches + 1));
  EXPECT_EQ(part.X.size(), whole[2].AcceptedBy[batches]);

  std::vector<double> reference;
  for (const auto& c : whole)
  {
    for (const glm::dvec3& x : c.X)
    {
      reference.insert(reference.end(), { x.x, x.y, x.z });
    }
  }
  reference.resize(3 * n);
  metropolis::SamplingBlocks unknown = blocks;
  unknown.Mass = -1.0;
  metropolis::SamplingBlocks optimistic = blocks;
  optimistic.Mass = optimistic.Weight; // waves of one chunk: chunk 2 in a wave of its own
  for (int threads : { 1, 2, 3 })
  {
    const metropolis::SamplingBlocks* const kinds[] = { &blocks, &optimistic, &unknown };
    for (const metropolis::SamplingBlocks* b : kinds)
    {
      std::vector<double> x(3 * n);
      const metropolis::BlockDrawResult r = metropolis::DrawFromBlocks(field.Grid,
        *b,
        corners,
        n,
        seed,
        threads,
        [&x](std::uint64_t i, const glm::dvec3& at, const metropolis::Evaluation&)
        {
          x[3 * i] = at.x;
          x[3 * i + 1] = at.y;
          x[3 * i + 2] = at.z;
        });
      ASSERT_TRUE(r.Ok);
      EXPECT_EQ(x, reference) << threads << " threads";
      const bool known = b != &unknown;
      EXPECT_EQ(r.Candidates, known ? expected : 3 * chunk) << threads << " threads";
      EXPECT_EQ(r.Accepted, known ? accepted : before + whole[2].X.size()) << threads;
    }
  }
}

// The cells' support found in the blocks' pass (SupportBricks): a cell is set where one of
// its eight corners has rho > 0, block by block (None, All, or its 64 bytes), on a grid of
// partial blocks along every axis (69 x 44 x 36 cells: rows over two words) with a ball of
// positive rho, isolated positive vertices outside it and a hole inside, on 1 and 3
// threads; one bit a cell from it (CellBitsOf) is the same. A block takes 4 bytes, and 64
// more where it is partly in the support.
TEST(BlockDrawsCore, TheSupportBricksAreTheCellsWithAPositiveCorner)
{
  const std::int64_t dims[3] = { 70, 45, 37 };
  metropolis::BlockGrid grid;
  for (int a = 0; a < 3; ++a)
  {
    grid.Dims[a] = dims[a];
  }
  grid.Spacing = glm::dvec3(1.0);
  const metropolis::TransferFunction f(
    { { 0.0, 0.0, 0.5, 0.0 }, { 0.5, 0.0, 0.5, 0.0 }, { 1.0, 1.0, 0.5, 0.0 } }, true);
  std::vector<float> s(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), 0.0f);
  metropolis::RandomStream rng(23);
  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j)
      for (std::int64_t i = 0; i < dims[0]; ++i)
      {
        const double r = std::hypot(i - 30.0, j - 20.0, k - 18.0);
        const bool inside = r < 16.0 && r > 3.0;
        s[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))] =
          inside || rng.Uniform() < 0.002 ? 0.9f : 0.2f;
      }
  const auto positive = [&](std::int64_t i, std::int64_t j, std::int64_t k)
  { return f(s[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))]) > 0.0; };
  for (int threads : { 1, 3 })
  {
    metropolis::SupportBricks bricks;
    const metropolis::SamplingBlocks blocks =
      metropolis::BuildComputedRhoBlocks(s.data(), f, grid, threads, &bricks);
    ASSERT_TRUE(blocks.Ok());
    const metropolis::CellBits bits = metropolis::CellBitsOf(bricks, threads);
    const std::int64_t cells[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
    ASSERT_EQ(bits.size(), static_cast<std::size_t>(cells[0] * cells[1] * cells[2]));
    std::int64_t set = 0;
    for (std::int64_t k = 0; k < cells[2]; ++k)
      for (std::int64_t j = 0; j < cells[1]; ++j)
        for (std::int64_t i = 0; i < cells[0]; ++i)
        {
          bool any = false;
          for (int c = 0; c < 8; ++c)
          {
            any = any || positive(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
          }
          set += any ? 1 : 0;
          ASSERT_EQ(bricks.Cell(i, j, k), any) << i << " " << j << " " << k;
          ASSERT_EQ(bits[static_cast<std::size_t>(i + cells[0] * (j + cells[1] * k))], any)
            << i << " " << j << " " << k << ", " << threads << " threads";
        }
    EXPECT_EQ(bits.CountSet(threads), set);
    int kinds[3] = { 0, 0, 0 };
    for (std::int64_t bz = 0; bz < bricks.Count[2]; ++bz)
      for (std::int64_t by = 0; by < bricks.Count[1]; ++by)
        for (std::int64_t bx = 0; bx < bricks.Count[0]; ++bx)
        {
          const std::uint32_t state = bricks.StateOf(bx, by, bz);
          ++kinds[std::min<std::uint32_t>(state, 2)];
          EXPECT_EQ(state == metropolis::SupportBricks::None,
            blocks.Bound[static_cast<std::size_t>(
              bx + blocks.Count[0] * (by + blocks.Count[1] * bz))] == 0.0);
        }
    EXPECT_GT(kinds[0], 0);
    EXPECT_GT(kinds[1], 0);
    EXPECT_GT(kinds[2], 0);
    // Four bytes a block, a pointer a row of blocks, 64 bytes a partial block.
    const std::size_t rows = static_cast<std::size_t>(bricks.Count[1] * bricks.Count[2]);
    EXPECT_EQ(bricks.MemoryBytes(),
      4 * static_cast<std::size_t>(kinds[0] + kinds[1] + kinds[2]) +
        rows * sizeof(std::unique_ptr<std::uint8_t[]>) + 64 * static_cast<std::size_t>(kinds[2]));
  }
}

TEST(BlockDrawsCore, NothingToDrawWhereRhoVanishes)
{
  BlockField field;
  const std::vector<float> zero(field.S.size(), 0.0f);
  const metropolis::SamplingBlocks blocks = metropolis::BuildRhoBlocks(zero.data(), field.Grid, 2);
  EXPECT_FALSE(blocks.Ok());
  EXPECT_EQ(blocks.Mass, 0.0);
}

namespace
{
std::string StorageOf(vtkDataObject* data)
{
  auto* a = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("DensityStorage"));
  return a ? a->GetValue(0) : "";
}

std::string IndependentDraws(vtkDataObject* data)
{
  auto* a =
    vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("IndependentDraws"));
  return a ? a->GetValue(0) : "";
}

/// A sampler of FloatImage(d) drawing independently by blocks (BlockDrawMinimumVertices 0).
void ConfigureBlocks(vtkMetropolisPointSampler* sampler, vtkDataObject* input)
{
  Configure(sampler, input);
  sampler->SetSamplingMethodToIndependent();
  sampler->SetBlockDrawMinimumVertices(0);
}

/// The exact masses of the image's cells from rho's floats at the vertices.
std::vector<double> CellMasses(vtkImageData* image, const float* rho, double& total)
{
  int dims[3];
  image->GetDimensions(dims);
  const double* h = image->GetSpacing();
  const double volume = h[0] * h[1] * h[2];
  std::vector<double> masses;
  total = 0.0;
  for (int k = 0; k + 1 < dims[2]; ++k)
    for (int j = 0; j + 1 < dims[1]; ++j)
      for (int i = 0; i + 1 < dims[0]; ++i)
      {
        double sum = 0.0;
        for (int n = 0; n < 8; ++n)
        {
          sum += rho[(i + (n & 1)) + dims[0] * ((j + ((n >> 1) & 1)) + dims[1] * (k + (n >> 2)))];
        }
        masses.push_back(volume * sum / 8.0);
        total += masses.back();
      }
  return masses;
}

/// The trilinear interpolation of values v at x in the image.
double Trilinear(vtkImageData* image, const float* v, const double x[3], vtkIdType& cell)
{
  int dims[3];
  image->GetDimensions(dims);
  const double* o = image->GetOrigin();
  const double* h = image->GetSpacing();
  int c[3];
  double f[3];
  for (int a = 0; a < 3; ++a)
  {
    const double t = (x[a] - o[a]) / h[a];
    c[a] = std::min(std::max(static_cast<int>(t), 0), dims[a] - 2);
    f[a] = t - c[a];
  }
  cell = c[0] + (dims[0] - 1) * (c[1] + (dims[1] - 1) * static_cast<vtkIdType>(c[2]));
  double sum = 0.0;
  for (int n = 0; n < 8; ++n)
  {
    const int i = c[0] + (n & 1), j = c[1] + ((n >> 1) & 1), k = c[2] + (n >> 2);
    sum += v[i + dims[0] * (j + dims[1] * k)] * ((n & 1) ? f[0] : 1 - f[0]) *
           ((n & 2) ? f[1] : 1 - f[1]) * ((n & 4) ? f[2] : 1 - f[2]);
  }
  return sum;
}
} // namespace

// 300,000 points by blocks on a 14^3 image: the cells' counts against their exact masses
// (chi-square at 1e-5; cells expecting fewer than 5 points pooled into one bin), the mean x
// against the exact first moment (4.5 standard deviations of the sample mean), rho and the
// scalar at every point the trilinear interpolation of port 1's floats and the input's
// scalars, the TotalMass the exact one.
TEST(BlockDrawsSampler, PointsFollowTheExactCellMasses)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(14);
  vtkNew<vtkMetropolisPointSampler> sampler;
  ConfigureBlocks(sampler, image);
  const vtkIdType n = 300000;
  sampler->SetNumberOfPoints(n);
  sampler->Update();
  vtkPolyData* points = sampler->GetOutput();
  ASSERT_EQ(points->GetNumberOfPoints(), n);
  EXPECT_EQ(Method(points), "Independent");
  EXPECT_EQ(IndependentDraws(points), "ByBlocks");
  auto* field = vtkImageData::SafeDownCast(sampler->GetOutputDataObject(1));
  vtkDataArray* rho = field->GetPointData()->GetArray("Density");
  ASSERT_NE(rho, nullptr);
  EXPECT_EQ(StorageOf(points), "Computed"); // the draws by blocks' volumes store no rho
  const float* s = vtkFloatArray::SafeDownCast(image->GetPointData()->GetArray("s"))->GetPointer(0);
  vtkPiecewiseFunction* f = sampler->GetTransferFunction();
  std::vector<float> floats(static_cast<std::size_t>(rho->GetNumberOfTuples()));
  for (vtkIdType v = 0; v < rho->GetNumberOfTuples(); ++v)
  {
    floats[static_cast<std::size_t>(v)] = static_cast<float>(rho->GetComponent(v, 0));
    ASSERT_EQ(floats[static_cast<std::size_t>(v)], static_cast<float>(f->GetValue(s[v]))) << v;
  }
  double total = 0.0;
  const std::vector<double> masses = CellMasses(image, floats.data(), total);
  EXPECT_NEAR(FieldValue(points, "TotalMass"), total, 1e-12 * total);
  // The acceptance estimates mass / (sum over the 8^3-cell blocks of their largest vertex
  // rho x volume): within 4.5 standard deviations of a binomial over the n / p candidates.
  int dims[3];
  image->GetDimensions(dims);
  const double* h = image->GetSpacing();
  const double volume = h[0] * h[1] * h[2];
  double weight = 0.0;
  for (int bz = 0; bz < dims[2] - 1; bz += 8)
    for (int by = 0; by < dims[1] - 1; by += 8)
      for (int bx = 0; bx < dims[0] - 1; bx += 8)
      {
        const int ex = std::min(bx + 8, dims[0] - 1), ey = std::min(by + 8, dims[1] - 1),
                  ez = std::min(bz + 8, dims[2] - 1);
        float largest = 0.0f;
        for (int k = bz; k <= ez; ++k)
          for (int j = by; j <= ey; ++j)
            for (int i = bx; i <= ex; ++i)
            {
              largest = std::max(
                largest, floats[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))]);
            }
        weight += largest * volume * (ex - bx) * (ey - by) * (ez - bz);
      }
  const double expected = total / weight;
  EXPECT_NEAR(FieldValue(points, "AcceptanceRate"),
    expected,
    4.5 * std::sqrt(expected * (1.0 - expected) / (n / expected)));
  EXPECT_LT(expected, 0.9); // the blocks' bounds are not tight on this field
  std::vector<double> counts(masses.size(), 0.0);
  double sumX = 0.0, sumX2 = 0.0, momentX = 0.0;
  vtkDataArray* density = points->GetPointData()->GetArray("Density");
  vtkDataArray* scalar = points->GetPointData()->GetArray("s");
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    vtkIdType cell = 0;
    const double r = Trilinear(image, floats.data(), x, cell);
    const double value = Trilinear(image, s, x, cell);
    // The points are stored as floats: rho and the scalar there to their rounding.
    ASSERT_NEAR(density->GetTuple1(i), r, 1e-5 * (1.0 + r)) << i;
    ASSERT_NEAR(scalar->GetTuple1(i), value, 1e-5) << i;
    ASSERT_GT(density->GetTuple1(i), 0.0) << i;
    counts[static_cast<std::size_t>(cell)] += 1.0;
    sumX += x[0];
    sumX2 += x[0] * x[0];
  }
  // The exact first moment of x: per cell, int x rho = x0 m + h_x V sum_c rho_c a_c with
  // a_c = 1/12 (x index 1) or 1/24 (0) over the unit cube.
  std::size_t c = 0;
  for (int k = 0; k + 1 < dims[2]; ++k)
    for (int j = 0; j + 1 < dims[1]; ++j)
      for (int i = 0; i + 1 < dims[0]; ++i, ++c)
      {
        double fx = 0.0;
        for (int m = 0; m < 8; ++m)
        {
          fx += floats[static_cast<std::size_t>(
                  (i + (m & 1)) + dims[0] * ((j + ((m >> 1) & 1)) + dims[1] * (k + (m >> 2))))] *
                ((m & 1) ? 1.0 / 12.0 : 1.0 / 24.0);
        }
        momentX += (image->GetOrigin()[0] + h[0] * i) * masses[c] + h[0] * volume * fx;
      }
  const double meanX = sumX / n, varX = sumX2 / n - meanX * meanX;
  EXPECT_NEAR(meanX, momentX / total, 4.5 * std::sqrt(varX / n));
  // Chi-square over the cells expecting at least 5 points, the rest pooled.
  std::vector<double> p, o;
  double pooledP = 0.0, pooledO = 0.0;
  for (std::size_t k = 0; k < masses.size(); ++k)
  {
    const double q = masses[k] / total;
    if (q * n >= 5.0)
    {
      p.push_back(q);
      o.push_back(counts[k]);
    }
    else
    {
      pooledP += q;
      pooledO += counts[k];
    }
  }
  p.push_back(pooledP);
  o.push_back(pooledO);
  ASSERT_GT(p.size(), 1000u);
  EXPECT_LT(coretest::ChiSquare(o, p, static_cast<double>(n)),
    coretest::ChiSquareBound(static_cast<double>(p.size() - 1)));
}

// The draws by mass and by blocks on the same image: the same TotalMass (to rounding: the
// sums run in another order) and port 1's Density; Automatic by blocks takes no pilots.
TEST(BlockDrawsSampler, TheDrawsByMassTotalMassAndDensity)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(18);
  vtkNew<vtkMetropolisPointSampler> byMass, byBlocks, automatic;
  Configure(byMass, image);
  byMass->SetSamplingMethodToIndependent();
  ConfigureBlocks(byBlocks, image);
  Configure(automatic, image);
  automatic->SetBlockDrawMinimumVertices(0);
  for (vtkMetropolisPointSampler* s : { byMass.Get(), byBlocks.Get(), automatic.Get() })
  {
    s->Update();
  }
  EXPECT_EQ(IndependentDraws(byMass->GetOutput()), "");
  EXPECT_EQ(IndependentDraws(byBlocks->GetOutput()), "ByBlocks");
  EXPECT_EQ(IndependentDraws(automatic->GetOutput()), "ByBlocks");
  EXPECT_EQ(Method(automatic->GetOutput()), "Independent");
  EXPECT_EQ(automatic->GetOutput()->GetFieldData()->GetArray("AutomaticChainTau"), nullptr);
  const double mass = FieldValue(byMass->GetOutput(), "TotalMass");
  EXPECT_NEAR(FieldValue(byBlocks->GetOutput(), "TotalMass"), mass, 1e-12 * mass);
  EXPECT_EQ(FieldValue(byBlocks->GetOutputDataObject(1), "TotalMass"),
    FieldValue(byBlocks->GetOutput(), "TotalMass"));
  auto density = [](vtkMetropolisPointSampler* s)
  {
    return vtkDataSet::SafeDownCast(s->GetOutputDataObject(1))->GetPointData()->GetArray("Density");
  };
  // Port 1's Density computed where read (byBlocks) and stored (byMass: below the
  // threshold): the same floats.
  ASSERT_NE(density(byBlocks), nullptr);
  ASSERT_NE(vtkFloatArray::SafeDownCast(density(byMass)), nullptr);
  EXPECT_EQ(vtkFloatArray::SafeDownCast(density(byBlocks)), nullptr);
  ASSERT_EQ(density(byBlocks)->GetNumberOfTuples(), density(byMass)->GetNumberOfTuples());
  for (vtkIdType v = 0; v < density(byMass)->GetNumberOfTuples(); ++v)
  {
    ASSERT_EQ(density(byBlocks)->GetComponent(v, 0), density(byMass)->GetComponent(v, 0)) << v;
  }
  EXPECT_NEAR(FieldValue(byBlocks->GetOutput(), "EffectiveSampleSize"), 40000.0, 0.1 * 40000.0);
}

// The points depend on the seed only: 1 and 3 threads, 1 and 6 chains give the same points;
// another seed other points.
TEST(BlockDrawsSampler, TheSamePointsOnAnyThreadCount)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(16);
  vtkNew<vtkMetropolisPointSampler> a, b;
  ConfigureBlocks(a, image);
  ConfigureBlocks(b, image);
  a->SetNumberOfThreads(1);
  b->SetNumberOfThreads(3);
  b->SetNumberOfChains(6);
  a->Update();
  b->Update();
  EXPECT_TRUE(SamePoints(a->GetOutput(), b->GetOutput()));
  b->SetSeed(5);
  b->Update();
  EXPECT_FALSE(SamePoints(a->GetOutput(), b->GetOutput()));
}

// A new Seed keeps the set-up (no second one); the chains on the same sampler build their
// tables on that set-up and report the same TotalMass; back to Independent, by blocks again.
TEST(BlockDrawsSampler, ASeedOrAnotherMethodKeepsTheSetUp)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(16);
  vtkNew<vtkMetropolisPointSampler> sampler;
  ConfigureBlocks(sampler, image);
  sampler->Update();
  vtkNew<vtkPolyData> first;
  first->DeepCopy(sampler->GetOutput());
  const double mass = FieldValue(first, "TotalMass");
  sampler->SetSeed(99);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 1);
  EXPECT_FALSE(SamePoints(first, sampler->GetOutput()));
  EXPECT_EQ(FieldValue(sampler->GetOutput(), "TotalMass"), mass);
  sampler->SetSamplingMethodToMetropolis();
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 1);
  EXPECT_EQ(Method(sampler->GetOutput()), "Metropolis");
  EXPECT_EQ(IndependentDraws(sampler->GetOutput()), "");
  EXPECT_NEAR(FieldValue(sampler->GetOutput(), "TotalMass"), mass, 1e-12 * mass);
  sampler->SetSamplingMethodToIndependent();
  sampler->SetSeed(4);
  sampler->Update();
  EXPECT_EQ(sampler->GetNumberOfSetUps(), 1);
  EXPECT_TRUE(SamePoints(first, sampler->GetOutput()));
}

// What the draws by blocks cannot take draws by mass (the same method, no IndependentDraws
// field): below the minimum, ghost cells, normals, post-classified, the paper's rules, cell
// scalars, a composite input.
TEST(BlockDrawsSampler, WhatItCannotTakeDrawsByMass)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(12);
  vtkNew<vtkFloatArray> cellScalars;
  cellScalars->SetName("c");
  cellScalars->SetNumberOfTuples(image->GetNumberOfCells());
  cellScalars->Fill(0.7);
  image->GetCellData()->AddArray(cellScalars);
  vtkSmartPointer<vtkImageData> ghosts = FloatImage(12);
  ghosts->AllocateCellGhostArray();
  ghosts->GetCellGhostArray()->SetValue(5, vtkDataSetAttributes::DUPLICATECELL);
  struct Case
  {
    const char* Name;
    vtkDataObject* Input;
    std::function<void(vtkMetropolisPointSampler*)> Set;
  };
  vtkNew<vtkMultiBlockDataSet> composite;
  composite->SetNumberOfBlocks(1);
  composite->SetBlock(0, image);
  const std::vector<Case> cases = {
    { "below the minimum",
      image,
      [](vtkMetropolisPointSampler* s) { s->SetBlockDrawMinimumVertices(2000); } },
    { "ghost cells", ghosts, [](vtkMetropolisPointSampler*) {} },
    { "normals", image, [](vtkMetropolisPointSampler* s) { s->SetGenerateNormals(true); } },
    { "post-classified",
      image,
      [](vtkMetropolisPointSampler* s)
      { s->SetClassification(vtkMetropolisPointSampler::POST_CLASSIFICATION); } },
    { "paper rules", image, [](vtkMetropolisPointSampler* s) { s->SetProposalRulesToPaper(); } },
    { "cell scalars",
      image,
      [](vtkMetropolisPointSampler* s)
      { s->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "c"); } },
    { "a composite", composite, [](vtkMetropolisPointSampler*) {} },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkMetropolisPointSampler> sampler;
    ConfigureBlocks(sampler, c.Input);
    c.Set(sampler);
    sampler->Update();
    EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 40000) << c.Name;
    EXPECT_EQ(Method(sampler->GetOutput()), "Independent") << c.Name;
    EXPECT_EQ(IndependentDraws(sampler->GetOutput()), "") << c.Name;
  }
  // At its default (2^25 vertices) a small image draws by mass.
  vtkNew<vtkMetropolisPointSampler> sampler;
  Configure(sampler, image);
  sampler->SetSamplingMethodToIndependent();
  EXPECT_EQ(sampler->GetBlockDrawMinimumVertices(), vtkIdType(1) << 25);
  sampler->Update();
  EXPECT_EQ(IndependentDraws(sampler->GetOutput()), "");
}

// A preview, then the full run by blocks after RefinePreview: bit for bit a fresh
// sampler's by blocks.
TEST(BlockDrawsSampler, APreviewRefinesIntoTheDrawsByBlocks)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(20);
  vtkNew<vtkMetropolisPointSampler> sampler, fresh;
  Configure(sampler, image);
  sampler->SetBlockDrawMinimumVertices(0);
  sampler->SetPreviewPoints(5000);
  sampler->SetPreviewMinimumVertices(0);
  sampler->Update();
  ASSERT_TRUE(sampler->GetPreviewShown());
  sampler->RefinePreview();
  sampler->Update();
  EXPECT_FALSE(sampler->GetPreviewShown());
  EXPECT_EQ(IndependentDraws(sampler->GetOutput()), "ByBlocks");
  Configure(fresh, image);
  fresh->SetBlockDrawMinimumVertices(0);
  fresh->Update();
  EXPECT_TRUE(SamePoints(sampler->GetOutput(), fresh->GetOutput()));
}

// rho zero everywhere: an error through VTK, no points, no crash.
TEST(BlockDrawsSampler, ZeroDensityIsAnError)
{
  vtkSmartPointer<vtkImageData> image = FloatImage(12);
  vtkNew<vtkMetropolisPointSampler> sampler;
  ConfigureBlocks(sampler, image);
  vtkNew<vtkPiecewiseFunction> zero;
  zero->AddPoint(0.0, 0.0);
  zero->AddPoint(1.0, 0.0);
  sampler->SetTransferFunction(zero);
  testdata::ErrorCatcher errors(sampler);
  sampler->Update();
  EXPECT_GT(errors.Errors, 0);
  EXPECT_EQ(sampler->GetOutput()->GetNumberOfPoints(), 0);
}

// Every storage layout of the scalars: in place (float, 8-bit), float pairs (floats with a
// NaN), double pairs (double scalars: port 1's Density is doubles, which the draws by
// blocks do not read, so they draw by mass). Each gives the draws by mass' TotalMass, and
// points where rho > 0.
TEST(BlockDrawsSampler, EveryStorageLayout)
{
  struct Case
  {
    const char* Name;
    vtkSmartPointer<vtkDataArray> Scalars;
    const char* Storage;
    bool ByBlocks;
  };
  const int d = 14;
  vtkSmartPointer<vtkImageData> base = FloatImage(d);
  auto* s = vtkFloatArray::SafeDownCast(base->GetPointData()->GetArray("s"));
  vtkNew<vtkFloatArray> withNaN;
  withNaN->DeepCopy(s);
  withNaN->SetValue(100, std::numeric_limits<float>::quiet_NaN());
  vtkNew<vtkUnsignedCharArray> bytes;
  vtkNew<vtkDoubleArray> doubles;
  bytes->SetNumberOfTuples(s->GetNumberOfTuples());
  doubles->SetNumberOfTuples(s->GetNumberOfTuples());
  for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i)
  {
    bytes->SetValue(i, static_cast<unsigned char>(255.0f * s->GetValue(i)));
    doubles->SetValue(i, s->GetValue(i));
  }
  const std::vector<Case> cases = { { "float", s, "Computed", true },
    { "float with a NaN", withNaN, "FloatPairs", true },
    { "8-bit", bytes, "Computed", true },
    { "double", doubles, "DoublePairs", false } };
  for (const Case& c : cases)
  {
    vtkNew<vtkImageData> image;
    image->CopyStructure(base);
    c.Scalars->SetName("s");
    image->GetPointData()->SetScalars(c.Scalars);
    vtkNew<vtkMetropolisPointSampler> blocks, mass;
    ConfigureBlocks(blocks, image);
    Configure(mass, image);
    mass->SetSamplingMethodToIndependent();
    if (c.Scalars == bytes.Get())
    {
      vtkNew<vtkPiecewiseFunction> f;
      f->AddPoint(0.0, 0.0);
      f->AddPoint(100.0, 0.0);
      f->AddPoint(230.0, 1.0);
      blocks->SetTransferFunction(f);
      mass->SetTransferFunction(f);
    }
    blocks->Update();
    mass->Update();
    vtkPolyData* out = blocks->GetOutput();
    ASSERT_EQ(out->GetNumberOfPoints(), 40000) << c.Name;
    auto* storage =
      vtkStringArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("DensityStorage"));
    ASSERT_NE(storage, nullptr) << c.Name;
    EXPECT_EQ(storage->GetValue(0), c.Storage) << c.Name;
    EXPECT_EQ(IndependentDraws(out), c.ByBlocks ? "ByBlocks" : "") << c.Name;
    const double exact = FieldValue(mass->GetOutput(), "TotalMass");
    EXPECT_NEAR(FieldValue(out, "TotalMass"), exact, 1e-12 * exact) << c.Name;
    vtkDataArray* density = out->GetPointData()->GetArray("Density");
    const double least = density->GetRange(0)[0];
    EXPECT_GT(least, 0.0) << c.Name;
  }
}
