"""Python trace and state files with both filters (pvpython).

A session builds tornado -> sampler (opacity function of the array) -> accumulator under
Python trace; the trace text is replayed in a reset session and must give the identical
image. The session is then saved as a .pvsm state, the session reset, the state loaded:
the same image again.
"""
import os
import sys
import tempfile

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

LoadPlugin(sys.argv[1], remote=False, ns=globals())
folder = tempfile.mkdtemp()


def image_values(proxy):
    image = sm.Fetch(proxy)
    array = image.GetPointData().GetArray('Estimate')
    return image.GetExtent(), [array.GetValue(i) for i in range(array.GetNumberOfTuples())]


def build():
    tornado = TornadoSource(registrationName='Tornado', Dimensions=[40, 40, 40])
    opacity = GetOpacityTransferFunction('VelocityMagnitude')
    opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
    sampler = MetropolisPointSampler(registrationName='Sampler', Input=tornado,
                                     Scalars=['POINTS', 'VelocityMagnitude'],
                                     TransferFunction=opacity, NumberOfPoints=30000, Seed=11)
    # pvpython traces the properties given at creation (the GUI traces Apply).
    accumulator = ParticleImageAccumulator(registrationName='Image',
                                           Input=OutputPort(sampler, 0),
                                           Source=OutputPort(sampler, 1),
                                           RenderingModel='Illuminant',  # not the default
                                           AttenuationA=80.0, ViewDirection=[0.0, 1.0, 0.0],
                                           ViewUp=[0.0, 0.0, 1.0])
    accumulator.UpdatePipeline()
    return accumulator


# As the GUI's Start Trace with "fully trace supplemental proxies" (the colour maps): the
# opacity function's points are part of the trace.
tracer = sm.vtkSMTrace.StartTrace()
tracer.SetFullyTraceSupplementalProxies(True)
original = image_values(build())
trace = sm.vtkSMTrace.StopTrace()
assert 'ParticleImageAccumulator(' in trace and 'MetropolisPointSampler(' in trace, trace
assert "RenderingModel = 'Illuminant'" in trace, trace
assert 'Points = [0.0, 0.0, 0.5, 0.0, 0.2' in trace, trace
with open(os.path.join(folder, 'trace.py'), 'w') as f:
    f.write(trace)

ResetSession()
namespace = {}
exec(compile(trace, 'trace.py', 'exec'), namespace)
replayed = FindSource('Image')
assert replayed is not None, 'the trace recreates the accumulator'
assert image_values(replayed) == original, 'the replayed trace gives the same image'

state = os.path.join(folder, 'session.pvsm')
SaveState(state)
ResetSession()
assert FindSource('Image') is None
LoadState(state)
loaded = FindSource('Image')
assert loaded is not None, 'the state recreates the accumulator'
assert loaded.RenderingModel == 'Illuminant' and loaded.AttenuationA == 80.0
assert image_values(loaded) == original, 'the loaded state gives the same image'
print('trace and state test passed')
