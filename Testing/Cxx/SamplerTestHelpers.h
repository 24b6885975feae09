// What the sampler's specification tests share (TestSampler, TestSamplerSetUp,
// TestSamplerOutput): a ramp transfer function with a flat zero part, a smooth field and
// its images and graded grids, exact point masses, the z-score limit.
#ifndef SamplerTestHelpers_h
#define SamplerTestHelpers_h

#include "SamplerTestData.h"

#include "Core/MetropolisChain.h"
#include "Core/RegularGridDensity.h"
#include "Core/TetrahedralMeshDensity.h"
#include "MetropolisDataSetDensity.h"
#include "vtkMetropolisPointSampler.h"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDiscretizableColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkShortArray.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

namespace
{

using testdata::ErrorCatcher;

inline double FieldValue(vtkPolyData* output, const char* name, int i = 0)
{
  vtkDataArray* a = output->GetFieldData()->GetArray(name);
  return a ? a->GetComponent(i, 0) : std::nan("");
}

// rho = f through a ramp with a flat zero part: the transfer function below sends
// f <= 0.2 to zero, so the support is a strict subset of the data.
inline vtkSmartPointer<vtkPiecewiseFunction> Ramp()
{
  auto tf = vtkSmartPointer<vtkPiecewiseFunction>::New();
  tf->AddPoint(0.0, 0.0);
  tf->AddPoint(0.2, 0.0);
  tf->AddPoint(1.0, 1.0);
  return tf;
}

inline double RampValue(double f)
{
  return f <= 0.2 ? 0.0 : (f >= 1.0 ? 1.0 : (f - 0.2) / 0.8);
}

inline double Smooth(double x, double y, double z)
{
  return 0.5 + 0.45 * std::sin(3.0 * x + 1.0) * std::cos(2.0 * y - 0.5) * std::cos(1.5 * z);
}

// Unit-spacing image data at the origin with f = Smooth(x / scale, y / scale, z / scale).
inline vtkSmartPointer<vtkImageData> SmoothImage(int nx, int ny, int nz, double scale)
{
  const int dims[3] = { nx, ny, nz };
  const double origin[3] = { 0, 0, 0 };
  const double spacing[3] = { 1, 1, 1 };
  return testdata::MakeImage(dims,
    origin,
    spacing,
    [scale](double x, double y, double z) { return Smooth(x / scale, y / scale, z / scale); });
}

using testdata::Sample;
using testdata::SpatialGroups;

// The fields the fast-path equivalence tests compare: mode 0 pre-classified and 1
// post-classified point data f, mode 2 cell data; one transfer function with a flat zero.
inline metropolis::DensityField EquivalenceField(int mode, vtkDataSet* data, vtkDataArray* f)
{
  metropolis::DensityField field;
  field.Function = metropolis::TransferFunction({ { 0.0, 0.0, 0.5, 0.0 },
                                                  { 0.4, 0.0, 0.5, 0.0 },
                                                  { 0.6, 1.0, 0.3, 0.4 },
                                                  { 1.0, 0.2, 0.5, 0.0 } },
    true);
  field.CellCentred = mode == 2;
  field.Mode = mode == 1 ? metropolis::Classification::Post : metropolis::Classification::Pre;
  const vtkIdType values = field.CellCentred ? data->GetNumberOfCells() : data->GetNumberOfPoints();
  for (vtkIdType i = 0; i < values; ++i)
  {
    field.Scalar.push_back(field.CellCentred ? 0.01 * (i % 97) : f->GetComponent(i, 0));
    field.Density.push_back(field.Function(field.Scalar.back()));
  }
  return field;
}

inline std::vector<double> PointMasses(vtkDataSet* data, const char* array = "f")
{
  vtkDataArray* f = data->GetPointData()->GetArray(array);
  return testdata::ExactCellMasses(
    data, [f](vtkIdType i) { return RampValue(f->GetComponent(i, 0)); }, false);
}

inline double Sum(const std::vector<double>& v)
{
  double s = 0.0;
  for (double x : v)
  {
    s += x;
  }
  return s;
}

// The threshold: every group within 4.5 standard deviations, tau measured from the
// chains (a false alarm about once in 10^4 runs for ~30 groups; seeds are fixed).
constexpr double ZLimit = 4.5;

// A rectilinear grid of n[0] x n[1] x n[2] points graded along each axis (spacings 0.1,
// 0.2, 0.3 in turn) with the point array f = Smooth, and the structured grid of the same
// points and array.
struct GradedGrids
{
  vtkNew<vtkRectilinearGrid> Rectilinear;
  vtkNew<vtkStructuredGrid> Structured;

  explicit GradedGrids(const int n[3])
  {
    this->Rectilinear->SetDimensions(n[0], n[1], n[2]);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkSmartPointer<vtkDoubleArray> axes[3];
    for (int a = 0; a < 3; ++a)
    {
      axes[a] = vtkSmartPointer<vtkDoubleArray>::New();
      double x = 0.0;
      for (int i = 0; i < n[a]; ++i)
      {
        axes[a]->InsertNextValue(x);
        x += 0.1 * (1.0 + i % 3);
      }
    }
    this->Rectilinear->SetXCoordinates(axes[0]);
    this->Rectilinear->SetYCoordinates(axes[1]);
    this->Rectilinear->SetZCoordinates(axes[2]);
    vtkNew<vtkDoubleArray> f;
    f->SetName("f");
    for (vtkIdType i = 0; i < this->Rectilinear->GetNumberOfPoints(); ++i)
    {
      double x[3];
      this->Rectilinear->GetPoint(i, x);
      points->InsertNextPoint(x);
      f->InsertNextValue(Smooth(x[0], x[1], x[2]));
    }
    this->Rectilinear->GetPointData()->SetScalars(f);
    this->Structured->SetDimensions(n[0], n[1], n[2]);
    this->Structured->SetPoints(points);
    this->Structured->GetPointData()->SetScalars(f);
  }
};

} // namespace

#endif
