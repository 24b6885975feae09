"""Seconds to the first picture of a big volume in a render view, step by step (issue 28):
the tornado's VelocityMagnitude (float, in memory; its own data information gathered before
the clock starts) through the funnel, a Metropolis Point Sampler asked for N points, then
  - its update, ParaView's data information of port 0 and of port 1, Show as a Metropolis
    Image (the default model) in a new 512 x 512 render view, the first Render, and a Render
    after a camera move;
  - with `preview`: the same with PreviewPoints = 1M (what the GUI's behaviour sets), the
    preview's update to its first Render, then the full run asked for (RefinePreview) and
    its Render;
  - with `outline`: the tornado shown in the view as an Outline and rendered before the
    clock starts, as in the GUI, where Apply on the source has already shown it (the view's
    window exists and ParaView has made its representation types once): then the clock
    measures what Apply on the sampler costs there.

    xvfb-run -a pvpython Testing/Benchmarks/view_first_picture.py <MetropolisSampling.so>
        [dimension 1024] [points 10000000] [preview] [outline]
"""
import sys
import time

from paraview.simple import *  # noqa: F401,F403

plugin = sys.argv[1]
dimension = int(sys.argv[2]) if len(sys.argv) > 2 else 1024
points = int(sys.argv[3]) if len(sys.argv) > 3 else 10000000
preview = 'preview' in sys.argv[4:]
outline = 'outline' in sys.argv[4:]
ns = globals()
LoadPlugin(plugin, remote=False, ns=ns)
tornado = ns['TornadoSource'](Dimensions=[dimension] * 3, GenerateVelocity=0)
tornado.UpdatePipeline()
start = time.time()
tornado.GetDataInformation().GetNumberOfPoints()
print('%d^3 tornado: ParaView\'s data information %.2f s (before the clock)' % (dimension, time.time() - start))
opacity = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
sampler = ns['MetropolisPointSampler'](Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                       TransferFunction=opacity, FollowColorMapOpacity=0,
                                       NumberOfPoints=points)
if preview:
    sampler.SMProxy.GetProperty('PreviewPoints').SetElement(0, 1000000)
    sampler.SMProxy.UpdateVTKObjects()
view = CreateRenderView()
view.ViewSize = [512, 512]
if outline:
    Show(tornado, view, Representation='Outline')
    Render(view)
t0 = time.time()
sampler.UpdatePipeline()
t1 = time.time()
sampler.GetDataInformation(0).GetNumberOfPoints()
t2 = time.time()
sampler.GetDataInformation(1).GetNumberOfPoints()
t3 = time.time()
Show(sampler, view)
t4 = time.time()
Render(view)
t5 = time.time()
sampler.SMProxy.UpdatePropertyInformation()
shown = sampler.SMProxy.GetProperty('PreviewShown').GetElement(0)
print('%s: update %.2f s, port 0 information %.2f s, port 1 information %.2f s, Show %.2f s, '
      'first Render %.2f s: the first picture %.2f s after the update began'
      % ('preview' if shown else 'full run', t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t5 - t0))
if shown:
    sampler.SMProxy.InvokeCommand('RefinePreview')
    sampler.SMProxy.MarkModified(sampler.SMProxy)
    t0 = time.time()
    sampler.UpdatePipeline()
    t1 = time.time()
    Render(view)
    t2 = time.time()
    print('then the full run: update %.2f s, Render %.2f s' % (t1 - t0, t2 - t1))
view.CameraPosition = [30, 20, 40]
t0 = time.time()
Render(view)
print('a Render after a camera move %.2f s' % (time.time() - t0))
