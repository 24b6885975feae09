"""VTK's own volume mappers as a reference picture for the accumulator's EmissionAbsorption model.

Import it from a pvpython (or pvbatch) script that runs under a display (``xvfb-run -a``):

    from volume_mapper_reference import Frame, render
    frame = Frame(direction=(0, 0, -1), up=(0, 1, 0), center=(0.5, 0.5, 0.5), height=1.2,
                  width_px=96, height_px=96)
    picture = render(image, 'scalars', colors, opacity, unit_distance=0.05,
                     mapper='fixed', sample_distance=0.01, frame=frame)
    picture.color  # numpy (H, W, 3), premultiplied: what the ray caster shows over black
    picture.alpha  # numpy (H, W): 1 - transmittance

Arrays are indexed [j, i] with i along right = normalize(d x up) and j along
up' = right x d, so ``picture.alpha.ravel()`` is in the accumulator's point order
(i + W j). The camera is a PARALLEL projection built from the accumulator's own window
(``Filters/Core/ImagePlane.h``, ``SetWindow``): ViewHeight h = 2 x parallel scale, focal point
the ViewCenter, W x H square pixels of h / H world units; VTK's viewport spans pixel edges, so
pixel centres are at half-integers as in the accumulator.

Mappers (``mapper=``):

- ``'fixed'``: vtkFixedPointVolumeRayCastMapper (CPU, image data). AutoAdjustSampleDistances
  off, SampleDistance = InteractiveSampleDistance = ``sample_distance``, ImageSampleDistance
  (and its minimum and maximum) 1, LockSampleDistanceToInputSpacing off. Read back from the
  mapper's own ray-cast image (``readback='raw'``, the default for this mapper: 15-bit fixed
  point, premultiplied colour) or from the frame buffer (``'framebuffer'``: 8 bits). The two
  differ in where edges land: see ``Docs`` in the closed-form test
  (test_volume_mapper_reference.py) and the report in its output.
- ``'gpu'``: vtkGPUVolumeRayCastMapper (OpenGL; under Xvfb Mesa llvmpipe). Same sample
  distance settings; frame buffer only (the window's colour buffer and the mapper's
  RenderToImage texture are both 8-bit RGBA; a float vtkFramebufferPass renders nothing with
  this mapper in VTK 9.2 here: an OpenGL "invalid operation" and a black image).
- ``'raycast'``: vtkUnstructuredGridVolumeRayCastMapper (CPU, tetrahedra; its integrator
  integrates each cell's segment exactly: no sample distance), ImageSampleDistance 1,
  AutoAdjustSampleDistances off; frame buffer (8 bits).
- ``'projected'``: vtkProjectedTetrahedraMapper (OpenGL, tetrahedra; no sample distance);
  frame buffer (8 bits).

All four return premultiplied colour over a black, alpha 0 background: the frame buffer
holds C = sum of premultiplied contributions (the mappers blend with ONE,
ONE_MINUS_SRC_ALPHA), and the fixed-point mapper's ray-cast image is premultiplied too. The
closed-form test checks C / Alpha = c0 for every mapper, which would fail by a factor Alpha
if a mapper were not premultiplied (or premultiplied twice).

Shading: ``shading=dict(ambient=.., diffuse=.., specular=.., power=..)`` turns it on with the
renderer's default headlight; None (the default) is shading off. The unstructured mappers
ignore it.

What the closed-form test measured (VTK 9.2 from Debian 12, Mesa llvmpipe under Xvfb):

- opacity: the image ray casters integrate sigma = -ln(1 - alpha) / u, the unstructured
  mappers sigma = alpha / u (OPACITY_AS, mapper_extinction): with alpha0 = 0.632 and L = u a
  slab shows Alpha 0.632 with the former and 0.468 with the latter;
- accuracy on a constant slab (exact for any sample distance that divides L): fixed-point
  15-bit image within 1e-4 in Alpha, its colour off by about half a 15-bit step a sample
  (L / d of them: 5e-3 at 320 samples); GPU within 1/255 except where a ray loses its last
  sample (19 of 20 at d = L / 20: Alpha 0.612 for 0.632); early ray termination caps
  Alpha at 0.993 (fixed point) and 254/255 (GPU); the unstructured ray caster within its
  8-bit image; projected tetrahedra 4-13 % low, view-dependent, and not deterministic from
  run to run (up to 4/255);
- footprint against the accumulator's pixel mapping: GPU and projected tetrahedra exact;
  the fixed-point mapper loses up to one row or column of edge pixels on a side (its
  ray-cast image covers the projected bounds rounded inwards); the unstructured ray caster
  is shifted by up to one pixel along i and half a pixel along j;
- smooth field: the fixed-point mapper's error falls as d^1 (successive halvings' ratios
  give orders 0.99, 0.95) down to its 15-bit floor (~3e-4 RMS); the GPU mapper's more slowly
  (0.7, 0.5, 0.5) towards its 8-bit floor (~1e-3).
"""
import math

import numpy as np

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL factories)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkUnsignedShortArray
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume, vtkVolumeProperty
from vtkmodules.vtkRenderingVolume import (vtkFixedPointVolumeRayCastMapper,
                                           vtkGPUVolumeRayCastMapper,
                                           vtkProjectedTetrahedraMapper,
                                           vtkUnstructuredGridVolumeRayCastMapper)
from vtkmodules.util.numpy_support import vtk_to_numpy

IMAGE_MAPPERS = ('fixed', 'gpu')
MESH_MAPPERS = ('raycast', 'projected')
MAPPER_CLASSES = {'fixed': vtkFixedPointVolumeRayCastMapper, 'gpu': vtkGPUVolumeRayCastMapper,
                  'raycast': vtkUnstructuredGridVolumeRayCastMapper,
                  'projected': vtkProjectedTetrahedraMapper}


def _normalized(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


class Frame:
    """The accumulator's image window: ViewDirection, ViewUp, ViewCenter, ViewHeight,
    Resolution (width_px x height_px)."""

    def __init__(self, direction, up, center, height, width_px, height_px):
        self.direction = _normalized(direction)
        self.up_hint = np.asarray(up, dtype=float)
        self.center = np.asarray(center, dtype=float)
        self.height = float(height)
        self.width_px = int(width_px)
        self.height_px = int(height_px)
        right = np.cross(self.direction, self.up_hint)
        if not np.linalg.norm(right) > 1e-12 * np.linalg.norm(self.up_hint):
            raise ValueError('view direction parallel to view up')
        self.right = right / np.linalg.norm(right)
        self.up = np.cross(self.right, self.direction)
        self.pixel = self.height / self.height_px  # square pixels

    def pixel_centers(self):
        """(u, v) of each pixel centre, relative to the projection of the centre, as two
        (H, W) arrays: u along right, v along up'."""
        i = np.arange(self.width_px)
        j = np.arange(self.height_px)
        u = (i + 0.5 - 0.5 * self.width_px) * self.pixel
        v = (j + 0.5 - 0.5 * self.height_px) * self.pixel
        return np.meshgrid(u, v)

    def world_points(self):
        """The world position of each pixel centre on the plane through the centre, (H, W, 3)."""
        u, v = self.pixel_centers()
        return self.center + u[..., None] * self.right + v[..., None] * self.up

    def scaled(self, factor):
        """The same window at factor x the pixels per side."""
        return Frame(self.direction, self.up_hint, self.center, self.height,
                     self.width_px * factor, self.height_px * factor)

    def turned(self, degrees):
        """The view direction turned about up' by this many degrees (the next frame)."""
        a = math.radians(degrees)
        d = math.cos(a) * self.direction + math.sin(a) * self.right
        return Frame(d, self.up, self.center, self.height, self.width_px, self.height_px)

    def apply(self, renderer, bounds):
        camera = renderer.GetActiveCamera()
        camera.ParallelProjectionOn()
        diagonal = math.sqrt(sum((bounds[2 * a + 1] - bounds[2 * a]) ** 2 for a in range(3)))
        box_centre = np.array([(bounds[2 * a] + bounds[2 * a + 1]) / 2 for a in range(3)])
        # Far enough in front of the data for any centre: the depth of the box's centre
        # from the focal point plus the diagonal.
        distance = abs(np.dot(box_centre - self.center, self.direction)) + diagonal + 1.0
        camera.SetFocalPoint(*self.center)
        camera.SetPosition(*(self.center - distance * self.direction))
        camera.SetViewUp(*self.up)
        camera.SetParallelScale(self.height / 2.0)
        renderer.ResetCameraClippingRange(bounds)


class Picture:
    """Premultiplied colour (H, W, 3) and alpha (H, W) in [0, 1], indexed [j, i]."""

    def __init__(self, color, alpha, mapper, readback, seconds=None):
        self.color = color
        self.alpha = alpha
        self.mapper = mapper
        self.readback = readback
        self.seconds = seconds

    def rgba(self):
        return np.concatenate([self.color, self.alpha[..., None]], axis=2)


def volume_property(colors, opacity, unit_distance, shading=None):
    prop = vtkVolumeProperty()
    prop.SetColor(colors)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(unit_distance)
    prop.SetInterpolationTypeToLinear()
    prop.IndependentComponentsOn()
    if shading:
        prop.ShadeOn()
        prop.SetAmbient(shading.get('ambient', 0.1))
        prop.SetDiffuse(shading.get('diffuse', 0.7))
        prop.SetSpecular(shading.get('specular', 0.2))
        prop.SetSpecularPower(shading.get('power', 10.0))
    else:
        prop.ShadeOff()
    return prop


def make_mapper(kind, sample_distance=None):
    mapper = MAPPER_CLASSES[kind]()
    if kind in IMAGE_MAPPERS:
        if sample_distance is None:
            raise ValueError(f'{kind}: a sample distance is needed')
        mapper.AutoAdjustSampleDistancesOff()
        mapper.LockSampleDistanceToInputSpacingOff()
        mapper.SetSampleDistance(sample_distance)
        mapper.SetImageSampleDistance(1.0)
        mapper.SetMinimumImageSampleDistance(1.0)
        mapper.SetMaximumImageSampleDistance(1.0)
        if kind == 'fixed':
            mapper.SetInteractiveSampleDistance(sample_distance)
    elif kind == 'raycast':
        mapper.AutoAdjustSampleDistancesOff()
        mapper.SetImageSampleDistance(1.0)
        mapper.SetMinimumImageSampleDistance(1.0)
        mapper.SetMaximumImageSampleDistance(1.0)
    return mapper


_KEEPER = []


def _keep_x_connection():
    """One 1 x 1 window kept open for the whole process: Xvfb resets when its last client
    disconnects, and a window created during the reset fails ("bad X server connection").
    Each Scene finalises its own window (a process can hold only ~150 open ones)."""
    if not _KEEPER:
        keeper = vtkRenderWindow()
        keeper.SetOffScreenRendering(1)
        keeper.SetSize(1, 1)
        keeper.Render()
        _KEEPER.append(keeper)


class Scene:
    """A window, renderer, volume and mapper kept alive, so that the next frame (a turned
    camera) can be rendered and timed as well as the first."""

    def __init__(self, data, array, colors, opacity, unit_distance, mapper, frame,
                 sample_distance=None, shading=None, readback=None):
        if mapper in IMAGE_MAPPERS and not isinstance(data, vtkImageData):
            raise TypeError(f'{mapper} needs vtkImageData')
        self.kind = mapper
        self.readback = readback or ('raw' if mapper == 'fixed' else 'framebuffer')
        if self.readback == 'raw' and mapper != 'fixed':
            raise ValueError('raw read-back is the fixed-point mapper only')
        # A copy holding only the array, as the active point scalars (the mappers take the
        # active scalars; SelectScalarArray would do as well but not for every mapper).
        only = data.NewInstance()
        only.CopyStructure(data)
        scalars = data.GetPointData().GetArray(array)
        if scalars is None:
            raise KeyError(f'no point array {array}')
        only.GetPointData().SetScalars(scalars)
        self.data = only
        self.mapper = make_mapper(mapper, sample_distance)
        self.mapper.SetInputData(only)
        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(volume_property(colors, opacity, unit_distance, shading))
        _keep_x_connection()
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0, 0, 0)
        self.renderer.SetBackgroundAlpha(0.0)
        self.renderer.AddVolume(self.volume)
        self.window = vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetAlphaBitPlanes(1)
        self.window.SetMultiSamples(0)
        self.window.AddRenderer(self.renderer)
        self.set_frame(frame)

    def close(self):
        """Release the window's X connection and GL context (a process opens only so many
        X connections: each window holds one until finalised)."""
        self.renderer.RemoveAllViewProps()
        self.window.Finalize()

    def set_frame(self, frame):
        self.frame = frame
        self.window.SetSize(frame.width_px, frame.height_px)
        frame.apply(self.renderer, self.data.GetBounds())

    def render(self):
        """Render and read back: a Picture (with the seconds the frame took, read-back
        included: reading finishes the GL work)."""
        import time
        start = time.perf_counter()
        self.window.Render()
        picture = self._read()
        picture.seconds = time.perf_counter() - start
        return picture

    def _read(self):
        W, H = self.frame.width_px, self.frame.height_px
        if self.readback == 'raw':
            image = self.mapper.GetRayCastImage()
            if abs(image.GetImageSampleDistance() - 1.0) > 1e-6:
                raise RuntimeError('the ray-cast image is not at one ray per pixel')
            mw, mh = image.GetImageMemorySize()
            iw, ih = image.GetImageInUseSize()
            ox, oy = image.GetImageOrigin()
            vw, vh = image.GetImageViewportSize()
            if (vw, vh) != (W, H):
                raise RuntimeError(f'viewport {vw}x{vh}, expected {W}x{H}')
            rgba = np.zeros((H, W, 4))
            if iw > 0 and ih > 0:
                shorts = vtkUnsignedShortArray()
                shorts.SetVoidArray(image.GetImage(), mw * mh * 4, 1)
                raw = vtk_to_numpy(shorts).reshape(mh, mw, 4).astype(float) / 32767.0
                rgba[oy:oy + ih, ox:ox + iw] = raw[:ih, :iw]
                del shorts
        else:
            values = vtkFloatArray()
            self.window.GetRGBAPixelData(0, 0, W - 1, H - 1, 0, values)
            rgba = vtk_to_numpy(values).reshape(H, W, 4).astype(float)
        return Picture(rgba[..., :3].copy(), rgba[..., 3].copy(), self.kind, self.readback)


def render(data, array, colors, opacity, unit_distance, mapper, frame, sample_distance=None,
           shading=None, readback=None):
    """One frame of ``data`` (vtkImageData for 'fixed' and 'gpu', a tetrahedral
    vtkUnstructuredGrid for 'raycast' and 'projected') as a Picture."""
    scene = Scene(data, array, colors, opacity, unit_distance, mapper, frame,
                  sample_distance=sample_distance, shading=shading, readback=readback)
    try:
        return scene.render()
    finally:
        scene.close()


def box_average(values, factor):
    """Average factor x factor blocks of an (H*f, W*f, ...) array: a picture rendered at
    factor x the pixels, brought to the accumulator's pixels (what its points average)."""
    h, w = values.shape[0] // factor, values.shape[1] // factor
    shape = (h, factor, w, factor) + values.shape[2:]
    return values.reshape(shape).mean(axis=(1, 3))


# What each mapper makes of the opacity transfer function alpha(s) (measured by the closed-form
# slab in test_volume_mapper_reference.py): the image ray casters treat it as the opacity of a
# slice u thick (opacity-corrected per sample: 1 - (1 - alpha)^(ds / u)), so their extinction is
# -ln(1 - alpha) / u, the sampler's TransferFunctionMode Opacity; the unstructured mappers
# (the ray caster's integrator and projected tetrahedra) use alpha / u itself as the
# extinction per world unit, the sampler's Density mode with the opacity curve over u.
OPACITY_AS = {'fixed': 'opacity', 'gpu': 'opacity', 'raycast': 'extinction',
              'projected': 'extinction'}


def mapper_extinction(kind, alpha, unit_distance):
    """sigma(s) per world unit that mapper `kind` integrates for opacity value alpha."""
    alpha = np.asarray(alpha, dtype=float)
    if OPACITY_AS[kind] == 'opacity':
        return -np.log1p(-np.minimum(alpha, 1.0 - 1e-12)) / unit_distance
    return alpha / unit_distance


def extinction(alpha, unit_distance, maximum_opacity=0.999):
    """The sampler's density in Opacity mode: sigma = -ln(1 - min(alpha, max)) / u."""
    return -np.log1p(-np.minimum(alpha, maximum_opacity)) / unit_distance
