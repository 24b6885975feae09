"""The Metropolis Image representation in a render view (pvpython, built-in server).

The sampler's points show by default as 'Metropolis Image'. Its picture is compared pixel
by pixel with the numbers behind it: a Particle Image Accumulator set from the same camera
(metropolis_sampling.image_from_camera: direction, up, the window the view shows, the
view's size) gives Intensity and Estimate; every pixel with Estimate > 0 must be drawn
grey floor(Intensity x 255 / I_max + 1/2), every other pixel the background. Then the camera
turns (oblique, and in perspective), the picture changes and matches the accumulator's
image for the new camera, while neither the sampler nor its source executes again; the
same camera renders again without a new accumulation; an interactive render uses
InteractivePoints points; each rendering model matches its accumulator.
    pvpython test_image_representation.py <plugin.so>
"""
import os
import sys
import tempfile

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOImage import vtkPNGReader

LoadPlugin(sys.argv[1], remote=False, ns=globals())
import metropolis_sampling  # noqa: E402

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


def info(name):
    rep.UpdatePropertyInformation()
    return rep.GetProperty(name).GetElement(0)


reference = ParticleImageAccumulator(Input=OutputPort(sampler, 0), Source=OutputPort(sampler, 1))
folder = tempfile.mkdtemp(prefix='metropolis-rep-')


def screenshot(name):
    path = os.path.join(folder, name + '.png')
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars())
    dims = image.GetDimensions()
    return pixels.reshape(dims[1], dims[0], -1)[:, :, :3].astype(int)


def compare(name, model):
    """The screenshot against the accumulator's image for the view's camera."""
    Render(view)
    shot = screenshot(name)
    reference.RenderingModel = model
    reference.AttenuationA = display.ImageAttenuationA
    metropolis_sampling.image_from_camera(reference, view)
    reference.UpdatePipeline()
    image = sm.Fetch(reference)
    w, h = image.GetDimensions()[:2]
    check((w, h) == (W, H), '%s: the accumulator image is the view size %dx%d' % (name, w, h))
    intensity = vtk_to_numpy(image.GetPointData().GetArray('Intensity')).reshape(h, w)
    estimate = vtk_to_numpy(image.GetPointData().GetArray('Estimate')).reshape(h, w)
    grey = np.floor(np.clip(intensity * 255.0 / reference.MaximumIntensity, 0, 255) + 0.5).astype(int)
    lit = estimate > 0
    check(lit.sum() > 0.05 * W * H and (~lit).sum() > 0.05 * W * H,
          '%s: %d of %d pixels hold points' % (name, lit.sum(), W * H))
    same_grey = (shot[:, :, 0] == shot[:, :, 1]) & (shot[:, :, 1] == shot[:, :, 2])
    drawn = shot[:, :, 0]
    bad_lit = int((lit & ~(same_grey & (drawn == grey))).sum())
    bad_empty = int((~lit & (shot.sum(axis=2) != 0)).sum())
    if bad_lit:
        wrong = lit & ~(same_grey & (drawn == grey))
        d = (drawn - grey)[wrong]
        print('   differences: min %d max %d, grey range of wrong %d-%d, same_grey %d' % (
            d.min(), d.max(), grey[wrong].min(), grey[wrong].max(), int((~same_grey)[wrong].sum())))
    check(bad_lit == 0, '%s: every lit pixel is drawn as its Intensity (%d differ)' % (name, bad_lit))
    check(bad_empty == 0, '%s: every empty pixel shows the background (%d differ)' % (name, bad_empty))
    return shot


view.CameraParallelProjection = 1
view.CameraPosition = [23.5, 23.5, 150.0]
view.CameraFocalPoint = [23.5, 23.5, 23.5]
view.CameraViewUp = [0, 1, 0]
ResetCamera(view)
first = compare('down-z', 'AttenuatedIlluminant')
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
for model in ('XRay', 'Illuminant'):
    display.ImageRenderingModel = model
    compare(model, model)
check(executions == runs, 'neither the sampler nor the tornado ran again: %s, then %s'
      % (runs, executions))

# While interacting, InteractivePoints of the points; all of them when it stops.
display.InteractivePoints = 50000
camera.Azimuth(10)
view.InteractiveRender()
check(info('LastPointsUsed') == 50000, 'an interactive render uses InteractivePoints: %d'
      % info('LastPointsUsed'))
Render(view)
check(info('LastPointsUsed') == N, 'the still render after it uses all points: %d'
      % info('LastPointsUsed'))
print('failed: ' + '; '.join(failures) if failures else 'passed')
if failures:
    # (only on failure: sys.exit after rendering under Xvfb crashes pvpython 5.11's
    # teardown, vtkPVRenderView's destructor, whatever the script did)
    sys.exit(1)
