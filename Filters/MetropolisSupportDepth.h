// z_max of the attenuated model (paper, eqs. 6-7): per pixel, the largest depth of the
// region where rho > 0 on the line through the pixel's centre, from the grid.
//
// The support is a set of cells: those whose cell array "Density" is positive, or, without
// one, those with a vertex whose point array "Density" is positive. For pre-classified and
// cell densities this is exact: rho is a positive combination of the vertex values inside
// a cell, so it is positive on the whole open cell as soon as one vertex value is. (For
// post-classification the cell is in the support when rho is positive somewhere in it, and
// z_max is then the face of that cell: at most one cell in front of the true surface.)
//
// General path: every support cell is rasterised over the pixel centres its projected
// bounding box covers, and the line through each is intersected with the cell by the
// cell's own IntersectWithLine (VTK's cell machinery, any cell type). Fast paths: image
// data seen along one of its axes walks the cell column under each pixel centre from the
// viewer's side; image data seen from any other direction and all-tetrahedra grids are
// rasterised like the general path but meet each line in closed form (a box's slabs, a
// tetrahedron's barycentric coordinates). All give the same depths (tested).
#ifndef MetropolisSupportDepth_h
#define MetropolisSupportDepth_h

#include "Core/ImagePlane.h"
#include "MetropolisSupportMask.h" // CellBits

#include <vtkType.h> // vtkMTimeType

#include <cstdint>
#include <string>
#include <vector>

class vtkDataSet;

namespace metropolis
{

struct SupportDepthResult
{
  std::vector<double> ZMax; ///< per pixel (i + W j); NaN where the line misses the support
  std::int64_t SupportCells = 0;
  const char* Method =
    ""; ///< "Grid (image columns)", "(voxel boxes)", "(tetrahedra)" or "(cell intersection)"
};

/// The support's cells of one source, kept between calls while the source (its geometry,
/// its arrays) does not change: a render view's camera moves, its grid does not. Keyed by
/// the source and its modification time.
struct SupportMaskCache
{
  const vtkDataSet* Source = nullptr;
  vtkMTimeType Time = 0;
  CellBits Mask; ///< set for a cell where rho > 0 somewhere (not a ghost)
  std::int64_t Count = 0;
};

/// What to compute z_max of, and how. With AllowFastPaths, image data and all-tetrahedra
/// grids use closed forms (the same depths as VTK's cell intersection, tested); otherwise
/// every cell goes through IntersectWithLine. Cache, when given, keeps the support's cells.
struct SupportDepthRequest
{
  vtkDataSet* Source = nullptr;
  const ImagePlane* Plane = nullptr;
  bool AllowFastPaths = true;
  int Threads = 1;
  SupportMaskCache* Cache = nullptr;
};

/// Of image data's support cells (mask; dims the image's point dimensions, cells numbered
/// i + nx (j + ny k)), those a line along plane.Direction can enter first: a support cell
/// whose every face turned towards the viewer borders another support cell is entered
/// where the line leaves that neighbour or later, so it never holds the largest depth.
CellBits FrontShell(const CellBits& mask, const int dims[3], const ImagePlane& plane, int threads);

/// False with `error` set when the source has no usable "Density" array.
bool ComputeSupportDepth(const SupportDepthRequest& request,
  SupportDepthResult& result,
  std::string& error);

} // namespace metropolis

#endif
