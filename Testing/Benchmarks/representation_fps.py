"""Frames per second of the Metropolis Image representation while the camera rotates.

The default scene (the 256^3 tornado, the funnel's transfer function, 10M points) shown
as Metropolis Image in a render view of --size pixels; the camera turns by 4 degrees a
frame about the view-up (an oblique orbit: 20 degrees of elevation), --frames frames:
- interactive renders (view.InteractiveRender(), what a drag does): InteractivePoints of
  the points, z_max from the pixels' points;
- still renders (Render(), what follows when the mouse stops): all points, z_max from the
  grid.
Each rendering model and InteractivePoints value in turn; seconds per frame as the median
over the frames, frames per second as its inverse; the sampling (once) is timed apart and
checked not to run again.

    xvfb-run -a -s "-screen 0 1600x1200x24" pvpython Testing/Benchmarks/representation_fps.py \
        --plugin build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MetropolisSampling/MetropolisSampling.so
"""
import argparse
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkCommonCore import vtkCommand

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--dimension', type=int, default=256)
parser.add_argument('--points', type=int, default=10000000)
parser.add_argument('--size', type=int, nargs=2, default=[1024, 768])
parser.add_argument('--frames', type=int, default=15)
parser.add_argument('--interactive-points', type=int, nargs='+', default=[250000, 1000000])
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

view = CreateRenderView()
view.ViewSize = args.size
view.OrientationAxesVisibility = 0
tornado = TornadoSource(Dimensions=[args.dimension] * 3)
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 NumberOfPoints=args.points)
sampler.TransferFunction = CreatePiecewiseFunction(
    Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
runs = [0]
sampler.GetClientSideObject().AddObserver(vtkCommand.StartEvent,
                                          lambda *a: runs.__setitem__(0, runs[0] + 1))
t = time.perf_counter()
sampler.UpdatePipeline()
sampling = time.perf_counter() - t
display = Show(sampler, view)
assert display.Representation == 'Metropolis Image', display.Representation
Hide(OutputPort(sampler, 1), view)
camera = GetActiveCamera()
ResetCamera(view)
camera.Elevation(20)
camera.OrthogonalizeViewUp()
t = time.perf_counter()
Render(view)
first = time.perf_counter() - t
print('%d^3 tornado, %d points (sampling %.2f s, first render %.2f s), view %dx%d, %d frames'
      % (args.dimension, args.points, sampling, first, args.size[0], args.size[1], args.frames))
print('model                | render      | points    | s/frame (median) | frames/s')
rows = []
for model in ('XRay', 'Illuminant', 'AttenuatedIlluminant'):
    display.ImageRenderingModel = model
    Render(view)
    for mode, counts in (('interactive', args.interactive_points), ('still', [0])):
        for k in counts:
            display.InteractivePoints = k
            times = []
            for _ in range(args.frames):
                camera.Azimuth(4.0)
                t = time.perf_counter()
                if mode == 'interactive':
                    view.InteractiveRender()
                else:
                    Render(view)
                times.append(time.perf_counter() - t)
            median = float(np.median(times))
            used = k if mode == 'interactive' else args.points
            print('%-20s | %-11s | %9d | %16.3f | %8.1f' % (model, mode, used, median, 1 / median),
                  flush=True)
assert runs[0] == 1, 'the sampler ran %d times' % runs[0]
print('the sampler ran once')
