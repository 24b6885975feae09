"""Helpers shipped inside the Metropolis Sampling plugin.

After ``LoadPlugin(...)`` (or Tools > Manage Plugins in the GUI) the module imports as
``import metropolis_sampling`` in pvpython, pvbatch and the GUI's Python shell.

- ``image_from_camera(accumulator, view=None, resolution=None)``: point the accumulator
  along the 3-D view's camera (direction, up) and match the view's size in pixels, so
  the image shows what the user is looking at (parallel projection).
- ``show_image(accumulator, view=None, colour_map='Grayscale')``: show an accumulator's
  image the way the paper's figures look: a 2-D image, one texel per pixel (no
  interpolation), coloured by Intensity through a colour map.
- ``paper_figures(source, scalars, ...)``: the sampler and the three accumulators of the
  paper's figures on one sample set, returned as a dict.
"""
import math

from paraview import simple

MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')


def _normalised(v):
    length = math.sqrt(sum(c * c for c in v))
    if length == 0.0:
        raise ValueError('zero vector')
    return [c / length for c in v]


def image_from_camera(accumulator, view=None, resolution=None):
    """Set ViewDirection, ViewUp and Resolution of ``accumulator`` from ``view``'s camera.

    The direction is from the camera's position to its focal point; up is the camera's
    view-up made orthogonal to it; the resolution is the view's size in pixels unless
    given. Returns (direction, up, resolution).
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
    accumulator.ViewDirection = direction
    accumulator.ViewUp = up
    accumulator.Resolution = size
    return direction, up, size


def show_image(accumulator, view=None, colour_map='Grayscale'):
    """Show the accumulator's image like the paper's figures; returns the display."""
    view = view or simple.GetActiveViewOrCreate('RenderView')
    display = simple.Show(accumulator, view)
    display.SetRepresentationType('Slice')
    simple.ColorBy(display, ('POINTS', 'Intensity'))
    lut = simple.GetColorTransferFunction('Intensity')
    lut.ApplyPreset(colour_map, True)
    lut.RescaleTransferFunction(0.0, float(accumulator.MaximumIntensity))
    lut.AutomaticRescaleRangeMode = 'Never'
    display.MapScalars = 1
    if hasattr(display, 'Interpolation'):
        display.Interpolation = 'Flat'
    view.InteractionMode = '2D'
    view.OrientationAxesVisibility = 0
    view.ResetCamera()
    return display


def paper_figures(source, scalars, transfer_function=None, points=10000000, attenuation=50.0,
                  **sampler_properties):
    """The sampler on ``source`` (``scalars`` as for its Scalars property) and one accumulator
    per rendering model sharing its points, z_max from the grid. Returns a dict with keys
    'sampler' and the model names."""
    sampler = simple.MetropolisPointSampler(Input=source, Scalars=scalars,
                                            NumberOfPoints=points, **sampler_properties)
    if transfer_function is not None:
        sampler.TransferFunction = transfer_function
    result = {'sampler': sampler}
    for model in MODELS:
        result[model] = simple.ParticleImageAccumulator(
            Input=simple.OutputPort(sampler, 0), Source=simple.OutputPort(sampler, 1),
            RenderingModel=model, AttenuationA=attenuation)
    return result
