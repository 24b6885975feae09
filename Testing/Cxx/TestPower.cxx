// Power of the sampler's statistical checks. Two kinds of check, each shown to
// reject a sampler that is slightly wrong, with fixed seeds:
//  - pooled over all cells: the score statistic, the points' mean of log(cell mean
//    density), on a density spanning a factor 45, on an image and on graded tetrahedra.
//    It rejects a sampler whose transfer function is t^1.05 or t^0.95 instead of t, and a
//    chain that drops its rejected steps; the true sampler passes. (A chi-square summing
//    per-group z^2 with per-group tau, X = sum_g z_g^2 (1 - q_g) over 64 groups, was tried
//    and dropped: groups are correlated through the chains, and along the smooth mode an
//    exponent error excites the variance is several times what per-group tau predicts.
//    Under t^1.05 and t^0.95, X came out at 145 to 337 against a predicted 222 to 237
//    with sd 29, so its chi-square(63) tail, hence its false-alarm rate, is not trusted.)
//  - inside cells: the mean fractional (image) or barycentric (tetrahedra) coordinates of
//    the points, and second moments, against the exact trilinear / linear moments. They
//    see errors that keep every cell mass, such as two trilinear weights swapped.
// Every threshold is set for a false alarm below 1e-4 per test; the power against the
// named alternative is computed from its exact shift and asserted beside it.
#include "SamplerTestData.h"

#include "Core/BuildSamplingTables.h"
#include "Core/MetropolisChain.h"
#include "Core/SamplerPasses.h"
#include "MetropolisDataSetDensity.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkCell.h>
#include <vtkDataArray.h>
#include <vtkGenericCell.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

namespace
{

using testdata::Sample;

// High contrast on [0,1]^3: f = 0.04 x 45^s with s in [0, 1] smooth, so rho = f spans a
// factor 45 (0.04 to 1.8, inside the identity transfer function's [0, 2]).
double HighContrast(double x, double y, double z)
{
  const double s =
    0.5 + 0.5 * std::sin(2.6 * x + 0.3) * std::cos(2.2 * y - 0.4) * std::cos(1.7 * z + 0.2);
  return 0.04 * std::pow(45.0, s);
}

// A transfer function t^e on [0, 2]: 0 and 400 nodes in geometric progression from 1e-3
// to 2, so between nodes the relative error of the linear interpolant is below
// e |e - 1| (ln ratio)^2 / 8 < 1e-6: the function is t^e for every purpose here.
vtkSmartPointer<vtkPiecewiseFunction> PowerFunction(double e)
{
  auto tf = vtkSmartPointer<vtkPiecewiseFunction>::New();
  tf->AddPoint(0.0, 0.0);
  const int nodes = 400;
  for (int i = 0; i < nodes; ++i)
  {
    const double t = 1e-3 * std::pow(2.0 / 1e-3, double(i) / (nodes - 1));
    tf->AddPoint(t, std::pow(t, e));
  }
  return tf;
}

vtkSmartPointer<vtkImageData> HighContrastImage(int cells)
{
  const int dims[3] = { cells + 1, cells + 1, cells + 1 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1.0 / cells, 1.0 / cells, 1.0 / cells };
  return testdata::MakeImage(dims, origin, spacing, HighContrast);
}

// Exact cell masses when the vertex densities are tf(f) (tf = nullptr: rho = f).
std::vector<double> Masses(vtkDataSet* data, vtkPiecewiseFunction* tf = nullptr)
{
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  return testdata::ExactCellMasses(
    data,
    [f, tf](vtkIdType i)
    {
      const double v = f->GetComponent(i, 0);
      return tf ? tf->GetValue(v) : v;
    },
    false);
}

// Batch means of a scalar series in chain order, as CheckDistribution does for group
// indicators: the mean and the variance of the mean, sum_b b^2 (mean_b - mean)^2 / N^2
// (batches of sqrt(m) consecutive points of one chain), never below the i.i.d. value.
struct SeriesMean
{
  double Mean = 0.0;
  double Variance = 0.0;
};

SeriesMean BatchMeans(const std::vector<double>& v, int chains);

// The cell holding each output point (-1: none).
std::vector<vtkIdType> CellOfEachPoint(vtkPolyData* out, vtkDataSet* data)
{
  const vtkIdType n = out->GetNumberOfPoints();
  std::vector<vtkIdType> cell(static_cast<std::size_t>(n), -1);
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(data);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> work;
  std::vector<double> w(static_cast<std::size_t>(data->GetMaxCellSize()));
  for (vtkIdType i = 0; i < n; ++i)
  {
    double pc[3];
    int subId;
    cell[i] = locator->FindCell(out->GetPoint(i), 0.0, work, subId, pc, w.data());
  }
  return cell;
}

// The score statistic: the mean over the points of h(cell) = log(mean density of the
// point's cell), against its exact expectation sum_c q_c h_c (q_c the exact cell
// probabilities). The derivative at e = 0 of the log-likelihood of a sampler targeting
// rho^(1 + e) is log rho(x) - E[log rho], so h is that score with rho taken per cell (which
// keeps the expectation in closed form): close to the locally most powerful one-number
// check against an exponent error. Its variance is measured by batch means on the very
// series it averages, so the tau is that of the statistic itself (no assumption on how
// the chains correlate different cells). Two-sided |z| < 3.89: false alarm 1e-4. An alternative
// that moves the expectation by d sd is caught with probability Phi(d - 3.89): d > 6.98
// gives power > 0.999.
constexpr double ScoreZLimit = 3.89;
constexpr double ScoreD999 = 6.98;

struct Score
{
  std::vector<double> H;      ///< log mean density per cell
  std::vector<double> Weight; ///< exact probability per cell
  double Expected = 0.0;
};

Score MakeScore(vtkDataSet* data, const std::vector<double>& mass)
{
  const auto volume = testdata::ExactCellMasses(
    data, [](vtkIdType) { return 1.0; }, false);
  Score s;
  double total = 0.0;
  for (double m : mass)
  {
    total += m;
  }
  for (std::size_t c = 0; c < mass.size(); ++c)
  {
    s.H.push_back(std::log(mass[c] / volume[c]));
    s.Weight.push_back(mass[c] / total);
    s.Expected += s.Weight.back() * s.H.back();
  }
  return s;
}

// Expectation of the score under other cell masses.
double ScoreExpectation(const Score& s, const std::vector<double>& mass)
{
  double total = 0.0, e = 0.0;
  for (std::size_t c = 0; c < mass.size(); ++c)
  {
    total += mass[c];
    e += mass[c] * s.H[c];
  }
  return e / total;
}

struct PooledRun
{
  double ScoreZ = 0.0;
  double ScoreSd = 0.0;
};

PooledRun Pooled(vtkPolyData* out, vtkDataSet* data, const Score& score)
{
  const auto cells = CellOfEachPoint(out, data);
  std::vector<double> h(cells.size());
  int outside = 0;
  for (std::size_t i = 0; i < cells.size(); ++i)
  {
    outside += cells[i] < 0;
    h[i] = cells[i] >= 0 ? score.H[cells[i]] : score.Expected;
  }
  EXPECT_EQ(outside, 0) << "points outside every cell";
  const SeriesMean m = BatchMeans(h, 16);
  PooledRun run;
  run.ScoreSd = std::sqrt(m.Variance);
  run.ScoreZ = (m.Mean - score.Expected) / run.ScoreSd;
  return run;
}

PooledRun RunPooled(vtkDataSet* data,
  vtkPiecewiseFunction* tf,
  vtkIdType n,
  unsigned seed,
  const Score& score)
{
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(tf);
  sampler->SetNumberOfPoints(n);
  sampler->SetSeed(seed);
  auto out = Sample(data, sampler);
  return Pooled(out, data, score);
}

// The pooled check on one data set: the true sampler passes; against t^1.05 and t^0.95
// the computed power is above 0.999 (asserted: the exact shift of the expectation, over
// the sd measured on the true run) and both are rejected.
void PooledCheckRejectsFivePercentExponents(vtkDataSet* data, vtkIdType n, unsigned seed)
{
  const auto truth = Masses(data);
  const Score score = MakeScore(data, truth);
  const PooledRun ok = RunPooled(data, testdata::IdentityFunction(), n, seed, score);
  EXPECT_LT(std::abs(ok.ScoreZ), ScoreZLimit);
  std::cout << "true sampler: score z = " << ok.ScoreZ << " (limit " << ScoreZLimit << ")\n";
  for (double e : { 1.05, 0.95 })
  {
    auto tf = PowerFunction(e);
    const double d =
      std::abs(ScoreExpectation(score, Masses(data, tf)) - score.Expected) / ok.ScoreSd;
    EXPECT_GT(d, ScoreD999) << "power against t^" << e << " is below 0.999";
    const PooledRun bad = RunPooled(data, tf, n, seed, score);
    EXPECT_GT(std::abs(bad.ScoreZ), ScoreZLimit) << "t^" << e << " passed";
    std::cout << "t^" << e << ": expected shift " << d << " sd, z = " << bad.ScoreZ << "\n";
  }
}

SeriesMean BatchMeans(const std::vector<double>& v, int chains)
{
  const std::uint64_t n = v.size();
  SeriesMean s;
  for (double x : v)
  {
    s.Mean += x / double(n);
  }
  double iid = 0.0;
  for (double x : v)
  {
    iid += (x - s.Mean) * (x - s.Mean);
  }
  const auto offsets = metropolis::ChainOffsets(n, static_cast<std::uint64_t>(chains));
  double batched = 0.0;
  for (int ch = 0; ch < chains; ++ch)
  {
    const std::uint64_t m = offsets[ch + 1] - offsets[ch];
    const std::uint64_t b =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::sqrt(double(m))));
    for (std::uint64_t st = offsets[ch]; st + b <= offsets[ch + 1]; st += b)
    {
      double sum = 0.0;
      for (std::uint64_t i = st; i < st + b; ++i)
      {
        sum += v[i];
      }
      const double d = sum / double(b) - s.Mean;
      batched += double(b) * double(b) * d * d;
    }
  }
  s.Variance = std::max(batched, iid) / (double(n) * double(n));
  return s;
}

// Each inside-cell test makes at most 5 two-sided z-tests at |z| < 4.4: P(|Z| > 4.4) =
// 1.08e-5, so a false alarm below 5 x 1.08e-5 = 5.4e-5 per test (Bonferroni). A shift of
// d standard deviations is caught with probability Phi(d - 4.4): d > 7.5 gives power >
// 0.999.
constexpr double MomentZLimit = 4.4;
constexpr double MomentD999 = 7.5;

// Trilinear moments. Corner c of a voxel (vtkVoxel order: bit 0 = x, bit 1 = y, bit 2 = z)
// carries the basis B(c) = prod over axes of (1 - u) or u. int_0^1 u^a (1 - u) du =
// 1/(a+1) - 1/(a+2) and int_0^1 u^a u du = 1/(a+2), so int u^a v^b w^c rho over the unit
// cube is a closed form in the eight corner densities.
double AxisIntegral(int power, int bit)
{
  return bit ? 1.0 / (power + 2) : 1.0 / (power + 1) - 1.0 / (power + 2);
}

struct Monomial
{
  int U, V, W;
  const char* Name;
};
const std::array<Monomial, 5> VoxelMoments = { { { 1, 0, 0, "E[u]" },
  { 0, 1, 0, "E[v]" },
  { 0, 0, 1, "E[w]" },
  { 2, 0, 0, "E[u^2]" },
  { 1, 1, 0, "E[u v]" } } };

double VoxelIntegral(const Monomial& m, const double r[8])
{
  double s = 0.0;
  for (int c = 0; c < 8; ++c)
  {
    s += r[c] * AxisIntegral(m.U, c & 1) * AxisIntegral(m.V, (c >> 1) & 1) *
         AxisIntegral(m.W, (c >> 2) & 1);
  }
  return s;
}

// The corner densities of voxel (i, j, k), in vtkVoxel order.
void CornerDensities(vtkImageData* image, int i, int j, int k, double r[8])
{
  int dims[3];
  image->GetDimensions(dims);
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  for (int c = 0; c < 8; ++c)
  {
    const vtkIdType id =
      (i + (c & 1)) + dims[0] * ((j + ((c >> 1) & 1)) + dims[1] * (k + (c >> 2)));
    r[c] = f->GetComponent(id, 0);
  }
}

// The pooled exact moments over all voxels (equal volumes): sum int m rho / sum int rho.
// swap01: with the trilinear weights of corners 0 and 1 exchanged (a sampler with that bug
// draws from this density; every cell mass is unchanged).
std::array<double, 5> ExactVoxelMoments(vtkImageData* image, bool swap01)
{
  int dims[3];
  image->GetDimensions(dims);
  std::array<double, 5> sums{};
  double mass = 0.0;
  const Monomial one{ 0, 0, 0, "1" };
  for (int k = 0; k + 1 < dims[2]; ++k)
    for (int j = 0; j + 1 < dims[1]; ++j)
      for (int i = 0; i + 1 < dims[0]; ++i)
      {
        double r[8];
        CornerDensities(image, i, j, k, r);
        if (swap01)
        {
          std::swap(r[0], r[1]);
        }
        mass += VoxelIntegral(one, r);
        for (std::size_t m = 0; m < VoxelMoments.size(); ++m)
        {
          sums[m] += VoxelIntegral(VoxelMoments[m], r);
        }
      }
  for (double& s : sums)
  {
    s /= mass;
  }
  return sums;
}

} // namespace

// A sampler whose transfer function is t^1.05 or t^0.95 instead of t (the identity) on a
// density spanning a factor 45: the score statistic (mean log cell density of the points)
// at 1.2M points rejects both, each with computed power > 0.999 (asserted), and the true
// sampler passes (false alarm 1e-4).
TEST(Power, ScoreOnAnImageRejectsExponentsFivePercentOff)
{
  auto image = HighContrastImage(16);
  PooledCheckRejectsFivePercentExponents(image, 1200000, 21);
}

// The same on 6000 tetrahedra graded 4x along x and y, at 1.5M points.
TEST(Power, ScoreOnTetrahedraRejectsExponentsFivePercentOff)
{
  auto grid = testdata::MakeGradedTetrahedra(10, 4.0, HighContrast);
  PooledCheckRejectsFivePercentExponents(grid, 1500000, 22);
}

// A chain that records only accepted moves draws from the wrong distribution: the score
// rejects it; the same chain recording its rejections passes.
TEST(Power, ScoreRejectsDroppedRejections)
{
  auto image = HighContrastImage(16);
  metropolis::DensityField field;
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  field.Function =
    metropolis::TransferFunction({ { 0.0, 0.0, 0.5, 0.0 }, { 2.0, 2.0, 0.5, 0.0 } }, true);
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    field.Scalar.push_back(f->GetComponent(i, 0));
    field.Density.push_back(field.Function(field.Scalar.back()));
  }
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(image);
  locator->BuildLocator();
  const metropolis::DataSetDensity density(image, locator, field);
  const auto tables = metropolis::BuildSamplingTables(density, 2);
  const Score score = MakeScore(image, Masses(image));
  const std::uint64_t n = 400000;
  for (bool repeat : { true, false })
  {
    metropolis::SamplerSettings settings;
    settings.NumberOfPoints = n;
    settings.NumberOfChains = 16;
    settings.Seed = 23;
    settings.Chain.StepLength = 5.0 * tables.CharacteristicCellSize();
    settings.Chain.RepeatRejected = repeat;
    vtkNew<vtkPoints> points;
    points->SetNumberOfPoints(static_cast<vtkIdType>(n));
    metropolis::RunSampler(
      density,
      tables,
      settings,
      [&](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation&)
      { points->SetPoint(static_cast<vtkIdType>(i), x.x, x.y, x.z); },
      nullptr);
    vtkNew<vtkPolyData> out;
    out->SetPoints(points);
    const PooledRun run = Pooled(out, image, score);
    std::cout << (repeat ? "rejections recorded" : "accepted moves only")
              << ": score z = " << run.ScoreZ << "\n";
    if (repeat)
    {
      EXPECT_LT(std::abs(run.ScoreZ), ScoreZLimit);
    }
    else
    {
      EXPECT_GT(std::abs(run.ScoreZ), ScoreZLimit);
    }
  }
}

namespace
{

// rho = 0.04 x 45^(0.7 x + 0.3 q(y, z)), q in [0, 1]: rising along x by 1.95x per voxel of
// width 1/4, so that a swap of the x-weights cannot cancel between voxels.
double RisingAlongX(double x, double y, double z)
{
  const double q = 0.5 + 0.5 * std::sin(3.0 * y + 0.5) * std::cos(2.0 * z);
  return 0.04 * std::pow(45.0, 0.7 * x + 0.3 * q);
}

// Inside voxels: the points' fractional coordinates (u, v, w) have the pooled exact
// trilinear moments E[u], E[v], E[w], E[u^2], E[u v] (each |z| < 4.4, tau measured). The
// field rises along x by 1.95x within a voxel (4 voxels per axis), so a
// sampler with the weights of corners 0 and 1 swapped (cell masses unchanged) shifts E[u]
// by more than 7.5 sd (power > 0.999, asserted from the closed form). A field that varies
// along y only would not show that swap at all (corners 0 and 1 then carry equal values;
// asserted too), which is why the field here varies along x.
void CheckVoxelMoments(unsigned seed, double* maxAbsZ)
{
  const int cells = 4;
  const int dims[3] = { cells + 1, cells + 1, cells + 1 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1.0 / cells, 1.0 / cells, 1.0 / cells };
  auto image = testdata::MakeImage(dims, origin, spacing, RisingAlongX);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(testdata::IdentityFunction());
  const vtkIdType n = 400000;
  sampler->SetNumberOfPoints(n);
  sampler->SetSeed(seed);
  auto out = Sample(image, sampler);
  ASSERT_EQ(out->GetNumberOfPoints(), n);
  std::vector<std::vector<double>> series(VoxelMoments.size(), std::vector<double>(n));
  for (vtkIdType p = 0; p < n; ++p)
  {
    double x[3];
    out->GetPoint(p, x);
    double t[3];
    for (int a = 0; a < 3; ++a)
    {
      const double s = x[a] * cells; // origin 0, spacing 1 / cells
      const double i = std::min(std::floor(s), double(cells - 1));
      t[a] = s - i;
    }
    for (std::size_t m = 0; m < VoxelMoments.size(); ++m)
    {
      const Monomial& mo = VoxelMoments[m];
      series[m][p] = std::pow(t[0], mo.U) * std::pow(t[1], mo.V) * std::pow(t[2], mo.W);
    }
  }
  const auto exact = ExactVoxelMoments(image, false);
  const auto swapped = ExactVoxelMoments(image, true);
  double maxD = 0.0;
  *maxAbsZ = 0.0;
  for (std::size_t m = 0; m < VoxelMoments.size(); ++m)
  {
    const SeriesMean s = BatchMeans(series[m], 16);
    const double sd = std::sqrt(s.Variance);
    const double z = (s.Mean - exact[m]) / sd;
    const double d = std::abs(swapped[m] - exact[m]) / sd;
    maxD = std::max(maxD, d);
    *maxAbsZ = std::max(*maxAbsZ, std::abs(z));
    EXPECT_LT(std::abs(z), MomentZLimit) << VoxelMoments[m].Name;
    std::cout << VoxelMoments[m].Name << ": observed " << s.Mean << ", exact " << exact[m]
              << ", z = " << z << "; swapped weights 0,1 would shift it by " << d << " sd\n";
  }
  EXPECT_GT(maxD, MomentD999) << "power against the swapped weights is below 0.999";
  // The y-only field: the swap changes nothing, so no moment can see it.
  auto yOnly = testdata::MakeImage(
    dims, origin, spacing, [](double, double y, double) { return HighContrast(0.5, y, 0.5); });
  const auto a = ExactVoxelMoments(yOnly, false);
  const auto b = ExactVoxelMoments(yOnly, true);
  for (std::size_t m = 0; m < a.size(); ++m)
  {
    EXPECT_NEAR(a[m], b[m], 1e-15);
  }
}

// Inside tetrahedra: the barycentric coordinates (l0..l3, VTK's vertex order) of points
// drawn from a linear density rho = sum r_a l_a have E[l_a | cell] = (S + r_a) / (5 S),
// S = sum r, and E[l_a^2 | cell] = (2 r_a + S) / (15 S), pooled over the cells with their
// masses as weights. Also the score s = sum_a l_a (r_a - S/4), whose conditional mean
// sum_a (r_a - S/4)^2 / (5 S) falls under any exchange of two weights (Cauchy-Schwarz),
// so pooling cannot cancel such a bug. Each |z| < 4.4; a sampler with the weights of
// vertices 0 and 1 exchanged (cell masses unchanged) would move the score by > 7.5 sd
// (power > 0.999, asserted from the closed form).
void CheckTetrahedronMoments(unsigned seed, double* maxAbsZ)
{
  auto grid = testdata::MakeGradedTetrahedra(4, 4.0, HighContrast);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetTransferFunction(testdata::IdentityFunction());
  const vtkIdType n = 400000;
  sampler->SetNumberOfPoints(n);
  sampler->SetSeed(seed);
  auto out = Sample(grid, sampler);
  ASSERT_EQ(out->GetNumberOfPoints(), n);
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  const vtkIdType cellsN = grid->GetNumberOfCells();
  // Per cell: volume, vertex densities.
  std::vector<std::array<double, 4>> r(cellsN);
  std::vector<double> volume(cellsN);
  for (vtkIdType c = 0; c < cellsN; ++c)
  {
    vtkCell* cell = grid->GetCell(c);
    ASSERT_EQ(cell->GetNumberOfPoints(), 4);
    double p[4][3];
    for (int a = 0; a < 4; ++a)
    {
      grid->GetPoint(cell->GetPointId(a), p[a]);
      r[c][a] = f->GetComponent(cell->GetPointId(a), 0);
    }
    double e[3][3];
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k)
        e[a][k] = p[a + 1][k] - p[0][k];
    volume[c] = std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                         e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
                6.0;
  }
  // Statistics: l0, l1, l2, l0^2, score. Exact integrals over a tetrahedron of volume V
  // (Dirichlet moments): int l_a l_b = V (1 + delta_ab) / 20, int l_a^2 l_b = V / 60 (a != b),
  // int l_a^3 = V / 20.
  const char* names[5] = { "E[l0]", "E[l1]", "E[l2]", "E[l0^2]", "E[score]" };
  auto exactOf = [&](bool swap01)
  {
    std::array<double, 5> sums{};
    double mass = 0.0;
    for (vtkIdType c = 0; c < cellsN; ++c)
    {
      std::array<double, 4> rho = r[c]; // the density's coefficients
      if (swap01)
      {
        std::swap(rho[0], rho[1]);
      }
      const double S = rho[0] + rho[1] + rho[2] + rho[3];
      const double V = volume[c];
      mass += V * S / 4.0;
      auto firstMoment = [&](int a) { return V * (S + rho[a]) / 20.0; };
      for (int a = 0; a < 3; ++a)
      {
        sums[a] += firstMoment(a);
      }
      sums[3] += V * (rho[0] / 20.0 + (S - rho[0]) / 60.0);
      // The score's weights come from the true vertex densities, not the density's.
      const double mean = (r[c][0] + r[c][1] + r[c][2] + r[c][3]) / 4.0;
      for (int a = 0; a < 4; ++a)
      {
        sums[4] += (r[c][a] - mean) * firstMoment(a);
      }
    }
    for (double& s : sums)
    {
      s /= mass;
    }
    return sums;
  };
  const auto exact = exactOf(false);
  const auto swapped = exactOf(true);
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> gcell;
  std::vector<std::vector<double>> series(5, std::vector<double>(n));
  for (vtkIdType p = 0; p < n; ++p)
  {
    double x[3], pc[3], w[4];
    int subId;
    out->GetPoint(p, x);
    const vtkIdType c = locator->FindCell(x, 0.0, gcell, subId, pc, w);
    ASSERT_GE(c, 0);
    const double mean = (r[c][0] + r[c][1] + r[c][2] + r[c][3]) / 4.0;
    series[0][p] = w[0];
    series[1][p] = w[1];
    series[2][p] = w[2];
    series[3][p] = w[0] * w[0];
    series[4][p] = 0.0;
    for (int a = 0; a < 4; ++a)
    {
      series[4][p] += w[a] * (r[c][a] - mean);
    }
  }
  double scoreD = 0.0;
  *maxAbsZ = 0.0;
  for (int m = 0; m < 5; ++m)
  {
    const SeriesMean s = BatchMeans(series[m], 16);
    const double sd = std::sqrt(s.Variance);
    const double z = (s.Mean - exact[m]) / sd;
    const double d = std::abs(swapped[m] - exact[m]) / sd;
    if (m == 4)
    {
      scoreD = d;
    }
    *maxAbsZ = std::max(*maxAbsZ, std::abs(z));
    EXPECT_LT(std::abs(z), MomentZLimit) << names[m];
    std::cout << names[m] << ": observed " << s.Mean << ", exact " << exact[m] << ", z = " << z
              << "; swapped weights 0,1 would shift it by " << d << " sd\n";
  }
  EXPECT_GT(scoreD, MomentD999) << "power against the swapped weights is below 0.999";
}

} // namespace

// Inside voxels, the moments of the fractional coordinates (CheckVoxelMoments).
TEST(Power, FractionalCoordinatesHaveTheTrilinearMoments)
{
  double maxAbsZ = 0.0;
  CheckVoxelMoments(24, &maxAbsZ);
}

// Inside tetrahedra, the moments of the barycentric coordinates (CheckTetrahedronMoments).
TEST(Power, BarycentricCoordinatesHaveTheLinearMoments)
{
  double maxAbsZ = 0.0;
  CheckTetrahedronMoments(25, &maxAbsZ);
}
