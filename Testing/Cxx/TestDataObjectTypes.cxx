// Every data-object type a ParaView/VTK pipeline can hand the two filters, one case per
// process: TestDataObjectTypes <filter> <case>, filter = sampler | points | source.
//
//   sampler  the case's data into vtkMetropolisPointSampler (array "f", point data).
//   points   the case's data on port 0 of vtkParticleImageAccumulator (no Source).
//   source   a good point cloud (the sampler's, from the good image) on port 0 and the
//            case's data on port 1 (Source), attenuated-illuminant model (so z_max is
//            taken from the Source), 128 x 128 pixels.
//
// As in ParaView: vtkCompositeDataPipeline is the default executive, the data comes from
// a vtkTrivialProducer, and errors and warnings of the filter and of its executive (which
// reports wrong input types) are caught by observers and printed on stdout.
//
// A case passes when its outcome is the one the table below expects:
//   Output  a valid output and no error: sampler: one vtkPolyData of exactly
//           NumberOfPoints (2000) finite points inside the input's bounds with a finite
//           "Density" >= 0 (and "CompositeIndex" for composite inputs), port 1 the
//           input's structure (a composite for a composite input) with a cell "Density";
//           accumulator: a non-empty vtkImageData whose arrays are all finite, with some
//           Intensity.
//   Error   at least one VTK error reported through the error mechanism, and empty
//           outputs.
// and in every case: no crash (signals are reported, then re-raised), no hang (a watchdog
// at 50 s; ctest's TIMEOUT is 60 s), and the input unchanged (the MTimes of every object
// in it and a checksum of its structure and arrays, before and after).
//
// Exit codes: 0 pass, 1 wrong outcome (or data that could not be built), 2 usage.

#include "SamplerTestData.h"
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkAMRBox.h>
#include <vtkAMRUtilities.h>
#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataPipeline.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataObjectTree.h>
#include <vtkDataObjectTreeIterator.h>
#include <vtkDataSetAttributes.h>
#include <vtkDirectedGraph.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkExplicitStructuredGrid.h>
#include <vtkFieldData.h>
#include <vtkHyperTreeGrid.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMath.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiPieceDataSet.h>
#include <vtkMutableDirectedGraph.h>
#include <vtkNew.h>
#include <vtkNonOverlappingAMR.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkOverlappingAMR.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkSelection.h>
#include <vtkSelectionNode.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkTable.h>
#include <vtkTrivialProducer.h>
#include <vtkUniformGrid.h>
#include <vtkUniformGridAMR.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVariant.h>

#ifdef DOT_HAVE_HTG_SOURCE
#include <vtkHyperTreeGridSource.h>
#endif
#ifdef DOT_HAVE_AMR_PULSE
#include <vtkAMRGaussianPulseSource.h>
#endif

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{

constexpr vtkIdType SamplePoints = 2000;
const char* CurrentFilter = "?";
const char* CurrentCase = "?";

// ---------------------------------------------------------------------------------------
// Crash and hang reporting.

void WriteRaw(const char* s)
{
  ssize_t ignored = write(STDOUT_FILENO, s, std::strlen(s));
  (void)ignored;
}

extern "C" void OnSignal(int sig)
{
  WriteRaw("\nCRASH: signal ");
  WriteRaw(sig == SIGSEGV ? "SIGSEGV" : sig == SIGBUS ? "SIGBUS" : sig == SIGFPE ? "SIGFPE"
             : sig == SIGILL ? "SIGILL" : sig == SIGABRT ? "SIGABRT" : "?");
  WriteRaw(" in filter ");
  WriteRaw(CurrentFilter);
  WriteRaw(", case ");
  WriteRaw(CurrentCase);
  WriteRaw("\n");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

extern "C" void OnAlarm(int)
{
  WriteRaw("\nHANG: still running after 50 s in filter ");
  WriteRaw(CurrentFilter);
  WriteRaw(", case ");
  WriteRaw(CurrentCase);
  WriteRaw("\n");
  _exit(124);
}

// ---------------------------------------------------------------------------------------
// Messages: observers on the filters, the producers and their executives; anything else
// that reaches the output window (objects without observers) is printed and counted too.

struct Messages
{
  int Errors = 0;
  int Warnings = 0;
  int Unobserved = 0; // errors that reached the output window (no observer on the object)
};
Messages Log;

class StdoutWindow : public vtkOutputWindow
{
public:
  static StdoutWindow* New();
  vtkTypeMacro(StdoutWindow, vtkOutputWindow);
  void DisplayText(const char* text) override { std::cout << "[text] " << text << std::flush; }
  void DisplayErrorText(const char* text) override
  {
    ++Log.Errors;
    ++Log.Unobserved;
    std::cout << "[unobserved ERROR] " << text << std::flush;
  }
  void DisplayWarningText(const char* text) override
  {
    ++Log.Warnings;
    std::cout << "[unobserved warning] " << text << std::flush;
  }
  void DisplayGenericWarningText(const char* text) override
  {
    ++Log.Warnings;
    std::cout << "[generic warning] " << text << std::flush;
  }
  void DisplayDebugText(const char* text) override { std::cout << "[debug] " << text << std::flush; }
};
vtkStandardNewMacro(StdoutWindow);

void Observe(vtkObject* object, vtkCallbackCommand* command)
{
  object->AddObserver(vtkCommand::ErrorEvent, command);
  object->AddObserver(vtkCommand::WarningEvent, command);
}

vtkSmartPointer<vtkCallbackCommand> MakeObserver()
{
  auto command = vtkSmartPointer<vtkCallbackCommand>::New();
  command->SetCallback(
    [](vtkObject* caller, unsigned long event, void*, void* data)
    {
      const bool error = event == vtkCommand::ErrorEvent;
      (error ? Log.Errors : Log.Warnings) += 1;
      std::cout << (error ? "[ERROR from " : "[warning from ") << caller->GetClassName()
                << "] " << (data ? static_cast<const char*>(data) : "(no text)") << std::endl;
    });
  return command;
}

// ---------------------------------------------------------------------------------------
// The data.

// Positive everywhere on [0,4]^3 (0.1 to 1), smooth, not separable.
double F(double x, double y, double z)
{
  return 0.5 + 0.4 * std::sin(1.3 * x) * std::cos(0.9 * y) + 0.1 * z / 4.0;
}

// Point arrays "f" (what the sampler samples) and "Density" (what the accumulator reads as
// rho, from its points or from its Source): the same values. Replaces existing ones.
void AddFields(vtkDataSet* data)
{
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(data->GetNumberOfPoints());
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    double x[3];
    data->GetPoint(i, x);
    f->SetValue(i, F(x[0], x[1], x[2]));
  }
  vtkNew<vtkDoubleArray> density;
  density->DeepCopy(f);
  density->SetName("Density");
  data->GetPointData()->SetScalars(f);
  data->GetPointData()->AddArray(density);
}

template <typename T>
vtkSmartPointer<T> NewImage(int n, const double origin[3], double h)
{
  auto image = vtkSmartPointer<T>::New();
  image->SetDimensions(n, n, n);
  image->SetOrigin(origin[0], origin[1], origin[2]);
  image->SetSpacing(h, h, h);
  return image;
}

const double Zero[3] = { 0.0, 0.0, 0.0 };

vtkSmartPointer<vtkDataObject> GoodImage()
{
  auto image = NewImage<vtkImageData>(9, Zero, 0.5);
  AddFields(image);
  return image;
}

vtkSmartPointer<vtkDataObject> FlatImage()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(9, 9, 1);
  image->SetSpacing(0.5, 0.5, 0.5);
  image->SetOrigin(0.0, 0.0, 2.0);
  AddFields(image);
  return image;
}

// Cells (i, j, k) in [2, 5]^3 are blanked: the box [1, 3]^3.
const double BlankedBox[6] = { 1.0, 3.0, 1.0, 3.0, 1.0, 3.0 };

vtkSmartPointer<vtkDataObject> BlankedUniformGrid()
{
  auto grid = NewImage<vtkUniformGrid>(9, Zero, 0.5);
  AddFields(grid);
  for (int k = 2; k <= 5; ++k)
    for (int j = 2; j <= 5; ++j)
      for (int i = 2; i <= 5; ++i)
      {
        grid->BlankCell(i, j, k);
      }
  return grid;
}

vtkSmartPointer<vtkDataObject> NonFiniteImage()
{
  auto image = NewImage<vtkImageData>(9, Zero, 0.5);
  AddFields(image);
  const double bad[3] = { std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  for (const char* name : { "f", "Density" })
  {
    auto* a = vtkDoubleArray::SafeDownCast(image->GetPointData()->GetArray(name));
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); i += 7)
    {
      a->SetValue(i, bad[(i / 7) % 3]);
    }
  }
  return image;
}

vtkSmartPointer<vtkDataObject> Rectilinear()
{
  auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
  grid->SetDimensions(9, 9, 9);
  const std::vector<double> c = testdata::GradedCoordinates(8, 3.0, 4.0);
  for (int axis = 0; axis < 3; ++axis)
  {
    vtkNew<vtkDoubleArray> coords;
    for (double v : c)
    {
      coords->InsertNextValue(v);
    }
    if (axis == 0)
      grid->SetXCoordinates(coords);
    else if (axis == 1)
      grid->SetYCoordinates(coords);
    else
      grid->SetZCoordinates(coords);
  }
  AddFields(grid);
  return grid;
}

vtkSmartPointer<vtkPoints> ShearedLattice(int n, double h, double shiftX)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        points->InsertNextPoint(shiftX + i * h + 0.05 * j * h, j * h, k * h);
      }
  return points;
}

vtkSmartPointer<vtkStructuredGrid> MakeStructured(double shiftX = 0.0)
{
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(9, 9, 9);
  grid->SetPoints(ShearedLattice(9, 0.5, shiftX));
  AddFields(grid);
  return grid;
}

vtkSmartPointer<vtkDataObject> Structured() { return MakeStructured(); }

vtkSmartPointer<vtkDataObject> ExplicitStructured()
{
  const int n = 9;
  auto grid = vtkSmartPointer<vtkExplicitStructuredGrid>::New();
  grid->SetDimensions(n, n, n);
  grid->SetPoints(ShearedLattice(n, 0.5, 0.0));
  vtkNew<vtkCellArray> cells;
  auto id = [n](int i, int j, int k) { return static_cast<vtkIdType>(i + n * (j + n * k)); };
  for (int k = 0; k + 1 < n; ++k)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
      {
        const vtkIdType hex[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
          id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        cells->InsertNextCell(8, hex);
      }
  grid->SetCells(cells);
  grid->ComputeFacesConnectivityFlagsArray();
  AddFields(grid);
  return grid;
}

vtkSmartPointer<vtkUnstructuredGrid> MakeTets(double z0 = 0.0, double depth = 4.0, int nz = 8)
{
  auto grid = testdata::MakeTensorGrid(testdata::UniformCoordinates(8, 4.0),
    testdata::UniformCoordinates(8, 4.0), testdata::UniformCoordinates(nz, depth, z0), F, true);
  AddFields(grid);
  return grid;
}

vtkSmartPointer<vtkDataObject> Tets() { return MakeTets(); }

vtkSmartPointer<vtkDataObject> Mixed()
{
  auto grid = testdata::MakeMixedCells(F);
  AddFields(grid);
  return grid;
}

// Quads and triangles in the plane z = 2: cells, but none 3-D.
vtkSmartPointer<vtkUnstructuredGrid> MakeSurfaceGrid()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  const int n = 9;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      points->InsertNextPoint(0.5 * i, 0.5 * j, 2.0);
    }
  grid->SetPoints(points);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i)
    {
      const vtkIdType a = i + n * j, b = a + 1, c = a + n + 1, d = a + n;
      if ((i + j) % 2 == 0)
      {
        const vtkIdType quad[4] = { a, b, c, d };
        grid->InsertNextCell(VTK_QUAD, 4, quad);
      }
      else
      {
        const vtkIdType t1[3] = { a, b, c }, t2[3] = { a, c, d };
        grid->InsertNextCell(VTK_TRIANGLE, 3, t1);
        grid->InsertNextCell(VTK_TRIANGLE, 3, t2);
      }
    }
  AddFields(grid);
  return grid;
}

vtkSmartPointer<vtkDataObject> SurfaceGrid() { return MakeSurfaceGrid(); }

vtkSmartPointer<vtkDataObject> GridWithoutCells()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(ShearedLattice(5, 1.0, 0.0));
  AddFields(grid);
  return grid;
}

vtkSmartPointer<vtkDataObject> GridWithoutPoints()
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  grid->SetPoints(points);
  grid->Allocate(0);
  AddFields(grid); // zero-length "f" and "Density"
  return grid;
}

vtkSmartPointer<vtkPolyData> MakeCloud(bool nonFinite = false)
{
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkMath::RandomSeed(7);
  for (int i = 0; i < 500; ++i)
  {
    points->InsertNextPoint(
      vtkMath::Random(0.0, 4.0), vtkMath::Random(0.0, 4.0), vtkMath::Random(0.0, 4.0));
  }
  cloud->SetPoints(points);
  AddFields(cloud);
  if (nonFinite)
  {
    const double bad[3] = { std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
    for (const char* name : { "f", "Density" })
    {
      auto* a = vtkDoubleArray::SafeDownCast(cloud->GetPointData()->GetArray(name));
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); i += 11)
      {
        a->SetValue(i, bad[(i / 11) % 3]);
      }
    }
  }
  return cloud;
}

vtkSmartPointer<vtkDataObject> Cloud() { return MakeCloud(); }
vtkSmartPointer<vtkDataObject> NonFiniteCloud() { return MakeCloud(true); }

vtkSmartPointer<vtkDataObject> Triangles()
{
  auto grid = MakeSurfaceGrid();
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(grid->GetPoints());
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCellPoints(c, ids);
    polys->InsertNextCell(ids);
  }
  poly->SetPolys(polys);
  AddFields(poly);
  return poly;
}

vtkSmartPointer<vtkDataObject> Table()
{
  auto table = vtkSmartPointer<vtkTable>::New();
  for (const char* name : { "f", "Density" })
  {
    vtkNew<vtkDoubleArray> column;
    column->SetName(name);
    for (int i = 0; i < 100; ++i)
    {
      column->InsertNextValue(F(0.04 * i, 1.0, 2.0));
    }
    table->AddColumn(column);
  }
  return table;
}

vtkSmartPointer<vtkDataObject> EmptyMultiBlock() { return vtkSmartPointer<vtkMultiBlockDataSet>::New(); }

vtkSmartPointer<vtkDataObject> MultiBlockNullLeaves()
{
  auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  mb->SetNumberOfBlocks(3);
  mb->SetBlock(1, MakeTets());
  return mb;
}

vtkSmartPointer<vtkDataObject> MultiBlockNestedEmpty()
{
  auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  vtkNew<vtkMultiBlockDataSet> empty;
  vtkNew<vtkMultiBlockDataSet> inner;
  inner->SetNumberOfBlocks(1);
  inner->SetBlock(0, MakeTets());
  mb->SetNumberOfBlocks(2);
  mb->SetBlock(0, empty);
  mb->SetBlock(1, inner);
  return mb;
}

vtkSmartPointer<vtkDataObject> MultiBlockTwo()
{
  auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  mb->SetNumberOfBlocks(2);
  mb->SetBlock(0, MakeTets());
  mb->SetBlock(1, MakeStructured(4.5)); // beside the tetrahedra, x in [4.5, 8.7]
  return mb;
}

vtkSmartPointer<vtkDataObject> MultiBlockNoArray()
{
  auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  mb->SetNumberOfBlocks(2);
  auto a = MakeTets();
  auto b = MakeStructured(4.5);
  for (vtkDataSet* ds : { static_cast<vtkDataSet*>(a), static_cast<vtkDataSet*>(b) })
  {
    ds->GetPointData()->Initialize();
  }
  mb->SetBlock(0, a);
  mb->SetBlock(1, b);
  return mb;
}

vtkSmartPointer<vtkDataObject> MultiBlockNoVolume()
{
  auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  mb->SetNumberOfBlocks(2);
  mb->SetBlock(0, MakeCloud());
  mb->SetBlock(1, MakeSurfaceGrid());
  return mb;
}

vtkSmartPointer<vtkDataObject> Partitioned()
{
  auto pds = vtkSmartPointer<vtkPartitionedDataSet>::New();
  pds->SetNumberOfPartitions(2);
  pds->SetPartition(0, MakeTets(0.0, 2.0, 4));
  pds->SetPartition(1, MakeTets(2.0, 2.0, 4));
  return pds;
}

vtkSmartPointer<vtkDataObject> PartitionedCollection()
{
  auto pdc = vtkSmartPointer<vtkPartitionedDataSetCollection>::New();
  pdc->SetNumberOfPartitionedDataSets(2);
  pdc->SetPartition(0, 0, MakeTets());
  pdc->SetPartition(1, 0, MakeStructured(4.5));
  return pdc;
}

vtkSmartPointer<vtkUniformGrid> AMRGrid(const double origin[3], int n, double h)
{
  auto grid = NewImage<vtkUniformGrid>(n, origin, h);
  AddFields(grid);
  return grid;
}

// Level 0: [0,4]^3 at h = 0.5; level 1: [1,3]^3 at h = 0.25; the covered coarse cells
// blanked by vtkAMRUtilities::BlankCells.
vtkSmartPointer<vtkDataObject> OverlappingAMR()
{
  auto amr = vtkSmartPointer<vtkOverlappingAMR>::New();
  const int blocksPerLevel[2] = { 1, 1 };
  amr->Initialize(2, blocksPerLevel);
  amr->SetOrigin(Zero);
  amr->SetGridDescription(VTK_XYZ_GRID);
  const double origins[2][3] = { { 0.0, 0.0, 0.0 }, { 1.0, 1.0, 1.0 } };
  const double h[2] = { 0.5, 0.25 };
  for (unsigned int level = 0; level < 2; ++level)
  {
    const double spacing[3] = { h[level], h[level], h[level] };
    const int dims[3] = { 9, 9, 9 };
    amr->SetSpacing(level, spacing);
    vtkAMRBox box(origins[level], dims, spacing, Zero, VTK_XYZ_GRID);
    amr->SetAMRBox(level, 0, box);
    amr->SetDataSet(level, 0, AMRGrid(origins[level], 9, h[level]));
  }
  amr->SetRefinementRatio(0, 2);
  amr->SetRefinementRatio(1, 2);
  vtkAMRUtilities::BlankCells(amr);
  return amr;
}

#ifdef DOT_HAVE_AMR_PULSE
vtkSmartPointer<vtkDataObject> GaussianPulseAMR()
{
  vtkNew<vtkAMRGaussianPulseSource> source;
  source->SetDimension(3);
  source->SetRefinementRatio(2);
  source->Update();
  // The source's own output (it outlives the source): in VTK 9.2 vtkOverlappingAMR::DeepCopy
  // into a new vtkOverlappingAMR keeps the boxes but leaves every grid nullptr.
  vtkSmartPointer<vtkOverlappingAMR> amr = source->GetOutput();
  vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(amr->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    AddFields(vtkDataSet::SafeDownCast(it->GetCurrentDataObject()));
  }
  return amr;
}
#else
vtkSmartPointer<vtkDataObject> GaussianPulseAMR()
{
  std::cout << "vtkAMRGaussianPulseSource (VTK::FiltersAMR) is not linked" << std::endl;
  return nullptr;
}
#endif

// Level 0: z in [0,2] at h = 0.5; level 1: z in [2,4] at h = 0.25 (disjoint).
vtkSmartPointer<vtkDataObject> NonOverlappingAMR()
{
  auto amr = vtkSmartPointer<vtkNonOverlappingAMR>::New();
  const int blocksPerLevel[2] = { 1, 1 };
  amr->Initialize(2, blocksPerLevel);
  auto coarse = vtkSmartPointer<vtkUniformGrid>::New();
  coarse->SetDimensions(9, 9, 5);
  coarse->SetSpacing(0.5, 0.5, 0.5);
  AddFields(coarse);
  auto fine = vtkSmartPointer<vtkUniformGrid>::New();
  fine->SetDimensions(17, 17, 9);
  fine->SetSpacing(0.25, 0.25, 0.25);
  fine->SetOrigin(0.0, 0.0, 2.0);
  AddFields(fine);
  amr->SetDataSet(0, 0, coarse);
  amr->SetDataSet(1, 0, fine);
  return amr;
}

#ifdef DOT_HAVE_HTG_SOURCE
vtkSmartPointer<vtkDataObject> HyperTreeGrid()
{
  vtkNew<vtkHyperTreeGridSource> source;
  source->SetDimensions(3, 3, 3); // 2 x 2 x 2 trees
  source->SetGridScale(2.0);
  source->SetBranchFactor(2);
  source->SetMaxDepth(2);
  source->SetDescriptor("R.......|........");
  source->Update();
  auto htg = vtkSmartPointer<vtkHyperTreeGrid>::New();
  htg->DeepCopy(source->GetOutput());
  for (const char* name : { "f", "Density" })
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(htg->GetNumberOfCells());
    for (vtkIdType i = 0; i < htg->GetNumberOfCells(); ++i)
    {
      a->SetValue(i, 0.5 + 0.01 * (i % 50));
    }
    htg->GetCellData()->AddArray(a);
  }
  return htg;
}
#else
vtkSmartPointer<vtkDataObject> HyperTreeGrid()
{
  std::cout << "vtkHyperTreeGridSource (VTK::FiltersSources) is not linked" << std::endl;
  return nullptr;
}
#endif

vtkSmartPointer<vtkDataObject> Graph()
{
  vtkNew<vtkMutableDirectedGraph> g;
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 4; ++i)
  {
    g->AddVertex();
    points->InsertNextPoint(i, 0.5 * i, 1.0);
  }
  g->AddEdge(0, 1);
  g->AddEdge(1, 2);
  g->AddEdge(2, 3);
  g->SetPoints(points);
  for (const char* name : { "f", "Density" })
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    for (int i = 0; i < 4; ++i)
    {
      a->InsertNextValue(0.5 + 0.1 * i);
    }
    g->GetVertexData()->AddArray(a);
  }
  auto graph = vtkSmartPointer<vtkDirectedGraph>::New();
  if (!graph->CheckedShallowCopy(g))
  {
    return nullptr;
  }
  return graph;
}

vtkSmartPointer<vtkDataObject> Selection()
{
  auto selection = vtkSmartPointer<vtkSelection>::New();
  vtkNew<vtkSelectionNode> node;
  node->SetFieldType(vtkSelectionNode::POINT);
  node->SetContentType(vtkSelectionNode::INDICES);
  vtkNew<vtkIdTypeArray> ids;
  for (vtkIdType i : { 0, 1, 2 })
  {
    ids->InsertNextValue(i);
  }
  node->SetSelectionList(ids);
  selection->AddNode(node);
  return selection;
}

// ---------------------------------------------------------------------------------------
// The table: what a demanding user expects once both filters take composite inputs.
//   sampler: a volume (>= 1 3-D cell) with "f" gives points, a composite of such leaves too
//            (empty/nullptr leaves ignored); anything without a volume or without the
//            array is an error.
//   points:  a vtkPointSet (or a composite of them) with points and a finite "Density" is
//            a point cloud; anything else is an error (image data is not points).
//   source:  a data set (or composite) with cells and "Density" defines z_max; sources
//            that are not data sets, or lack "Density", are errors.

enum class Expect
{
  Output,
  Error
};

struct Case
{
  const char* Name;
  std::function<vtkSmartPointer<vtkDataObject>()> Make;
  Expect Sampler;
  Expect Points;
  Expect Source;
  const char* Note;
};

#define DOT_CASE(name, make, sampler, points, source, note)                                     \
  Case { name, make, Expect::sampler, Expect::points, Expect::source, note }

// clang-format off
const std::vector<Case>& Cases()
{
  static const std::vector<Case> cases = {
    // name, builder, sampler, points (port 0), source (port 1), why
    DOT_CASE("image", GoodImage, Output, Error, Output, "the reference volume; not points"),
    DOT_CASE("image-flat", FlatImage, Error, Error, Output, "9x9x1: no 3-D cell; as Source its pixels have Density"),
    DOT_CASE("uniform-grid-blanked", BlankedUniformGrid, Output, Error, Output, "no point may fall in a blanked cell"),
    DOT_CASE("rectilinear", Rectilinear, Output, Error, Output, "graded coordinates"),
    DOT_CASE("structured", Structured, Output, Output, Output, "sheared hexahedra; a vtkPointSet"),
    DOT_CASE("explicit-structured", ExplicitStructured, Output, Output, Output, "hexahedra; a vtkPointSet"),
    DOT_CASE("ug-tets", Tets, Output, Output, Output, "tetrahedra"),
    DOT_CASE("ug-mixed", Mixed, Output, Output, Output, "hexahedron, wedges, pyramids, tetrahedra"),
    DOT_CASE("ug-2d-cells", SurfaceGrid, Error, Output, Output, "quads and triangles only: no volume"),
    DOT_CASE("ug-no-cells", GridWithoutCells, Error, Output, Error, "points only; as Source: no cells to find z_max from (an error)"),
    DOT_CASE("ug-no-points", GridWithoutPoints, Error, Error, Error, "empty grid, zero-length arrays"),
    DOT_CASE("polydata-points", Cloud, Error, Output, Error, "a point cloud without cells"),
    DOT_CASE("polydata-triangles", Triangles, Error, Output, Output, "a surface, not a volume"),
    DOT_CASE("polydata-nonfinite", NonFiniteCloud, Error, Error, Error, "points with NaN/inf Density"),
    DOT_CASE("table", Table, Error, Error, Error, "not a data set"),
    DOT_CASE("image-nonfinite", NonFiniteImage, Output, Error, Output, "NaN/inf scalars: density 0 there (a warning)"),
    DOT_CASE("mb-empty", EmptyMultiBlock, Error, Error, Error, "a composite with nothing in it; as Source: no cells (an error)"),
    DOT_CASE("mb-null-leaves", MultiBlockNullLeaves, Output, Output, Output, "{nullptr, tets, nullptr}"),
    DOT_CASE("mb-nested-empty", MultiBlockNestedEmpty, Output, Output, Output, "{{}, {tets}}"),
    DOT_CASE("mb-two-blocks", MultiBlockTwo, Output, Output, Output, "{tets, structured grid beside it}"),
    DOT_CASE("mb-no-array", MultiBlockNoArray, Error, Error, Error, "two volumes without f or Density"),
    DOT_CASE("mb-no-volume", MultiBlockNoVolume, Error, Output, Output, "{point cloud, 2-D cells}: no volume"),
    DOT_CASE("pds", Partitioned, Output, Output, Output, "vtkPartitionedDataSet of two tet slabs"),
    DOT_CASE("pdc", PartitionedCollection, Output, Output, Output, "vtkPartitionedDataSetCollection {tets}, {structured}"),
    DOT_CASE("amr-overlapping", OverlappingAMR, Output, Error, Output, "2 levels, vtkAMRUtilities::BlankCells; uniform grids are not points"),
    DOT_CASE("amr-gaussian-pulse", GaussianPulseAMR, Output, Error, Output, "vtkAMRGaussianPulseSource (3-D, 2 levels) plus f/Density"),
    DOT_CASE("amr-nonoverlapping", NonOverlappingAMR, Output, Error, Output, "2 levels side by side"),
    DOT_CASE("htg", HyperTreeGrid, Error, Error, Error, "vtkHyperTreeGrid is not a vtkDataSet: must be refused, not crash"),
    DOT_CASE("graph", Graph, Error, Error, Error, "vtkDirectedGraph with points and vertex data"),
    DOT_CASE("selection", Selection, Error, Error, Error, "vtkSelection"),
  };
  return cases;
}
// clang-format on

// ---------------------------------------------------------------------------------------
// The input must not change: every object's MTime and a checksum of its content.

struct Digest
{
  std::uint64_t Hash = 1469598103934665603ULL;
  std::vector<vtkMTimeType> MTimes;

  void Bytes(const void* data, std::size_t n)
  {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i)
    {
      this->Hash = (this->Hash ^ p[i]) * 1099511628211ULL;
    }
  }
  void Text(const char* s) { this->Bytes(s ? s : "(null)", s ? std::strlen(s) : 6); }
  void Number(double v) { this->Bytes(&v, sizeof v); }
  void Integer(long long v) { this->Bytes(&v, sizeof v); }

  void Array(vtkAbstractArray* a)
  {
    if (!a)
    {
      this->Text("no array");
      return;
    }
    this->MTimes.push_back(a->GetMTime());
    this->Text(a->GetClassName());
    this->Text(a->GetName());
    this->Integer(a->GetNumberOfComponents());
    this->Integer(a->GetNumberOfTuples());
    if (auto* d = vtkDataArray::SafeDownCast(a))
    {
      for (vtkIdType t = 0; t < d->GetNumberOfTuples(); ++t)
        for (int c = 0; c < d->GetNumberOfComponents(); ++c)
        {
          this->Number(d->GetComponent(t, c));
        }
    }
    else
    {
      for (vtkIdType v = 0; v < a->GetNumberOfValues(); ++v)
      {
        this->Text(a->GetVariantValue(v).ToString().c_str());
      }
    }
  }
  void Fields(vtkFieldData* fd)
  {
    if (!fd)
    {
      this->Text("no fields");
      return;
    }
    this->MTimes.push_back(fd->GetMTime());
    this->Integer(fd->GetNumberOfArrays());
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      this->Array(fd->GetAbstractArray(i));
    }
  }
  void Cells(vtkCellArray* cells)
  {
    if (!cells)
    {
      this->Text("no cells");
      return;
    }
    this->MTimes.push_back(cells->GetMTime());
    this->Array(cells->GetOffsetsArray());
    this->Array(cells->GetConnectivityArray());
  }

  void Object(vtkDataObject* o)
  {
    if (!o)
    {
      this->Text("nullptr");
      return;
    }
    this->Text(o->GetClassName());
    this->MTimes.push_back(o->GetMTime());
    this->Fields(o->GetFieldData());
    if (auto* amr = vtkUniformGridAMR::SafeDownCast(o))
    {
      this->Integer(amr->GetNumberOfLevels());
      for (unsigned int l = 0; l < amr->GetNumberOfLevels(); ++l)
      {
        this->Integer(amr->GetNumberOfDataSets(l));
        for (unsigned int i = 0; i < amr->GetNumberOfDataSets(l); ++i)
        {
          this->Object(amr->GetDataSet(l, i));
        }
      }
    }
    else if (auto* pdc = vtkPartitionedDataSetCollection::SafeDownCast(o))
    {
      this->Integer(pdc->GetNumberOfPartitionedDataSets());
      for (unsigned int i = 0; i < pdc->GetNumberOfPartitionedDataSets(); ++i)
      {
        this->Object(pdc->GetPartitionedDataSet(i));
      }
    }
    else if (auto* pds = vtkPartitionedDataSet::SafeDownCast(o))
    {
      this->Integer(pds->GetNumberOfPartitions());
      for (unsigned int i = 0; i < pds->GetNumberOfPartitions(); ++i)
      {
        this->Object(pds->GetPartitionAsDataObject(i));
      }
    }
    else if (auto* mb = vtkMultiBlockDataSet::SafeDownCast(o))
    {
      this->Integer(mb->GetNumberOfBlocks());
      for (unsigned int i = 0; i < mb->GetNumberOfBlocks(); ++i)
      {
        this->Object(mb->GetBlock(i));
      }
    }
    else if (auto* ds = vtkDataSet::SafeDownCast(o))
    {
      this->Integer(ds->GetNumberOfPoints());
      this->Integer(ds->GetNumberOfCells());
      this->Fields(ds->GetPointData());
      this->Fields(ds->GetCellData());
      if (auto* ps = vtkPointSet::SafeDownCast(ds))
      {
        this->Array(ps->GetPoints() ? ps->GetPoints()->GetData() : nullptr);
      }
      if (auto* ug = vtkUnstructuredGrid::SafeDownCast(ds))
      {
        this->Cells(ug->GetCells());
        this->Array(ug->GetCellTypesArray());
      }
      else if (auto* pd = vtkPolyData::SafeDownCast(ds))
      {
        for (vtkCellArray* c : { pd->GetVerts(), pd->GetLines(), pd->GetPolys(), pd->GetStrips() })
        {
          this->Cells(c);
        }
      }
      else if (auto* es = vtkExplicitStructuredGrid::SafeDownCast(ds))
      {
        this->Cells(es->GetCells());
        for (int i = 0; i < 6; ++i)
          this->Integer(es->GetExtent()[i]);
      }
      else if (auto* sg = vtkStructuredGrid::SafeDownCast(ds))
      {
        for (int i = 0; i < 6; ++i)
          this->Integer(sg->GetExtent()[i]);
      }
      else if (auto* rg = vtkRectilinearGrid::SafeDownCast(ds))
      {
        for (int i = 0; i < 6; ++i)
          this->Integer(rg->GetExtent()[i]);
        this->Array(rg->GetXCoordinates());
        this->Array(rg->GetYCoordinates());
        this->Array(rg->GetZCoordinates());
      }
      else if (auto* im = vtkImageData::SafeDownCast(ds))
      {
        for (int i = 0; i < 6; ++i)
          this->Integer(im->GetExtent()[i]);
        for (int i = 0; i < 3; ++i)
        {
          this->Number(im->GetOrigin()[i]);
          this->Number(im->GetSpacing()[i]);
        }
        for (int i = 0; i < 9; ++i)
          this->Number(im->GetDirectionMatrix()->GetData()[i]);
      }
    }
    else if (auto* table = vtkTable::SafeDownCast(o))
    {
      this->Fields(table->GetRowData());
    }
    else if (auto* graph = vtkGraph::SafeDownCast(o))
    {
      this->Integer(graph->GetNumberOfVertices());
      this->Integer(graph->GetNumberOfEdges());
      this->Fields(graph->GetVertexData());
      this->Fields(graph->GetEdgeData());
      this->Array(graph->GetPoints() ? graph->GetPoints()->GetData() : nullptr);
      for (vtkIdType e = 0; e < graph->GetNumberOfEdges(); ++e)
      {
        this->Integer(graph->GetSourceVertex(e));
        this->Integer(graph->GetTargetVertex(e));
      }
    }
    else if (auto* htg = vtkHyperTreeGrid::SafeDownCast(o))
    {
      this->Integer(htg->GetNumberOfCells());
      this->Fields(htg->GetCellData());
    }
    else if (auto* selection = vtkSelection::SafeDownCast(o))
    {
      this->Integer(selection->GetNumberOfNodes());
      for (unsigned int i = 0; i < selection->GetNumberOfNodes(); ++i)
      {
        vtkSelectionNode* node = selection->GetNode(i);
        this->MTimes.push_back(node->GetMTime());
        this->Integer(node->GetFieldType());
        this->Integer(node->GetContentType());
        this->Fields(node->GetSelectionData());
      }
    }
  }
};

Digest Take(vtkDataObject* o)
{
  Digest d;
  d.Object(o);
  return d;
}

bool Unchanged(const char* what, const Digest& before, vtkDataObject* o)
{
  const Digest after = Take(o);
  if (after.Hash != before.Hash || after.MTimes != before.MTimes)
  {
    std::cout << "FAIL: the " << what << " changed (checksum "
              << (after.Hash == before.Hash ? "same" : "differs") << ", MTimes "
              << (after.MTimes == before.MTimes ? "same" : "differ") << ")" << std::endl;
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------
// Outputs.

vtkIdType TotalPoints(vtkDataObject* o)
{
  if (auto* ds = vtkDataSet::SafeDownCast(o))
  {
    return ds->GetNumberOfPoints();
  }
  if (auto* cds = vtkCompositeDataSet::SafeDownCast(o))
  {
    return cds->GetNumberOfPoints();
  }
  return 0;
}

vtkIdType TotalCells(vtkDataObject* o)
{
  if (auto* ds = vtkDataSet::SafeDownCast(o))
  {
    return ds->GetNumberOfCells();
  }
  if (auto* cds = vtkCompositeDataSet::SafeDownCast(o))
  {
    return cds->GetNumberOfCells();
  }
  return 0;
}

bool Empty(vtkDataObject* o) { return TotalPoints(o) == 0 && TotalCells(o) == 0; }

std::string Describe(vtkDataObject* o)
{
  std::ostringstream s;
  if (!o)
  {
    return "nullptr";
  }
  s << o->GetClassName() << " (" << TotalPoints(o) << " points, " << TotalCells(o) << " cells)";
  return s.str();
}

bool InputBounds(vtkDataObject* input, double b[6])
{
  if (auto* ds = vtkDataSet::SafeDownCast(input))
  {
    ds->GetBounds(b);
    return true;
  }
  if (auto* cds = vtkCompositeDataSet::SafeDownCast(input))
  {
    cds->GetBounds(b);
    return b[0] <= b[1];
  }
  return false;
}

bool AllFinite(vtkDataArray* a, bool nonNegative = false)
{
  for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      const double v = a->GetComponent(t, c);
      if (!std::isfinite(v) || (nonNegative && v < 0.0))
      {
        return false;
      }
    }
  return true;
}

// Port 1's "Density": rho at the points (pre-classified) or cells (post-classified, cell
// data), on exactly one of them.
vtkDataArray* PortDensity(vtkDataSet* field)
{
  vtkDataArray* p = field->GetPointData()->GetArray("Density");
  return p ? p : field->GetCellData()->GetArray("Density");
}

std::string PortDensityProblem(vtkDataSet* field)
{
  vtkDataArray* p = field->GetPointData()->GetArray("Density");
  vtkDataArray* c = field->GetCellData()->GetArray("Density");
  if (!p == !c)
  {
    return p ? "\"Density\" on both the points and the cells" : "no \"Density\" array";
  }
  vtkDataArray* d = p ? p : c;
  const vtkIdType expected = p ? field->GetNumberOfPoints() : field->GetNumberOfCells();
  if (d->GetNumberOfTuples() != expected || d->GetNumberOfComponents() != 1 || !AllFinite(d, true))
  {
    return std::string("its ") + (p ? "point" : "cell") +
      " \"Density\" has the wrong length, components, or values that are not finite and >= 0";
  }
  return "";
}

// Why the sampler's output is not valid, or "" if it is.
std::string SamplerOutputProblem(vtkDataObject* input, vtkDataObject* out0, vtkDataObject* out1)
{
  auto* cloud = vtkPolyData::SafeDownCast(out0);
  if (!cloud)
  {
    return "port 0 is " + Describe(out0) + ", not one vtkPolyData";
  }
  const vtkIdType n = cloud->GetNumberOfPoints();
  if (n != SamplePoints)
  {
    return "port 0 has " + std::to_string(n) + " points, not " + std::to_string(SamplePoints);
  }
  double b[6];
  if (!InputBounds(input, b))
  {
    return "the input has no bounds (the test cannot check the points)";
  }
  const double tol = 1e-6 * std::max(1.0, std::sqrt((b[1] - b[0]) * (b[1] - b[0]) +
                                            (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4])));
  int inBlanked = 0;
  const bool blanked = input->IsA("vtkUniformGrid") && !input->IsA("vtkUniformGridAMR");
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    cloud->GetPoint(i, x);
    for (int a = 0; a < 3; ++a)
    {
      if (!std::isfinite(x[a]) || x[a] < b[2 * a] - tol || x[a] > b[2 * a + 1] + tol)
      {
        std::ostringstream s;
        s << "point " << i << " (" << x[0] << ", " << x[1] << ", " << x[2]
          << ") is outside the input's bounds or not finite";
        return s.str();
      }
    }
    if (blanked)
    {
      bool inside = true;
      for (int a = 0; a < 3; ++a)
      {
        inside = inside && x[a] > BlankedBox[2 * a] + 1e-9 && x[a] < BlankedBox[2 * a + 1] - 1e-9;
      }
      inBlanked += inside ? 1 : 0;
    }
  }
  if (inBlanked > 0)
  {
    return std::to_string(inBlanked) + " of " + std::to_string(n) +
           " points lie in blanked cells (vtkUniformGrid blanking ignored)";
  }
  vtkDataArray* density = cloud->GetPointData()->GetArray("Density");
  if (!density || density->GetNumberOfTuples() != n || density->GetNumberOfComponents() != 1)
  {
    return "port 0 has no one-component point array \"Density\" of one value per point";
  }
  if (!AllFinite(density, true))
  {
    return "port 0's \"Density\" has negative or non-finite values";
  }
  const bool composite = input->IsA("vtkCompositeDataSet");
  if (composite)
  {
    vtkDataArray* index = cloud->GetPointData()->GetArray("CompositeIndex");
    if (!index || index->GetNumberOfTuples() != n)
    {
      return "composite input, but port 0 has no point array \"CompositeIndex\" of one value per "
             "point";
    }
    auto* field = vtkCompositeDataSet::SafeDownCast(out1);
    if (!field)
    {
      return "composite input, but port 1 is " + Describe(out1) + ", not a composite";
    }
    if (std::strcmp(field->GetClassName(), input->GetClassName()) != 0)
    {
      std::cout << "note: port 1 is a " << field->GetClassName() << " for a "
                << input->GetClassName() << " input" << std::endl;
    }
    bool anyDensity = false;
    vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(field->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto* leaf = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
      if (leaf && PortDensity(leaf))
      {
        anyDensity = true;
        const std::string problem = PortDensityProblem(leaf);
        if (!problem.empty())
        {
          return "a leaf of port 1: " + problem;
        }
      }
    }
    if (!anyDensity)
    {
      return "no leaf of port 1 has a \"Density\" array";
    }
  }
  else
  {
    auto* field = vtkDataSet::SafeDownCast(out1);
    if (!field || !field->IsA(input->GetClassName()))
    {
      return "port 1 is " + Describe(out1) + ", not the input's type " + input->GetClassName();
    }
    auto* ds = vtkDataSet::SafeDownCast(input);
    if (field->GetNumberOfCells() != ds->GetNumberOfCells() ||
      field->GetNumberOfPoints() != ds->GetNumberOfPoints())
    {
      return "port 1 lacks the input's points or cells";
    }
    const std::string problem = PortDensityProblem(field);
    if (!problem.empty())
    {
      return "port 1: " + problem;
    }
  }
  return "";
}

std::string AccumulatorOutputProblem(vtkDataObject* out)
{
  auto* image = vtkImageData::SafeDownCast(out);
  if (!image || image->GetNumberOfPoints() == 0)
  {
    return "the output is " + Describe(out) + ", not a non-empty vtkImageData";
  }
  vtkPointData* pd = image->GetPointData();
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* a = pd->GetArray(i);
    if (a && !AllFinite(a))
    {
      return std::string("the image's array ") + (a->GetName() ? a->GetName() : "?") +
             " has non-finite values";
    }
  }
  vtkDataArray* intensity = pd->GetArray("Intensity");
  if (!intensity)
  {
    return "the image has no \"Intensity\"";
  }
  double range[2];
  intensity->GetRange(range, 0);
  if (!(range[1] > 0.0))
  {
    return "the image is black (Intensity is 0 everywhere)";
  }
  return "";
}

// ---------------------------------------------------------------------------------------

vtkSmartPointer<vtkMetropolisPointSampler> NewSampler()
{
  auto sampler = vtkSmartPointer<vtkMetropolisPointSampler>::New();
  sampler->SetTransferFunction(testdata::IdentityFunction());
  sampler->SetNumberOfPoints(SamplePoints);
  sampler->SetNumberOfChains(4);
  sampler->SetNumberOfThreads(2);
  sampler->SetSeed(3);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "f");
  return sampler;
}

// The sampler's points from the good image, detached from any pipeline.
vtkSmartPointer<vtkPolyData> GoodCloud()
{
  auto image = GoodImage();
  auto sampler = NewSampler();
  sampler->SetInputData(image);
  sampler->Update();
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->DeepCopy(sampler->GetOutput());
  return cloud;
}

const char* Name(Expect e)
{
  return e == Expect::Output ? "output" : "error";
}

int Run(const std::string& filter, const Case& c)
{
  Expect expected = filter == "sampler" ? c.Sampler : filter == "points" ? c.Points : c.Source;
  std::cout << "filter " << filter << ", case " << c.Name << " (" << c.Note << "): expected "
            << Name(expected) << std::endl;

  vtkSmartPointer<vtkDataObject> input = c.Make();
  if (!input)
  {
    std::cout << "FAIL: the case's data could not be constructed" << std::endl;
    return 1;
  }
  std::cout << "input: " << Describe(input) << std::endl;
  const Digest before = Take(input);

  vtkSmartPointer<vtkPolyData> cloud;
  Digest cloudBefore;
  if (filter == "source")
  {
    cloud = GoodCloud();
    cloudBefore = Take(cloud);
    if (cloud->GetNumberOfPoints() != SamplePoints)
    {
      std::cout << "FAIL: the good cloud could not be made (" << Describe(cloud) << ")"
                << std::endl;
      return 1;
    }
  }
  Log = Messages{}; // count only what the case's execution reports

  auto observer = MakeObserver();
  vtkNew<vtkTrivialProducer> producer;
  vtkNew<vtkTrivialProducer> cloudProducer;
  Observe(producer, observer);
  Observe(producer->GetExecutive(), observer);
  Observe(cloudProducer, observer);
  Observe(cloudProducer->GetExecutive(), observer);

  vtkSmartPointer<vtkAlgorithm> algorithm;
  if (filter == "sampler")
  {
    auto sampler = NewSampler();
    producer->SetOutput(input);
    sampler->SetInputConnection(producer->GetOutputPort());
    algorithm = sampler;
  }
  else
  {
    auto accumulator = vtkSmartPointer<vtkParticleImageAccumulator>::New();
    accumulator->SetRenderingModelToAttenuatedIlluminant();
    accumulator->SetNumberOfThreads(2);
    if (filter == "points")
    {
      producer->SetOutput(input);
      accumulator->SetInputConnection(producer->GetOutputPort());
    }
    else
    {
      // 128 x 128 rather than the automatic 512 along the longer side: z_max through the
      // general cell path costs about 15 s per case at 512 (the points cases keep the
      // automatic resolution, which sizes the image from the input's bounds).
      accumulator->SetResolution(128, 128);
      cloudProducer->SetOutput(cloud);
      producer->SetOutput(input);
      accumulator->SetInputConnection(cloudProducer->GetOutputPort());
      accumulator->SetSourceConnection(producer->GetOutputPort());
    }
    algorithm = accumulator;
  }
  Observe(algorithm, observer);
  Observe(algorithm->GetExecutive(), observer);
  std::cout << "executive: " << algorithm->GetExecutive()->GetClassName() << std::endl;

  const int updated = algorithm->GetExecutive()->Update();
  std::cout << "Update() returned " << updated << "; " << Log.Errors << " error(s) ("
            << Log.Unobserved << " not through an observer), " << Log.Warnings
            << " warning(s)" << std::endl;

  // The outcome. The outputs are read from the output information: GetOutputDataObject
  // would run REQUEST_DATA_OBJECT again (and repeat its errors).
  auto outputOf = [&algorithm](int port)
  { return algorithm->GetExecutive()->GetOutputInformation(port)->Get(vtkDataObject::DATA_OBJECT()); };
  std::string problem;
  bool empty = true;
  if (filter == "sampler")
  {
    vtkDataObject* out0 = outputOf(0);
    vtkDataObject* out1 = outputOf(1);
    std::cout << "port 0: " << Describe(out0) << "; port 1: " << Describe(out1) << std::endl;
    problem = SamplerOutputProblem(input, out0, out1);
    empty = Empty(out0) && Empty(out1);
  }
  else
  {
    vtkDataObject* out = outputOf(0);
    std::cout << "output: " << Describe(out) << std::endl;
    problem = AccumulatorOutputProblem(out);
    empty = TotalPoints(out) == 0;
  }
  const bool output = problem.empty() && Log.Errors == 0;
  const bool error = Log.Errors > 0 && empty;
  std::cout << "outcome: "
            << (output ? "OUTPUT" : error ? "ERROR (clean)" : "INCONSISTENT") << std::endl;
  if (!output && !error)
  {
    if (Log.Errors == 0)
    {
      std::cout << "  no error was reported, and the output is not valid: " << problem
                << std::endl;
    }
    else if (problem.empty())
    {
      std::cout << "  a valid output, but errors were reported" << std::endl;
    }
    else
    {
      std::cout << "  errors were reported, but the output is not empty: " << problem
                << std::endl;
    }
  }
  else if (!output && !problem.empty())
  {
    std::cout << "  (" << problem << ")" << std::endl;
  }

  bool pass = true;
  if (!Unchanged("input", before, input))
  {
    pass = false;
  }
  if (cloud && !Unchanged("good point cloud on port 0", cloudBefore, cloud))
  {
    pass = false;
  }
  const bool asExpected = expected == Expect::Output ? output : error;
  if (!asExpected)
  {
    std::cout << "FAIL: expected " << Name(expected) << std::endl;
    pass = false;
  }
  std::cout << (pass ? "PASS" : "FAIL") << std::endl;
  return pass ? 0 : 1;
}

} // namespace

int main(int argc, char* argv[])
{
  vtkNew<vtkCompositeDataPipeline> prototype;
  vtkAlgorithm::SetDefaultExecutivePrototype(prototype);
  vtkNew<StdoutWindow> window;
  vtkOutputWindow::SetInstance(window);

  const std::vector<std::string> filters = { "sampler", "points", "source" };
  if (argc == 2 && std::string(argv[1]) == "--list")
  {
    for (const auto& f : filters)
      for (const Case& c : Cases())
      {
        std::cout << f << " " << c.Name << "\n";
      }
    return 0;
  }
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " sampler|points|source <case> (or --list)" << std::endl;
    return 2;
  }
  const std::string filter = argv[1];
  if (std::find(filters.begin(), filters.end(), filter) == filters.end())
  {
    std::cerr << "unknown filter " << filter << std::endl;
    return 2;
  }
  for (const Case& c : Cases())
  {
    if (c.Name == std::string(argv[2]))
    {
      CurrentFilter = argv[1];
      CurrentCase = c.Name;
      for (int sig : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT })
      {
        std::signal(sig, OnSignal);
      }
      std::signal(SIGALRM, OnAlarm);
      alarm(50);
      const int rc = Run(filter, c);
      alarm(0);
      std::cout << std::flush;
      return rc;
    }
  }
  std::cerr << "unknown case " << argv[2] << " (in this build; see --list)" << std::endl;
  return 2;
}
