// Test data sets with densities whose cell masses are known in closed form, and
// the statistical check every distribution test uses.
#ifndef SamplerTestData_h
#define SamplerTestData_h

#include <vtkCallbackCommand.h>
#include <vtkDataSet.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOverlappingAMR.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

class vtkMetropolisPointSampler;
class vtkPiecewiseFunction;

namespace testdata
{

using Field = std::function<double(double, double, double)>;

/// The accumulator tests' density: max(0, 1 + sin(x/4) cos(y/5) / 2 - z/6), which falls
/// to zero between z = 3 and z = 9 depending on (x, y), so z_max differs between columns.
double SlopingField(double x, double y, double z);

/// The identity transfer function on [0, 2] (rho = the scalar).
vtkSmartPointer<vtkPiecewiseFunction> IdentityFunction();

/// Image data with point array "f" = f(x, y, z).
vtkSmartPointer<vtkImageData> MakeImage(const int dims[3],
  const double origin[3],
  const double spacing[3],
  const Field& f);

/// Image data with cell array "c" = f(cell centre).
vtkSmartPointer<vtkImageData> MakeCellImage(const int dims[3],
  const double origin[3],
  const double spacing[3],
  const Field& f);

/// Tetrahedra filling [0,1]^3: a tensor grid graded along x and y (cell widths growing by
/// a factor `grading` across the box), each box split into six tetrahedra (Kuhn). Point
/// array "f".
vtkSmartPointer<vtkUnstructuredGrid> MakeGradedTetrahedra(int cells,
  double grading,
  const Field& f);

/// Maps a point in place (for example a rotation).
using Transform = std::function<void(double[3])>;

/// The tensor grid xs x ys x zs as hexahedra, or each box split into six Kuhn tetrahedra.
/// Point array "f" = f at the untransformed position; the points are then transformed.
vtkSmartPointer<vtkUnstructuredGrid> MakeTensorGrid(const std::vector<double>& xs,
  const std::vector<double>& ys,
  const std::vector<double>& zs,
  const Field& f,
  bool tetrahedra = true,
  const Transform& transform = {});

/// Two AMR levels over [0,1]^3: level 0 of 8^3 cells (h 1/8), level 1 of 8^3 cells (h
/// 1/16) refining [0, 1/2]^3, each with point array "f" = f; the refined coarse cells are
/// blanked (vtkAMRUtilities::BlankCells: REFINEDCELL), as ParaView's AMR readers hand them.
vtkSmartPointer<vtkOverlappingAMR> MakeTwoLevelAmr(const Field& f);

/// cells + 1 coordinates from 0 to length, widths in geometric progression (last/first =
/// grading).
std::vector<double> GradedCoordinates(int cells, double grading, double length = 1.0);

/// cells + 1 evenly spaced coordinates from start to start + length.
std::vector<double> UniformCoordinates(int cells, double length = 1.0, double start = 0.0);

/// Collects the messages of VTK's error mechanism (errors and warnings) from one object.
struct ErrorCatcher
{
  vtkNew<vtkCallbackCommand> Command;
  std::string Messages;
  int Errors = 0;
  int Warnings = 0;
  explicit ErrorCatcher(vtkObject* object);
};

/// Four unit cubes along x: one hexahedron, two wedges, six pyramids around the cube's
/// centre, six tetrahedra. Point array "f".
vtkSmartPointer<vtkUnstructuredGrid> MakeMixedCells(const Field& f);

/// The exact integral of rho over each cell, computed from vertex (or cell) densities with
/// the closed forms: volume times the mean of the vertex values for boxes, tetrahedra and
/// right prisms; volume times (3/16 sum(base) + 1/4 apex) for pyramids with a parallelogram
/// base. rhoOfId gives rho at a vertex id (or a cell id when cellData).
std::vector<double> ExactCellMasses(vtkDataSet* data,
  const std::function<double(vtkIdType)>& rhoOfId,
  bool cellData);

/// Run the sampler on data with the given input array and return a copy of its points.
vtkSmartPointer<vtkPolyData> Sample(vtkDataSet* data,
  vtkMetropolisPointSampler* sampler,
  const char* array = "f",
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS);

/// Groups of cells: each cell's centre binned on a gx x gy x gz lattice over the bounds.
std::function<int(vtkIdType)> SpatialGroups(vtkDataSet* data, int gx, int gy, int gz);

struct DistributionCheck
{
  std::vector<double> Z;        ///< standardised deviation of each group
  std::vector<double> Tau;      ///< measured integrated autocorrelation time of each group
  std::vector<double> Observed; ///< fraction of points per group
  std::vector<double> Expected; ///< exact probability per group
  double MaxAbsZ = 0.0;
  std::string Report() const;
};

/// Histogram the points over groups of cells and compare with the exact masses. The
/// variance of a group's fraction is p (1 - p) tau / N, tau measured from the chains by
/// batch means (batches of sqrt(n) consecutive points of one chain): correlated chains
/// widen the threshold by exactly the amount their correlation costs.
DistributionCheck CheckDistribution(vtkPolyData* points,
  int chains,
  vtkDataSet* data,
  const std::vector<double>& cellMass,
  const std::function<int(vtkIdType)>& groupOfCell,
  int groups);

} // namespace testdata

#endif
