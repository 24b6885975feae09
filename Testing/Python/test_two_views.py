"""Two render views in one pvpython session: the sampler's points shown as 'Metropolis
Image' in both, a Box and a Plane shown and hidden in turn, a screenshot of each view after
each step; the script, and so pvpython, must end with exit status 0 (ParaView's views,
their render windows and everything drawn in them are destroyed at exit).
    pvpython test_two_views.py <plugin.so> [<output folder>] [--representation NAME]
        [--fxaa 0|1] [--no-plugin] [--exit clean|sys-exit]
--representation Points and --no-plugin (a Wavelet's points instead of the sampler) tell
ParaView's own behaviour from the plugin's. --exit: how the script ends. clean (default):
the views are deleted, then sys.exit(0). sys-exit: sys.exit(0) with the views alive, which
crashes pvpython 5.11 with or without the plugin (SIGSEGV: Py_Exit -> exit() -> the static
vtkProcessModule's destructor -> ~vtkPVRenderView -> vtkOpenGLFXAAFilter::FreeGLObjects ->
~vtkTextureObject -> MakeCurrent on a GLX context libGL has already torn down; with FXAA
off, the first GL resource released there fails the same way)."""
import argparse
import os
import sys
import tempfile

from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser()
parser.add_argument('plugin')
parser.add_argument('folder', nargs='?', default=None)
parser.add_argument('--representation', default='Metropolis Image')
parser.add_argument('--fxaa', type=int, default=None)
parser.add_argument('--no-plugin', action='store_true')
parser.add_argument('--import-module', action='store_true',
                    help='import metropolis_sampling (its exit hook deletes the views)')
parser.add_argument('--exit', choices=('clean', 'sys-exit'), default='clean')
args = parser.parse_args()
folder = args.folder or tempfile.mkdtemp(prefix='metropolis-two-views-')
os.makedirs(folder, exist_ok=True)
if not args.no_plugin:
    LoadPlugin(args.plugin, remote=False, ns=globals())
    if args.import_module:
        import metropolis_sampling  # noqa: F401

views = [CreateRenderView() for _ in range(2)]
for view in views:
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    if args.fxaa is not None:
        view.UseFXAA = args.fxaa
print('UseFXAA', [v.UseFXAA for v in views], flush=True)
if args.no_plugin:
    points = Wavelet()
else:
    tornado = TornadoSource(Dimensions=[24, 24, 24])
    tornado.UpdatePipeline()
    points = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                    NumberOfPoints=20000, Seed=1)
box = Box()
plane = Plane()
for view in views:
    display = Show(points, view)
    display.SetRepresentationType(args.representation if not args.no_plugin else 'Points')
    ResetCamera(view)
shots = 0
for step, (shown, hidden) in enumerate(((box, None), (plane, box), (None, plane))):
    for v, view in enumerate(views):
        if shown is not None:
            Show(shown, view)
        if hidden is not None:
            Hide(hidden, view)
        Render(view)
        SaveScreenshot(os.path.join(folder, 'step%d-view%d.png' % (step, v)), view,
                       ImageResolution=[160, 120])
        shots += 1
print('%d screenshots in %s' % (shots, folder), flush=True)
missing = [name for name in sorted(os.listdir(folder)) if os.path.getsize(os.path.join(folder, name)) == 0]
if shots != 6 or missing:
    print('FAIL screenshots missing or empty: %s' % missing, flush=True)
status = 0 if shots == 6 and not missing else 1
if args.exit == 'clean':
    # ParaView's views (and their GL resources) go while the X display and libGL are alive.
    for view in views:
        Delete(view)
    del views, view
sys.exit(status)
