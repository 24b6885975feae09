// The data of the tests of the draws by blocks (TestPreview, TestBlockDraws): a small grid
// of scalars with a transfer function and its exact cell masses, the draws from blocks into
// arrays, and a float image with the helpers to sample it through the pipeline.
#ifndef BlockTestData_h
#define BlockTestData_h

#include "Core/PreviewBlocks.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace blocktest
{
// 21 x 14 x 11 vertices: 20 x 13 x 10 cells, so that the last blocks along every axis are
// partial (8 + 8 + 4, 8 + 5, 8 + 2 cells).
struct BlockField
{
  metropolis::BlockGrid Grid;
  std::vector<float> S;
  metropolis::TransferFunction F;
  BlockField()
    : F({ { 0.0, 0.0, 0.5, 0.0 },
          { 0.3, 0.0, 0.5, 0.0 },
          { 0.6, 1.0, 0.3, 0.4 },
          { 1.0, 0.4, 0.5, 0.0 } },
        true)
  {
    const std::int64_t dims[3] = { 21, 14, 11 };
    for (int a = 0; a < 3; ++a)
    {
      this->Grid.Dims[a] = dims[a];
    }
    this->Grid.Origin = glm::dvec3(-1.0, 2.0, 0.5);
    this->Grid.Spacing = glm::dvec3(0.5, 0.25, 1.0);
    // A smooth field with some noise: the blocks' ranges differ, some reach the function's
    // peak (0.6) and some do not, and rho is 0 (below 0.3) on part of the grid.
    metropolis::RandomStream rng(5);
    this->S.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
    for (std::int64_t k = 0; k < dims[2]; ++k)
      for (std::int64_t j = 0; j < dims[1]; ++j)
        for (std::int64_t i = 0; i < dims[0]; ++i)
        {
          const double v =
            0.5 + 0.4 * std::sin(0.3 * i + 0.2 * j) * std::cos(0.25 * k) + 0.08 * rng.Symmetric();
          this->S[static_cast<std::size_t>(this->Vertex(i, j, k))] = static_cast<float>(v);
        }
  }
  std::int64_t Vertex(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return i + this->Grid.Dims[0] * (j + this->Grid.Dims[1] * k);
  }
  double Rho(std::int64_t v) const
  {
    const double s = static_cast<double>(this->S[static_cast<std::size_t>(v)]);
    return std::isfinite(s) ? this->F(s) : 0.0;
  }
  std::int64_t Cells(int a) const { return this->Grid.Dims[a] - 1; }
  std::size_t CellOf(const glm::dvec3& x) const
  {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a)
    {
      const double t = (x[a] - this->Grid.Origin[a]) / this->Grid.Spacing[a];
      c[a] = std::min<std::int64_t>(
        std::max<std::int64_t>(static_cast<std::int64_t>(t), 0), this->Cells(a) - 1);
    }
    return static_cast<std::size_t>(c[0] + this->Cells(0) * (c[1] + this->Cells(1) * c[2]));
  }
  /// The corners' rho of cell (i, j, k) in vtkVoxel order.
  void Corners(std::int64_t i, std::int64_t j, std::int64_t k, double c[8]) const
  {
    for (int n = 0; n < 8; ++n)
    {
      c[n] = this->Rho(this->Vertex(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1)));
    }
  }
  /// Exact masses per cell, and the exact integral of x * rho over the whole grid.
  std::vector<double> Masses(double& total, double& firstMomentX) const
  {
    const double volume = this->Grid.Spacing.x * this->Grid.Spacing.y * this->Grid.Spacing.z;
    std::vector<double> m;
    total = 0.0;
    firstMomentX = 0.0;
    for (std::int64_t k = 0; k < this->Cells(2); ++k)
    {
      for (std::int64_t j = 0; j < this->Cells(1); ++j)
      {
        for (std::int64_t i = 0; i < this->Cells(0); ++i)
        {
          double c[8];
          this->Corners(i, j, k, c);
          double sum = 0.0, fx = 0.0;
          for (int n = 0; n < 8; ++n)
          {
            sum += c[n];
            // int f w_n over the unit cube: 1/3 (x index 1) or 1/6 (0) along x, 1/2 twice.
            fx += c[n] * ((n & 1) ? 1.0 / 3.0 : 1.0 / 6.0) * 0.25;
          }
          const double mass = volume * sum / 8.0;
          m.push_back(mass);
          total += mass;
          const double x0 = this->Grid.Origin.x + this->Grid.Spacing.x * static_cast<double>(i);
          firstMomentX += x0 * mass + this->Grid.Spacing.x * volume * fx;
        }
      }
    }
    return m;
  }
};

struct Drawn
{
  std::vector<glm::dvec3> X;
  std::vector<metropolis::Evaluation> E;
};

/// n points drawn from blocks with the candidates evaluated by corners (DrawFromBlocks).
template<class Corners>
inline Drawn DrawWith(const BlockField& field,
  const metropolis::SamplingBlocks& blocks,
  const Corners& corners,
  std::uint64_t n,
  std::uint64_t seed,
  int threads,
  metropolis::BlockDrawResult& result)
{
  Drawn d;
  d.X.resize(n);
  d.E.resize(n);
  result = metropolis::DrawFromBlocks(field.Grid,
    blocks,
    corners,
    n,
    seed,
    threads,
    [&](std::uint64_t i, const glm::dvec3& x, const metropolis::Evaluation& e)
    {
      d.X[i] = x;
      d.E[i] = e;
    });
  return d;
}

/// The preview's draws (PreviewCorners: rho through the transfer function).
inline Drawn Draw(const BlockField& field,
  const metropolis::SamplingBlocks& blocks,
  std::uint64_t n,
  std::uint64_t seed,
  int threads,
  metropolis::BlockDrawResult& result)
{
  return DrawWith(field,
    blocks,
    metropolis::PreviewCorners<float>{ field.S.data(), field.Grid, field.F },
    n,
    seed,
    threads,
    result);
}

// A float image of d^3 points with the scalar "s" = a smooth field in [0, 1].
inline vtkSmartPointer<vtkImageData> FloatImage(int d)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(d, d, d);
  image->SetOrigin(-1.0, 0.0, 2.0);
  image->SetSpacing(0.5, 0.75, 0.25);
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(static_cast<vtkIdType>(d) * d * d);
  for (int k = 0; k < d; ++k)
    for (int j = 0; j < d; ++j)
      for (int i = 0; i < d; ++i)
      {
        const double v = 0.5 + 0.5 * std::sin(0.3 * i) * std::cos(0.2 * j + 0.1 * k);
        s->SetValue(i + d * (j + d * k), static_cast<float>(v));
      }
  image->GetPointData()->SetScalars(s);
  return image;
}

inline vtkSmartPointer<vtkPiecewiseFunction> Funnel()
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  f->AddPoint(0.0, 0.0);
  f->AddPoint(0.4, 0.0);
  f->AddPoint(0.9, 1.0);
  return f;
}

inline void Configure(vtkMetropolisPointSampler* sampler, vtkDataObject* input)
{
  sampler->SetInputData(input);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "s");
  sampler->SetTransferFunction(Funnel());
  sampler->SetNumberOfPoints(40000);
  sampler->SetSeed(4);
  sampler->SetNumberOfThreads(2);
}

inline double FieldValue(vtkDataObject* data, const char* name)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : std::numeric_limits<double>::quiet_NaN();
}

inline std::string Method(vtkDataObject* data)
{
  auto* a = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("SamplingMethod"));
  return a ? a->GetValue(0) : "";
}

inline bool SamePoints(vtkPolyData* a, vtkPolyData* b)
{
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints())
  {
    return false;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double x[3], y[3];
    a->GetPoint(i, x);
    b->GetPoint(i, y);
    if (x[0] != y[0] || x[1] != y[1] || x[2] != y[2])
    {
      return false;
    }
  }
  return true;
}

} // namespace blocktest

#endif
