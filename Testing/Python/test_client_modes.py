"""The Metropolis Image representation from a pvpython client connected to a pvserver
(1 or more ranks), in both rendering modes: the client renders (RemoteRenderThreshold
high: the points are delivered to the client) and the server renders (threshold 0: the
ranks render and IceT composites them). In each mode a Sphere is shown first (the harness
works), then the sampler's points as 'Metropolis Image' (X-ray model); each screenshot is
saved and the picture is compared with the accumulator's image for the view's camera
(picture_reference.expected_picture, formed on the server over all ranks).
    pvpython test_client_modes.py <plugin.so> <port> <client|remote> <output folder>
Exits non-zero on any failed check (an aborted client exits with SIGABRT)."""
import os
import sys

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

plugin, port, mode, folder = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
assert mode in ('client', 'remote'), mode
os.makedirs(folder, exist_ok=True)
Connect('localhost', port)
LoadPlugin(plugin, remote=True, ns=globals())
LoadPlugin(plugin, remote=False, ns=globals())
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from picture_reference import expected_picture, screenshot  # noqa: E402

RANKS = sm.ActiveConnection.GetNumberOfDataPartitions()
failures = []


def check(condition, text):
    print(('ok   ' if condition else 'FAIL ') + '[%d rank(s), %s] %s' % (RANKS, mode, text),
          flush=True)
    if not condition:
        failures.append(text)


W, H = 200, 160
view = CreateRenderView()
view.ViewSize = [W, H]
view.Background = [0.0, 0.0, 0.0]
view.UseColorPaletteForBackground = 0
view.OrientationAxesVisibility = 0
view.RemoteRenderThreshold = 1e9 if mode == 'client' else 0.0
if os.environ.get('CS_LOSSLESS'):
    view.CompressorConfig = os.environ['CS_LOSSLESS']
# The picture is exact, pixel for pixel: no FXAA smoothing (pvpython's default is on).
view.UseFXAA = 0
print('UseFXAA', view.UseFXAA, 'CompressorConfig', view.CompressorConfig, flush=True)


def shot(name):
    return screenshot(view, os.path.join(folder, '%s-%s-%d.png' % (name, mode, RANKS)), [W, H])


# The harness itself: a white Sphere must cover a good part of the view.
sphere = Sphere(ThetaResolution=32, PhiResolution=32)
sphere_display = Show(sphere, view)
sphere_display.AmbientColor = sphere_display.DiffuseColor = [1.0, 1.0, 1.0]
ResetCamera(view)
Render(view)
sphere_lit = (shot('sphere').max(axis=2) > 0).mean()
check(sphere_lit > 0.1, 'the Sphere is drawn (%.3f of the pixels)' % sphere_lit)
Hide(sphere, view)

tornado = TornadoSource(Dimensions=[32, 32, 32])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 NumberOfPoints=100000, Seed=3)
display = Show(sampler, view)
check(display.Representation == 'Metropolis Image',
      'the points show as Metropolis Image: %s' % display.Representation)
ColorBy(display, None)
display.ImageRenderingModel = 'XRay'
ResetCamera(view)
Render(view)
picture = shot('xray')
lit, expected = expected_picture(sampler, display, view, ParticleImageAccumulator)
drawn = picture.max(axis=2) > 0
visible = expected.max(axis=2) > 0  # lit pixels whose grey rounds above black
check(lit.sum() > 0.05 * lit.size, 'the reference image has points (%d pixels)' % lit.sum())
check(drawn.sum() > 0, 'the picture is drawn (%d of %d pixels lit)' % (drawn.sum(), lit.sum()))
same = (drawn == visible).mean()
check(same > 0.99, 'the drawn pixels are the image\'s visible pixels (%.4f agree)' % same)
both = lit & drawn
if both.any():
    error = np.abs(picture[both] - expected[both]).max(axis=1)
    check(error.max() <= 1, 'the grey levels are the image\'s (largest difference %d, '
          '%d pixels differ by more than 1)' % (error.max(), (error > 1).sum()))

Delete(sampler)
Delete(tornado)
Delete(sphere)
print('%d failure(s)' % len(failures), flush=True)
# The session (its views, their render windows) ends here, while X and GL are still there:
# pvpython 5.11 crashes in sys.exit otherwise (the views are destroyed by exit()'s static
# destructors, after libGL's: vtkOpenGLFXAAFilter / vtkTextureObject release in a dead
# context; see test_two_views.py).
Disconnect()
sys.exit(1 if failures else 0)
