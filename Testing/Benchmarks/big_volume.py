"""A volume larger than 1024^3 in pvpython (issue 28): the tornado's VelocityMagnitude (float,
in memory) of dimension^3 vertices through the funnel, the sampler at its defaults asked for
10M points (no view), then an X-ray image of 256^2; the update's and the image's seconds,
port 1's Density range and the process's peak resident memory (the input included).

    pvpython Testing/Benchmarks/big_volume.py <MetropolisSampling.so> [dimension 1300]
"""
import sys
import time

from paraview.simple import *  # noqa: F401,F403

plugin = sys.argv[1]
dimension = int(sys.argv[2]) if len(sys.argv) > 2 else 1300
ns = globals()
LoadPlugin(plugin, remote=False, ns=ns)
tornado = ns['TornadoSource'](Dimensions=[dimension] * 3, GenerateVelocity=0)
tornado.UpdatePipeline()
funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
sampler = ns['MetropolisPointSampler'](Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                       TransferFunction=funnel, FollowColorMapOpacity=0,
                                       NumberOfPoints=10000000)
start = time.time()
sampler.UpdatePipeline()
print('%d^3 (%d vertices): update %.2f s, %d points' % (
    dimension, dimension ** 3, time.time() - start, sampler.GetDataInformation().GetNumberOfPoints()))
density = sampler.GetDataInformation(1).GetPointDataInformation().GetArrayInformation('Density')
print("port 1's Density range", density.GetComponentRange(0))
image = ns['ParticleImageAccumulator'](Input=sampler, Resolution=[256, 256])
start = time.time()
image.UpdatePipeline()
print('X-ray image %.2f s' % (time.time() - start))
for line in open('/proc/self/status'):
    if line.startswith('VmHWM'):
        print('peak resident memory ' + line.split(':')[1].strip())
