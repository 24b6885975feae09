"""What the Metropolis Image representation must draw for a view, formed independently of
it: a Particle Image Accumulator set from the view's camera (image_from_camera: direction,
up, the window the view shows, its size), on the sampler's points, with the sampler's
grid as Source. When the display colours by a point array, each point is given the colour
map's colour for its value first (the array mapped through the display's LookupTable, as
'Colors'), and the illuminant models' RGB is expected; otherwise grey
floor(Intensity x 255 / I_max + 1/2). Shared by test_image_representation.py (pvpython)
and Testing/GUI/route_check.py (the GUI), with the screenshot read back as numbers."""
import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkIOImage import vtkPNGReader


def screenshot(view, path, size):
    """The view saved at `size` (no transparency) and read back: h x w x 3 integers."""
    simple.SaveScreenshot(path, view, ImageResolution=list(size), TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h = image.GetDimensions()[:2]
    return vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(int)


def expected_picture(sampler, display, view, make_accumulator=None):
    """(lit, rgb): the pixels holding points (h x w booleans) and their expected colours
    (h x w x 3 integers), for the display's model, colouring and the view's camera.
    make_accumulator: the ParticleImageAccumulator constructor where LoadPlugin put it
    (paraview.simple's in the GUI)."""
    import metropolis_sampling
    array = display.ColorArrayName[1] if display.ColorArrayName else ''
    points = sm.Fetch(sampler)
    producer = None
    if array and array != 'Colors' and points.GetPointData().GetArray(array) is not None:
        colored = vtkPolyData()
        colored.ShallowCopy(points)
        table = display.LookupTable.GetClientSideObject()
        colors = table.MapScalars(points.GetPointData().GetArray(array), 1, -1)
        colors.SetName('Colors')
        colored.GetPointData().AddArray(colors)
        producer = simple.PVTrivialProducer()
        producer.GetClientSideObject().SetOutput(colored)
        points_input = producer
    else:
        points_input = simple.OutputPort(sampler, 0)
    make_accumulator = make_accumulator or simple.ParticleImageAccumulator
    reference = make_accumulator(Input=points_input, Source=simple.OutputPort(sampler, 1))
    reference.RenderingModel = display.ImageRenderingModel
    reference.AttenuationA = display.ImageAttenuationA
    reference.UseColors = 1 if producer is not None or array == 'Colors' else 0
    metropolis_sampling.image_from_camera(reference, view)
    reference.UpdatePipeline()
    image = sm.Fetch(reference)
    maximum = reference.MaximumIntensity
    simple.Delete(reference)
    if producer is not None:
        simple.Delete(producer)
    simple.SetActiveSource(sampler)
    w, h = image.GetDimensions()[:2]
    estimate = vtk_to_numpy(image.GetPointData().GetArray('Estimate')).reshape(h, w)
    rgb = image.GetPointData().GetArray('RGB')
    if rgb is not None:
        expected = vtk_to_numpy(rgb).reshape(h, w, 3).astype(int)
    else:
        intensity = vtk_to_numpy(image.GetPointData().GetArray('Intensity')).reshape(h, w)
        grey = np.floor(np.clip(intensity * 255.0 / maximum, 0, 255) + 0.5).astype(int)
        expected = np.repeat(grey[:, :, None], 3, axis=2)
    return estimate > 0, expected
