#include "MetropolisPictureCompositing.h"

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtk_glew.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace metropolis
{
namespace picture
{

bool ReadDepth(const Viewport& view, std::vector<float>& depth)
{
  vtkOpenGLRenderWindow* window = view.Window;
  const int* origin = view.Origin;
  const int* size = view.Size;
  depth.assign(static_cast<std::size_t>(size[0]) * size[1], 1.0f);
  vtkOpenGLState* state = window->GetState();
  GLint drawn = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawn);
  while (glGetError() != GL_NO_ERROR)
  {
  }
  state->PushReadFramebufferBinding();
  state->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<unsigned int>(drawn));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(origin[0], origin[1], size[0], size[1], GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  const bool ok = glGetError() == GL_NO_ERROR;
  state->PopReadFramebufferBinding();
  if (!ok)
  {
    std::fill(depth.begin(), depth.end(), 1.0f);
  }
  return ok;
}

void OccluderFrom(vtkRenderer* renderer,
  const double direction[3],
  const int size[2],
  const std::vector<float>& depth,
  double* z)
{
  vtkMatrix4x4* projection = renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
    renderer->GetTiledAspectRatio(), -1.0, 1.0);
  double inverse[16];
  vtkMatrix4x4::Invert(*projection->Element, inverse);
  // z = (a . ndc) / (b . ndc): a = -(d^T inverse[0..2]), b = inverse[3].
  double a[4];
  for (int c = 0; c < 4; ++c)
  {
    a[c] =
      -(direction[0] * inverse[c] + direction[1] * inverse[4 + c] + direction[2] * inverse[8 + c]);
  }
  const double* b = inverse + 12;
  for (int j = 0; j < size[1]; ++j)
  {
    const double y = 2.0 * (j + 0.5) / size[1] - 1.0;
    for (int i = 0; i < size[0]; ++i)
    {
      const std::size_t p = static_cast<std::size_t>(i) + static_cast<std::size_t>(size[0]) * j;
      if (!(depth[p] < 1.0f))
      {
        z[p] = -INFINITY;
        continue;
      }
      const double x = 2.0 * (i + 0.5) / size[0] - 1.0;
      const double n = 2.0 * depth[p] - 1.0;
      z[p] = (a[0] * x + a[1] * y + a[2] * n + a[3]) / (b[0] * x + b[1] * y + b[2] * n + b[3]);
    }
  }
}

void BlendPicture(const Viewport& view, unsigned char* rgba)
{
  vtkOpenGLRenderWindow* window = view.Window;
  const int* origin = view.Origin;
  const int* size = view.Size;
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunction(state);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  window->DrawPixels(origin[0],
    origin[1],
    origin[0] + size[0] - 1,
    origin[1] + size[1] - 1,
    0,
    0,
    size[0] - 1,
    size[1] - 1,
    size[0],
    size[1],
    4,
    VTK_UNSIGNED_CHAR,
    rgba);
}

void WriteDepth(const Viewport& view, std::vector<float>& depth)
{
  vtkOpenGLRenderWindow* window = view.Window;
  const int* origin = view.Origin;
  const int* size = view.Size;
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglColorMask colorMask(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  GLint function = GL_LEQUAL;
  glGetIntegerv(GL_DEPTH_FUNC, &function);
  state->vtkglDepthMask(GL_TRUE);
  window->SetZbufferData(
    origin[0], origin[1], origin[0] + size[0] - 1, origin[1] + size[1] - 1, depth.data());
  state->vtkglDepthFunc(static_cast<GLenum>(function));
}

bool BlendOverRanks(const Viewport& view, const RankDepths& depths, const unsigned char* rgba)
{
  // IceT keeps each pixel of the rank whose depth is nearest: blend where this rank's
  // geometry is the nearest, and on the first rank where there is only background, whose
  // depth then moves just in front of the far plane so that the pixel is kept.
  const std::size_t pixels = depths.Global->size();
  std::vector<unsigned char>& blended = *depths.Blended;
  std::vector<float>& local = *depths.Local;
  blended.assign(4 * pixels, 0);
  bool background = false;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const bool far = !((*depths.Global)[p] < 1.0f);
    const bool mine = far ? depths.First : local[p] == (*depths.Global)[p];
    if (mine && rgba[4 * p + 3] > 0)
    {
      std::memcpy(blended.data() + 4 * p, rgba + 4 * p, 4);
      if (far)
      {
        local[p] = std::nextafter(1.0f, 0.0f);
        background = true;
      }
    }
  }
  BlendPicture(view, blended.data());
  if (background)
  {
    WriteDepth(view, local);
  }
  return background;
}

} // namespace picture
} // namespace metropolis
