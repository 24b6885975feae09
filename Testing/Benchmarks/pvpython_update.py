"""The sampler's update in pvpython, then after an edit of the transfer function (issue 28):
the tornado's VelocityMagnitude (float, in memory) through the funnel, 10M points, no view.
With `skip` the input's own data information is not gathered first (it takes 40 s at
1024^3), to tell its effect on the update from the sampler's own.

    pvpython Testing/Benchmarks/pvpython_update.py <MetropolisSampling.so> [dimension 1024] [skip]
"""
import sys
import time

from paraview.simple import *  # noqa: F401,F403

plugin = sys.argv[1]
dimension = int(sys.argv[2]) if len(sys.argv) > 2 else 1024
skip_information = len(sys.argv) > 3 and sys.argv[3] == 'skip'
ns = globals()
LoadPlugin(plugin, remote=False, ns=ns)
tornado = ns['TornadoSource'](Dimensions=[dimension] * 3, GenerateVelocity=0)
tornado.UpdatePipeline()
if not skip_information:
    start = time.time()
    tornado.GetDataInformation().GetNumberOfPoints()
    print('%d^3 tornado: data information %.1f s' % (dimension, time.time() - start))
opacity = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
sampler = ns['MetropolisPointSampler'](Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                       TransferFunction=opacity, FollowColorMapOpacity=0,
                                       NumberOfPoints=10000000)
start = time.time()
sampler.UpdatePipeline()
print('first update %.2f s' % (time.time() - start))
opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.201, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
start = time.time()
sampler.UpdatePipeline()
print('after a transfer-function edit %.2f s' % (time.time() - start))
