"""The Metropolis Image representation in a render view (pvpython, built-in server).

The sampler's points show by default as 'Metropolis Image'. Its picture is compared pixel
by pixel with the numbers behind it: a Particle Image Accumulator set from the same camera
(metropolis_sampling.image_from_camera: direction, up, the window the view shows, the
view's size) gives Intensity, Estimate and RGB; every pixel with Estimate > 0 must be drawn
as picture_reference.expected_picture says, every other pixel the background. Then the camera
turns (oblique, and in perspective), the picture changes and matches the accumulator's
image for the new camera, while neither the sampler nor its source executes again; the
same camera renders again without a new accumulation; an interactive render uses
InteractivePoints points; each rendering model matches its accumulator, in grey (Solid
Color) and coloured by Density through the display's colour map (picture_reference.py).
    pvpython test_image_representation.py <plugin.so>
"""
import os
import sys
import tempfile

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkCommonCore import vtkCommand

LoadPlugin(sys.argv[1], remote=False, ns=globals())
import metropolis_sampling  # noqa: E402, F401

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from picture_reference import expected_picture, screenshot as read_screenshot  # noqa: E402

failures = []


def check(condition, text):
    print(('ok   ' if condition else 'FAIL ') + text, flush=True)
    if not condition:
        failures.append(text)


W, H = 240, 180
N = 300000
view = CreateRenderView()
view.ViewSize = [W, H]
view.Background = [0.0, 0.0, 0.0]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
tornado = TornadoSource(Dimensions=[48, 48, 48])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 NumberOfPoints=N, Seed=3)
sampler.TransferFunction = CreatePiecewiseFunction(
    Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
executions = {'sampler': 0, 'tornado': 0}
for name, proxy in (('sampler', sampler), ('tornado', tornado)):
    proxy.GetClientSideObject().AddObserver(
        vtkCommand.StartEvent, lambda *a, name=name: executions.__setitem__(name, executions[name] + 1))
display = Show(sampler, view)
check(display.Representation == 'Metropolis Image',
      'the points show as Metropolis Image by default: %s' % display.Representation)
rep = display.SMProxy
ColorBy(display, None)  # Solid Color: the paper's grey picture


def info(name):
    rep.UpdatePropertyInformation()
    return rep.GetProperty(name).GetElement(0)


folder = tempfile.mkdtemp(prefix='metropolis-rep-')


def screenshot(name):
    return read_screenshot(view, os.path.join(folder, name + '.png'), [W, H])


def compare(name, model):
    """The screenshot against the accumulator's image for the view's camera."""
    display.ImageRenderingModel = model
    Render(view)
    shot = screenshot(name)
    lit, expected = expected_picture(sampler, display, view, ParticleImageAccumulator)
    h, w = lit.shape
    check((w, h) == (W, H), '%s: the accumulator image is the view size %dx%d' % (name, w, h))
    check(lit.sum() > 0.05 * W * H and (~lit).sum() > 0.05 * W * H,
          '%s: %d of %d pixels hold points' % (name, lit.sum(), W * H))
    wrong = lit & (shot != expected).any(axis=2)
    bad_empty = int((~lit & (shot.sum(axis=2) != 0)).sum())
    if wrong.any():
        d = (shot - expected)[wrong]
        print('   differences: min %d max %d' % (d.min(), d.max()))
    check(not wrong.any(), '%s: every lit pixel is drawn as the accumulator gives it (%d differ)'
          % (name, int(wrong.sum())))
    check(bad_empty == 0, '%s: every empty pixel shows the background (%d differ)' % (name, bad_empty))
    return shot


def compare_reevaluated(name, shot):
    """The screenshot against a reference whose points' attributes are re-evaluated at their
    positions by VTK's interpolation (picture_reference.reevaluated): a wrong Density or
    scalar on the points changes the picture. The points are floats, so the re-evaluated
    values differ from the sampler's by the field's change over a float rounding (about
    1e-7 of them): within one level of 255 on every pixel."""
    lit, expected = expected_picture(sampler, display, view, ParticleImageAccumulator,
                                     reevaluate=True)
    worst = int(np.abs(shot - expected)[lit].max()) if lit.any() else 0
    check(worst <= 1, '%s: drawn as the points re-evaluated at their positions give it (largest '
          'difference %d levels)' % (name, worst))


view.CameraParallelProjection = 1
view.CameraPosition = [23.5, 23.5, 150.0]
view.CameraFocalPoint = [23.5, 23.5, 23.5]
view.CameraViewUp = [0, 1, 0]
ResetCamera(view)
first = compare('down-z', 'AttenuatedIlluminant')
compare_reevaluated('down-z', first)
runs = dict(executions)
accumulations = info('NumberOfAccumulations')
check(info('LastPointsUsed') == N, 'a still render uses all %d points' % N)
Render(view)
check(info('NumberOfAccumulations') == accumulations,
      'the same camera renders again without a new accumulation')

# An oblique camera: the picture follows it; nothing upstream runs.
camera = GetActiveCamera()
camera.Azimuth(35)
camera.Elevation(25)
camera.OrthogonalizeViewUp()
oblique = compare('oblique', 'AttenuatedIlluminant')
check(np.abs(oblique - first).sum() > 0, 'the picture changes with the camera')
check(info('NumberOfAccumulations') > accumulations, 'the new camera accumulated again')
camera.Zoom(1.6)
compare('zoomed', 'AttenuatedIlluminant')
view.CameraParallelProjection = 0
compare('perspective', 'AttenuatedIlluminant')
view.CameraParallelProjection = 1
for model in ('XRay', 'Illuminant', 'EmissionAbsorption'):
    compare(model, model)
# Coloured by a point array: each particle takes the colour map's colour, the illuminant
# models draw the mean colour (the legend of that array describes them); X-ray stays grey.
ColorBy(display, ('POINTS', 'Density'))
for model in ('Illuminant', 'AttenuatedIlluminant', 'EmissionAbsorption', 'XRay'):
    shot = compare('coloured ' + model, model)
    compare_reevaluated('coloured ' + model, shot)
    if model != 'XRay':
        check((shot[:, :, 0] != shot[:, :, 2]).any(), 'coloured %s: the picture has colour' % model)
ColorBy(display, None)
check(executions == runs, 'neither the sampler nor the tornado ran again: %s, then %s'
      % (runs, executions))

# Shade: the points' Normals light the picture (the display's Lighting coefficients), as
# the accumulator with the same settings draws it.
sampler.GenerateNormals = 1
display.ImageShade = 1
display.Ambient = 0.2
display.Diffuse = 0.8
for model in ('EmissionAbsorption', 'Illuminant'):
    ColorBy(display, ('POINTS', 'Density') if model == 'Illuminant' else None)
    shot = compare('shaded ' + model, model)
display.ImageShade = 0
plain = compare('unshaded EmissionAbsorption', 'EmissionAbsorption')
ColorBy(display, None)
display.ImageShade = 1
shaded = compare('shaded EmissionAbsorption again', 'EmissionAbsorption')
check(np.abs(shaded - plain).sum() > 0, 'shading changes the picture')
display.ImageShade = 0
sampler.GenerateNormals = 0

# While interacting, InteractivePoints of the points; all of them when it stops.
display.InteractivePoints = 50000
camera.Azimuth(10)
view.InteractiveRender()
check(info('LastPointsUsed') == 50000, 'an interactive render uses InteractivePoints: %d'
      % info('LastPointsUsed'))
Render(view)
check(info('LastPointsUsed') == N, 'the still render after it uses all points: %d'
      % info('LastPointsUsed'))
# Views that refine (EmissionAbsorption, RefinementSteps K = 4): still renders of one view
# each add a quarter of the points; the picture drawn is the mean of the quarters' pictures
# so far, each formed here by an accumulator on that quarter alone; after K renders nothing
# is accumulated again; a new camera starts at step 1.
from vtkmodules.vtkCommonCore import vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPolyData  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402


def quarter(points, k, steps):
    n = points.GetNumberOfPoints()
    begin, end = n * k // steps, n * (k + 1) // steps
    part = vtkPolyData()
    coordinates = vtkPoints()
    coordinates.SetDataType(points.GetPoints().GetDataType())
    coordinates.SetNumberOfPoints(end - begin)
    coordinates.GetData().InsertTuples(0, end - begin, begin, points.GetPoints().GetData())
    part.SetPoints(coordinates)
    for a in range(points.GetPointData().GetNumberOfArrays()):
        array = points.GetPointData().GetArray(a)
        piece = array.NewInstance()
        piece.SetName(array.GetName())
        piece.SetNumberOfComponents(array.GetNumberOfComponents())
        piece.SetNumberOfTuples(end - begin)
        piece.InsertTuples(0, end - begin, begin, array)
        part.GetPointData().AddArray(piece)
    part.GetFieldData().ShallowCopy(points.GetFieldData())
    return part


steps = 4
display.ImageRenderingModel = 'EmissionAbsorption'
display.RefinementSteps = steps
camera.Azimuth(7)
cloud = sm.Fetch(sampler)
means = None
for k in range(steps):
    shot = screenshot('refine %d' % k)  # (a screenshot is a still render: one more step)
    check(info('RefinementStep') == k + 1, 'render %d holds %d steps: %d'
          % (k + 1, k + 1, info('RefinementStep')))
    check(info('LastPointsUsed') == N * (k + 1) // steps - N * k // steps,
          'step %d used a quarter of the points: %d' % (k + 1, info('LastPointsUsed')))
    producer = PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(quarter(cloud, k, steps))
    reference = ParticleImageAccumulator(Input=producer, RenderingModel='EmissionAbsorption',
                                         UseColors=0)
    metropolis_sampling.image_from_camera(reference, view)
    reference.UpdatePipeline()
    image = sm.Fetch(reference)
    h, w = image.GetDimensions()[1], image.GetDimensions()[0]
    colour = vtk_to_numpy(image.GetPointData().GetArray('ColorEstimate')).reshape(h, w, 3)
    alpha = vtk_to_numpy(image.GetPointData().GetArray('Opacity')).reshape(h, w)
    Delete(reference)
    Delete(producer)
    SetActiveSource(sampler)
    if means is None:
        means = [colour.copy(), alpha.copy()]
    else:
        means[0] += (colour - means[0]) / (k + 1)
        means[1] += (alpha - means[1]) / (k + 1)
    expected = np.floor(np.clip(means[0], 0, 1) * 255.0 + 0.5).astype(int)
    lit = means[1] > 0
    wrong = int((lit & (shot != expected).any(axis=2)).sum())
    check(wrong == 0, 'step %d: the picture is the mean of the quarters so far (%d pixels differ)'
          % (k + 1, wrong))
accumulations = info('NumberOfAccumulations')
Render(view)
check(info('NumberOfAccumulations') == accumulations and info('RefinementStep') == steps,
      'after the last step the same view renders without accumulating')
camera.Azimuth(5)
Render(view)
check(info('RefinementStep') == 1, 'a new camera starts again at step 1: %d' % info('RefinementStep'))
display.RefinementSteps = 1
print('failed: ' + '; '.join(failures) if failures else 'passed')
if failures:
    # (only on failure: sys.exit after rendering under Xvfb crashes pvpython 5.11's
    # teardown, vtkPVRenderView's destructor, whatever the script did)
    sys.exit(1)
