// The point-attribute oracle (issue 29): every value a sampled point carries, its Density,
// its scalar and its colour, equals an independent evaluation at the point's position by
// VTK's own cell location and interpolation (vtkStaticCellLocator::FindCell, the cell's
// interpolation weights), with the transfer function applied here: pre-classified, the
// function at the cell's vertices interpolated; post-classified, the function of the
// interpolated scalar; cell data, the function of the cell's value. On every path the
// sampler can take: chains and independent draws (by mass on image data, by bound
// elsewhere), the fast paths on and off, point data as float or double, cell data, image,
// rectilinear, structured, tetrahedra, hexahedra, mixed cells and a composite's leaves.
//
// The bound: the points are written in double precision (OutputPointsPrecision), so the
// oracle sees the very position the sampler evaluated at; the two evaluations differ only
// in how their weights are computed (closed forms against VTK's EvaluatePosition), which
// agree to about 1e-13 of the field's range (measured: 1e-16 to 2e-9 over the cases). 1e-9
// of the range is far above that and far below a wrong weight or a wrong cell (a swap of two
// trilinear weights is off by up to 0.95 on this field). Float data are stored as floats
// (measured: 3e-8): 1e-6 of the range there. The colour is the colour map's byte of the oracle's scalar, within
// one level (a rounding at a half-level).
#include "SamplerTestData.h"

#include "vtkMetropolisPointSampler.h"

#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkDataSetAttributes.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPartitionedDataSet.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace
{

/// A field in [0, 2] with curvature along every axis (so that a wrong weight shows).
double Field(double x, double y, double z)
{
  return 1.0 + 0.5 * std::sin(2.1 * x + 0.3) * std::cos(1.7 * y) + 0.45 * std::sin(2.9 * z);
}

/// A transfer function that is neither linear nor monotone: pre- and post-classification
/// differ.
vtkSmartPointer<vtkPiecewiseFunction> Function()
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  f->AddPoint(0.0, 0.0);
  f->AddPoint(0.6, 0.1);
  f->AddPoint(1.0, 1.0);
  f->AddPoint(1.4, 0.3);
  f->AddPoint(2.0, 0.8);
  return f;
}

vtkSmartPointer<vtkColorTransferFunction> Colors()
{
  auto c = vtkSmartPointer<vtkColorTransferFunction>::New();
  c->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
  c->AddRGBPoint(1.0, 0.0, 1.0, 0.0);
  c->AddRGBPoint(2.0, 1.0, 0.0, 0.0);
  return c;
}

/// The point array "f" as floats instead of doubles.
void AsFloats(vtkDataSet* data)
{
  vtkDataArray* f = data->GetPointData()->GetArray("f");
  vtkNew<vtkFloatArray> floats;
  floats->DeepCopy(f);
  floats->SetName("f");
  data->GetPointData()->RemoveArray("f");
  data->GetPointData()->AddArray(floats);
}

vtkSmartPointer<vtkRectilinearGrid> Rectilinear()
{
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  const std::vector<double> xs = testdata::GradedCoordinates(9, 3.0, 1.2);
  const std::vector<double> ys = testdata::GradedCoordinates(7, 0.5, 1.0);
  const std::vector<double> zs = testdata::UniformCoordinates(6, 0.9);
  grid->SetDimensions(static_cast<int>(xs.size()), static_cast<int>(ys.size()),
    static_cast<int>(zs.size()));
  vtkNew<vtkDoubleArray> cx, cy, cz;
  for (double v : xs)
  {
    cx->InsertNextValue(v);
  }
  for (double v : ys)
  {
    cy->InsertNextValue(v);
  }
  for (double v : zs)
  {
    cz->InsertNextValue(v);
  }
  grid->SetXCoordinates(cx);
  grid->SetYCoordinates(cy);
  grid->SetZCoordinates(cz);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double x[3];
    grid->GetPoint(i, x);
    f->InsertNextValue(Field(x[0], x[1], x[2]));
  }
  grid->GetPointData()->AddArray(f);
  return grid;
}

/// A structured grid with a sheared, curved geometry (its hexahedra are not boxes).
vtkSmartPointer<vtkStructuredGrid> Structured()
{
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  const int n[3] = { 8, 7, 6 };
  grid->SetDimensions(n);
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      for (int i = 0; i < n[0]; ++i)
      {
        const double u = i / 7.0, v = j / 6.0, w = k / 5.0;
        const double x = u + 0.2 * v, y = v + 0.1 * std::sin(3.0 * u), z = w + 0.15 * u * v;
        points->InsertNextPoint(x, y, z);
        f->InsertNextValue(Field(x, y, z));
      }
    }
  }
  grid->SetPoints(points);
  grid->GetPointData()->AddArray(f);
  return grid;
}

struct Case
{
  std::string Name;
  vtkSmartPointer<vtkDataObject> Data;
  int Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
};

std::vector<Case> Cases()
{
  std::vector<Case> cases;
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { 0.1, -0.2, 0.3 };
  const double spacing[3] = { 0.15, 0.12, 0.17 };
  cases.push_back({ "image, double", testdata::MakeImage(dims, origin, spacing, Field) });
  auto floats = testdata::MakeImage(dims, origin, spacing, Field);
  AsFloats(floats);
  cases.push_back({ "image, float", floats });
  cases.push_back({ "image, cell data", testdata::MakeCellImage(dims, origin, spacing, Field),
    vtkDataObject::FIELD_ASSOCIATION_CELLS });
  cases.push_back({ "rectilinear", Rectilinear() });
  cases.push_back({ "structured (curved)", Structured() });
  cases.push_back({ "tetrahedra (graded)", testdata::MakeGradedTetrahedra(5, 4.0, Field) });
  auto tetFloats = testdata::MakeGradedTetrahedra(5, 4.0, Field);
  AsFloats(tetFloats);
  cases.push_back({ "tetrahedra, float", tetFloats });
  cases.push_back({ "hexahedra (rotated tensor grid)",
    testdata::MakeTensorGrid(testdata::GradedCoordinates(5, 2.0), testdata::UniformCoordinates(4),
      testdata::UniformCoordinates(4), Field, false,
      [](double p[3])
      {
        const double c = std::cos(0.5), s = std::sin(0.5);
        const double x = c * p[0] - s * p[1], y = s * p[0] + c * p[1];
        p[0] = x;
        p[1] = y;
      }) });
  cases.push_back({ "mixed cells", testdata::MakeMixedCells(Field) });
  auto blocks = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, testdata::MakeImage(dims, origin, spacing, Field));
  const double shifted[3] = { 2.0, 0.0, 0.0 };
  blocks->SetBlock(1, testdata::MakeImage(dims, shifted, spacing, Field));
  cases.push_back({ "multiblock of two images", blocks });
  auto partitions = vtkSmartPointer<vtkPartitionedDataSet>::New();
  partitions->SetNumberOfPartitions(2);
  partitions->SetPartition(0, testdata::MakeGradedTetrahedra(4, 3.0, Field));
  partitions->SetPartition(1, testdata::MakeImage(dims, shifted, spacing, Field));
  cases.push_back({ "partitioned: tetrahedra and an image", partitions });
  // Ghost cells: a layer owned elsewhere and a hidden one carry no density; no point may
  // lie in them (checked below).
  auto ghosted = testdata::MakeImage(dims, origin, spacing, Field);
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfTuples(ghosted->GetNumberOfCells());
  for (vtkIdType cell = 0; cell < ghosted->GetNumberOfCells(); ++cell)
  {
    const vtkIdType i = cell % (dims[0] - 1), k = cell / ((dims[0] - 1) * (dims[1] - 1));
    ghosts->SetValue(cell, i == 0 ? vtkDataSetAttributes::DUPLICATECELL
        : k == dims[2] - 2    ? vtkDataSetAttributes::HIDDENCELL
                              : 0);
  }
  ghosted->GetCellData()->AddArray(ghosts);
  cases.push_back({ "image with ghost cells", ghosted });
  return cases;
}

/// The leaves of a data object in flat order (as the sampler's CompositeIndex counts them
/// from 1 for a multiblock's children), or the data set itself.
std::vector<vtkDataSet*> Leaves(vtkDataObject* data)
{
  std::vector<vtkDataSet*> leaves;
  if (auto* partitions = vtkPartitionedDataSet::SafeDownCast(data))
  {
    for (unsigned p = 0; p < partitions->GetNumberOfPartitions(); ++p)
    {
      leaves.push_back(partitions->GetPartition(p));
    }
  }
  else if (auto* blocks = vtkMultiBlockDataSet::SafeDownCast(data))
  {
    for (unsigned b = 0; b < blocks->GetNumberOfBlocks(); ++b)
    {
      leaves.push_back(vtkDataSet::SafeDownCast(blocks->GetBlock(b)));
    }
  }
  else
  {
    leaves.push_back(vtkDataSet::SafeDownCast(data));
  }
  return leaves;
}

struct Oracle
{
  vtkDataSet* Data;
  vtkNew<vtkStaticCellLocator> Locator;
  vtkNew<vtkGenericCell> Cell;
  vtkNew<vtkIdList> Candidates;
  vtkIdType Found = -1; ///< the cell of the last At
  /// Whether the last At's cell is a ghost the sampler must not sample (owned elsewhere,
  /// hidden or refined).
  bool InGhost() const
  {
    vtkUnsignedCharArray* ghosts = this->Data->GetCellGhostArray();
    return ghosts && this->Found >= 0 &&
      (ghosts->GetValue(this->Found) &
        (vtkDataSetAttributes::DUPLICATECELL | vtkDataSetAttributes::HIDDENCELL |
          vtkDataSetAttributes::REFINEDCELL));
  }
  std::vector<double> Weights = std::vector<double>(64);
  vtkDataArray* Scalars;
  bool CellData;

  Oracle(vtkDataSet* data, bool cellData)
    : Data(data)
    , Scalars(cellData ? data->GetCellData()->GetArray("c") : data->GetPointData()->GetArray("f"))
    , CellData(cellData)
  {
    this->Locator->SetDataSet(data);
    this->Locator->BuildLocator();
  }

  /// The scalar and rho at x, or false when no cell holds it. The cell is the one x lies
  /// most inside (the largest smallest interpolation weight) of those whose bounds hold it:
  /// VTK's FindCell accepts a cell up to 1e-3 outside its parametric range, and a
  /// neighbour's interpolant extrapolated there is not the field (the linear pieces of
  /// two tetrahedra differ off their common face).
  bool At(const double x[3], vtkPiecewiseFunction* tf, bool post, double& s, double& rho)
  {
    int subId = 0;
    double pcoords[3], closest[3], dist2;
    double p[3] = { x[0], x[1], x[2] };
    const double e = 1e-9 * (1.0 + std::abs(x[0]) + std::abs(x[1]) + std::abs(x[2]));
    double box[6] = { x[0] - e, x[0] + e, x[1] - e, x[1] + e, x[2] - e, x[2] + e };
    this->Locator->FindCellsWithinBounds(box, this->Candidates);
    vtkIdType cell = -1;
    double best = -INFINITY;
    std::vector<double> weights(64);
    for (vtkIdType k = 0; k < this->Candidates->GetNumberOfIds(); ++k)
    {
      const vtkIdType id = this->Candidates->GetId(k);
      this->Data->GetCell(id, this->Cell);
      if (this->Cell->GetCellDimension() != 3 ||
          this->Cell->EvaluatePosition(p, closest, subId, pcoords, dist2, weights.data()) < 0)
      {
        continue;
      }
      double smallest = INFINITY;
      for (vtkIdType v = 0; v < this->Cell->GetNumberOfPoints(); ++v)
      {
        smallest = std::min(smallest, weights[v]);
      }
      if (smallest > best)
      {
        best = smallest;
        cell = id;
        this->Weights = weights;
      }
    }
    if (cell < 0 || best < -1e-9)
    {
      return false;
    }
    this->Found = cell;
    this->Data->GetCell(cell, this->Cell);
    if (this->CellData)
    {
      s = this->Scalars->GetComponent(cell, 0);
      rho = tf->GetValue(s);
      return true;
    }
    s = 0.0;
    double pre = 0.0;
    for (vtkIdType k = 0; k < this->Cell->GetNumberOfPoints(); ++k)
    {
      const double v = this->Scalars->GetComponent(this->Cell->GetPointId(k), 0);
      s += this->Weights[k] * v;
      pre += this->Weights[k] * tf->GetValue(v);
    }
    rho = post ? tf->GetValue(s) : std::max(pre, 0.0);
    return true;
  }
};

} // namespace

TEST(PointAttributes, EveryPointCarriesTheFieldAtItsPosition)
{
  vtkSmartPointer<vtkPiecewiseFunction> tf = Function();
  vtkSmartPointer<vtkColorTransferFunction> lut = Colors();
  // Of the field's range [0, 2] (see the file's comment); float data are stored and
  // interpolated as floats (a relative rounding of 6e-8): 1e-6 of the range there.
  const double doubleBound = 1e-9 * 2.0;
  const double floatBound = 1e-6 * 2.0;
  for (const Case& c : Cases())
  {
    const bool cellData = c.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
    const double bound = c.Name.find("float") != std::string::npos ? floatBound : doubleBound;
    const char* arrayName = cellData ? "c" : "f";
    std::vector<Oracle*> oracles;
    for (vtkDataSet* leaf : Leaves(c.Data))
    {
      oracles.push_back(new Oracle(leaf, cellData));
    }
    for (int method = 0; method < 2; ++method)
    {
      for (int post = 0; post < 2; ++post)
      {
        for (int fast = 0; fast < 2; ++fast)
        {
          vtkNew<vtkMetropolisPointSampler> sampler;
          sampler->SetInputDataObject(c.Data);
          sampler->SetInputArrayToProcess(0, 0, 0, c.Association, arrayName);
          sampler->SetTransferFunction(tf);
          sampler->SetColorTransferFunction(lut);
          sampler->SetClassification(post ? vtkMetropolisPointSampler::POST_CLASSIFICATION
                                          : vtkMetropolisPointSampler::PRE_CLASSIFICATION);
          if (method == 0)
          {
            sampler->SetSamplingMethodToMetropolis();
          }
          else
          {
            sampler->SetSamplingMethodToIndependent();
          }
          sampler->SetUseImageFastPath(fast != 0);
          sampler->SetUseTetrahedralFastPath(fast != 0);
          sampler->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
          sampler->SetNumberOfPoints(3000);
          sampler->SetSeed(7);
          sampler->Update();
          vtkPolyData* points = vtkPolyData::SafeDownCast(sampler->GetOutputDataObject(0));
          ASSERT_NE(points, nullptr);
          const std::string label = c.Name + (method ? ", independent" : ", chains") +
            (post ? ", post" : ", pre") + (fast ? ", fast paths" : ", general path");
          ASSERT_EQ(points->GetNumberOfPoints(), 3000) << label;
          vtkDataArray* density = points->GetPointData()->GetArray("Density");
          vtkDataArray* scalar = points->GetPointData()->GetArray(arrayName);
          auto* colors =
            vtkUnsignedCharArray::SafeDownCast(points->GetPointData()->GetArray("Colors"));
          vtkDataArray* leafOf = points->GetPointData()->GetArray("CompositeIndex");
          ASSERT_TRUE(density && scalar && colors) << label;
          int missing = 0, wrongDensity = 0, wrongScalar = 0, wrongColor = 0, inGhosts = 0;
          double worst = 0.0;
          for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p)
          {
            double x[3];
            points->GetPoint(p, x);
            const std::size_t leaf =
              leafOf ? static_cast<std::size_t>(leafOf->GetComponent(p, 0)) - 1 : 0;
            ASSERT_LT(leaf, oracles.size()) << label;
            double s = 0.0, rho = 0.0;
            if (!oracles[leaf]->At(x, tf, post != 0, s, rho))
            {
              ++missing;
              continue;
            }
            inGhosts += oracles[leaf]->InGhost() ? 1 : 0;
            const double ds = std::abs(scalar->GetComponent(p, 0) - s);
            const double dr = std::abs(density->GetComponent(p, 0) - rho);
            worst = std::max(worst, std::max(ds, dr));
            wrongScalar += ds > bound ? 1 : 0;
            wrongDensity += dr > bound ? 1 : 0;
            const unsigned char* expected = lut->MapValue(s);
            for (int k = 0; k < 3; ++k)
            {
              if (std::abs(static_cast<int>(colors->GetComponent(p, k)) - expected[k]) > 1)
              {
                ++wrongColor;
                break;
              }
            }
          }
          EXPECT_EQ(missing, 0) << label;
          EXPECT_EQ(inGhosts, 0) << label;
          EXPECT_EQ(wrongScalar, 0) << label << " (worst difference " << worst << ")";
          EXPECT_EQ(wrongDensity, 0) << label << " (worst difference " << worst << ")";
          EXPECT_EQ(wrongColor, 0) << label;
          std::cout << label << ": largest difference " << worst << "\n";
        }
      }
    }
    for (Oracle* o : oracles)
    {
      delete o;
    }
  }
}
