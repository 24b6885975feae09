// The Metropolis Image in the render view's frame (OpenGL): the depth buffer read and
// turned into the accumulator's depths, the picture blended over what is drawn, and, when
// several ranks render one frame (IceT), each rank's share of the blending. Used by
// vtkMetropolisImageRepresentation while the view draws its volumetric pass.
#ifndef MetropolisPictureCompositing_h
#define MetropolisPictureCompositing_h

#include <vector>

class vtkOpenGLRenderWindow;
class vtkRenderer;

namespace metropolis
{
namespace picture
{

/// A renderer's viewport in its window: where the picture's pixels are.
struct Viewport
{
  vtkOpenGLRenderWindow* Window = nullptr;
  int Origin[2] = { 0, 0 };
  int Size[2] = { 0, 0 };
};

/// The viewport's depth buffer in the frame being drawn (the framebuffer bound for
/// drawing), window depths in [0, 1], row by row from the bottom. False (all 1) where it
/// cannot be read (a multisampled framebuffer).
bool ReadDepth(const Viewport& view, std::vector<float>& depth);

/// Window depths to the accumulator's depth z = -d . x of the surface point seen through
/// each pixel's centre, d the viewing direction (-inf where the buffer holds the far
/// plane: nothing there).
void OccluderFrom(vtkRenderer* renderer,
  const double direction[3],
  const int size[2],
  const std::vector<float>& depth,
  double* z);

/// Blends premultiplied RGBA bytes over the viewport ("over": src + (1 - src alpha) dst),
/// leaving the GL state as it was.
void BlendPicture(const Viewport& view, unsigned char* rgba);

/// Writes window depths into the viewport's depth buffer (colours untouched).
void WriteDepth(const Viewport& view, std::vector<float>& depth);

/// This rank's and all ranks' (nearest) depths, and the buffer for its share.
struct RankDepths
{
  std::vector<float>* Local = nullptr; ///< this rank's; background pixels it blends change
  const std::vector<float>* Global = nullptr;
  std::vector<unsigned char>* Blended = nullptr;
  bool First = false; ///< the first rank blends the pixels where only background is
};

/// One rank's share of a picture that IceT composites by depth: blended where this rank's
/// geometry is the nearest, and (the first rank) over background, whose depth is then
/// written just in front of the far plane so that IceT keeps the pixel. True when it wrote
/// depths.
bool BlendOverRanks(const Viewport& view, const RankDepths& depths, const unsigned char* rgba);

} // namespace picture
} // namespace metropolis

#endif
