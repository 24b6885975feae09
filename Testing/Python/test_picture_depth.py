"""The Metropolis Image composited with opaque geometry by depth (pvpython, built-in).

An opaque slab lies in the cloud over its left half (its top face at z = 40, inside the
tornado's 0..47), and a plane lies behind the whole cloud (z = -10); the camera looks down
-z, with a parallel and then a perspective projection. For every rendering model the
screenshot is compared with the picture the maths gives: a Particle Image Accumulator on
the same points whose Occluder is the slab's depth (40) where the slab covers the pixel's
centre and the plane's (-10) elsewhere, computed here from the camera's window (not read
from the view), blended with its Opacity over a screenshot of the same view without the
points. Every pixel (bar a one-pixel band along the slab's edges) must agree within one
grey level (8-bit blending). The same script runs in every session: built-in (pvpython),
pvbatch under mpirun (the ranks hold different points: the reference accumulator adds
them up as the picture must), and a pvpython client of a pvserver of 1 or more ranks with
the client or the server rendering (--connect PORT --render client|remote; a client that
renders has the points, not the grid: the attenuated model's z_max is then the points'). The test must be able to fail: the picture without the
occluder differs from the screenshot on more than a tenth of the slab's pixels with
points (X-ray, whose dense core stays saturated) and most of them (illuminant models).
    pvpython test_picture_depth.py <plugin.so> [--connect PORT --render client|remote]
        [--models XRay,Illuminant,AttenuatedIlluminant,EmissionAbsorption] [--projections parallel,perspective]
"""
import argparse
import os
import sys
import tempfile

import numpy as np
from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser()
parser.add_argument('plugin')
parser.add_argument('--connect', type=int, default=0)
parser.add_argument('--render', choices=('client', 'remote'), default='client')
parser.add_argument('--models', default='XRay,Illuminant,AttenuatedIlluminant,EmissionAbsorption')
parser.add_argument('--projections', default='parallel,perspective')
args = parser.parse_args()
if args.connect:
    Connect('localhost', args.connect)
    LoadPlugin(args.plugin, remote=True, ns=globals())
LoadPlugin(args.plugin, remote=False, ns=globals())
import metropolis_sampling  # noqa: E402
from paraview import servermanager as sm  # noqa: E402
RANKS = sm.ActiveConnection.GetNumberOfDataPartitions()
GRID = not (args.connect and args.render == 'client')
SESSION = ('client of %d rank(s), %s rendering' % (RANKS, args.render) if args.connect
           else '%d rank(s)' % RANKS)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from picture_reference import expected_picture, screenshot as read_screenshot  # noqa: E402

failures = []


def check(condition, text):
    print(('ok   ' if condition else 'FAIL ') + '[%s] ' % SESSION + text, flush=True)
    if not condition:
        failures.append(text)


W, H = 240, 180
SLAB_TOP, PLANE_Z = 40.0, -10.0
SLAB_X, SLAB_Y = (-10.0, 21.3), (-10.0, 57.0)
view = CreateRenderView()
view.ViewSize = [W, H]
view.Background = [0.0, 0.0, 0.0]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.UseFXAA = 0  # the picture is compared pixel for pixel: no smoothing
if args.connect:
    view.RemoteRenderThreshold = 1e9 if args.render == 'client' else 0.0
tornado = TornadoSource(Dimensions=[48, 48, 48])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 NumberOfPoints=300000, Seed=5)
sampler.TransferFunction = CreatePiecewiseFunction(
    Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
display = Show(sampler, view)
ColorBy(display, None)
slab = Box(XLength=SLAB_X[1] - SLAB_X[0], YLength=SLAB_Y[1] - SLAB_Y[0], ZLength=2.0,
           Center=[0.5 * sum(SLAB_X), 0.5 * sum(SLAB_Y), SLAB_TOP - 1.0])
plane = Plane(Origin=[-300, -300, PLANE_Z], Point1=[350, -300, PLANE_Z], Point2=[-300, 350, PLANE_Z])
for source, colour in ((slab, [0.9, 0.5, 0.2]), (plane, [0.2, 0.4, 0.8])):
    shown = Show(source, view)
    shown.ColorArrayName = ['POINTS', '']
    shown.AmbientColor = shown.DiffuseColor = colour
    shown.Ambient, shown.Diffuse = 1.0, 0.0  # flat colours: the same on every pixel
folder = tempfile.mkdtemp(prefix='metropolis-depth-')


def pixel_centres(details, perspective):
    """World (x, y) where each pixel's centre ray meets the slab's top face."""
    u0, v0, du = details['origin'][0], details['origin'][1], details['spacing'][0]
    u = u0 + du * np.arange(W)
    v = v0 + du * np.arange(H)
    U, V = np.meshgrid(u, v)
    if not perspective:
        return U, V
    eye = np.array(view.CameraPosition)
    focal_z = view.CameraFocalPoint[2]
    t = (SLAB_TOP - eye[2]) / (focal_z - eye[2])
    return eye[0] + t * (U - eye[0]), eye[1] + t * (V - eye[1])


def run(model, perspective):
    name = '%s %s' % (model, 'perspective' if perspective else 'parallel')
    display.ImageRenderingModel = model
    view.CameraParallelProjection = 0 if perspective else 1
    view.CameraPosition = [23.5, 23.5, 150.0]
    view.CameraFocalPoint = [23.5, 23.5, 23.5]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = 30.0
    view.CameraViewAngle = 30.0
    Hide(sampler, view)
    behind = read_screenshot(view, os.path.join(folder, name + ' behind.png'), [W, H])
    Show(sampler, view)
    shot = read_screenshot(view, os.path.join(folder, name + '.png'), [W, H])
    display.SMProxy.UpdatePropertyInformation()
    zmax_from = display.SMProxy.GetProperty('LastZMaxSource').GetElement(0)
    if model == 'AttenuatedIlluminant' and not args.connect:  # (a client holds its own copy)
        check(zmax_from.startswith('Grid'),
              '%s: the still picture took z_max from %s' % (name, zmax_from))
    details = {}
    free_lit, free = expected_picture(sampler, display, view, ParticleImageAccumulator,
                                      behind=behind, details=details, grid=GRID)
    # The plane of the accumulator's image: its origin and spacing from a bare image.
    probe = ParticleImageAccumulator(Input=sampler)
    metropolis_sampling.image_from_camera(probe, view)
    probe.UpdatePipeline()
    image = sm.Fetch(probe)
    Delete(probe)
    SetActiveSource(sampler)
    details['origin'], details['spacing'] = image.GetOrigin(), image.GetSpacing()
    x, y = pixel_centres(details, perspective)
    inside = (x > SLAB_X[0]) & (x < SLAB_X[1]) & (y > SLAB_Y[0]) & (y < SLAB_Y[1])
    margin = details['spacing'][0] * (1.2 if perspective else 1.0)
    edge = np.abs(x - SLAB_X[1]) < 1.5 * margin
    occluder = np.where(inside, SLAB_TOP, PLANE_Z)
    lit, expected = expected_picture(sampler, display, view, ParticleImageAccumulator,
                                     occluder=occluder, behind=behind, details=details,
                                     grid=GRID)
    compared = ~edge
    difference = np.abs(shot - expected).max(axis=2)
    wrong = compared & (difference > 1)
    on_the_client = False
    if wrong.any() and args.connect and args.render == 'remote' and GRID and \
            model == 'AttenuatedIlluminant':
        # ParaView 5.11 now and then draws a frame on the client although the server
        # renders (RemoteRenderThreshold 0): the client forms the picture from the points
        # delivered to it, with their z_max, the picture right for that mode. Exactly that
        # picture is accepted then, and said.
        _, on_client = expected_picture(sampler, display, view, ParticleImageAccumulator,
                                        occluder=occluder, behind=behind, grid=False)
        if not (compared & (np.abs(shot - on_client).max(axis=2) > 1)).any():
            print('   this frame was drawn on the client: the picture is the client\'s '
                  '(z_max from the points), pixel for pixel', flush=True)
            expected = on_client
            on_the_client = True
            difference = np.abs(shot - expected).max(axis=2)
            wrong = compared & (difference > 1)
    # The harness itself: without the points the view shows the slab and the plane.
    colours = behind[compared & inside].mean(axis=0), behind[compared & ~inside].mean(axis=0)
    check(colours[0][0] > colours[0][2] + 50 and colours[1][2] > colours[1][0] + 50,
          '%s: without the points the slab (%s) and the plane (%s) are drawn'
          % (name, colours[0].round(), colours[1].round()))
    check(inside.sum() > 0.3 * W * H and (~inside).sum() > 0.3 * W * H,
          '%s: the slab covers %d of %d pixels' % (name, inside.sum(), W * H))
    check(details.get('OccludedPoints', 0) > 10000,
          '%s: %d points lie behind the slab' % (name, details.get('OccludedPoints', 0)))
    under = compared & inside & lit
    check(under.sum() > 1000, '%s: %d slab pixels show particles in front of it'
          % (name, under.sum()))
    if wrong.any():
        rows, columns = np.nonzero(wrong)
        print('   worst difference %d at %d pixels (rows %d-%d, columns %d-%d); the reference\'s '
              'z_max from %s, %s points outside, %s occluded' % (
                  difference[wrong].max(), wrong.sum(), rows.min(), rows.max(), columns.min(),
                  columns.max(), details.get('ZMaxSource'), details.get('OutsidePoints'),
                  details.get('OccludedPoints')), flush=True)
    check(not wrong.any(), '%s: every pixel is the occluded picture over the geometry '
          '(%d of %d differ by more than 1)' % (name, wrong.sum(), compared.sum()))
    # The same picture from the points' positions alone, their attributes re-evaluated by
    # VTK's interpolation of the density field (issue 29's oracle): a wrong Density or
    # colour on the points fails here. Within two levels: one of the blending, one of the
    # attributes at float positions (a relative 1e-6 or so of the field).
    _, from_positions = expected_picture(sampler, display, view, ParticleImageAccumulator,
                                         occluder=occluder, behind=behind,
                                         grid=GRID and not on_the_client, reevaluate=True)
    worst = int(np.abs(shot - from_positions).max(axis=2)[compared].max())
    check(worst <= 2, '%s: drawn as the points re-evaluated at their positions give it '
          '(largest difference %d levels)' % (name, worst))
    # The power of the comparison: ignoring the slab would be seen.
    ignored = compared & inside & (np.abs(shot - free).max(axis=2) > 1)
    check(ignored.sum() > 0.1 * (compared & inside & free_lit).sum(),
          '%s: the picture ignoring the slab differs on %d of %d slab pixels with points'
          % (name, ignored.sum(), (compared & inside & free_lit).sum()))
    # The plane shows through where the cloud is thin (opacity < 1), not only where empty.
    thin = compared & ~inside & lit & (details['Opacity'] < 0.5)
    check(thin.sum() > 100 and (shot[thin][:, 2] > 0).all(),
          '%s: the plane shows through %d thin pixels' % (name, thin.sum()))


for projection in args.projections.split(','):
    for model in args.models.split(','):
        run(model, projection == 'perspective')
print('failed: ' + '; '.join(failures) if failures else 'passed')
if args.connect:
    # The session (its views and their render windows) ends while X and GL are still
    # there: pvpython 5.11 crashes in sys.exit otherwise (test_two_views.py).
    Disconnect()
    sys.exit(1 if failures else 0)
if failures:
    sys.exit(1)
