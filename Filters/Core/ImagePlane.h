// The one definition of the image plane and its pixel mapping (parallel projection).
//
// The viewer looks along ViewDirection d. The plane's axes are right = d x up
// (normalised) and up' = right x d; depth z = -d . x grows towards the viewer, so for the
// default view d = (0,0,-1), up = (0,1,0) these are world x, y and z. The plane covers
// the projection of the source's bounding box: [U0, U0 + W du] x [V0, V0 + H dv], pixel
// (i, j) holds points with U0 + i du <= u < U0 + (i+1) du (the far edge belongs to the
// last pixel), and its centre is (U0 + (i + 1/2) du, V0 + (j + 1/2) dv).
#ifndef ImagePlane_h
#define ImagePlane_h

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace metropolis
{

class ImagePlane
{
public:
  /// False when the direction is zero or parallel to up, or the resolution is empty.
  bool Set(const glm::dvec3& direction,
    const glm::dvec3& up,
    const double bounds[6],
    int width,
    int height)
  {
    if (width < 1 || height < 1 || !(glm::length(direction) > 0.0))
    {
      return false;
    }
    this->Direction = glm::normalize(direction);
    const glm::dvec3 right = glm::cross(this->Direction, up);
    if (!(glm::length(right) > 1e-12 * glm::length(up)))
    {
      return false;
    }
    this->Right = glm::normalize(right);
    this->Up = glm::cross(this->Right, this->Direction);
    double lo[3] = { INFINITY, INFINITY, INFINITY };
    double hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int c = 0; c < 8; ++c)
    {
      const glm::dvec3 corner(
        bounds[c & 1], bounds[2 + ((c >> 1) & 1)], bounds[4 + ((c >> 2) & 1)]);
      const glm::dvec3 p = this->Project(corner);
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
    }
    this->Width = width;
    this->Height = height;
    this->U0 = lo[0];
    this->V0 = lo[1];
    // A flat extent (data seen edge-on) still gets pixels of positive size.
    const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    const double tiny = extent > 0.0 ? 1e-9 * extent : 1.0;
    this->Du = std::max(hi[0] - lo[0], tiny) / width;
    this->Dv = std::max(hi[1] - lo[1], tiny) / height;
    return true;
  }

  /// A window of the plane instead of the source's box: `height` world units tall
  /// (square pixels of height / pixels tall), centred on the projection of `center`, as a
  /// render view's parallel projection shows (height = 2 x its parallel scale, center its
  /// focal point). False as Set, or when height is not positive.
  bool SetWindow(const glm::dvec3& direction,
    const glm::dvec3& up,
    const glm::dvec3& center,
    double height,
    int width,
    int pixelsHigh)
  {
    const double unit[6] = { 0, 0, 0, 0, 0, 0 };
    if (!(height > 0.0) || !std::isfinite(height) ||
        !this->Set(direction, up, unit, width, pixelsHigh))
    {
      return false;
    }
    const glm::dvec3 c = this->Project(center);
    this->Dv = height / pixelsHigh;
    this->Du = this->Dv;
    this->U0 = c.x - 0.5 * width * this->Du;
    this->V0 = c.y - 0.5 * pixelsHigh * this->Dv;
    return true;
  }
  /// (u, v, z): the plane coordinates and the depth (larger is nearer the viewer).
  glm::dvec3 Project(const glm::dvec3& x) const
  {
    return glm::dvec3(
      glm::dot(x, this->Right), glm::dot(x, this->Up), -glm::dot(x, this->Direction));
  }

  /// The pixel index i + W j of a projected point; -1 outside the plane.
  std::int64_t Pixel(const glm::dvec3& projected) const
  {
    const double fu = (projected.x - this->U0) / this->Du;
    const double fv = (projected.y - this->V0) / this->Dv;
    // A point on the far edge (within rounding) belongs to the last pixel.
    const double slack = 1e-9;
    if (!(fu >= -slack && fv >= -slack && fu <= this->Width + slack && fv <= this->Height + slack))
    {
      return -1;
    }
    const std::int64_t i = std::min<std::int64_t>(
      std::max<std::int64_t>(0, static_cast<std::int64_t>(fu)), this->Width - 1);
    const std::int64_t j = std::min<std::int64_t>(
      std::max<std::int64_t>(0, static_cast<std::int64_t>(fv)), this->Height - 1);
    return i + static_cast<std::int64_t>(this->Width) * j;
  }

  glm::dvec3 Direction{ 0, 0, -1 };
  glm::dvec3 Right{ 1, 0, 0 };
  glm::dvec3 Up{ 0, 1, 0 };
  int Width = 0;
  int Height = 0;
  double U0 = 0.0;
  double V0 = 0.0;
  double Du = 1.0;
  double Dv = 1.0;
};

/// The default resolution. Image data seen along one of its axes (axes: three unit
/// vectors, dims: point counts) gets its point counts along the axes that map to right and
/// up, as the paper renders the 301x324x56 lobster at 301x324; anything else gets `longer`
/// pixels along the longer side of the projected bounds and the other side in proportion
/// (at least 1). False when the view is invalid.
inline bool DefaultResolution(const glm::dvec3& direction,
  const glm::dvec3& up,
  const double bounds[6],
  const int* dims,
  const double* axes,
  int& width,
  int& height,
  int longer = 512)
{
  ImagePlane plane;
  if (!plane.Set(direction, up, bounds, 1, 1))
  {
    return false;
  }
  if (dims && axes)
  {
    int along = -1, right = -1, upward = -1;
    for (int a = 0; a < 3; ++a)
    {
      const glm::dvec3 axis =
        glm::normalize(glm::dvec3(axes[3 * a], axes[3 * a + 1], axes[3 * a + 2]));
      const double tight = 1.0 - 1e-9;
      along = std::abs(glm::dot(axis, plane.Direction)) > tight ? a : along;
      right = std::abs(glm::dot(axis, plane.Right)) > tight ? a : right;
      upward = std::abs(glm::dot(axis, plane.Up)) > tight ? a : upward;
    }
    if (along >= 0 && right >= 0 && upward >= 0)
    {
      width = dims[right];
      height = dims[upward];
      return true;
    }
  }
  // With a 1 x 1 plane the pixel sizes are the projected extents.
  const double lu = plane.Du;
  const double lv = plane.Dv;
  const auto shorter = [longer](double ratio)
  { return std::max(1, static_cast<int>(std::lround(longer * ratio))); };
  width = lu >= lv ? longer : shorter(lu / lv);
  height = lu >= lv ? shorter(lv / lu) : longer;
  return true;
}

} // namespace metropolis

#endif
