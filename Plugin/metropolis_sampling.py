"""Helpers shipped inside the Metropolis Sampling plugin.

After ``LoadPlugin(...)`` (or Tools > Manage Plugins in the GUI) the module imports as
``import metropolis_sampling`` in pvpython, pvbatch and the GUI's Python shell.

- ``image_from_camera(accumulator, view=None, resolution=None)``: point the accumulator
  along the 3-D view's camera (direction, up) and match the view's size in pixels, so
  the image shows what the user is looking at (parallel projection).
- ``show_image(accumulator, view=None, colour_map='Grayscale')``: show an accumulator's
  image the way the paper's figures look: a 2-D image, one texel per pixel (no
  interpolation), coloured by Intensity through a colour map.
- ``use_array_functions(sampler, colour=True)``: make the sampler use the opacity
  transfer function (and colour map) of its Scalars array, the ones the Color Map Editor
  edits: edit them there, press Apply, and the points follow.
- ``points_for_error(sampler, accumulator, target)``: the accuracy knob. Two pilot runs
  measure the image's noise, and the sampler's NumberOfPoints is set so that the RMS
  relative error of the accumulator's Estimate (over the pixels holding at least a quarter
  of the mean) is ``target``.
- ``paper_figures(source, scalars, ...)``: the sampler and the three accumulators of the
  paper's figures on one sample set, returned as a dict; ``show_figures(figures, view)``
  shows the three images side by side in one 2-D view.

The macros in the plugin's Macros folder (Macros > Import new macro... in the GUI) call
these on the active source and view.
"""
import atexit
import math
import sys

from paraview import simple

MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')


def _delete_views_at_exit():
    """pvpython and pvbatch 5.11 crash (SIGSEGV in vtkOpenGLFXAAFilter::FreeGLObjects under
    ~vtkPVRenderView) when a script ends with sys.exit() while render views are alive:
    sys.exit skips their finalisation, and the views are destroyed by static destructors
    after libGL has gone, with or without this plugin. Deleting the views while Python
    ends, before those destructors, avoids it. Only for a script's run (the GUI's Python
    shell has no __main__.__file__ and ends its views itself)."""
    main = sys.modules.get('__main__')
    if not getattr(main, '__file__', None):
        return
    try:
        for view in list(simple.GetViews()):
            simple.Delete(view)
    except Exception:  # noqa: BLE001 (the session may be gone already)
        pass


atexit.register(_delete_views_at_exit)

def _constructor(name):
    """paraview.simple's creation function of one of the plugin's proxies, wherever the
    plugin was loaded from (GUI, or LoadPlugin with another namespace)."""
    function = getattr(simple, name, None)
    if function is None:
        simple._add_functions(vars(simple))
        function = getattr(simple, name)
    return function


def sampler(source, **properties):
    """A Metropolis Point Sampler on ``source`` (registered like any filter)."""
    return _constructor('MetropolisPointSampler')(Input=source, **properties)


def accumulator(sampler_proxy, **properties):
    """A Particle Image Accumulator on ``sampler_proxy``'s points, z_max from its grid."""
    return _constructor('ParticleImageAccumulator')(Input=simple.OutputPort(sampler_proxy, 0),
                                                    Source=simple.OutputPort(sampler_proxy, 1),
                                                    **properties)


def _normalised(v):
    length = math.sqrt(sum(c * c for c in v))
    if length == 0.0:
        raise ValueError('zero vector')
    return [c / length for c in v]


def use_array_functions(sampler, colour=True):
    """Link ``sampler``'s TransferFunction to the opacity function of its Scalars array
    (and its ColorTransferFunction to the array's colour map when ``colour``). Returns
    the (opacity, colour map) proxies."""
    association, name = sampler.Scalars[0], sampler.Scalars[1]
    if not name:
        raise ValueError('choose the sampler\'s Scalars array first')
    opacity = simple.GetOpacityTransferFunction(name)
    sampler.TransferFunction = opacity
    lut = simple.GetColorTransferFunction(name)
    if colour:
        sampler.ColorTransferFunction = lut
    return opacity, lut


def _estimate(accumulator):
    from paraview import servermanager
    image = servermanager.Fetch(accumulator)
    array = image.GetPointData().GetArray('Estimate')
    return [array.GetValue(i) for i in range(array.GetNumberOfTuples())]


def points_for_error(sampler, accumulator, target, pilot=200000):
    """Set ``sampler.NumberOfPoints`` so that ``accumulator``'s image has RMS relative error
    ``target`` (over the pixels holding at least a quarter of the mean Estimate). Two pilot
    runs of ``pilot`` points with different seeds measure the noise: their RMS relative
    difference is sqrt(2) times one image's error, which falls as 1/sqrt(N). The chain's
    correlation is included, since it is measured. Returns the number of points chosen."""
    if not target > 0:
        raise ValueError('target must be positive')
    seed = sampler.Seed
    sampler.NumberOfPoints = pilot
    first = _estimate(accumulator)
    sampler.Seed = seed + 1
    second = _estimate(accumulator)
    sampler.Seed = seed
    values = [0.5 * (a + b) for a, b in zip(first, second)]
    positive = [v for v in values if v > 0]
    if not positive:
        raise ValueError('the pilot image is empty')
    floor = 0.25 * sum(positive) / len(positive)
    terms = [((a - b) / (0.5 * (a + b))) ** 2 for a, b in zip(first, second)
             if 0.5 * (a + b) >= floor]
    error = math.sqrt(sum(terms) / len(terms) / 2.0)
    points = max(1000, int(math.ceil(pilot * (error / target) ** 2)))
    sampler.NumberOfPoints = points
    return points


def camera_window(view):
    """(center, height) of what ``view`` shows at its focal point, in world units.

    With parallel projection: the focal point and 2 x the parallel scale, exactly what is
    drawn. With perspective the paper's parallel projection is only defined at one depth:
    the window is the one the view's frustum cuts at the focal point (2 d tan(angle / 2),
    d the camera's distance to it), so the image matches the view in the focal plane and
    differs from it in front of and behind it.
    """
    position = list(view.CameraPosition)
    focal = list(view.CameraFocalPoint)
    if getattr(view, 'CameraParallelProjection', 0):
        return focal, 2.0 * float(view.CameraParallelScale)
    distance = math.sqrt(sum((f - p) ** 2 for f, p in zip(focal, position)))
    return focal, 2.0 * distance * math.tan(math.radians(float(view.CameraViewAngle)) / 2.0)


def image_from_camera(accumulator, view=None, resolution=None):
    """Set ViewDirection, ViewUp, ViewCenter, ViewHeight and Resolution of ``accumulator``
    from ``view``'s camera: its image is then the picture the view shows.

    The direction is from the camera's position to its focal point; up is the camera's
    view-up made orthogonal to it; the window is camera_window's; the resolution is the
    view's size in pixels unless given. Returns (direction, up, resolution).
    """
    view = view or simple.GetActiveView()
    if view is None or not hasattr(view, 'CameraPosition'):
        raise ValueError('image_from_camera needs a 3-D render view')
    position = list(view.CameraPosition)
    focal = list(view.CameraFocalPoint)
    direction = _normalised([f - p for f, p in zip(focal, position)])
    up = list(view.CameraViewUp)
    along = sum(u * d for u, d in zip(up, direction))
    up = _normalised([u - along * d for u, d in zip(up, direction)])
    size = list(resolution or view.ViewSize)
    center, height = camera_window(view)
    accumulator.ViewDirection = direction
    accumulator.ViewUp = up
    accumulator.ViewCenter = center
    accumulator.ViewHeight = height
    accumulator.Resolution = size
    return direction, up, size


def show_image(accumulator, view=None, colour_map='Grayscale', rgb=False):
    """Show the accumulator's image like the paper's figures; returns the display.

    ``colour_map`` colours Intensity (for example 'Grayscale', 'Jet', 'Rainbow Uniform');
    ``rgb=True`` shows the colour image of the illuminant models (the RGB array, as is).
    """
    view = view or simple.GetActiveViewOrCreate('RenderView')
    display = simple.Show(accumulator, view)
    display.SetRepresentationType('Slice')
    if rgb:
        simple.ColorBy(display, ('POINTS', 'RGB'))
        display.MapScalars = 0
    else:
        simple.ColorBy(display, ('POINTS', 'Intensity'))
        lut = simple.GetColorTransferFunction('Intensity')
        lut.ApplyPreset(colour_map, True)
        lut.RescaleTransferFunction(0.0, float(accumulator.MaximumIntensity))
        lut.AutomaticRescaleRangeMode = 'Never'
        display.MapScalars = 1
    if hasattr(display, 'Interpolation'):
        display.Interpolation = 'Flat'
    _face_the_image_plane(view)
    return display


def _face_the_image_plane(view):
    """Images lie in the z = 0 plane in (right, up) coordinates: look at them from +z."""
    view.InteractionMode = '2D'
    view.OrientationAxesVisibility = 0
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [0.0, 0.0, 1.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera()


def show_figures(figures, view=None, colour_map='Jet', aspect=None):
    """Show the three images of ``paper_figures`` side by side in one 2-D view (X-ray,
    illuminant, attenuated from left to right), framed for a view (or screenshot) of
    width / height ``aspect`` (default: the view's); returns the displays."""
    view = view or simple.GetActiveViewOrCreate('RenderView')
    displays = []
    offset = 0.0
    for model in MODELS:
        display = show_image(figures[model], view, colour_map=colour_map)
        bounds = figures[model].GetDataInformation().GetBounds()
        display.Position = [offset, 0.0, 0.0]
        offset += 1.08 * (bounds[1] - bounds[0])
        displays.append(display)
    # Frame the row (the camera reset does not see the displays' offsets).
    bounds = figures[MODELS[0]].GetDataInformation().GetBounds()
    width = offset - 0.08 * (bounds[1] - bounds[0])
    height = bounds[3] - bounds[2]
    centre = [bounds[0] + 0.5 * width, 0.5 * (bounds[2] + bounds[3]), 0.0]
    aspect = aspect or view.ViewSize[0] / max(1, view.ViewSize[1])
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[0], centre[1], 10.0 * max(width, height)]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.52 * max(height, width / aspect)
    return displays


def paper_figures(source, scalars, transfer_function=None, points=10000000, attenuation=50.0,
                  **sampler_properties):
    """The sampler on ``source`` (``scalars`` as for its Scalars property) and one accumulator
    per rendering model sharing its points, z_max from the grid. Returns a dict with keys
    'sampler' and the model names."""
    points_proxy = sampler(source, Scalars=scalars, NumberOfPoints=points, **sampler_properties)
    if transfer_function is not None:
        points_proxy.TransferFunction = transfer_function
    result = {'sampler': points_proxy}
    for model in MODELS:
        result[model] = accumulator(points_proxy, RenderingModel=model, AttenuationA=attenuation)
    return result
