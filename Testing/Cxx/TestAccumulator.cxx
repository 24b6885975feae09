// Specifications of vtkParticleImageAccumulator through the VTK pipeline, fed by the
// Metropolis sampler: each rendering model converges to its exact limit (column integrals
// by quadrature on the same density, written here independently of the filters) on a
// regular grid and on a tetrahedral mesh, at the rate and below the noise the chain's
// measured correlation predicts; z_max from the grid matches a ball; an oblique view of
// rotated data equals the axis view; images of two seeds align; the sampler runs once
// for many views; bad input is a clear error.
#include "MetropolisRandom.h"
#include "RayIntegration.h" // Gauss-Legendre nodes
#include "SamplerTestData.h"

#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPointDataToCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <glm/glm.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

using testdata::ErrorCatcher;

namespace
{

// ---------------------------------------------------------------------------------------
// The scene: rho = max(0, g) at the vertices, interpolated by the cells (pre-classification
// with an identity transfer function). g falls to zero between z = 3 and z = 9 depending on
// (x, y), so z_max differs from column to column.
constexpr int NX = 24; // cells along x (= pixels)
constexpr int NY = 20; // cells along y (= pixels)
constexpr int NZ = 9;  // cells along z, unit spacing, z in [0, 9]
constexpr double A = 50.0;

double G(double x, double y, double z)
{
  return testdata::SlopingField(x, y, z);
}

vtkSmartPointer<vtkPiecewiseFunction> Identity()
{
  return testdata::IdentityFunction();
}

vtkSmartPointer<vtkImageData> SceneImage()
{
  const int dims[3] = { NX + 1, NY + 1, NZ + 1 };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  return testdata::MakeImage(dims, origin, spacing, G);
}

// The same box as tetrahedra, graded along z (the top layer 4x the bottom one).
vtkSmartPointer<vtkUnstructuredGrid> SceneTetrahedra()
{
  return testdata::MakeTensorGrid(testdata::UniformCoordinates(NX, NX),
    testdata::UniformCoordinates(NY, NY),
    testdata::GradedCoordinates(8, 4.0, NZ),
    G);
}

// ---------------------------------------------------------------------------------------
// Exact limits per pixel column by quadrature. Each cell is a list of quadrature points
// (z, weight, rho) in the pixel column it belongs to; rho is the cell's own interpolant.
struct Node
{
  double Z, Weight, Rho;
};

struct ColumnLimits
{
  double I1 = 0, I2 = 0, I3 = 0, I5 = 0; // int rho^k over the column
  double W1 = 0, W2 = 0;                 // int w rho, int w rho^2
  double K1 = 0, K2 = 0, K3 = 0;         // int w^2 rho^k
  double ZMax = -INFINITY;               // front face of the support on the centre line
  double XRay(double area) const { return this->I1 / area; }
  double Illuminant() const { return this->I1 > 0 ? this->I2 / this->I1 : 0.0; }
  double Attenuated() const { return this->W1 > 0 ? this->W2 / this->W1 : 0.0; }
};

struct SceneLimits
{
  std::vector<ColumnLimits> Columns; // pixel i + NX j
  double Mass = 0.0;
};

// Quadrature nodes of the voxel (i, j, k) of the image scene: trilinear rho, 3 x 3 x 10
// Gauss points (exact for rho^5 along x and y; w(z) is smooth over a unit cell).
template<class Visit>
void VoxelNodes(vtkImageData* image, int i, int j, int k, Visit&& visit)
{
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  double v[8];
  for (int b = 0; b < 8; ++b)
  {
    const int ijk[3] = { i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1) };
    v[b] = f->GetComponent(image->ComputePointId(const_cast<int*>(ijk)), 0);
  }
  std::vector<double> gx, wx, gz, wz;
  metropolis::GaussLegendre01(3, gx, wx);
  metropolis::GaussLegendre01(10, gz, wz);
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      for (int c = 0; c < 10; ++c)
      {
        const double s = gx[a], t = gx[b], u = gz[c];
        double rho = 0.0;
        for (int q = 0; q < 8; ++q)
        {
          rho += v[q] * ((q & 1) ? s : 1 - s) * (((q >> 1) & 1) ? t : 1 - t) *
                 (((q >> 2) & 1) ? u : 1 - u);
        }
        visit(Node{ k + u, wx[a] * wx[b] * wz[c], rho });
      }
    }
  }
}

// Quadrature nodes of a tetrahedron: linear rho; Duffy's map of the cube with 6 Gauss
// points per axis (exact for polynomials of degree 11 in each collapsed variable).
template<class Visit>
void TetraNodes(const glm::dvec3 p[4], const double rho[4], Visit&& visit)
{
  std::vector<double> g, w;
  metropolis::GaussLegendre01(6, g, w);
  const double volume = std::abs(glm::dot(p[1] - p[0], glm::cross(p[2] - p[0], p[3] - p[0]))) / 6.0;
  for (int a = 0; a < 6; ++a)
  {
    for (int b = 0; b < 6; ++b)
    {
      for (int c = 0; c < 6; ++c)
      {
        const double s = g[a], t = g[b], u = g[c];
        const double l1 = s, l2 = (1 - s) * t, l3 = (1 - s) * (1 - t) * u;
        const double l0 = 1 - l1 - l2 - l3;
        const double jacobian = 6.0 * volume * (1 - s) * (1 - s) * (1 - t);
        const glm::dvec3 x = l0 * p[0] + l1 * p[1] + l2 * p[2] + l3 * p[3];
        visit(Node{ x.z,
          w[a] * w[b] * w[c] * jacobian,
          l0 * rho[0] + l1 * rho[1] + l2 * rho[2] + l3 * rho[3] });
      }
    }
  }
}

void Add(ColumnLimits& col, const Node& n, bool weighted)
{
  if (!weighted)
  {
    col.I1 += n.Weight * n.Rho;
    col.I2 += n.Weight * n.Rho * n.Rho;
    col.I3 += n.Weight * n.Rho * n.Rho * n.Rho;
    col.I5 += n.Weight * std::pow(n.Rho, 5);
    return;
  }
  const double d = col.ZMax - n.Z;
  const double w = A / (d * d + A);
  col.W1 += n.Weight * w * n.Rho;
  col.W2 += n.Weight * w * n.Rho * n.Rho;
  col.K1 += n.Weight * w * w * n.Rho;
  col.K2 += n.Weight * w * w * n.Rho * n.Rho;
  col.K3 += n.Weight * w * w * n.Rho * n.Rho * n.Rho;
}

SceneLimits ImageLimits(vtkImageData* image)
{
  SceneLimits limits;
  limits.Columns.resize(NX * NY);
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  for (int j = 0; j < NY; ++j)
  {
    for (int i = 0; i < NX; ++i)
    {
      ColumnLimits& col = limits.Columns[i + NX * j];
      // z_max: top face of the highest voxel with a positive vertex.
      for (int k = 0; k < NZ; ++k)
      {
        bool positive = false;
        for (int b = 0; b < 8; ++b)
        {
          int ijk[3] = { i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1) };
          positive = positive || f->GetComponent(image->ComputePointId(ijk), 0) > 0.0;
        }
        col.ZMax = positive ? k + 1.0 : col.ZMax;
      }
      for (int pass = 0; pass < 2; ++pass)
      {
        for (int k = 0; k < NZ; ++k)
        {
          VoxelNodes(image, i, j, k, [&](const Node& n) { Add(col, n, pass == 1); });
        }
      }
      limits.Mass += col.I1;
    }
  }
  return limits;
}

// The vertical line through (x, y) inside the tetrahedron: [zlo, zhi], or false.
bool LineInTetra(const glm::dvec3 p[4], double x, double y, double& zlo, double& zhi)
{
  // Barycentric coordinates are affine in z along the line: l(z) = l(0) + z dl.
  const glm::dmat3 m(p[1] - p[0], p[2] - p[0], p[3] - p[0]);
  const glm::dmat3 inverse = glm::inverse(m);
  const glm::dvec3 b0 = inverse * (glm::dvec3(x, y, 0.0) - p[0]);
  const glm::dvec3 db = inverse * glm::dvec3(0.0, 0.0, 1.0);
  zlo = -INFINITY;
  zhi = INFINITY;
  const double c0[4] = { 1 - b0.x - b0.y - b0.z, b0.x, b0.y, b0.z };
  const double dc[4] = { -db.x - db.y - db.z, db.x, db.y, db.z };
  for (int q = 0; q < 4; ++q)
  {
    if (std::abs(dc[q]) < 1e-14)
    {
      if (c0[q] < -1e-12)
      {
        return false;
      }
      continue;
    }
    const double root = -c0[q] / dc[q];
    if (dc[q] > 0)
    {
      zlo = std::max(zlo, root);
    }
    else
    {
      zhi = std::min(zhi, root);
    }
  }
  return zlo <= zhi;
}

SceneLimits TetraLimits(vtkUnstructuredGrid* grid)
{
  SceneLimits limits;
  limits.Columns.resize(NX * NY);
  vtkDataArray* f = grid->GetPointData()->GetArray("f");
  struct Tet
  {
    glm::dvec3 P[4];
    double Rho[4];
    int Column;
  };
  std::vector<Tet> tets(grid->GetNumberOfCells());
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids;
    vtkIdType count;
    grid->GetCellPoints(c, count, ids);
    glm::dvec3 centre(0.0);
    for (int q = 0; q < 4; ++q)
    {
      double x[3];
      grid->GetPoint(ids[q], x);
      tets[c].P[q] = glm::dvec3(x[0], x[1], x[2]);
      tets[c].Rho[q] = f->GetComponent(ids[q], 0);
      centre += 0.25 * tets[c].P[q];
    }
    tets[c].Column = static_cast<int>(centre.x) + NX * static_cast<int>(centre.y);
  }
  for (const Tet& t : tets)
  {
    ColumnLimits& col = limits.Columns[t.Column];
    const bool positive = t.Rho[0] > 0 || t.Rho[1] > 0 || t.Rho[2] > 0 || t.Rho[3] > 0;
    double zlo, zhi;
    const int i = t.Column % NX, j = t.Column / NX;
    if (positive && LineInTetra(t.P, i + 0.5, j + 0.5, zlo, zhi))
    {
      col.ZMax = std::max(col.ZMax, zhi);
    }
  }
  for (int pass = 0; pass < 2; ++pass)
  {
    for (const Tet& t : tets)
    {
      ColumnLimits& col = limits.Columns[t.Column];
      TetraNodes(t.P, t.Rho, [&](const Node& n) { Add(col, n, pass == 1); });
    }
  }
  for (const ColumnLimits& col : limits.Columns)
  {
    limits.Mass += col.I1;
  }
  return limits;
}

// ---------------------------------------------------------------------------------------
// Running the filters.
struct Image
{
  vtkSmartPointer<vtkImageData> Data;
  vtkSmartPointer<vtkPolyData> Points; // the sampler's output behind it
  double N = 0.0;
};

double Field(vtkDataObject* data, const char* name)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(0, 0) : std::nan("");
}

std::vector<double> PointArray(vtkImageData* image, const char* name)
{
  vtkDataArray* a = image->GetPointData()->GetArray(name);
  std::vector<double> v;
  if (!a)
  {
    return v;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    v.push_back(a->GetComponent(i, 0));
  }
  return v;
}

struct Pipeline
{
  vtkNew<vtkMetropolisPointSampler> Sampler;
  vtkNew<vtkParticleImageAccumulator> Accumulator;
  explicit Pipeline(vtkDataSet* data, bool withSource = true)
  {
    this->Sampler->SetInputData(data);
    this->Sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
    this->Sampler->SetTransferFunction(Identity());
    this->Accumulator->SetInputConnection(this->Sampler->GetOutputPort(0));
    if (withSource)
    {
      this->Accumulator->SetSourceConnection(this->Sampler->GetOutputPort(1));
    }
    this->Accumulator->SetAttenuationA(A);
  }
  Image Run(int model, vtkIdType n, unsigned seed = 1)
  {
    this->Sampler->SetNumberOfPoints(n);
    this->Sampler->SetSeed(seed);
    this->Accumulator->SetRenderingModel(model);
    this->Accumulator->Update();
    Image image;
    image.Data = vtkSmartPointer<vtkImageData>::New();
    image.Data->DeepCopy(this->Accumulator->GetOutput());
    image.Points = vtkSmartPointer<vtkPolyData>::New();
    image.Points->ShallowCopy(this->Sampler->GetOutput());
    image.N = static_cast<double>(n);
    return image;
  }
};

// The predicted variance of one pixel's estimate for independent points (delta method),
// and the estimate's limit.
void Prediction(int model,
  const ColumnLimits& c,
  double mass,
  double n,
  double area,
  double& limit,
  double& variance)
{
  const double p = c.I1 / mass;
  switch (model)
  {
    case vtkParticleImageAccumulator::XRAY:
      limit = c.XRay(area);
      variance = limit * limit * (1 - p) / (n * p);
      break;
    case vtkParticleImageAccumulator::ILLUMINANT:
    {
      limit = c.Illuminant();
      const double second = c.I3 / c.I1; // E[rho^2] over the column's points
      variance = (second - limit * limit) / (n * p);
      break;
    }
    default:
    {
      limit = c.Attenuated();
      const double ew = c.W1 / c.I1;
      const double spread = (c.K3 - 2 * limit * c.K2 + limit * limit * c.K1) / c.I1;
      variance = spread / (n * p * ew * ew);
      break;
    }
  }
}

// Squared relative errors summed over the pixels, measured and predicted.
struct Errors
{
  double Measured = 0.0;
  double Predicted = 0.0;
  int Pixels = 0;
  double MeasuredRms() const { return std::sqrt(this->Measured / this->Pixels); }
  double PredictedRms() const { return std::sqrt(this->Predicted / this->Pixels); }
};

// The pixel column of each cell (by its centre).
std::function<int(vtkIdType)> ColumnOfCell(vtkDataSet* data)
{
  auto column = std::make_shared<std::vector<int>>(data->GetNumberOfCells());
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    double b[6];
    data->GetCellBounds(c, b);
    (*column)[c] =
      static_cast<int>(0.5 * (b[0] + b[1])) + NX * static_cast<int>(0.5 * (b[2] + b[3]));
  }
  return [column](vtkIdType c) { return (*column)[c]; };
}

// The measured error of one image and its prediction: the independent-point variance of
// each pixel times that pixel's integrated autocorrelation time tau_p, measured on the
// chains by batch means of the pixel's indicator.
void Compare(int model,
  const Image& image,
  const SceneLimits& limits,
  vtkDataSet* data,
  const std::vector<double>& cellMass,
  Errors& errors)
{
  const std::vector<double> estimate = PointArray(image.Data, "Estimate");
  const testdata::DistributionCheck chains = testdata::CheckDistribution(image.Points,
    image.Points->GetFieldData()->GetArray("NumberOfChains")->GetComponent(0, 0),
    data,
    cellMass,
    ColumnOfCell(data),
    NX * NY);
  const double pixels = static_cast<double>(limits.Columns.size());
  for (std::size_t p = 0; p < limits.Columns.size(); ++p)
  {
    const ColumnLimits& c = limits.Columns[p];
    // Columns with at least a quarter of the mean mass (the others hold too few points
    // for a ratio to be near its limit at the smallest N).
    if (c.I1 < 0.25 * limits.Mass / pixels)
    {
      continue;
    }
    double limit, variance;
    Prediction(model, c, limits.Mass, image.N, 1.0, limit, variance);
    const double r = (estimate[p] - limit) / limit;
    errors.Measured += r * r;
    errors.Predicted += chains.Tau[p] * variance / (limit * limit);
    ++errors.Pixels;
  }
}

const char* ModelName(int model)
{
  return model == 0 ? "XRay" : (model == 1 ? "Illuminant" : "AttenuatedIlluminant");
}

// RMS relative errors at N, 4N, 16N (two seeds pooled at each): each at most 0.6 times
// the previous (the rate 1/sqrt(N) gives 0.5; a bias would stall it) and at most 1.5
// times the prediction from the chains' measured correlation.
void CheckConvergence(vtkDataSet* data, const SceneLimits& limits, const char* mesh)
{
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  const std::vector<double> cellMass = testdata::ExactCellMasses(
    data, [f](vtkIdType i) { return f->GetComponent(i, 0); }, false);
  Pipeline pipeline(data);
  pipeline.Accumulator->SetResolution(NX, NY);
  for (int model = 0; model < 3; ++model)
  {
    double previous = 0.0;
    for (int level = 0; level < 3; ++level)
    {
      const vtkIdType n = 20000 << (2 * level);
      Errors e;
      for (unsigned seed = 1; seed <= 2; ++seed)
      {
        const Image image = pipeline.Run(model, n, seed);
        Compare(model, image, limits, data, cellMass, e);
        // Every point lands in the image.
        const std::vector<double> count = PointArray(image.Data, "Count");
        if (!count.empty())
        {
          double total = 0.0;
          for (double c : count)
          {
            total += c;
          }
          EXPECT_EQ(total, static_cast<double>(n));
        }
        EXPECT_EQ(Field(image.Data, "OutsidePoints"), 0.0);
      }
      std::cout << mesh << " " << ModelName(model) << " N=" << n << ": RMS relative error "
                << e.MeasuredRms() << ", predicted " << e.PredictedRms() << "\n";
      EXPECT_LT(e.MeasuredRms(), 1.5 * e.PredictedRms())
        << mesh << " " << ModelName(model) << " N=" << n;
      if (level > 0)
      {
        EXPECT_LE(e.MeasuredRms(), 0.6 * previous) << mesh << " " << ModelName(model) << " N=" << n;
      }
      previous = e.MeasuredRms();
    }
  }
}

} // namespace

// The sampler's TotalMass is the exact integral of rho (cell by cell, closed forms), on
// both meshes; the quadrature of the limits agrees with it.
TEST(ParticleImageAccumulator, TotalMassIsTheExactIntegral)
{
  auto image = SceneImage();
  auto tets = SceneTetrahedra();
  for (vtkDataSet* data : { static_cast<vtkDataSet*>(image), static_cast<vtkDataSet*>(tets) })
  {
    vtkDataArray* f = data->GetPointData()->GetArray("f");
    const std::vector<double> masses = testdata::ExactCellMasses(
      data, [f](vtkIdType i) { return f->GetComponent(i, 0); }, false);
    double exact = 0.0;
    for (double m : masses)
    {
      exact += m;
    }
    Pipeline pipeline(data);
    pipeline.Accumulator->SetResolution(NX, NY);
    const Image out = pipeline.Run(vtkParticleImageAccumulator::XRAY, 1000);
    EXPECT_NEAR(Field(pipeline.Sampler->GetOutput(), "TotalMass"), exact, 1e-12 * exact);
    EXPECT_NEAR(Field(out.Data, "TotalMass"), exact, 1e-12 * exact);
  }
}

// The quadrature behind the limits integrates rho exactly: its mass equals the closed
// forms cell by cell, on both meshes.
TEST(ParticleImageAccumulator, QuadratureIsExactForRho)
{
  auto image = SceneImage();
  auto tets = SceneTetrahedra();
  const double imageMass = ImageLimits(image).Mass;
  const double tetMass = TetraLimits(tets).Mass;
  for (auto [data, mass] : { std::pair<vtkDataSet*, double>(image, imageMass),
         std::pair<vtkDataSet*, double>(tets, tetMass) })
  {
    vtkDataArray* f = data->GetPointData()->GetArray("f");
    double exact = 0.0;
    for (double m : testdata::ExactCellMasses(
           data, [f](vtkIdType i) { return f->GetComponent(i, 0); }, false))
    {
      exact += m;
    }
    EXPECT_NEAR(mass, exact, 1e-10 * exact);
  }
}

TEST(ParticleImageAccumulator, ConvergesOnARegularGrid)
{
  auto image = SceneImage();
  CheckConvergence(image, ImageLimits(image), "image");
}

TEST(ParticleImageAccumulator, ConvergesOnATetrahedralMesh)
{
  auto tets = SceneTetrahedra();
  CheckConvergence(tets, TetraLimits(tets), "tetrahedra");
}

// z_max from the grid is the exact front face of the support cells: on the image scene it
// equals the highest positive voxel's top face, and on the tetrahedra the exit of the
// centre line from the highest positive tetrahedron.
TEST(ParticleImageAccumulator, ZMaxIsTheFrontOfTheSupport)
{
  auto image = SceneImage();
  auto tets = SceneTetrahedra();
  const SceneLimits imageLimits = ImageLimits(image);
  const SceneLimits tetLimits = TetraLimits(tets);
  for (int mesh = 0; mesh < 2; ++mesh)
  {
    Pipeline pipeline(mesh == 0 ? static_cast<vtkDataSet*>(image) : tets);
    pipeline.Accumulator->SetResolution(NX, NY);
    const Image out = pipeline.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 20000);
    const std::vector<double> zmax = PointArray(out.Data, "ZMax");
    const SceneLimits& limits = mesh == 0 ? imageLimits : tetLimits;
    ASSERT_EQ(zmax.size(), limits.Columns.size());
    for (std::size_t p = 0; p < zmax.size(); ++p)
    {
      EXPECT_NEAR(zmax[p], limits.Columns[p].ZMax, 1e-9) << "mesh " << mesh << " pixel " << p;
    }
  }
}

// A very large AttenuationA weighs all points equally: the Illuminant image.
TEST(ParticleImageAccumulator, LargeAttenuationIsIlluminant)
{
  auto image = SceneImage();
  Pipeline pipeline(image);
  pipeline.Accumulator->SetAttenuationA(1e14);
  const Image attenuated = pipeline.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000);
  const Image illuminant = pipeline.Run(vtkParticleImageAccumulator::ILLUMINANT, 50000);
  const std::vector<double> a = PointArray(attenuated.Data, "Estimate");
  const std::vector<double> b = PointArray(illuminant.Data, "Estimate");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t p = 0; p < a.size(); ++p)
  {
    EXPECT_NEAR(a[p], b[p], 1e-9 * (1.0 + b[p]));
  }
}

namespace
{

// A ball of radius R about C: point array "Density" = max(0, R - |x - C|) on a lattice of
// spacing H over [-1, 1]^3.
constexpr double R = 0.7;
constexpr double H = 0.05;
const glm::dvec3 C(0.1, -0.05, 0.02);

double Ball(double x, double y, double z)
{
  return std::max(0.0, R - glm::length(glm::dvec3(x, y, z) - C));
}

void RenameToDensity(vtkDataSet* data)
{
  data->GetPointData()->GetArray("f")->SetName("Density");
}

vtkSmartPointer<vtkImageData> BallImage()
{
  const int dims[3] = { 41, 41, 41 };
  const double origin[3] = { -1, -1, -1 };
  const double spacing[3] = { H, H, H };
  auto image = testdata::MakeImage(dims, origin, spacing, Ball);
  RenameToDensity(image);
  return image;
}

// One point with a density: the accumulator needs points, z_max comes from the Source.
vtkSmartPointer<vtkPolyData> OnePoint()
{
  auto points = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->InsertNextPoint(C.x, C.y, C.z);
  points->SetPoints(p);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("Density");
  rho->InsertNextValue(R);
  points->GetPointData()->AddArray(rho);
  return points;
}

std::vector<double> BallDepths(vtkDataSet* source,
  const glm::dvec3& direction,
  const glm::dvec3& up,
  bool fast,
  vtkImageData* out = nullptr)
{
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputData(OnePoint());
  accumulator->SetInputData(1, source);
  accumulator->SetRenderingModelToAttenuatedIlluminant();
  accumulator->SetViewDirection(direction.x, direction.y, direction.z);
  accumulator->SetViewUp(up.x, up.y, up.z);
  accumulator->SetResolution(48, 40);
  accumulator->SetUseImageFastPath(fast);
  accumulator->Update();
  if (out)
  {
    out->DeepCopy(accumulator->GetOutput());
  }
  return PointArray(accumulator->GetOutput(), "ZMax");
}

// The closed-form depths (boxes, tetrahedra) are VTK's cell intersection's: the same
// pixels are hit, at the same depth to rounding.
void ExpectSameDepths(const std::vector<double>& a, const std::vector<double>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  int hit = 0;
  for (std::size_t p = 0; p < a.size(); ++p)
  {
    // ZMax is 0 where the line misses the support and no point lies in the pixel.
    EXPECT_NEAR(a[p], b[p], 1e-9) << what << " pixel " << p;
    hit += a[p] != 0.0 ? 1 : 0;
  }
  EXPECT_GT(hit, 300) << what;
}

// Checks depths against the ball: z_max = C.(-d) + sqrt(R^2 - s^2), s the distance of the
// pixel's line from C, wherever the line is well inside the silhouette (s < 0.8 R). The
// support cells are those with a vertex inside the ball: their front face lies at most one
// cell (plus the surface's rise over a cell diagonal, slope <= 4/3 there) in front of the
// sphere, and at most one cell behind it.
void CheckBall(const std::vector<double>& zmax, vtkImageData* image, const char* what)
{
  const glm::dvec3 d =
    glm::normalize(glm::dvec3(image->GetFieldData()->GetArray("ViewDirection")->GetTuple3(0)[0],
      image->GetFieldData()->GetArray("ViewDirection")->GetTuple3(0)[1],
      image->GetFieldData()->GetArray("ViewDirection")->GetTuple3(0)[2]));
  double r3[3], u3[3];
  image->GetFieldData()->GetArray("ViewRight")->GetTuple(0, r3);
  image->GetFieldData()->GetArray("ViewUp")->GetTuple(0, u3);
  const glm::dvec3 right(r3[0], r3[1], r3[2]), up(u3[0], u3[1], u3[2]);
  int checked = 0;
  double meanError = 0.0;
  for (int j = 0; j < 40; ++j)
  {
    for (int i = 0; i < 48; ++i)
    {
      double centre[3];
      const int ijk[3] = { i, j, 0 };
      image->GetPoint(image->ComputePointId(const_cast<int*>(ijk)), centre);
      const double su = centre[0] - glm::dot(C, right);
      const double sv = centre[1] - glm::dot(C, up);
      const double s2 = su * su + sv * sv;
      if (s2 > 0.64 * R * R)
      {
        continue;
      }
      const double exact = -glm::dot(C, d) + std::sqrt(R * R - s2);
      const double error = zmax[i + 48 * j] - exact;
      EXPECT_LE(error, H * (1.0 + std::sqrt(3.0) * 4.0 / 3.0))
        << what << " pixel " << i << "," << j;
      EXPECT_GE(error, -std::sqrt(3.0) * H) << what << " pixel " << i << "," << j;
      meanError += error;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
  // On average the front face is about half a cell in front of the sphere.
  meanError /= checked;
  EXPECT_GT(meanError, 0.0) << what;
  EXPECT_LT(meanError, 1.5 * H) << what;
}

} // namespace

// A support full of holes (4% of the points positive at random): an oblique view's voxel
// boxes, which rasterise only the cells a line can enter first (the front shell), give VTK's
// cell intersection's depths over every cell, pixel for pixel, lines that only touch a cell
// at an edge included; a second camera on the same grid (its support kept) too, and one
// after the Density changed. The support's cell count is that of cells with a positive
// corner, counted here.
TEST(ParticleImageAccumulator, VoxelBoxesOfAHollowSupportAreTheCellIntersections)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(21, 17, 19);
  image->SetSpacing(0.5, 0.75, 0.6);
  image->SetOrigin(-1.0, 0.5, 2.0);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("Density");
  rho->SetNumberOfValues(image->GetNumberOfPoints());
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (vtkIdType i = 0; i < rho->GetNumberOfValues(); ++i)
  {
    rho->SetValue(i, uniform(random) < 0.04 ? 1.0 : 0.0);
  }
  image->GetPointData()->AddArray(rho);
  vtkNew<vtkPolyData> points;
  vtkNew<vtkPoints> p;
  p->InsertNextPoint(4.0, 6.5, 7.4);
  points->SetPoints(p);
  vtkNew<vtkDoubleArray> pointRho;
  pointRho->SetName("Density");
  pointRho->InsertNextValue(1.0);
  points->GetPointData()->AddArray(pointRho);
  auto depths = [&](vtkParticleImageAccumulator* accumulator, const glm::dvec3& d, bool fast)
  {
    accumulator->SetInputData(points);
    accumulator->SetInputData(1, image);
    accumulator->SetRenderingModelToAttenuatedIlluminant();
    accumulator->SetViewDirection(d.x, d.y, d.z);
    accumulator->SetViewUp(0.0, 0.0, 1.0);
    accumulator->SetResolution(64, 56);
    accumulator->SetUseImageFastPath(fast);
    accumulator->Update();
    return PointArray(accumulator->GetOutput(), "ZMax");
  };
  const glm::dvec3 directions[2] = { glm::normalize(glm::dvec3(0.8, -0.45, 0.3)),
    glm::normalize(glm::dvec3(-0.3, 0.6, -0.74)) };
  vtkNew<vtkParticleImageAccumulator> kept; // one accumulator for both cameras
  for (const glm::dvec3& d : directions)
  {
    vtkNew<vtkParticleImageAccumulator> general;
    const std::vector<double> exact = depths(general, d, false);
    const std::vector<double> boxes = depths(kept, d, true);
    EXPECT_EQ(std::string(kept->GetOutput()
                            ->GetFieldData()
                            ->GetAbstractArray("ZMaxSource")
                            ->GetVariantValue(0)
                            .ToString()),
      "Grid (voxel boxes)");
    ExpectSameDepths(boxes,
      exact,
      d.x > 0 ? "hollow support, first camera" : "hollow support, second camera (support kept)");
  }
  const int* dims = image->GetDimensions();
  int withPositiveCorner = 0;
  for (int k = 0; k + 1 < dims[2]; ++k)
  {
    for (int j = 0; j + 1 < dims[1]; ++j)
    {
      for (int i = 0; i + 1 < dims[0]; ++i)
      {
        bool positive = false;
        for (int corner = 0; corner < 8; ++corner)
        {
          int ijk[3] = { i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1) };
          positive = positive || rho->GetValue(image->ComputePointId(ijk)) > 0.0;
        }
        withPositiveCorner += positive ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(
    kept->GetOutput()->GetFieldData()->GetArray("SupportCells")->GetTuple1(0), withPositiveCorner);
  EXPECT_GT(withPositiveCorner, 500);
  EXPECT_LT(withPositiveCorner, 4000);
  // A changed Density (the same grid object) is seen: the kept support is not reused.
  for (vtkIdType i = 0; i < rho->GetNumberOfValues(); ++i)
  {
    rho->SetValue(i, 1.0 - rho->GetValue(i));
  }
  rho->Modified();
  vtkNew<vtkParticleImageAccumulator> general;
  ExpectSameDepths(depths(kept, directions[0], true),
    depths(general, directions[0], false),
    "after the Density changed");
}

// z_max from the grid matches the ball along the axis and obliquely, through the image
// columns and through cell intersection; the two paths agree exactly where both apply;
// tetrahedra of the same lattice give the same shape.
TEST(ParticleImageAccumulator, ZMaxMatchesABall)
{
  auto image = BallImage();
  vtkNew<vtkImageData> out;
  const glm::dvec3 down(0, 0, -1), up(0, 1, 0);
  const std::vector<double> fast = BallDepths(image, down, up, true, out);
  EXPECT_EQ(
    std::string(out->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString()),
    "Grid (image columns)");
  CheckBall(fast, out, "image, axis view, columns");
  const std::vector<double> general = BallDepths(image, down, up, false, out);
  EXPECT_EQ(
    std::string(out->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString()),
    "Grid (cell intersection)");
  ASSERT_EQ(fast.size(), general.size());
  for (std::size_t p = 0; p < fast.size(); ++p)
  {
    EXPECT_NEAR(fast[p], general[p], 1e-12) << "pixel " << p;
  }
  // Looking up the x axis, and from an oblique direction.
  const glm::dvec3 alongX(1, 0, 0), upZ(0, 0, 1);
  const std::vector<double> xFast = BallDepths(image, alongX, upZ, true, out);
  CheckBall(xFast, out, "image, +x view, columns");
  const std::vector<double> xGeneral = BallDepths(image, alongX, upZ, false, out);
  for (std::size_t p = 0; p < xFast.size(); ++p)
  {
    EXPECT_NEAR(xFast[p], xGeneral[p], 1e-12) << "pixel " << p;
  }
  const glm::dvec3 oblique(0.3, -0.5, -0.8);
  const std::vector<double> boxes = BallDepths(image, oblique, up, true, out);
  EXPECT_EQ(
    std::string(out->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString()),
    "Grid (voxel boxes)");
  CheckBall(boxes, out, "image, oblique view, boxes");
  const std::vector<double> obliqueGeneral = BallDepths(image, oblique, up, false, out);
  CheckBall(obliqueGeneral, out, "image, oblique view, cell intersection");
  ExpectSameDepths(boxes, obliqueGeneral, "image, oblique: boxes vs cell intersection");

  auto tets = testdata::MakeTensorGrid(testdata::UniformCoordinates(40, 2.0, -1.0),
    testdata::UniformCoordinates(40, 2.0, -1.0),
    testdata::UniformCoordinates(40, 2.0, -1.0),
    Ball);
  RenameToDensity(tets);
  for (const glm::dvec3& view : { down, oblique })
  {
    const std::vector<double> closed = BallDepths(tets, view, up, true, out);
    EXPECT_EQ(std::string(
                out->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString()),
      "Grid (tetrahedra)");
    CheckBall(closed, out, "tetrahedra, closed form");
    const std::vector<double> vtk = BallDepths(tets, view, up, false, out);
    CheckBall(vtk, out, "tetrahedra, cell intersection");
    ExpectSameDepths(closed, vtk, "tetrahedra: closed form vs cell intersection");
  }
}

// Cells the Source's vtkGhostType marks as hidden (or owned elsewhere, or refined) carry no
// density, whatever their corners' point Density or their cell Density says: with the
// ball's cells from z = 0.05 up hidden, the front of the support is that plane, through
// the image columns and through cell intersection alike.
TEST(ParticleImageAccumulator, GhostCellsLeaveTheSupport)
{
  const int kCut = 21; // cells k >= kCut hidden: their lower face z >= -1 + kCut H = 0.05
  const double zCut = -1.0 + kCut * H;
  auto image = BallImage();
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfTuples(image->GetNumberOfCells());
  for (vtkIdType c = 0; c < image->GetNumberOfCells(); ++c)
  {
    const vtkIdType k = c / (40 * 40);
    ghosts->SetValue(c, k >= kCut ? vtkDataSetAttributes::HIDDENCELL : 0);
  }
  vtkNew<vtkPointDataToCellData> toCells; // the same support as cell Density
  toCells->SetInputData(image);
  toCells->Update();
  vtkSmartPointer<vtkImageData> cellImage = vtkImageData::SafeDownCast(toCells->GetOutput());
  cellImage->GetPointData()->RemoveArray("Density");
  ASSERT_NE(cellImage->GetCellData()->GetArray("Density"), nullptr);
  const glm::dvec3 down(0, 0, -1), up(0, 1, 0);
  for (vtkImageData* source : { image.GetPointer(), cellImage.GetPointer() })
  {
    const char* what = source == image.GetPointer() ? "point Density" : "cell Density";
    const std::vector<double> whole = BallDepths(source, down, up, true);
    source->GetCellData()->AddArray(ghosts);
    for (bool fast : { true, false })
    {
      const std::vector<double> cut = BallDepths(source, down, up, fast);
      ASSERT_EQ(cut.size(), whole.size());
      int onPlane = 0;
      for (std::size_t p = 0; p < cut.size(); ++p)
      {
        // Only where the whole ball's front lies above the plane does the cut change it.
        if (whole[p] > zCut + 1e-9)
        {
          EXPECT_NEAR(cut[p], zCut, 1e-9)
            << what << (fast ? " columns" : " cells") << " pixel " << p;
          ++onPlane;
        }
        else
        {
          EXPECT_NEAR(cut[p], whole[p], 1e-9) << what << " pixel " << p;
        }
      }
      EXPECT_GT(onPlane, 500) << what;
    }
    source->GetCellData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  }
}

// Without the grid z_max is the front-most point of each pixel: never in front of the
// grid's z_max, and the field data says which was used.
TEST(ParticleImageAccumulator, ZMaxFromPointsLiesBehindTheGrids)
{
  auto image = SceneImage();
  Pipeline withGrid(image);
  Pipeline withoutGrid(image, false);
  withoutGrid.Accumulator->UseSamplerDensityFieldOff();
  withGrid.Accumulator->SetResolution(NX, NY);
  withoutGrid.Accumulator->SetResolution(NX, NY);
  const Image a = withGrid.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000);
  const Image b = withoutGrid.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000);
  EXPECT_EQ(
    std::string(
      b.Data->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString()),
    "Points");
  const std::vector<double> grid = PointArray(a.Data, "ZMax");
  const std::vector<double> points = PointArray(b.Data, "ZMax");
  double gap = 0.0;
  for (std::size_t p = 0; p < grid.size(); ++p)
  {
    EXPECT_LE(points[p], grid[p] + 1e-12);
    gap += grid[p] - points[p];
  }
  EXPECT_GT(gap / grid.size(), 0.0);
}

// With no Source connected, the accumulator takes the grid from the sampler its points
// come from (no second input to pick in the GUI): the same z_max and the same image as
// with the Source connected, bit for bit, and the field data says the grid was used.
TEST(ParticleImageAccumulator, FindsTheSamplersDensityField)
{
  auto image = SceneImage();
  Pipeline connected(image);
  Pipeline found(image, false);
  connected.Accumulator->SetResolution(NX, NY);
  found.Accumulator->SetResolution(NX, NY);
  const Image a = connected.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000);
  const Image b = found.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000);
  const std::string source =
    b.Data->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString();
  EXPECT_EQ(
    source, a.Data->GetFieldData()->GetAbstractArray("ZMaxSource")->GetVariantValue(0).ToString());
  EXPECT_NE(source, "Points");
  EXPECT_EQ(PointArray(a.Data, "ZMax"), PointArray(b.Data, "ZMax"));
  EXPECT_EQ(PointArray(a.Data, "Estimate"), PointArray(b.Data, "Estimate"));
  // A new seed: the field found is the one formed with the new points.
  const Image c = found.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000, 2);
  const Image d = connected.Run(vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT, 50000, 2);
  EXPECT_EQ(PointArray(c.Data, "Estimate"), PointArray(d.Data, "Estimate"));
}

// An oblique view of rotated data is the axis view of the data: a cube [-1, 1]^3 of
// hexahedra, rotated 45 degrees about x and seen along the rotated -z, projects onto the
// same square, so with twice the height the pixels coincide (offset H/2) and the rest is
// empty. z_max agrees to rounding; the X-ray estimates of the two independent samples
// differ by no more than their noise: relative variance tau_p / N_p each, tau_p measured
// on each chain by batch means of the pixel's indicator.
TEST(ParticleImageAccumulator, ObliqueViewOfRotatedDataEqualsAxisView)
{
  const double c = std::sqrt(0.5);
  auto field = [](double x, double y, double z)
  {
    return std::max(
      0.0, 0.9 - 0.5 * (x - 0.2) * (x - 0.2) - 0.7 * y * y - 0.3 * (z + 0.4) * (z + 0.4) - 0.2 * z);
  };
  const int cells = 16;
  const std::vector<double> axis = testdata::UniformCoordinates(cells, 2.0, -1.0);
  auto straight = testdata::MakeTensorGrid(axis, axis, axis, field, false);
  auto rotated = testdata::MakeTensorGrid(axis,
    axis,
    axis,
    field,
    false,
    [c](double x[3])
    {
      const double y = x[1], z = x[2];
      x[1] = c * y - c * z;
      x[2] = c * y + c * z;
    });
  Pipeline a(straight);
  a.Accumulator->SetResolution(cells, cells);
  Pipeline b(rotated);
  b.Accumulator->SetResolution(cells, 2 * cells);
  b.Accumulator->SetViewDirection(0, c, -c); // R (0, 0, -1)
  b.Accumulator->SetViewUp(0, c, c);         // R (0, 1, 0)
  const vtkIdType n = 200000;
  const auto pixelOf = [&](int i, int j) { return i + cells * (j + cells / 2); };

  const int attenuated = vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT;
  const std::vector<double> za = PointArray(a.Run(attenuated, n, 3).Data, "ZMax");
  const std::vector<double> zb = PointArray(b.Run(attenuated, n, 4).Data, "ZMax");
  for (int j = 0; j < cells; ++j)
  {
    for (int i = 0; i < cells; ++i)
    {
      EXPECT_NEAR(zb[pixelOf(i, j)], za[i + cells * j], 1e-9) << "pixel " << i << "," << j;
    }
  }

  const Image ia = a.Run(vtkParticleImageAccumulator::XRAY, n, 3);
  const Image ib = b.Run(vtkParticleImageAccumulator::XRAY, n, 4);
  for (int k = 0; k < 2; ++k)
  {
    EXPECT_NEAR(ia.Data->GetSpacing()[k], ib.Data->GetSpacing()[k], 1e-12);
  }
  EXPECT_NEAR(ia.Data->GetOrigin()[0], ib.Data->GetOrigin()[0], 1e-12);
  EXPECT_NEAR(ia.Data->GetOrigin()[1],
    ib.Data->GetOrigin()[1] + 0.5 * cells * ib.Data->GetSpacing()[1],
    1e-12);
  const std::vector<double> ea = PointArray(ia.Data, "Estimate");
  const std::vector<double> eb = PointArray(ib.Data, "Estimate");
  const std::vector<double> na = PointArray(ia.Data, "Count");
  // Pixel columns of the cells (the same cell order in both grids).
  const auto column = [cells](vtkIdType cell)
  { return static_cast<int>(cell % cells) + cells * static_cast<int>((cell / cells) % cells); };
  const std::vector<double> mass(straight->GetNumberOfCells(), 1.0);
  const auto ta = testdata::CheckDistribution(ia.Points, 16, straight, mass, column, cells * cells);
  const auto tb = testdata::CheckDistribution(ib.Points, 16, rotated, mass, column, cells * cells);
  double squared = 0.0, predicted = 0.0;
  int used = 0;
  for (int j = 0; j < 2 * cells; ++j)
  {
    for (int i = 0; i < cells; ++i)
    {
      if (j < cells / 2 || j >= cells + cells / 2)
      {
        EXPECT_EQ(eb[i + cells * j], 0.0) << "outside the square: empty";
      }
    }
  }
  for (int p = 0; p < cells * cells; ++p)
  {
    if (na[p] < 50)
    {
      continue; // too few points for the relative variance to be 1 / N_p
    }
    const double r = (eb[pixelOf(p % cells, p / cells)] - ea[p]) / ea[p];
    squared += r * r;
    predicted += (ta.Tau[p] + tb.Tau[p]) / na[p];
    ++used;
  }
  const double rms = std::sqrt(squared / used);
  const double bound = 1.5 * std::sqrt(predicted / used);
  std::cout << "oblique vs axis (X-ray): RMS relative difference " << rms << " over " << used
            << " pixels; predicted " << std::sqrt(predicted / used) << "\n";
  EXPECT_GT(used, 100);
  EXPECT_LT(rms, bound);
}

// Images of two seeds (and two point counts) align pixel for pixel; the plane covers the
// source's bounds, not the points'.
TEST(ParticleImageAccumulator, ImagesOfTwoSeedsAlign)
{
  auto image = SceneImage();
  Pipeline pipeline(image);
  const Image a = pipeline.Run(vtkParticleImageAccumulator::XRAY, 3000, 1);
  const Image b = pipeline.Run(vtkParticleImageAccumulator::XRAY, 7000, 2);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_EQ(a.Data->GetOrigin()[k], b.Data->GetOrigin()[k]);
    EXPECT_EQ(a.Data->GetSpacing()[k], b.Data->GetSpacing()[k]);
  }
  for (int k = 0; k < 6; ++k)
  {
    EXPECT_EQ(a.Data->GetExtent()[k], b.Data->GetExtent()[k]);
  }
  // Default resolution for image data seen along z: its point counts; the origin is the
  // centre of pixel (0, 0) and the plane spans the bounds.
  EXPECT_EQ(a.Data->GetExtent()[1], NX);
  EXPECT_EQ(a.Data->GetExtent()[3], NY);
  const double du = static_cast<double>(NX) / (NX + 1);
  EXPECT_NEAR(a.Data->GetSpacing()[0], du, 1e-12);
  EXPECT_NEAR(a.Data->GetOrigin()[0], 0.5 * du, 1e-12);
}

// ViewHeight > 0: the image is the window a render view shows (centre, height, square
// pixels, the camera's right and up), not the source's box. The counts are those of the
// points binned here by that definition, the pixels outside hold nothing, the points
// outside the window are OutsidePoints, and no warning is raised for them.
TEST(ParticleImageAccumulator, ViewWindowIsTheCameraFrame)
{
  auto points = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("Density");
  metropolis::RandomStream rng(11);
  const int n = 20000;
  for (int i = 0; i < n; ++i)
  {
    p->InsertNextPoint(rng.Uniform() * 2 - 1, rng.Uniform() * 3 - 1, rng.Uniform() - 0.5);
    rho->InsertNextValue(1.0);
  }
  points->SetPoints(p);
  points->GetPointData()->AddArray(rho);
  const glm::dvec3 d = glm::normalize(glm::dvec3(-1.0, -2.0, -3.0));
  const glm::dvec3 upHint(0.0, 0.0, 1.0);
  const glm::dvec3 center(0.2, 0.4, -0.1);
  const double height = 1.7;
  const int W = 37, H = 23;
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputData(points);
  accumulator->SetViewDirection(d.x, d.y, d.z);
  accumulator->SetViewUp(upHint.x, upHint.y, upHint.z);
  accumulator->SetViewCenter(center.x, center.y, center.z);
  accumulator->SetViewHeight(height);
  accumulator->SetResolution(W, H);
  testdata::ErrorCatcher errors(accumulator);
  accumulator->Update();
  EXPECT_EQ(errors.Errors, 0);
  EXPECT_EQ(errors.Warnings, 0);
  vtkImageData* image = accumulator->GetOutput();
  ASSERT_EQ(image->GetDimensions()[0], W);
  ASSERT_EQ(image->GetDimensions()[1], H);
  const glm::dvec3 right = glm::normalize(glm::cross(d, upHint));
  const glm::dvec3 up = glm::cross(right, d);
  const double dv = height / H;
  EXPECT_NEAR(image->GetSpacing()[0], dv, 1e-15);
  EXPECT_NEAR(image->GetSpacing()[1], dv, 1e-15);
  // The image's centre is the centre's projection.
  EXPECT_NEAR(image->GetOrigin()[0] + 0.5 * (W - 1) * dv, glm::dot(center, right), 1e-12);
  EXPECT_NEAR(image->GetOrigin()[1] + 0.5 * (H - 1) * dv, glm::dot(center, up), 1e-12);
  std::vector<double> expected(static_cast<std::size_t>(W) * H, 0.0);
  int outside = 0;
  const double u0 = glm::dot(center, right) - 0.5 * W * dv;
  const double v0 = glm::dot(center, up) - 0.5 * H * dv;
  for (int i = 0; i < n; ++i)
  {
    double x[3];
    p->GetPoint(i, x);
    const glm::dvec3 X(x[0], x[1], x[2]);
    const double fu = (glm::dot(X, right) - u0) / dv, fv = (glm::dot(X, up) - v0) / dv;
    if (fu < 0 || fv < 0 || fu >= W || fv >= H)
    {
      ++outside;
      continue;
    }
    expected[static_cast<std::size_t>(fu) +
             static_cast<std::size_t>(W) * static_cast<std::size_t>(fv)] += 1;
  }
  ASSERT_GT(outside, n / 10); // the window leaves part of the points out
  ASSERT_LT(outside, n - n / 10);
  vtkDataArray* count = image->GetPointData()->GetArray("Count");
  ASSERT_NE(count, nullptr);
  for (vtkIdType q = 0; q < count->GetNumberOfTuples(); ++q)
  {
    ASSERT_EQ(count->GetTuple1(q), expected[static_cast<std::size_t>(q)]) << "pixel " << q;
  }
  EXPECT_EQ(image->GetFieldData()->GetArray("OutsidePoints")->GetTuple1(0), outside);
}

// The default resolution: image data along each axis gets its point counts (right, up);
// an oblique view and a tetrahedral mesh get 512 along the longer side, in proportion.
TEST(ParticleImageAccumulator, DefaultResolution)
{
  auto image = SceneImage();
  auto tets = SceneTetrahedra();
  struct Case
  {
    vtkDataSet* Data;
    glm::dvec3 Direction, Up;
    int Width, Height;
  };
  const Case cases[] = {
    { image, { 0, 0, -1 }, { 0, 1, 0 }, NX + 1, NY + 1 },
    { image, { 1, 0, 0 }, { 0, 0, 1 }, NY + 1, NZ + 1 },
    { image, { 0, -1, 0 }, { 1, 0, 0 }, NZ + 1, NX + 1 },
    { image, { 0.2, 0.1, -1 }, { 0, 1, 0 }, 512, -1 },
    { tets, { 0, 0, -1 }, { 0, 1, 0 }, 512, static_cast<int>(std::lround(512.0 * NY / NX)) },
  };
  for (const Case& k : cases)
  {
    Pipeline pipeline(k.Data);
    int executions = 0;
    vtkNew<vtkCallbackCommand> counter;
    counter->SetClientData(&executions);
    counter->SetCallback(
      [](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
    pipeline.Sampler->AddObserver(vtkCommand::EndEvent, counter);
    pipeline.Accumulator->SetViewDirection(k.Direction.x, k.Direction.y, k.Direction.z);
    pipeline.Accumulator->SetViewUp(k.Up.x, k.Up.y, k.Up.z);
    const Image out = pipeline.Run(vtkParticleImageAccumulator::XRAY, 2000);
    const int* e = out.Data->GetExtent();
    EXPECT_EQ(e[1] + 1, k.Width);
    if (k.Height > 0)
    {
      EXPECT_EQ(e[3] + 1, k.Height);
    }
    else
    {
      EXPECT_LT(e[3] + 1, 512);
    }
    EXPECT_EQ(executions, 1) << "the sampler runs once, also when its output sizes the image";
  }
}

// One sample set, many views: changing the view, resolution or model re-executes only
// the accumulator.
TEST(ParticleImageAccumulator, ChangingTheViewDoesNotResample)
{
  auto image = SceneImage();
  Pipeline pipeline(image);
  int samplerRuns = 0, accumulatorRuns = 0;
  vtkNew<vtkCallbackCommand> a, b;
  auto count = [](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); };
  a->SetClientData(&samplerRuns);
  a->SetCallback(count);
  b->SetClientData(&accumulatorRuns);
  b->SetCallback(count);
  pipeline.Sampler->AddObserver(vtkCommand::EndEvent, a);
  pipeline.Accumulator->AddObserver(vtkCommand::EndEvent, b);
  pipeline.Run(vtkParticleImageAccumulator::XRAY, 5000);
  EXPECT_EQ(samplerRuns, 1);
  EXPECT_EQ(accumulatorRuns, 1);
  pipeline.Accumulator->SetViewDirection(1, 0, 0);
  pipeline.Accumulator->SetViewUp(0, 0, 1);
  pipeline.Accumulator->Update();
  pipeline.Accumulator->SetResolution(30, 12);
  pipeline.Accumulator->Update();
  pipeline.Accumulator->SetRenderingModelToAttenuatedIlluminant();
  pipeline.Accumulator->Update();
  pipeline.Accumulator->SetAttenuationA(100);
  pipeline.Accumulator->Update();
  EXPECT_EQ(samplerRuns, 1);
  EXPECT_EQ(accumulatorRuns, 5);
  EXPECT_EQ(pipeline.Accumulator->GetOutput()->GetExtent()[1], 29);
}

// Bad input: a clear error through VTK, an empty image, the input untouched.
TEST(ParticleImageAccumulator, BadInputIsAClearError)
{
  auto points = OnePoint();
  const vtkMTimeType before = points->GetMTime();
  struct Case
  {
    const char* Expect;
    std::function<void(vtkParticleImageAccumulator*)> Set;
  };
  auto image = BallImage();
  auto noDensity = vtkSmartPointer<vtkImageData>::New();
  noDensity->ShallowCopy(image);
  noDensity->GetPointData()->RemoveArray("Density");
  const Case cases[] = {
    { "AttenuationA must be positive",
      [](vtkParticleImageAccumulator* f) { f->SetAttenuationA(0); } },
    { "AttenuationA must be positive",
      [](vtkParticleImageAccumulator* f) { f->SetAttenuationA(std::nan("")); } },
    { "MaximumIntensity must be positive",
      [](vtkParticleImageAccumulator* f) { f->SetMaximumIntensity(-1); } },
    { "not parallel to ViewUp", [](vtkParticleImageAccumulator* f) { f->SetViewUp(0, 0, 2); } },
    { "not parallel to ViewUp",
      [](vtkParticleImageAccumulator* f) { f->SetViewDirection(0, 0, 0); } },
    { "Resolution must be positive",
      [](vtkParticleImageAccumulator* f) { f->SetResolution(-3, 4); } },
    { "pixels", [](vtkParticleImageAccumulator* f) { f->SetResolution(1000000, 1000000); } },
    { "no \"Density\" array",
      [&](vtkParticleImageAccumulator* f)
      {
        f->SetInputData(1, noDensity);
        f->SetRenderingModelToAttenuatedIlluminant();
      } },
  };
  for (const Case& k : cases)
  {
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputData(points);
    accumulator->SetResolution(8, 8);
    k.Set(accumulator);
    ErrorCatcher errors(accumulator);
    ErrorCatcher executive(accumulator->GetExecutive());
    accumulator->Update();
    EXPECT_GE(errors.Errors, 1) << k.Expect;
    EXPECT_NE(errors.Messages.find(k.Expect), std::string::npos) << errors.Messages;
    EXPECT_EQ(accumulator->GetOutput()->GetNumberOfPoints(), 0) << k.Expect;
  }
  // Points without a Density array, and a Density of the wrong shape or sign.
  auto bare = vtkSmartPointer<vtkPolyData>::New();
  bare->ShallowCopy(points);
  bare->GetPointData()->RemoveArray("Density");
  auto negative = vtkSmartPointer<vtkPolyData>::New();
  negative->DeepCopy(points);
  vtkDoubleArray::SafeDownCast(negative->GetPointData()->GetArray("Density"))->SetValue(0, -1.0);
  for (auto [data, expect] :
    { std::pair<vtkPolyData*, const char*>(bare, "no point array \"Density\""),
      std::pair<vtkPolyData*, const char*>(negative, "must be finite and >= 0") })
  {
    vtkNew<vtkParticleImageAccumulator> accumulator;
    accumulator->SetInputData(data);
    accumulator->SetResolution(8, 8);
    ErrorCatcher errors(accumulator);
    ErrorCatcher executive(accumulator->GetExecutive());
    accumulator->Update();
    EXPECT_NE(errors.Messages.find(expect), std::string::npos) << errors.Messages;
    EXPECT_EQ(accumulator->GetOutput()->GetNumberOfPoints(), 0);
  }
  EXPECT_EQ(points->GetMTime(), before);
  EXPECT_EQ(points->GetPointData()->GetArray("Density")->GetComponent(0, 0), R);
}

namespace
{

// Colour through the sampler's ColorTransferFunction: c(s) = (s / 2, 0, 1 - s / 2) on
// [0, 2] (the scene's scalar is rho itself), or white.
vtkSmartPointer<vtkColorTransferFunction> Colors(bool white)
{
  auto ctf = vtkSmartPointer<vtkColorTransferFunction>::New();
  if (white)
  {
    ctf->AddRGBPoint(0.0, 1.0, 1.0, 1.0);
    ctf->AddRGBPoint(2.0, 1.0, 1.0, 1.0);
  }
  else
  {
    ctf->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
    ctf->AddRGBPoint(2.0, 1.0, 0.0, 0.0);
  }
  return ctf;
}

std::vector<double> Component(vtkImageData* image, const char* name, int component)
{
  vtkDataArray* a = image->GetPointData()->GetArray(name);
  std::vector<double> v;
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
  {
    v.push_back(a->GetComponent(i, component));
  }
  return v;
}

} // namespace

// White particles give the grey image exactly: ColorEstimate = Estimate in each channel
// and RGB = Intensity (I_max 255), for both illuminant models. X-ray ignores colours.
TEST(ParticleImageAccumulator, WhiteParticlesGiveTheGreyImage)
{
  auto image = SceneImage();
  Pipeline pipeline(image);
  pipeline.Sampler->SetColorTransferFunction(Colors(true));
  for (int model :
    { vtkParticleImageAccumulator::ILLUMINANT, vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT })
  {
    const Image out = pipeline.Run(model, 40000);
    ASSERT_NE(out.Points->GetPointData()->GetArray("Colors"), nullptr);
    const std::vector<double> estimate = PointArray(out.Data, "Estimate");
    const std::vector<double> intensity = PointArray(out.Data, "Intensity");
    for (int k = 0; k < 3; ++k)
    {
      const std::vector<double> colour = Component(out.Data, "ColorEstimate", k);
      const std::vector<double> rgb = Component(out.Data, "RGB", k);
      ASSERT_EQ(colour.size(), estimate.size());
      for (std::size_t p = 0; p < estimate.size(); ++p)
      {
        EXPECT_NEAR(colour[p], estimate[p], 1e-12 * (1.0 + estimate[p]));
        EXPECT_EQ(rgb[p], std::round(intensity[p])) << ModelName(model) << " pixel " << p;
      }
    }
  }
  const Image xray = pipeline.Run(vtkParticleImageAccumulator::XRAY, 40000);
  EXPECT_EQ(xray.Data->GetPointData()->GetArray("RGB"), nullptr);
  pipeline.Accumulator->UseColorsOff();
  const Image plain = pipeline.Run(vtkParticleImageAccumulator::ILLUMINANT, 40000);
  EXPECT_EQ(plain.Data->GetPointData()->GetArray("RGB"), nullptr);
}

// SumArrays off (what the Metropolis Image representation asks for): the sums are not
// written, every other array and the field data are those of the same run with them, bit
// for bit, for each model with colours and opacity; on again, the sums come back.
TEST(ParticleImageAccumulator, SumArraysOffKeepsThePictureArrays)
{
  auto image = SceneImage();
  Pipeline pipeline(image);
  pipeline.Sampler->SetColorTransferFunction(Colors(false));
  pipeline.Accumulator->ComputeOpacityOn();
  const char* sums[] = {
    "Count", "DensitySum", "WeightSum", "WeightedDensitySum", "ZMax", "ColorSum"
  };
  for (int model : { vtkParticleImageAccumulator::XRAY,
         vtkParticleImageAccumulator::ILLUMINANT,
         vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT })
  {
    pipeline.Accumulator->SumArraysOn();
    const Image all = pipeline.Run(model, 20000);
    pipeline.Accumulator->SumArraysOff();
    const Image picture = pipeline.Run(model, 20000);
    vtkPointData* a = all.Data->GetPointData();
    vtkPointData* b = picture.Data->GetPointData();
    ASSERT_NE(a->GetArray("Count"), nullptr) << ModelName(model);
    if (model == vtkParticleImageAccumulator::ATTENUATED_ILLUMINANT)
    {
      ASSERT_NE(a->GetArray("WeightSum"), nullptr);
      ASSERT_NE(a->GetArray("ZMax"), nullptr);
    }
    if (model != vtkParticleImageAccumulator::XRAY) // X-ray has no colours
    {
      ASSERT_NE(a->GetArray("ColorSum"), nullptr) << ModelName(model);
    }
    for (const char* name : sums)
    {
      EXPECT_EQ(b->GetArray(name), nullptr) << name << " " << ModelName(model);
    }
    int kept = 0;
    for (int i = 0; i < a->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* x = a->GetArray(i);
      if (std::find_if(std::begin(sums),
            std::end(sums),
            [&](const char* n) { return std::string(n) == x->GetName(); }) != std::end(sums))
      {
        continue;
      }
      vtkDataArray* y = b->GetArray(x->GetName());
      ASSERT_NE(y, nullptr) << x->GetName() << " " << ModelName(model);
      ASSERT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues()) << x->GetName();
      for (vtkIdType v = 0; v < x->GetNumberOfValues(); ++v)
      {
        ASSERT_EQ(x->GetVariantValue(v), y->GetVariantValue(v)) << x->GetName() << " " << v;
      }
      ++kept;
    }
    // Intensity, Estimate, Opacity; with colours ColorEstimate and RGB
    EXPECT_EQ(kept, model == vtkParticleImageAccumulator::XRAY ? 3 : 5) << ModelName(model);
    EXPECT_EQ(b->GetNumberOfArrays(), kept) << ModelName(model);
    vtkFieldData* fa = all.Data->GetFieldData();
    vtkFieldData* fb = picture.Data->GetFieldData();
    ASSERT_EQ(fa->GetNumberOfArrays(), fb->GetNumberOfArrays());
    for (int i = 0; i < fa->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* x = fa->GetAbstractArray(i);
      vtkAbstractArray* y = fb->GetAbstractArray(x->GetName());
      ASSERT_NE(y, nullptr) << x->GetName();
      for (vtkIdType v = 0; v < x->GetNumberOfValues(); ++v)
      {
        EXPECT_EQ(x->GetVariantValue(v), y->GetVariantValue(v)) << x->GetName();
      }
    }
  }
  pipeline.Accumulator->SumArraysOn();
  EXPECT_NE(
    pipeline.Run(vtkParticleImageAccumulator::XRAY, 20000).Data->GetPointData()->GetArray("Count"),
    nullptr);
}

// A colour ramp c(s) = (s/2, 0, 1 - s/2) with s = rho: the channels split the estimate
// (red + blue = Estimate, to the bytes' rounding) and red converges to its exact limit
// int rho^3 / (2 int rho): at 4N the error is at most 0.6 times that at N, and at most 1.5
// times the prediction tau_p Var(rho^2 / 2) / N_p (moments by the same quadrature, tau_p
// by batch means as in the convergence tests) plus the bytes' rounding.
TEST(ParticleImageAccumulator, ColoursConvergeToTheirLimit)
{
  auto image = SceneImage();
  const SceneLimits limits = ImageLimits(image);
  vtkDataArray* f = image->GetPointData()->GetArray("f");
  const std::vector<double> cellMass = testdata::ExactCellMasses(
    image, [f](vtkIdType i) { return f->GetComponent(i, 0); }, false);
  Pipeline pipeline(image);
  pipeline.Accumulator->SetResolution(NX, NY);
  pipeline.Sampler->SetColorTransferFunction(Colors(false));
  double previous = 0.0;
  for (int level = 0; level < 2; ++level)
  {
    const vtkIdType n = 80000 << (2 * level);
    const Image out = pipeline.Run(vtkParticleImageAccumulator::ILLUMINANT, n, 2);
    const testdata::DistributionCheck chains =
      testdata::CheckDistribution(out.Points, 16, image, cellMass, ColumnOfCell(image), NX * NY);
    const std::vector<double> estimate = PointArray(out.Data, "Estimate");
    const std::vector<double> red = Component(out.Data, "ColorEstimate", 0);
    const std::vector<double> green = Component(out.Data, "ColorEstimate", 1);
    const std::vector<double> blue = Component(out.Data, "ColorEstimate", 2);
    double squared = 0.0, predicted = 0.0;
    int used = 0;
    for (std::size_t p = 0; p < estimate.size(); ++p)
    {
      EXPECT_NEAR(red[p] + blue[p], estimate[p], 1.0 / 255.0 * estimate[p] + 1e-12);
      EXPECT_EQ(green[p], 0.0);
      const ColumnLimits& c = limits.Columns[p];
      if (c.I1 < 0.25 * limits.Mass / limits.Columns.size())
      {
        continue;
      }
      const double exact = c.I3 / (2.0 * c.I1);
      const double variance = (c.I5 / (4.0 * c.I1) - exact * exact) / (n * c.I1 / limits.Mass);
      squared += (red[p] - exact) * (red[p] - exact) / (exact * exact);
      predicted += chains.Tau[p] * variance / (exact * exact);
      ++used;
    }
    const double rms = std::sqrt(squared / used);
    // Bytes round each colour by at most 1/510: a relative bias of at most 1/255 for red.
    const double bound = 1.5 * std::sqrt(predicted / used) + 1.0 / 255.0;
    std::cout << "red channel N=" << n << ": RMS relative error " << rms << ", predicted "
              << std::sqrt(predicted / used) << "\n";
    if (level > 0)
    {
      EXPECT_LE(rms, 0.6 * previous);
    }
    EXPECT_LT(rms, bound);
    previous = rms;
  }
}
