// Image data with a direction matrix (rotated or permuted axes). VTK 9.1 hands out its cells
// as vtkVoxel, which assumes axis-aligned voxels (its bounds are its box): before the fix
// 1-3% of the sampler's points fell outside a rotated image and a permuted one could not be
// sampled at all ("Could not draw starting points"). The sampler now samples such an image
// as the structured grid of its world points: its output is that of the explicit grid, bit
// for bit, and every point lies inside the image. The accumulator cannot intersect its
// voxels either: z_max comes from the points, with a warning, never from wrong boxes.
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkStructuredGrid.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{

/// A 12 x 10 x 8 image, spacing 0.5, origin (1, 2, 3), with the given direction (rows of
/// the matrix), and a smooth positive scalar of the index (so the density does not depend on
/// the orientation).
vtkSmartPointer<vtkImageData> Image(const double direction[9])
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(12, 10, 8);
  image->SetSpacing(0.5, 0.5, 0.5);
  image->SetOrigin(1, 2, 3);
  image->SetDirectionMatrix(direction);
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType id = 0; id < image->GetNumberOfPoints(); ++id)
  {
    const int i = id % 12, j = (id / 12) % 10, k = static_cast<int>(id / 120);
    s->SetValue(id, 1.0 + std::sin(0.4 * i) * std::cos(0.3 * j) + 0.1 * k);
  }
  image->GetPointData()->SetScalars(s);
  return image;
}

vtkSmartPointer<vtkStructuredGrid> Explicit(vtkImageData* image)
{
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetExtent(image->GetExtent());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    double x[3];
    image->GetPoint(i, x);
    points->SetPoint(i, x);
  }
  grid->SetPoints(points);
  grid->GetPointData()->ShallowCopy(image->GetPointData());
  return grid;
}

vtkSmartPointer<vtkPolyData> Sample(vtkDataSet* data, bool independent)
{
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(data);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "s");
  sampler->SetNumberOfPoints(20000);
  sampler->SetSeed(4);
  sampler->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  if (independent)
  {
    sampler->SetSamplingMethodToIndependent();
  }
  else
  {
    sampler->SetSamplingMethodToMetropolis();
  }
  sampler->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(sampler->GetOutput());
  return out;
}

const double Rotated[9] = { 0.8, -0.6, 0.0, 0.6, 0.8, 0.0, 0.0, 0.0, 1.0 };      // 36.9 deg about z
const double Permuted[9] = { 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0 };      // axes cycled
const double Oblique[9] = { 0.36, 0.48, -0.8, -0.8, 0.6, 0.0, 0.48, 0.64, 0.6 }; // a rotation

} // namespace

TEST(ObliqueImages, SampledAsTheirExplicitGridBitForBitAndInside)
{
  for (const double* direction : { Rotated, Permuted, Oblique })
  {
    vtkSmartPointer<vtkImageData> image = Image(direction);
    vtkSmartPointer<vtkStructuredGrid> grid = Explicit(image);
    for (bool independent : { false, true })
    {
      vtkSmartPointer<vtkPolyData> fromImage = Sample(image, independent);
      vtkSmartPointer<vtkPolyData> fromGrid = Sample(grid, independent);
      ASSERT_EQ(fromImage->GetNumberOfPoints(), 20000);
      ASSERT_EQ(fromGrid->GetNumberOfPoints(), 20000);
      EXPECT_EQ(fromImage->GetFieldData()->GetArray("TotalMass")->GetComponent(0, 0),
        fromGrid->GetFieldData()->GetArray("TotalMass")->GetComponent(0, 0));
      vtkIdType outside = 0, differ = 0;
      for (vtkIdType p = 0; p < 20000; ++p)
      {
        double x[3], y[3], ijk[3];
        fromImage->GetPoint(p, x);
        fromGrid->GetPoint(p, y);
        differ += (x[0] != y[0] || x[1] != y[1] || x[2] != y[2]) ? 1 : 0;
        image->TransformPhysicalPointToContinuousIndex(x, ijk);
        const int dims[3] = { 12, 10, 8 };
        for (int a = 0; a < 3; ++a)
        {
          if (ijk[a] < -1e-9 || ijk[a] > dims[a] - 1 + 1e-9)
          {
            ++outside;
            break;
          }
        }
      }
      EXPECT_EQ(differ, 0) << (independent ? "independent" : "chains");
      EXPECT_EQ(outside, 0) << (independent ? "independent" : "chains");
    }
  }
}

TEST(ObliqueImages, AccumulatorTakesZMaxFromThePointsWithAWarning)
{
  vtkSmartPointer<vtkImageData> image = Image(Rotated);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputData(image);
  sampler->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "s");
  sampler->SetNumberOfPoints(5000);
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort());
  accumulator->SetSourceConnection(sampler->GetOutputPort(1));
  accumulator->SetRenderingModelToAttenuatedIlluminant();
  accumulator->SetResolution(16, 16);
  int warnings = 0;
  vtkNew<vtkCallbackCommand> count;
  count->SetClientData(&warnings);
  count->SetCallback(
    [](vtkObject*, unsigned long, void* data, void*) { ++*static_cast<int*>(data); });
  accumulator->AddObserver(vtkCommand::WarningEvent, count);
  accumulator->Update();
  EXPECT_EQ(warnings, 1);
  vtkAbstractArray* from = accumulator->GetOutput()->GetFieldData()->GetAbstractArray("ZMaxSource");
  ASSERT_NE(from, nullptr);
  EXPECT_EQ(from->GetVariantValue(0).ToString(), "Points");
}
