"""Seconds to the first picture of a big volume (issue 28's first target): the tornado's
VelocityMagnitude (float, in memory, generated before the clock starts) through the funnel,
a fresh Metropolis Point Sampler at its defaults asked for N points (the set-up,
Automatic's pilots, the draws), then an X-ray Particle Image Accumulator of 512 x 512 on
them (the first picture); then the same after a new Seed (the set-up kept).

With a fourth argument `volume`, beside it in the same process (after the sampler's
figures): ParaView's own Volume representation of the same array with the same opacity
curve in a 512 x 512 render view, timed from Show to the end of the first Render (its
first frame; software OpenGL under Xvfb on a machine without a GPU), then a second Render
(the camera moved).

    pvpython Testing/Benchmarks/first_picture.py <MetropolisSampling.so> [dimension 1024]
        [points 10000000] [volume]
    xvfb-run -a pvpython ... 512 10000000 volume
"""
import sys
import time

from paraview.simple import *  # noqa: F401,F403

plugin = sys.argv[1]
dimension = int(sys.argv[2]) if len(sys.argv) > 2 else 1024
points = int(sys.argv[3]) if len(sys.argv) > 3 else 10000000
volume = len(sys.argv) > 4 and sys.argv[4] == 'volume'
ns = globals()
LoadPlugin(plugin, remote=False, ns=ns)
tornado = ns['TornadoSource'](Dimensions=[dimension] * 3, GenerateVelocity=0)
tornado.UpdatePipeline()
sampler = ns['MetropolisPointSampler'](Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                       NumberOfPoints=points)
sampler.TransferFunction = CreatePiecewiseFunction(
    Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
image = ns['ParticleImageAccumulator'](Input=sampler, Source=OutputPort(sampler, 1))
image.RenderingModel = 'XRay'
image.Resolution = [512, 512]
start = time.time()
sampler.UpdatePipeline()
sampled = time.time()
image.UpdatePipeline()
pictured = time.time()
sampler.Seed = 7
sampler.UpdatePipeline()
resampled = time.time()
image.UpdatePipeline()
again = time.time()
print('tornado %d^3, %d points: sampler %.2f s (set-up, the choice of method, draws), X-ray 512^2 %.2f s, '
      'first picture %.2f s; after a new Seed: sampler %.2f s, picture %.2f s'
      % (dimension, points, sampled - start, pictured - sampled, pictured - start,
         resampled - pictured, again - resampled))
if volume:
    view = CreateRenderView(ViewSize=[512, 512])
    Delete(image)
    Delete(sampler)
    start = time.time()
    display = Show(tornado, view)
    display.SetRepresentationType('Volume')
    ColorBy(display, ('POINTS', 'VelocityMagnitude'))
    opacity = GetOpacityTransferFunction('VelocityMagnitude')
    opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]
    view.ResetCamera()
    Render(view)
    first = time.time()
    camera = view.GetActiveCamera()
    camera.Azimuth(30)
    Render(view)
    second = time.time()
    print('ParaView Volume representation, the same %d^3 array and opacity, 512^2: first frame '
          '%.2f s (Show to the first Render), next frame %.2f s (mapper %s)'
          % (dimension, first - start, second - first, display.VolumeRenderingMode))
