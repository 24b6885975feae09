"""Seconds per frame of the Metropolis Image on one rank and on several (pvbatch), with an
opaque slice through the volume.

The brain MRI (../shared/data, T1), the default sampler (1M points), a Slice through the
middle of the brain shown beside the points as Metropolis Image in a --size view; the
camera turns 4 degrees a frame on an oblique orbit. Interactive renders (the view's
InteractiveRender: InteractivePoints of the points, z_max from the points) and still
renders (all points, z_max from the grid), median seconds per frame, for each model. Run
it with pvpython (built-in) and with `mpirun -np N pvbatch` (the ranks reduce the depth
buffer and the pixels' sums every frame): the difference is what the distributed picture
costs. The bytes a pixel reduces per frame are printed beside (one float of depth, then the
model's sums: see the table in PERFORMANCE.md).

    xvfb-run -a -s "-screen 0 1600x1200x24" pvpython Testing/Benchmarks/picture_ranks.py --plugin $P
    xvfb-run -a -s "-screen 0 1600x1200x24" mpirun --allow-run-as-root -np 2 pvbatch \\
        Testing/Benchmarks/picture_ranks.py --plugin $P
"""
import argparse
import os
import time

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--volume', default=os.path.join(HERE, '..', '..', '..', 'shared', 'data',
                                                     'mni_icbm152_t1_2009a.vti'))
parser.add_argument('--size', type=int, nargs=2, default=[1024, 768])
parser.add_argument('--frames', type=int, default=9)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
ranks = sm.ActiveConnection.GetNumberOfDataPartitions()

reader = XMLImageDataReader(FileName=[os.path.abspath(args.volume)])
reader.UpdatePipeline()
sampler = MetropolisPointSampler(Input=reader, Scalars=['POINTS', 'T1'])
view = CreateRenderView()
view.ViewSize = args.size
view.OrientationAxesVisibility = 0
start = time.time()
display = Show(sampler, view)
ColorBy(display, ('POINTS', 'T1'))
slice_ = Slice(Input=reader)
slice_.SliceType.Normal = [0, 0, 1]
Show(slice_, view)
ResetCamera(view)
camera = view.GetActiveCamera()
camera.Elevation(25)
camera.OrthogonalizeViewUp()
Render(view)
print('ranks %d, first picture (sampling included) %.2f s' % (ranks, time.time() - start))

BYTES = {'XRay': 4 + 8, 'Illuminant': 4 + 8 + 8 + 24, 'AttenuatedIlluminant': 4 + 5 * 8 + 24}
print('| ranks | model | render | s / frame | frames / s | bytes a pixel reduced |')
print('| --- | --- | --- | --- | --- | --- |')
for model in ('XRay', 'Illuminant', 'AttenuatedIlluminant'):
    display.ImageRenderingModel = model
    Render(view)
    for kind in ('interactive', 'still'):
        times = []
        for _ in range(args.frames):
            camera.Azimuth(4)
            t = time.time()
            if kind == 'interactive':
                view.InteractiveRender()
            else:
                view.StillRender()
            times.append(time.time() - t)
        median = float(np.median(times))
        print('| %d | %s | %s | %.3f | %.1f | %s |' % (
            ranks, model, kind, median, 1.0 / median, BYTES[model] if ranks > 1 else '-'),
            flush=True)
Delete(view)
