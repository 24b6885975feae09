// The point-attribute oracle (issue 29): every value a sampled point carries, its Density,
// its scalar and its colour, equals an independent evaluation at the point's position by
// VTK's own cell location and interpolation (vtkStaticCellLocator::FindCell, the cell's
// interpolation weights), with the transfer function applied here: pre-classified, the
// function at the cell's vertices interpolated; post-classified, the function of the
// interpolated scalar; cell data, the function of the cell's value. On every path the
// sampler can take: chains and independent draws (by mass on image data, by bound
// elsewhere), the fast paths on and off, every storage layout of the density by the name the
// sampler reports (DensityStorage: InPlace for float, 8- and 16-bit integer arrays,
// FloatPairs for a float component, a non-standard layout or NaNs, DoublePairs for doubles
// and for float data whose rho leaves a float's range, Scalars when post-classified), cell
// data, image, rectilinear, structured, tetrahedra, hexahedra, mixed cells, and the leaves
// of a multiblock, a partitioned data set, a partitioned collection with an assembly, and
// overlapping and non-overlapping AMR.
//
// The bound: the points are written in double precision (OutputPointsPrecision), so the
// oracle sees the very position the sampler evaluated at; the two evaluations differ only
// in how their weights are computed (closed forms against VTK's EvaluatePosition), which
// agree to about 1e-15 of the field's range (measured: at most 1.1e-15 for the scalar over
// all 168 runs). 1e-9 of the range is far above that and far below a wrong weight or a
// wrong cell (a swap of two trilinear weights is off by up to 0.95 on this field). Where
// the sampler stores rho as floats (InPlace, FloatPairs: the documented rounding of the
// transfer function, a relative 6e-8; measured 3e-8 of rho's range) rho's bound is 1e-6 of
// its range. The colour is the colour map's byte of the oracle's scalar, within one level
// (a rounding at a half-level).
#include "SamplerTestData.h"

#include "vtkMetropolisPointSampler.h"

#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataPipeline.h>
#include <vtkDataArray.h>
#include <vtkDataAssembly.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkNonOverlappingAMR.h>
#include <vtkOverlappingAMR.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSOADataArrayTemplate.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkStringArray.h>
#include <vtkStructuredGrid.h>
#include <vtkUniformGrid.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace
{

/// A field in [0, 2] with curvature along every axis (so that a wrong weight shows).
double Field(double x, double y, double z)
{
  return 1.0 + 0.5 * std::sin(2.1 * x + 0.3) * std::cos(1.7 * y) + 0.45 * std::sin(2.9 * z);
}

/// How a case stores the field: the stored value is Scale * Field + Offset (integers need a
/// wider range than [0, 2]), and the transfer function is RhoScale times the one below
/// with its abscissae mapped the same way.
struct Storage
{
  double Scale = 1.0;
  double Offset = 0.0;
  double RhoScale = 1.0;
};

/// A transfer function that is neither linear nor monotone: pre- and post-classification
/// differ.
vtkSmartPointer<vtkPiecewiseFunction> Function(const Storage& st = {})
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  const double nodes[5][2] = {
    { 0.0, 0.0 }, { 0.6, 0.1 }, { 1.0, 1.0 }, { 1.4, 0.3 }, { 2.0, 0.8 }
  };
  for (const auto& node : nodes)
  {
    f->AddPoint(st.Scale * node[0] + st.Offset, st.RhoScale * node[1]);
  }
  return f;
}

vtkSmartPointer<vtkColorTransferFunction> Colors(const Storage& st = {})
{
  auto c = vtkSmartPointer<vtkColorTransferFunction>::New();
  c->AddRGBPoint(st.Offset, 0.0, 0.0, 1.0);
  c->AddRGBPoint(st.Scale + st.Offset, 0.0, 1.0, 0.0);
  c->AddRGBPoint(2.0 * st.Scale + st.Offset, 1.0, 0.0, 0.0);
  return c;
}

/// Every leaf's point array "f" replaced by make(f) (named "f").
template<class Make>
void Retype(vtkDataObject* data, Make make)
{
  auto replace = [&make](vtkDataSet* leaf)
  {
    vtkSmartPointer<vtkDataArray> values = make(leaf->GetPointData()->GetArray("f"));
    values->SetName("f");
    leaf->GetPointData()->RemoveArray("f");
    leaf->GetPointData()->AddArray(values);
  };
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(data))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      replace(vtkDataSet::SafeDownCast(it->GetCurrentDataObject()));
    }
    return;
  }
  replace(vtkDataSet::SafeDownCast(data));
}

/// The values as floats (read in place).
vtkSmartPointer<vtkDataArray> AsFloats(vtkDataArray* f)
{
  auto floats = vtkSmartPointer<vtkFloatArray>::New();
  floats->DeepCopy(f);
  return floats;
}

/// Scale * f + Offset rounded, as integers of type A (read in place).
template<class A>
vtkSmartPointer<vtkDataArray> AsIntegers(vtkDataArray* f, const Storage& st)
{
  auto out = vtkSmartPointer<A>::New();
  out->SetNumberOfTuples(f->GetNumberOfTuples());
  for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
  {
    out->SetTuple1(i, std::round(st.Scale * f->GetTuple1(i) + st.Offset));
  }
  return out;
}

/// Three float components with f as the second (the sampler's ScalarComponent 1): the
/// component is copied as float pairs.
vtkSmartPointer<vtkDataArray> AsSecondOfThreeFloats(vtkDataArray* f)
{
  auto out = vtkSmartPointer<vtkFloatArray>::New();
  out->SetNumberOfComponents(3);
  out->SetNumberOfTuples(f->GetNumberOfTuples());
  for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
  {
    out->SetTuple3(i, 7.0 + i % 3, f->GetTuple1(i), -3.0);
  }
  return out;
}

/// Floats in a structure-of-arrays array (no standard memory layout: float pairs).
vtkSmartPointer<vtkDataArray> AsStructureOfArrays(vtkDataArray* f)
{
  auto out = vtkSmartPointer<vtkSOADataArrayTemplate<float>>::New();
  out->SetNumberOfComponents(1);
  out->SetNumberOfTuples(f->GetNumberOfTuples());
  for (vtkIdType i = 0; i < f->GetNumberOfTuples(); ++i)
  {
    out->SetTuple1(i, f->GetTuple1(i));
  }
  return out;
}

/// Floats with a NaN at every 29th vertex (not finite: float pairs, rho = scalar = 0 there).
vtkSmartPointer<vtkDataArray> AsFloatsWithNaNs(vtkDataArray* f)
{
  vtkSmartPointer<vtkDataArray> out = AsFloats(f);
  for (vtkIdType i = 5; i < out->GetNumberOfTuples(); i += 29)
  {
    out->SetTuple1(i, std::nan(""));
  }
  return out;
}

vtkSmartPointer<vtkRectilinearGrid> Rectilinear()
{
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  const std::vector<double> xs = testdata::GradedCoordinates(9, 3.0, 1.2);
  const std::vector<double> ys = testdata::GradedCoordinates(7, 0.5, 1.0);
  const std::vector<double> zs = testdata::UniformCoordinates(6, 0.9);
  grid->SetDimensions(
    static_cast<int>(xs.size()), static_cast<int>(ys.size()), static_cast<int>(zs.size()));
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

/// A uniform grid of cells^3 cells of width h at the origin, with point array "f".
vtkSmartPointer<vtkUniformGrid> UniformGrid(int cells, double h, const double origin[3])
{
  auto grid = vtkSmartPointer<vtkUniformGrid>::New();
  grid->SetOrigin(origin[0], origin[1], origin[2]);
  grid->SetSpacing(h, h, h);
  grid->SetDimensions(cells + 1, cells + 1, cells + 1);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    const double* x = grid->GetPoint(i);
    f->SetValue(i, Field(x[0], x[1], x[2]));
  }
  grid->GetPointData()->AddArray(f);
  return grid;
}

vtkSmartPointer<vtkNonOverlappingAMR> NonOverlappingAmr()
{
  auto amr = vtkSmartPointer<vtkNonOverlappingAMR>::New();
  const int blocks[2] = { 1, 1 };
  amr->Initialize(2, blocks);
  const double a[3] = { 0, 0, 0 }, b[3] = { 1, 0, 0 };
  amr->SetDataSet(0, 0, UniformGrid(4, 0.25, a));
  amr->SetDataSet(1, 0, UniformGrid(8, 0.125, b));
  return amr;
}

struct Case
{
  std::string Name;
  vtkSmartPointer<vtkDataObject> Data;
  /// The layout the sampler must report (DensityStorage, or every LeafDensityStorage)
  /// when pre-classifying; post-classified point data are "Scalars".
  std::string PreStorage = "DoublePairs";
  int Association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  Storage Values;
  int Component = -1; ///< the sampler's ScalarComponent (-1: a single component)
};

std::vector<Case> Cases()
{
  std::vector<Case> cases;
  auto add = [&cases](const std::string& name,
               vtkSmartPointer<vtkDataObject> data,
               const std::string& storage = "DoublePairs",
               int association = vtkDataObject::FIELD_ASSOCIATION_POINTS) -> Case&
  {
    Case c;
    c.Name = name;
    c.Data = std::move(data);
    c.PreStorage = storage;
    c.Association = association;
    cases.push_back(c);
    return cases.back();
  };
  const int dims[3] = { 9, 8, 7 };
  const double origin[3] = { 0.1, -0.2, 0.3 };
  const double spacing[3] = { 0.15, 0.12, 0.17 };
  auto image = [&]() { return testdata::MakeImage(dims, origin, spacing, Field); };
  add("image, double", image());
  auto floats = image();
  Retype(floats, AsFloats);
  add("image, float", floats, "InPlace");
  const Storage bytes{ 100.0, 0.0, 1.0 }, shorts{ 100.0, -100.0, 1.0 };
  auto uint8 = image();
  Retype(uint8, [&](vtkDataArray* f) { return AsIntegers<vtkUnsignedCharArray>(f, bytes); });
  add("image, 8-bit unsigned", uint8, "InPlace");
  cases.back().Values = bytes;
  auto int16 = image();
  Retype(int16, [&](vtkDataArray* f) { return AsIntegers<vtkShortArray>(f, shorts); });
  add("image, 16-bit signed", int16, "InPlace");
  cases.back().Values = shorts;
  auto component = image();
  Retype(component, AsSecondOfThreeFloats);
  add("image, float component 1 of 3", component, "FloatPairs");
  cases.back().Component = 1;
  auto soa = image();
  Retype(soa, AsStructureOfArrays);
  add("image, float structure of arrays", soa, "FloatPairs");
  auto nans = image();
  Retype(nans, AsFloatsWithNaNs);
  add("image, float with NaNs", nans, "FloatPairs");
  // rho below a float's smallest normal number: the float layouts would lose it.
  auto tiny = image();
  Retype(tiny, AsFloats);
  add("image, float, rho below 1.2e-38", tiny, "DoublePairs");
  cases.back().Values = Storage{ 1.0, 0.0, 1e-39 };
  add("image, cell data",
    testdata::MakeCellImage(dims, origin, spacing, Field),
    "DoublePairs",
    vtkDataObject::FIELD_ASSOCIATION_CELLS);
  add("rectilinear", Rectilinear());
  add("structured (curved)", Structured());
  add("tetrahedra (graded)", testdata::MakeGradedTetrahedra(5, 4.0, Field));
  auto tetFloats = testdata::MakeGradedTetrahedra(5, 4.0, Field);
  Retype(tetFloats, AsFloats);
  add("tetrahedra, float", tetFloats, "InPlace");
  add("hexahedra (rotated tensor grid)",
    testdata::MakeTensorGrid(testdata::GradedCoordinates(5, 2.0),
      testdata::UniformCoordinates(4),
      testdata::UniformCoordinates(4),
      Field,
      false,
      [](double p[3])
      {
        const double c = std::cos(0.5), s = std::sin(0.5);
        const double x = c * p[0] - s * p[1], y = s * p[0] + c * p[1];
        p[0] = x;
        p[1] = y;
      }));
  add("mixed cells", testdata::MakeMixedCells(Field));
  auto blocks = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  blocks->SetNumberOfBlocks(2);
  blocks->SetBlock(0, image());
  const double shifted[3] = { 2.0, 0.0, 0.0 };
  blocks->SetBlock(1, testdata::MakeImage(dims, shifted, spacing, Field));
  add("multiblock of two images", blocks);
  auto partitions = vtkSmartPointer<vtkPartitionedDataSet>::New();
  partitions->SetNumberOfPartitions(2);
  partitions->SetPartition(0, testdata::MakeGradedTetrahedra(4, 3.0, Field));
  partitions->SetPartition(1, testdata::MakeImage(dims, shifted, spacing, Field));
  add("partitioned: tetrahedra and an image", partitions);
  // As ParaView's IOSS and CGNS readers hand it: partitioned sets named by an assembly.
  auto collection = vtkSmartPointer<vtkPartitionedDataSetCollection>::New();
  collection->SetPartitionedDataSet(0, partitions);
  vtkNew<vtkPartitionedDataSet> second;
  const double far[3] = { 0.0, 2.0, 0.0 };
  second->SetPartition(0, testdata::MakeImage(dims, far, spacing, Field));
  collection->SetPartitionedDataSet(1, second);
  vtkNew<vtkDataAssembly> assembly;
  assembly->SetRootNodeName("collection");
  assembly->AddDataSetIndex(assembly->AddNode("blocks"), 0);
  assembly->AddDataSetIndex(assembly->AddNode("sides"), 1);
  collection->SetDataAssembly(assembly);
  add("partitioned collection with an assembly", collection);
  add("overlapping AMR (refined cells blanked)", testdata::MakeTwoLevelAmr(Field));
  add("non-overlapping AMR", NonOverlappingAmr());
  // Ghost cells: a layer owned elsewhere and a hidden one carry no density; no point may
  // lie in them (checked below).
  auto ghosted = image();
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfTuples(ghosted->GetNumberOfCells());
  for (vtkIdType cell = 0; cell < ghosted->GetNumberOfCells(); ++cell)
  {
    const vtkIdType i = cell % (dims[0] - 1), k = cell / ((dims[0] - 1) * (dims[1] - 1));
    ghosts->SetValue(cell,
      i == 0             ? vtkDataSetAttributes::DUPLICATECELL
      : k == dims[2] - 2 ? vtkDataSetAttributes::HIDDENCELL
                         : 0);
  }
  ghosted->GetCellData()->AddArray(ghosts);
  add("image with ghost cells", ghosted);
  return cases;
}

/// The leaves of a data object by the flat index the sampler's CompositeIndex names them
/// with (the composite's own iterator, empty nodes skipped), or the data set itself at 0.
std::map<unsigned int, vtkDataSet*> Leaves(vtkDataObject* data)
{
  std::map<unsigned int, vtkDataSet*> leaves;
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(data))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(composite->NewIterator());
    it->SkipEmptyNodesOn();
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      leaves[it->GetCurrentFlatIndex()] = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
    }
    return leaves;
  }
  leaves[0] = vtkDataSet::SafeDownCast(data);
  return leaves;
}

struct Oracle
{
  vtkDataSet* Data;
  vtkNew<vtkStaticCellLocator> Locator;
  vtkNew<vtkGenericCell> Cell;
  vtkNew<vtkIdList> Candidates;
  vtkIdType Found = -1; ///< the cell of the last At
  std::vector<double> Weights = std::vector<double>(64);
  vtkDataArray* Scalars;
  bool CellData;
  int Component;

  Oracle(vtkDataSet* data, bool cellData, int component)
    : Data(data)
    , Scalars(cellData ? data->GetCellData()->GetArray("c") : data->GetPointData()->GetArray("f"))
    , CellData(cellData)
    , Component(component < 0 ? 0 : component)
  {
    this->Locator->SetDataSet(data);
    this->Locator->BuildLocator();
  }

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

  /// The stored value at a vertex or cell; a non-finite value counts as 0 with rho 0 (the
  /// sampler's documented rule: it must not poison the interpolation).
  double Value(vtkIdType id, bool& finite) const
  {
    const double v = this->Scalars->GetComponent(id, this->Component);
    finite = std::isfinite(v);
    return finite ? v : 0.0;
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
    bool finite = true;
    if (this->CellData)
    {
      s = this->Value(cell, finite);
      rho = finite ? tf->GetValue(s) : 0.0;
      return true;
    }
    s = 0.0;
    double pre = 0.0;
    for (vtkIdType k = 0; k < this->Cell->GetNumberOfPoints(); ++k)
    {
      const double v = this->Value(this->Cell->GetPointId(k), finite);
      s += this->Weights[k] * v;
      pre += this->Weights[k] * (finite ? tf->GetValue(v) : 0.0);
    }
    rho = post ? tf->GetValue(s) : std::max(pre, 0.0);
    return true;
  }
};

/// The layouts the sampler reports for its leaves (DensityStorage, or LeafDensityStorage
/// of a composite), each once.
std::string ReportedStorage(vtkPolyData* points)
{
  vtkFieldData* fd = points->GetFieldData();
  if (auto* one = vtkStringArray::SafeDownCast(fd->GetAbstractArray("DensityStorage")))
  {
    return one->GetValue(0);
  }
  auto* leaves = vtkStringArray::SafeDownCast(fd->GetAbstractArray("LeafDensityStorage"));
  if (!leaves)
  {
    return "(none reported)";
  }
  std::string all;
  for (vtkIdType i = 0; i < leaves->GetNumberOfValues(); ++i)
  {
    const std::string name = leaves->GetValue(i);
    all += all.find(name) == std::string::npos ? (all.empty() ? "" : ",") + name : "";
  }
  return all;
}

/// Port 1 (the density field) against the oracle, for a data set input. Pre-classified (and
/// cell data): its Density is rho at each vertex (cell), the transfer function of the stored
/// value (0 where that is not finite), within `bound`. Post-classified point data: its cell
/// Density (the cell's mean of rho) is positive in every sampled cell whose centre has a
/// positive rho (rho = f(s) is continuous, so positive near the centre), and zero in ghost
/// cells.
void CheckPortOne(vtkDataSet* field,
  Oracle& oracle,
  vtkPiecewiseFunction* tf,
  bool post,
  double bound,
  const std::string& label)
{
  const bool onCells = oracle.CellData || post;
  vtkDataArray* density = onCells ? field->GetCellData()->GetArray("Density")
                                  : field->GetPointData()->GetArray("Density");
  ASSERT_NE(density, nullptr) << label << ": port 1 has no " << (onCells ? "cell" : "point")
                              << " Density";
  int wrong = 0;
  if (!post || oracle.CellData)
  {
    for (vtkIdType id = 0; id < density->GetNumberOfTuples(); ++id)
    {
      bool finite = true;
      const double v = oracle.Value(id, finite);
      const double rho = finite ? tf->GetValue(v) : 0.0;
      wrong += std::abs(density->GetComponent(id, 0) - rho) > bound ? 1 : 0;
    }
    EXPECT_EQ(wrong, 0) << label << ": port 1's Density differs from rho at the "
                        << (onCells ? "cells" : "vertices");
    return;
  }
  vtkNew<vtkGenericCell> cell;
  vtkUnsignedCharArray* ghosts = field->GetCellGhostArray();
  for (vtkIdType id = 0; id < field->GetNumberOfCells(); ++id)
  {
    field->GetCell(id, cell);
    double pcoords[3], centre[3], weights[64];
    int subId = 0;
    cell->GetParametricCenter(pcoords);
    cell->EvaluateLocation(subId, pcoords, centre, weights);
    double s = 0.0, rho = 0.0;
    const bool ghost = ghosts && ghosts->GetValue(id) != 0;
    if (!oracle.At(centre, tf, true, s, rho))
    {
      continue;
    }
    const double mean = density->GetComponent(id, 0);
    wrong += ghost ? (mean != 0.0) : (rho > bound && !(mean > 0.0));
  }
  EXPECT_EQ(wrong, 0) << label << ": cells whose centre has rho > 0 with no mass on port 1 "
                      << "(or a ghost cell with mass)";
}

} // namespace

TEST(PointAttributes, EveryPointCarriesTheFieldAtItsPosition)
{
  for (const Case& c : Cases())
  {
    vtkSmartPointer<vtkPiecewiseFunction> tf = Function(c.Values);
    vtkSmartPointer<vtkColorTransferFunction> lut = Colors(c.Values);
    const bool cellData = c.Association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
    // Of the ranges (see the file's comment): the scalar's 2 Scale, rho's RhoScale.
    const double scalarBound = 1e-9 * 2.0 * c.Values.Scale;
    const char* arrayName = cellData ? "c" : "f";
    std::map<unsigned int, std::unique_ptr<Oracle>> oracles;
    for (const auto& leaf : Leaves(c.Data))
    {
      oracles[leaf.first] = std::make_unique<Oracle>(leaf.second, cellData, c.Component);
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
          sampler->SetScalarComponent(c.Component);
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
          testdata::ErrorCatcher catcher(sampler);
          sampler->Update();
          vtkPolyData* points = vtkPolyData::SafeDownCast(sampler->GetOutputDataObject(0));
          ASSERT_NE(points, nullptr);
          const std::string label = c.Name + (method ? ", independent" : ", chains") +
                                    (post ? ", post" : ", pre") +
                                    (fast ? ", fast paths" : ", general path");
          EXPECT_EQ(catcher.Errors, 0) << label << ": " << catcher.Messages;
          ASSERT_EQ(points->GetNumberOfPoints(), 3000) << label;
          const std::string storage = post && !cellData ? "Scalars" : c.PreStorage;
          EXPECT_EQ(ReportedStorage(points), storage) << label;
          const bool floatRho = storage == "InPlace" || storage == "FloatPairs";
          const double densityBound = (floatRho ? 1e-6 : 1e-9) * c.Values.RhoScale;
          vtkDataArray* density = points->GetPointData()->GetArray("Density");
          vtkDataArray* scalar = points->GetPointData()->GetArray(arrayName);
          auto* colors =
            vtkUnsignedCharArray::SafeDownCast(points->GetPointData()->GetArray("Colors"));
          vtkDataArray* leafOf = points->GetPointData()->GetArray("CompositeIndex");
          ASSERT_TRUE(density && scalar && colors) << label;
          int missing = 0, wrongDensity = 0, wrongScalar = 0, wrongColor = 0, inGhosts = 0;
          double worstScalar = 0.0, worstDensity = 0.0;
          for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p)
          {
            double x[3];
            points->GetPoint(p, x);
            const unsigned int leaf =
              leafOf ? static_cast<unsigned int>(leafOf->GetComponent(p, 0)) : 0;
            auto oracle = oracles.find(leaf);
            ASSERT_NE(oracle, oracles.end()) << label << ": no leaf " << leaf;
            double s = 0.0, rho = 0.0;
            if (!oracle->second->At(x, tf, post != 0, s, rho))
            {
              ++missing;
              continue;
            }
            inGhosts += oracle->second->InGhost() ? 1 : 0;
            const double ds = std::abs(scalar->GetComponent(p, 0) - s);
            const double dr = std::abs(density->GetComponent(p, 0) - rho);
            worstScalar = std::max(worstScalar, ds);
            worstDensity = std::max(worstDensity, dr);
            wrongScalar += ds > scalarBound ? 1 : 0;
            wrongDensity += dr > densityBound ? 1 : 0;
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
          EXPECT_EQ(wrongScalar, 0) << label << " (worst " << worstScalar << ")";
          EXPECT_EQ(wrongDensity, 0) << label << " (worst " << worstDensity << ")";
          EXPECT_EQ(wrongColor, 0) << label;
          if (auto* field = vtkDataSet::SafeDownCast(sampler->GetOutputDataObject(1)))
          {
            CheckPortOne(field, *oracles.begin()->second, tf, post != 0, densityBound, label);
          }
          std::cout << label << ": largest differences " << worstScalar / (2.0 * c.Values.Scale)
                    << " (scalar) and " << worstDensity / c.Values.RhoScale
                    << " (rho) of the range\n";
        }
      }
    }
  }
}

TEST(PointAttributes, PartitionedCollectionKeepsItsAssemblyOnPortOne)
{
  std::vector<Case> cases = Cases();
  for (const Case& c : cases)
  {
    auto* collection = vtkPartitionedDataSetCollection::SafeDownCast(c.Data);
    if (!collection)
    {
      continue;
    }
    vtkNew<vtkMetropolisPointSampler> sampler;
    sampler->SetInputDataObject(c.Data);
    sampler->SetInputArrayToProcess(0, 0, 0, c.Association, "f");
    sampler->SetTransferFunction(Function());
    sampler->SetNumberOfPoints(1000);
    sampler->Update();
    auto* field = vtkPartitionedDataSetCollection::SafeDownCast(sampler->GetOutputDataObject(1));
    ASSERT_NE(field, nullptr);
    ASSERT_NE(field->GetDataAssembly(), nullptr);
    EXPECT_EQ(field->GetDataAssembly()->SerializeToXML(vtkIndent()),
      collection->GetDataAssembly()->SerializeToXML(vtkIndent()));
    // The input is not changed: its leaves hold no Density array.
    EXPECT_EQ(collection->GetPartition(0, 0)->GetPointData()->GetArray("Density"), nullptr);
    return;
  }
  FAIL() << "no partitioned collection among the cases";
}
