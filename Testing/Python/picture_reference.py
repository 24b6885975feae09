"""What the Metropolis Image representation must draw for a view, formed independently of
it: a Particle Image Accumulator set from the view's camera (image_from_camera: direction,
up, the window the view shows, its size), on the sampler's points, with the sampler's
grid as Source. When the display colours by a point array, each point is given the colour
map's colour for its value first (the array mapped through the display's LookupTable, as
'Colors'), and the illuminant models' RGB is expected; otherwise grey Intensity x 255 / I_max.
The picture is blended over what lies behind it with each pixel's Opacity (premultiplied:
floor(colour x Opacity + 1/2), over a black background exactly that; EmissionAbsorption's
colour is premultiplied already, floor(255 C + 1/2)); an occluder (the
depth of the opaque geometry in front, per pixel) leaves out the points behind it. Shared by test_image_representation.py (pvpython)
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


def occluder_image(depth):
    """Image data for the accumulator's Occluder from an h x w array of depths (the
    accumulator's z: larger is nearer; -inf where nothing is in front)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    h, w = depth.shape
    image = vtkImageData()
    image.SetDimensions(w, h, 1)
    array = numpy_to_vtk(np.ascontiguousarray(depth.reshape(-1), dtype=np.float64), deep=1)
    array.SetName('Depth')
    image.GetPointData().SetScalars(array)
    return image


_OCCLUDER_SCRIPT = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
w, h = %d, %d
depth = np.frombuffer(bytes.fromhex('%s'), dtype='<f8')
output = self.GetOutput()
output.SetExtent(0, w - 1, 0, h - 1, 0, 0)
array = numpy_to_vtk(depth.copy(), deep=1)
array.SetName('Depth')
output.GetPointData().SetScalars(array)
"""
_OCCLUDER_INFORMATION = """
from paraview import util
util.SetOutputWholeExtent(self, [0, %d, 0, %d, 0, 0])
"""


def occluder_source(depth):
    """A Programmable Source giving the Occluder image of an h x w array of depths on
    every process that executes it (the server's ranks too, in any session)."""
    h, w = depth.shape
    values = np.ascontiguousarray(depth.reshape(-1), dtype='<f8').tobytes().hex()
    return simple.ProgrammableSource(
        OutputDataSetType='vtkImageData',
        Script=_OCCLUDER_SCRIPT % (w, h, values),
        ScriptRequestInformation=_OCCLUDER_INFORMATION % (w - 1, h - 1))


def reevaluated(sampler):
    """A filter giving the sampler's points with their Density and the input's point arrays
    re-evaluated at each point's position by VTK's own interpolation of the sampler's
    density field (port 1: the input's arrays and the pre-classified Density; ParaView's
    Resample With Dataset, vtkPResampleWithDataSet, so in every session and on every rank),
    not taken from the points: a picture formed from them sees a wrong attribute (issue 29's
    oracle). The points' own arrays are dropped (Colors: the display's colour map is applied
    to the re-evaluated scalar); their field data (TotalMass, PieceMass, SourceBounds) are
    kept. Pre-classified point data only (the default). (Not a Programmable Filter: creating
    one in pvpython 5.11 empties the information properties of the representations shown.)"""
    return simple.ResampleWithDataset(
        SourceDataArrays=simple.OutputPort(sampler, 1), DestinationMesh=simple.OutputPort(sampler, 0),
        PassPointArrays=0, PassFieldArrays=1)


def expected_picture(sampler, display, view, make_accumulator=None, occluder=None,
                     behind=None, details=None, grid=True, reevaluate=False):
    """(lit, rgb): the pixels the picture covers (h x w booleans) and the expected colours
    of the view there (h x w x 3 integers), for the display's model, colouring and the
    view's camera: the premultiplied picture over `behind` (what the view shows without the
    points, h x w x 3; default black). make_accumulator: the ParticleImageAccumulator
    constructor where LoadPlugin put it (paraview.simple's in the GUI). occluder: h x w
    depths of the opaque geometry in front (occluder_image). details: a dict that receives
    the image's arrays (Opacity, Estimate, Count where there) and its field data.
    grid=False: z_max from the points, as a client that renders without the grid does.
    reevaluate: the points' attributes re-evaluated at their positions (reevaluated)."""
    import metropolis_sampling
    array = display.ColorArrayName[1] if display.ColorArrayName else ''
    source = reevaluated(sampler) if reevaluate else sampler
    points = sm.Fetch(source) if array and array != 'Colors' else None
    producer = None
    if points is not None and points.GetPointData().GetArray(array) is not None:
        # The colour map applied here, on a producer of the client (pvpython and the GUI
        # built in, pvbatch's root).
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
        points_input = simple.OutputPort(source, 0)
    make_accumulator = make_accumulator or simple.ParticleImageAccumulator
    if grid:
        reference = make_accumulator(Input=points_input, Source=simple.OutputPort(sampler, 1))
    else:
        reference = make_accumulator(Input=points_input, UseSamplerDensityField=0)
    reference.RenderingModel = display.ImageRenderingModel
    reference.AttenuationA = display.ImageAttenuationA
    reference.UseColors = 1 if producer is not None or array == 'Colors' else 0
    metropolis_sampling.image_from_camera(reference, view)
    reference.ComputeOpacity = 1
    reference.Shade = display.ImageShade
    reference.Ambient = display.Ambient
    reference.Diffuse = display.Diffuse
    reference.Specular = display.Specular
    reference.SpecularPower = display.SpecularPower
    reference.OpacityUnitDistance = display.ImageOpacityUnitDistance
    occluding = None
    if occluder is not None:
        occluding = occluder_source(occluder)
        reference.Occluder = occluding
    reference.UpdatePipeline()
    image = sm.Fetch(reference)
    maximum = reference.MaximumIntensity
    simple.Delete(reference)
    if occluding is not None:
        simple.Delete(occluding)
    if producer is not None:
        simple.Delete(producer)
    if source is not sampler:
        simple.Delete(source)
    simple.SetActiveSource(sampler)
    w, h = image.GetDimensions()[:2]
    estimate = vtk_to_numpy(image.GetPointData().GetArray('Estimate')).reshape(h, w)
    opacity = vtk_to_numpy(image.GetPointData().GetArray('Opacity')).reshape(h, w)
    rgb = image.GetPointData().GetArray('RGB')
    if rgb is not None:
        colour = vtk_to_numpy(rgb).reshape(h, w, 3).astype(float)
    else:
        intensity = vtk_to_numpy(image.GetPointData().GetArray('Intensity')).reshape(h, w)
        grey = np.clip(intensity * 255.0 / maximum, 0, 255)
        colour = np.repeat(grey[:, :, None], 3, axis=2)
    lit = (estimate > 0) & (opacity > 0)
    alpha = np.where(lit, opacity, 0.0)
    premultiplied = np.floor(colour * alpha[:, :, None] + 0.5)
    if image.GetFieldData().GetAbstractArray('RenderingModel').GetValue(0) == 'EmissionAbsorption':
        # The ray caster's picture is premultiplied already: C as bytes.
        emitted = vtk_to_numpy(image.GetPointData().GetArray('ColorEstimate')).reshape(h, w, 3)
        premultiplied = np.where(lit[:, :, None], np.floor(np.clip(emitted, 0, 1) * 255.0 + 0.5), 0)
    alpha_byte = np.floor(255.0 * alpha + 0.5)
    if details is not None:
        for a in range(image.GetPointData().GetNumberOfArrays()):
            name = image.GetPointData().GetArrayName(a)
            details[name] = vtk_to_numpy(image.GetPointData().GetArray(a)).reshape(h, w, -1).squeeze()
        fd = image.GetFieldData()
        for a in range(fd.GetNumberOfArrays()):
            array = fd.GetArray(a)
            if array is not None:
                details[fd.GetArrayName(a)] = array.GetTuple(0)[0]
            elif fd.GetAbstractArray(a) is not None:
                details[fd.GetArrayName(a)] = fd.GetAbstractArray(a).GetVariantValue(0).ToString()
    if behind is None:
        return lit, np.where(lit[:, :, None], premultiplied, 0).astype(int)
    over = premultiplied + behind * (1.0 - alpha_byte[:, :, None] / 255.0)
    return lit, np.floor(np.clip(over, 0, 255) + 0.5).astype(int)
