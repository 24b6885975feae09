"""The sampler's set-up in a ParaView process (issue 28's memory target, measured in pvpython
rather than a C++ process): the tornado's VelocityMagnitude (float, in memory, its data
information gathered first), a sampler with the funnel asked for 1,000 points (the set-up
is nearly all of it), updated with both outputs' data information; the process's peak
resident memory during that (VmHWM after /proc/self/clear_refs) beyond the resident memory
before it, per vertex.

    pvpython Testing/Benchmarks/pvpython_memory.py <MetropolisSampling.so> [dimension 512]
"""
import sys
import time

from paraview.simple import *  # noqa: F401,F403


def status(key):
    for line in open('/proc/self/status'):
        if line.startswith(key + ':'):
            return float(line.split()[1]) * 1024
    return 0.0


plugin = sys.argv[1]
dimension = int(sys.argv[2]) if len(sys.argv) > 2 else 512
ns = globals()
LoadPlugin(plugin, remote=False, ns=ns)
tornado = ns['TornadoSource'](Dimensions=[dimension] * 3, GenerateVelocity=0)
tornado.UpdatePipeline()
tornado.GetDataInformation().GetNumberOfPoints()
opacity = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
sampler = ns['MetropolisPointSampler'](Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                       TransferFunction=opacity, FollowColorMapOpacity=0,
                                       NumberOfPoints=1000)
before = status('VmRSS')
with open('/proc/self/clear_refs', 'w') as f:
    f.write('5')
start = time.time()
sampler.UpdatePipeline()
sampler.GetDataInformation(0).GetNumberOfPoints()
sampler.GetDataInformation(1).GetNumberOfPoints()
seconds = time.time() - start
peak = status('VmHWM')
vertices = dimension ** 3
print('%d^3: set-up and data information %.2f s; peak beyond the resident input %.0f MB = %.2f '
      'bytes a vertex (the input array: %.0f MB)'
      % (dimension, seconds, (peak - before) / 1e6, (peak - before) / vertices, 4.0 * vertices / 1e6))
