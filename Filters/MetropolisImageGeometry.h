// The geometry of image data as its pipeline information gives it, before any data flows
// (WHOLE_EXTENT, ORIGIN, SPACING, DIRECTION): bounds, point counts and axes.
#ifndef MetropolisImageGeometry_h
#define MetropolisImageGeometry_h

class vtkInformation;

namespace metropolis
{

struct ImageGeometry
{
  double Bounds[6];
  int Dimensions[3];
  double Axes[9]; ///< axis a of the image in world coordinates: Axes[3a .. 3a+2]
};

/// False unless the information describes image data with a whole extent.
bool ImageGeometryFromInformation(vtkInformation* info, ImageGeometry& geometry);

} // namespace metropolis

#endif
